"""The world model follows the task: a skill that tells the planner what the tree has changed.

The environment model (configs/environment.yaml) names its shapes; which of them are there is
the run's world state (``SkillContext.world``), and every planned motion keeps out of those.
``UpdateWorld`` switches shapes on and off where a tree changes the board: the battery lid
stands open, the plug has moved to the target port, a part is held in the hand.
"""

from __future__ import annotations

from dataclasses import dataclass

from py_trees.common import Status

from configs.schema import param
from skills.base import Skill, SkillParams, timeout_field
from skills.context import SkillConfigs
from skills.registry import register


@dataclass(frozen=True)
class UpdateWorldParams(SkillParams):
    add: tuple[str, ...] = param(
        (),
        doc="shapes of configs/environment.yaml that are there from now on (an obstacle the "
        "task put there; an attached shape: a part now held in the hand)",
    )
    remove: tuple[str, ...] = param(
        (),
        doc="shapes of configs/environment.yaml that are gone from now on (a part taken away, "
        "a part let go of)",
    )
    timeout_s: float = timeout_field(1.0)

    def __post_init__(self) -> None:
        both = sorted(set(self.add) & set(self.remove))
        if both:
            raise ValueError(f"remove: {both[0]} is also in add")


@register
class UpdateWorld(Skill):
    """Switch shapes of the planner's environment model (configs/environment.yaml) on
    (``add``) and off (``remove``); it succeeds at once. Planned motions from then on keep
    out of what is there now: put it right after the skill that changed the board."""

    Params = UpdateWorldParams
    summary = "tell the planner what the task changed: environment shapes on and off"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}

    @classmethod
    def check(cls, params: SkillParams, configs: SkillConfigs) -> tuple[str, str] | None:
        for key in ("add", "remove"):
            for name in getattr(params, key):
                problem = configs.environment.unknown_shape(name)
                if problem is not None:
                    return key, problem
        return None

    def precondition(self) -> str | None:
        p = self.params
        for name in (*p.add, *p.remove):  # type: ignore[attr-defined]
            problem = self.ctx.environment.unknown_shape(name)
            if problem is not None:
                return problem
        return None

    def start(self) -> None:
        p = self.params
        add, remove = p.add, p.remove  # type: ignore[attr-defined]
        added, removed = self.ctx.update_world(add, remove)
        parts = [
            f"{what} {', '.join(names)}"
            for what, names in (("added", added), ("removed", removed))
            if names
        ]
        same = [f"{n} already there" for n in dict.fromkeys(add) if n not in added]
        same += [f"{n} already gone" for n in dict.fromkeys(remove) if n not in removed]
        text = f"world: {'; '.join(parts)}" if parts else "world unchanged"
        if same:
            text += f" ({', '.join(same)})"
        # the SUCCESS event of the run's log carries it
        self.feedback_message = text

    def step(self) -> Status:
        return Status.SUCCESS
