"""Build a py_trees tree from validated NodeSpecs, wiring every port to its blackboard key."""

from __future__ import annotations

import py_trees
from py_trees.ports import PortsMixin

from skills.context import SkillContext
from skills.registry import get_skill
from skills.retry_adapt import RetryAdaptPose
from trees.spec import NodeSpec


def build_node(spec: NodeSpec, ctx: SkillContext) -> py_trees.behaviour.Behaviour:
    """The py_trees behaviour for ``spec`` (recursively), ports set up on the blackboard."""
    children = [build_node(c, ctx) for c in spec.children]
    o = spec.options
    node: py_trees.behaviour.Behaviour
    if spec.kind == "sequence":
        node = py_trees.composites.Sequence(spec.name, memory=o["memory"], children=children)
    elif spec.kind == "selector":
        node = py_trees.composites.Selector(spec.name, memory=o["memory"], children=children)
    elif spec.kind == "parallel":
        policy = (
            py_trees.common.ParallelPolicy.SuccessOnAll()
            if o["policy"] == "all"
            else py_trees.common.ParallelPolicy.SuccessOnOne()
        )
        node = py_trees.composites.Parallel(spec.name, policy=policy, children=children)
    elif spec.kind == "retry":
        node = py_trees.decorators.Retry(spec.name, children[0], o["num_failures"])
    elif spec.kind == "timeout":
        node = SimTimeout(spec.name, children[0], o["duration"], ctx)
    elif spec.kind == "inverter":
        node = py_trees.decorators.Inverter(spec.name, children[0])
    elif spec.kind == "retry_adapt":
        node = RetryAdaptPose(spec.name, children[0], ctx=ctx, params=spec.params)
    else:
        node = get_skill(spec.skill)(name=spec.name, ctx=ctx, params=spec.params)
    if isinstance(node, PortsMixin):
        node.setup_ports({port: "/" + key for port, key in spec.ports.items()})
    return node


class SimTimeout(py_trees.decorators.Decorator):
    """Fail the child after ``duration`` s of the robot's clock (simulated time in simulation;
    py_trees' own Timeout reads the wall clock)."""

    def __init__(
        self, name: str, child: py_trees.behaviour.Behaviour, duration: float, ctx: SkillContext
    ) -> None:
        super().__init__(name=name, child=child)
        self.duration = duration
        self.ctx = ctx
        self._t0 = 0.0

    def initialise(self) -> None:
        self._t0 = self.ctx.now()

    def update(self) -> py_trees.common.Status:
        if self.ctx.now() - self._t0 > self.duration:
            self.feedback_message = f"timed out after {self.duration:g} s"
            self.decorated.stop(py_trees.common.Status.INVALID)
            return py_trees.common.Status.FAILURE
        return self.decorated.status
