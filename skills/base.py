"""The situated skill: a py_trees behaviour with declared parameters and ports, pre- and
postconditions that give a reason (cognizant failure), a timeout, and a record for the report.

Life of a skill tick by tick (never blocking):
``initialise`` checks the precondition and calls ``start`` (which starts a controller or a
gripper command); each ``update`` checks the timeout and calls ``step``, which watches progress
and returns RUNNING, SUCCESS or FAILURE; on SUCCESS the postcondition is checked; ``terminate``
records the outcome. Subclasses override ``precondition``, ``start``, ``step``,
``postcondition`` and, if they must clean up, ``finish``.

What every skill shares lives here too: the hand pose from the encoders, the torque now
commanded (so a new controller starts smoothly), whether the arm has stopped, and the calls
that go through the run's hooks (events, captures, controllers, outputs).
"""

from __future__ import annotations

import contextlib
import dataclasses
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import py_trees
import yaml
from numpy.typing import NDArray
from py_trees.common import Status
from py_trees.ports import PortsMixin

from configs.errors import RgcError
from configs.schema import build, param
from control.interfaces import Controller
from perception.interfaces import RgbdFrame
from skills.context import SkillConfigs, SkillContext, SkillRecord

#: rad/s on every joint: the arm counts as stopped
SETTLED_SPEED = 0.02


def timeout_field(default: float) -> Any:
    """A skill's ``timeout_s`` (s) with its bound (> 0), meaning and unit: a subclass that
    changes the default through this keeps the base class's validation."""
    return param(
        default,
        doc="the skill fails after this long from its start",
        unit="s",
        lo=0.0,
        open_lo=True,
    )


@dataclass(frozen=True)
class SkillParams:
    """Parameters every skill has. Subclasses' Params dataclasses extend this one and change
    the default timeout with ``timeout_s: float = timeout_field(...)``. Every field is declared
    with ``configs.schema.param`` (bounds, meaning, unit: what ``rgc skills`` shows)."""

    timeout_s: float = timeout_field(30.0)


class SkillFailure(RgcError):
    """Raised inside a skill's hooks to fail it with a reason."""


class Skill(PortsMixin, py_trees.behaviour.Behaviour):
    """Base of every skill (abstract: subclasses declare INPUT_PORTS and OUTPUT_PORTS).

    Args:
        name: the node's name in the tree (unique).
        ctx: the shared SkillContext.
        params: a ``Params`` instance, or its fields as keyword arguments.
    """

    Params: ClassVar[type[SkillParams]] = SkillParams
    #: one-line description shown by ``rgc skills`` and in exported XML
    summary: ClassVar[str] = ""

    def __init__(
        self,
        name: str | None = None,
        ctx: SkillContext | None = None,
        params: SkillParams | None = None,
        behaviour_class_name: str | None = None,
        **kwargs: Any,
    ) -> None:
        super().__init__(
            name=name or type(self).__name__, behaviour_class_name=behaviour_class_name
        )
        if ctx is None:
            raise TypeError(f"{type(self).__name__} needs a SkillContext (ctx=...)")
        self.ctx = ctx
        if params is None:
            params = build(self.Params, coerce_strings(self.Params, kwargs), f"skill {self.name}")
        elif kwargs:
            raise TypeError("give either params or keyword parameters, not both")
        self.params = params
        self.record = ctx.records.setdefault(self.name, SkillRecord(name=self.name))
        self._t0 = 0.0
        self._failure: str | None = None

    # -- hooks for subclasses ----------------------------------------------------------------
    @classmethod
    def check(cls, params: SkillParams, configs: SkillConfigs) -> tuple[str, str] | None:
        """Why ``params`` cannot work with the user's configs, as (parameter, problem), or
        None. Called when a tree is loaded (``rgc validate``), before anything runs."""
        return None

    def precondition(self) -> str | None:
        """Why the skill cannot start now, or None."""
        return None

    def start(self) -> None:
        """Start the skill's action (a controller, a gripper command). Never blocks."""

    def step(self) -> Status:
        """Watch the action; RUNNING, SUCCESS or FAILURE (raise SkillFailure for a reason)."""
        return Status.SUCCESS

    def postcondition(self) -> str | None:
        """Why the skill's effect is not there although the action finished, or None."""
        return None

    def finish(self, status: Status) -> None:
        """Clean up after SUCCESS, FAILURE or preemption (INVALID)."""

    # -- the py_trees life -------------------------------------------------------------------
    @property
    def elapsed(self) -> float:
        return self.ctx.now() - self._t0

    def fail(self, reason: str) -> Status:
        self._failure = reason
        self.feedback_message = reason
        return Status.FAILURE

    def initialise(self) -> None:
        self._t0 = self.ctx.now()
        self._failure = None
        self.feedback_message = ""
        rec = self.record
        rec.attempts += 1
        rec.t_start, rec.t_end, rec.status, rec.message = self._t0, None, "RUNNING", ""
        self.ctx.hooks.event(self._t0, self.name, f"start (attempt {rec.attempts})")
        reason = self.precondition()
        if reason is not None:
            self._failure = f"precondition: {reason}"
            return
        try:
            self.start()
        except RgcError as exc:
            self._failure = str(exc)

    def update(self) -> Status:
        if self._failure is not None:
            return self.fail(self._failure)
        if self.elapsed > self.params.timeout_s:
            return self.fail(f"timeout after {self.params.timeout_s:g} s")
        try:
            status = self.step()
        except RgcError as exc:
            return self.fail(str(exc))
        if status == Status.SUCCESS:
            reason = self.postcondition()
            if reason is not None:
                return self.fail(f"postcondition: {reason}")
        return status

    def terminate(self, new_status: Status) -> None:
        self.finish(new_status)
        rec = self.record
        if new_status == Status.INVALID and rec.status in ("SUCCESS", "FAILURE"):
            # a parent resetting a finished child (a selector moving on, Algorithm 1 running
            # its child again): the record keeps the outcome
            return
        rec.t_end = self.ctx.now()
        rec.status = new_status.name
        if new_status == Status.FAILURE:
            rec.message = self._failure or self.feedback_message
        elif new_status == Status.SUCCESS:
            rec.message = self.feedback_message
        self.ctx.hooks.event(rec.t_end, self.name, f"{new_status.name} {rec.message}".rstrip())

    # -- helpers -----------------------------------------------------------------------------
    def input(self, port: str) -> Any:
        """Read an input port; a missing value fails the skill with the port's name."""
        try:
            return self.get_input(port)
        except Exception as exc:  # py_trees raises NoDataAvailable/KeyError
            raise SkillFailure(f"input port '{port}' has no data ({type(exc).__name__})") from None

    def optional_input(self, port: str) -> Any:
        """Read an optional input port; None when it holds no data."""
        try:
            return self.get_input(port)
        except Exception:  # py_trees raises NoDataAvailable or KeyError
            return None

    def output(self, port: str, value: Any) -> None:
        """Write a declared output port (and tell the run's observers)."""
        self._set_output(port, value)
        self.ctx.hooks.output(self.name, port, value)

    def event(self, text: str) -> None:
        """A line of the run's log from this skill, at the robot's time."""
        self.ctx.hooks.event(self.ctx.now(), self.name, text)

    def capture(self) -> RgbdFrame:
        """A camera capture (the run's observers see it)."""
        frame = self.ctx.camera.capture()
        self.ctx.hooks.capture(self.name, frame)
        return frame

    @contextlib.contextmanager
    def computing(self, what: str) -> Iterator[None]:
        """Time the wall clock spent in the block as compute of kind ``what`` (``detection``,
        ``ik``, ``planning``), reported to the run's observers even if the block raises."""
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.ctx.hooks.compute(self.name, self.ctx.now(), what, time.perf_counter() - t0)

    def set_controller(self, controller: Controller | None) -> None:
        """Run ``controller`` on the robot from the next 1 kHz cycle (None: brakes)."""
        self.ctx.robot.set_controller(controller)
        self.ctx.controller = controller
        self.ctx.hooks.controller(self.name, self.ctx.now(), controller)

    def hand_pose(self) -> NDArray[np.float64]:
        """``base_T_ee`` from the joint encoders (the robot model's forward kinematics)."""
        s = self.ctx.robot.state()
        return self.ctx.model.fk(s.q, s.gripper_width)

    def previous_user_torque(self) -> NDArray[np.float64]:
        """The gravity-free torque now commanded, Nm, so the next controller starts smoothly.

        Where the robot still runs the last controller a skill set (its last torque is the
        one commanded), that controller's own gravity-free torque: with the gravity of the
        state it saw. The state read here is a cycle newer, and its gravity moved the rate
        limit's start by up to 1 % of a cycle's step at a handover (benchmarks/robot_limits.py).
        """
        s = self.ctx.robot.state()
        limiter = getattr(self.ctx.controller, "limiter", None)
        if limiter is not None:
            last = limiter.last
            # set and not yet run (a hold set by the skill that just ended): where it would
            # have started from, unless the brakes have since taken over (no torque)
            if (
                np.array_equal(last, s.tau_commanded)
                if last is not None
                else bool(np.any(s.tau_commanded))
            ):
                return np.array(limiter.previous, dtype=float)
        return s.tau_commanded - self.ctx.model.gravity(s.q, s.gripper_width)

    def settled(self, speed: float = SETTLED_SPEED) -> bool:
        """The arm has stopped: every joint slower than ``speed`` rad/s."""
        return bool(np.max(np.abs(self.ctx.robot.state().dq)) < speed)


def coerce_strings(cls: type, values: dict[str, Any]) -> dict[str, Any]:
    """Parameters given as text (XML attributes: "0.5", "true", "0.04;0;0.02") as YAML values,
    except for the fields that are strings."""
    seq_fields = {f.name for f in dataclasses.fields(cls) if "tuple" in str(f.type)}
    text_fields = {
        f.name
        for f in dataclasses.fields(cls)
        if ("str" in str(f.type) or "Literal" in str(f.type)) and f.name not in seq_fields
    }
    out = {}
    for key, value in values.items():
        if isinstance(value, str) and key not in text_fields:
            if ";" in value:
                value = [yaml.safe_load(v) for v in value.split(";")]
            elif value.strip() == "" and key in seq_fields:
                value = []
            else:
                value = yaml.safe_load(value)
                if key in seq_fields and not isinstance(value, list):
                    value = [value]
        out[key] = value
    return out


def as_pose(value: Any) -> np.ndarray:
    """A 4x4 pose from a blackboard value, or SkillFailure."""
    arr = np.asarray(value, dtype=float)
    if arr.shape != (4, 4) or not np.all(np.isfinite(arr)):
        raise SkillFailure(f"expected a finite 4x4 pose, got shape {arr.shape}")
    return arr
