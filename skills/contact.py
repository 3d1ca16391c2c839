"""Contact skills on the PCAC (Algorithm 2): press, insert with the wiggle, turn, pull out.

Each starts a PCAC with the parameters of one task of configs/pcac.yaml (the task frame is the
hand frame at start, so +z points out of the fingers) and watches it: the paper's Task
Supervisor (the force reached when pressing) and Algorithm 1's insertion check (depth z_lim
reached before t_lim).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from py_trees.common import Status

from configs.schema import bounds
from control.pcac import Pcac
from skills.base import Skill, SkillFailure, SkillParams
from skills.motion import hand_pose, previous_user_torque
from skills.registry import register


class _PcacSkill(Skill):
    """Shared: start a PCAC from configs/pcac.yaml, track the hand in the task frame."""

    pcac_task: str = "hold"
    pcac: Pcac | None = None

    def _start_pcac(self, force_override: dict[int, float] | None = None) -> None:
        name = getattr(self.params, "pcac", self.pcac_task)
        if name not in self.ctx.pcac:
            raise SkillFailure(
                f"no PCAC task '{name}' in pcac.yaml; known: {sorted(self.ctx.pcac)}"
            )
        params = self.ctx.pcac[name]
        if force_override:
            force = list(params.force)
            for axis, value in force_override.items():
                force[axis] = value
            params = dataclasses.replace(params, force=tuple(force))
        self.pcac = Pcac(self.ctx.model, params, previous_user_torque=previous_user_torque(self))
        self.ctx.robot.set_controller(self.pcac)
        self.T0 = hand_pose(self)

    def finish(self, status: Status) -> None:
        """Hand over to a pure impedance hold where the hand is now: a force-controlled axis
        left running would keep pushing (or turning) through whatever skill comes next."""
        if getattr(self, "pcac", None) is None:
            return
        hold = self.ctx.pcac.get("hold")
        if hold is not None and self.ctx.robot.state() is not None:
            self.ctx.robot.set_controller(
                Pcac(self.ctx.model, hold, previous_user_torque=previous_user_torque(self))
            )
        self.pcac = None

    def travel(self) -> np.ndarray:
        """Hand displacement since start in the start hand frame, m."""
        T = hand_pose(self)
        return self.T0[:3, :3].T @ (T[:3, 3] - self.T0[:3, 3])

    def turned(self) -> float:
        """Rotation about the start hand frame's z since start, rad."""
        R = self.T0[:3, :3].T @ hand_pose(self)[:3, :3]
        return math.atan2(R[1, 0], R[0, 0])


@dataclass(frozen=True)
class PressButtonParams(SkillParams):
    pcac: str = "press_button"
    force: float = field(default=10.0, metadata=bounds(lo=0.0, hi=40.0, open_lo=True))
    hold_s: float = field(default=0.3, metadata=bounds(lo=0.0))
    max_travel: float = field(default=0.03, metadata=bounds(lo=0.0, open_lo=True))
    reached: float = field(default=0.9, metadata=bounds(lo=0.1, hi=1.0))
    timeout_s: float = 6.0


@register
class PressButton(_PcacSkill):
    """Press along the hand's z with ``force`` N; the Task Supervisor's check: the estimated
    contact force stays at least ``reached`` x force for ``hold_s`` s."""

    Params = PressButtonParams
    summary = "press with a force until the force is reached and held"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        self._start_pcac({2: self.params.force})
        self._held_since: float | None = None

    def step(self) -> Status:
        p = self.params
        depth = float(self.travel()[2])
        if depth > p.max_travel:
            return self.fail(
                f"no contact within {p.max_travel * 1e3:.0f} mm (pressed {depth * 1e3:.0f} mm)"
            )
        force = float(self.pcac.applied_wrench[2])
        if force >= p.reached * p.force:
            now = self.ctx.now()
            self._held_since = self._held_since if self._held_since is not None else now
            if now - self._held_since >= p.hold_s:
                self.feedback_message = f"{force:.1f} N held {p.hold_s:g} s"
                return Status.SUCCESS
        else:
            self._held_since = None
        return Status.RUNNING


@dataclass(frozen=True)
class InsertParams(SkillParams):
    pcac: str = "insert_key"
    z_lim: float = field(default=0.01, metadata=bounds(lo=0.0, open_lo=True))
    t_lim: float = field(default=6.0, metadata=bounds(lo=0.0, open_lo=True))
    timeout_s: float = 10.0


@register
class Insert(_PcacSkill):
    """Insert along the hand's z with the PCAC's force and wiggle (insertionTask): success
    once the hand has gone ``z_lim`` m deeper than at start, failure at ``t_lim`` s
    (Algorithm 1, lines 4-8)."""

    Params = InsertParams
    summary = "PCAC insertion with wiggle: success at depth z_lim, failure at t_lim"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        self._start_pcac()

    def step(self) -> Status:
        depth = float(self.travel()[2])
        if depth >= self.params.z_lim:
            self.feedback_message = f"inserted {depth * 1e3:.1f} mm"
            return Status.SUCCESS
        if self.elapsed >= self.params.t_lim:
            return self.fail(
                f"not inserted after {self.params.t_lim:g} s: {depth * 1e3:.1f} of "
                f"{self.params.z_lim * 1e3:.1f} mm"
            )
        return Status.RUNNING


@dataclass(frozen=True)
class TurnParams(SkillParams):
    pcac: str = "turn_key"
    angle_deg: float = field(default=90.0, metadata=bounds(lo=-180.0, hi=180.0))
    torque: float = field(default=0.25, metadata=bounds(lo=0.0, hi=3.0, open_lo=True))
    timeout_s: float = 8.0


@register
class Turn(_PcacSkill):
    """Turn about the hand's z by ``angle_deg`` with a PCAC torque (the key)."""

    Params = TurnParams
    summary = "turn about the tool axis with a torque until an angle is reached"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        p = self.params
        self._start_pcac({5: math.copysign(p.torque, p.angle_deg)})

    def step(self) -> Status:
        turned = math.degrees(self.turned())
        if abs(turned) >= abs(self.params.angle_deg) and turned * self.params.angle_deg > 0:
            self.feedback_message = f"turned {turned:.0f} deg"
            return Status.SUCCESS
        return Status.RUNNING


@dataclass(frozen=True)
class PullOutParams(SkillParams):
    pcac: str = "pull_out"
    distance: float = field(default=0.02, metadata=bounds(lo=0.0, open_lo=True))
    force: float = field(default=15.0, metadata=bounds(lo=0.0, hi=40.0, open_lo=True))
    timeout_s: float = 5.0


@register
class PullOut(_PcacSkill):
    """Pull the held part out along the hand's -z with ``force`` N until it moved
    ``distance`` m (the plug, a cell)."""

    Params = PullOutParams
    summary = "pull a held part out with a force until it moved a distance"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        self._start_pcac({2: -self.params.force})

    def step(self) -> Status:
        pulled = -float(self.travel()[2])
        if pulled >= self.params.distance:
            self.feedback_message = f"pulled {pulled * 1e3:.0f} mm"
            return Status.SUCCESS
        return Status.RUNNING

    def postcondition(self) -> str | None:
        if not self.ctx.gripper.state().is_grasped:
            return "the part slipped out of the fingers"
        return None
