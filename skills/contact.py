"""Contact skills on the PCAC (Algorithm 2): press, insert with the wiggle (and a spiral
search), turn, pull out.

Each starts a PCAC with the parameters of one task of configs/pcac.yaml (the task frame is the
hand frame at start, so +z points out of the fingers) and watches it: the paper's Task
Supervisor (the force reached when pressing) and Algorithm 1's insertion check (depth z_lim
reached before t_lim).

One owner for each force: configs/pcac.yaml holds every task's desired forces and torques.
A skill parameter that names a force (PressButton ``force``, Turn ``torque``, PullOut
``force``, Insert ``search_force``) is left out by default, and then the PCAC task's value is
used; set in a tree, it replaces that value on its one axis, explicitly (Insert's only while
it searches: once the part is in, the task's force pushes it home). Nothing else changes a
force. A tree is refused when it names a PCAC task that does not exist, or overrides a force
on an axis the task controls by stiffness (where a force would be dead).
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from py_trees.common import Status
from py_trees.ports import PortInformation

from configs.schema import bounds, param
from control.pcac import ArchimedeanSpiral, Pcac
from control.pcac_config import AXES, PcacParams
from skills.base import Skill, SkillFailure, SkillParams, timeout_field
from skills.context import SkillConfigs
from skills.registry import register

#: a force parameter's bounds, N (None: the PCAC task's value)
_FORCE = bounds(lo=0.0, hi=40.0, open_lo=True)
_PCAC_DOC = "the PCAC task of configs/pcac.yaml that drives the skill (stiffness, forces, wiggle)"


class _PcacSkill(Skill):
    """Shared: start a PCAC from configs/pcac.yaml, track the hand in the task frame.

    ``FORCE_PARAMS`` maps a force parameter of the skill's Params to the task-frame axis it
    sets (0..5: x, y, z, rx, ry, rz).
    """

    FORCE_PARAMS: dict[str, int] = {}
    pcac: Pcac | None = None

    @classmethod
    def check(cls, params: SkillParams, configs: SkillConfigs) -> tuple[str, str] | None:
        name = params.pcac  # type: ignore[attr-defined]
        if name not in configs.pcac:
            return "pcac", f"no PCAC task '{name}' in pcac.yaml; known: {sorted(configs.pcac)}"
        task = configs.pcac[name]
        for key, axis in cls.FORCE_PARAMS.items():
            if getattr(params, key) is not None and not task.force_axes[axis]:
                return key, (
                    f"PCAC task '{name}' controls axis {AXES[axis]} by stiffness "
                    f"({task.stiffness[axis]:g}); a force there would be dead"
                )
        return None

    def pcac_task(self) -> PcacParams:
        """The PCAC task of the ``pcac`` parameter, or SkillFailure."""
        name = self.params.pcac  # type: ignore[attr-defined]
        if name not in self.ctx.pcac:
            raise SkillFailure(
                f"no PCAC task '{name}' in pcac.yaml; known: {sorted(self.ctx.pcac)}"
            )
        return self.ctx.pcac[name]

    def _start_pcac(self, force_override: dict[int, float] | None = None) -> None:
        params = self.pcac_task()
        if force_override:
            force = list(params.force)
            for axis, value in force_override.items():
                force[axis] = value
            try:
                params = dataclasses.replace(params, force=tuple(force))
            except ValueError as exc:  # a force on a stiff axis: check() refuses it in trees
                raise SkillFailure(f"PCAC task '{self.params.pcac}': {exc}") from None
        self.pcac = Pcac(self.ctx.model, params, previous_user_torque=self.previous_user_torque())
        self.set_controller(self.pcac)
        self.T0 = self.hand_pose()

    def finish(self, status: Status) -> None:
        """Hand over to a pure impedance hold where the hand is now: a force-controlled axis
        left running would keep pushing (or turning) through whatever skill comes next."""
        if getattr(self, "pcac", None) is None:
            return
        hold = self.ctx.pcac.get("hold")
        if hold is not None and self.ctx.robot.state() is not None:
            self.set_controller(
                Pcac(self.ctx.model, hold, previous_user_torque=self.previous_user_torque())
            )
        self.pcac = None

    def travel(self) -> np.ndarray:
        """Hand displacement since start in the start hand frame, m."""
        T = self.hand_pose()
        return self.T0[:3, :3].T @ (T[:3, 3] - self.T0[:3, 3])

    def turned(self) -> float:
        """Rotation about the start hand frame's z since start, rad."""
        R = self.T0[:3, :3].T @ self.hand_pose()[:3, :3]
        return math.atan2(R[1, 0], R[0, 0])


#: rad/s on every joint: the pressing hand has stopped (the cap bottomed out)
PRESS_STILL = 0.01


@dataclass(frozen=True)
class PressButtonParams(SkillParams):
    pcac: str = param("press_button", doc=_PCAC_DOC)
    force: float | None = param(
        None,
        doc="the press along the hand's z (left out: the PCAC task's z force)",
        unit="N",
        **_FORCE,
    )
    hold_s: float = param(
        0.3, doc="the contact force must stay reached this long", unit="s", lo=0.0
    )
    max_travel: float = param(
        0.03,
        doc="fail when the hand has moved this deep along its z (no contact within it)",
        unit="m",
        lo=0.0,
        open_lo=True,
    )
    reached: float = param(
        0.9,
        doc="the estimated contact force must reach this fraction of the press force",
        lo=0.1,
        hi=1.0,
    )
    timeout_s: float = timeout_field(6.0)


@register
class PressButton(_PcacSkill):
    """Press along the hand's z with ``force`` N; the Task Supervisor's check: the estimated
    contact force stays at least ``reached`` x force for ``hold_s`` s with the hand still."""

    Params = PressButtonParams
    summary = "press with a force until the force is reached and held"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}
    FORCE_PARAMS = {"force": 2}

    def start(self) -> None:
        force = self.params.force
        self._force = self.pcac_task().force[2] if force is None else force
        self._start_pcac({2: self._force})
        self._held_since: float | None = None

    def step(self) -> Status:
        p = self.params
        depth = float(self.travel()[2])
        if depth > p.max_travel:
            return self.fail(
                f"no contact within {p.max_travel * 1e3:.0f} mm (pressed {depth * 1e3:.0f} mm)"
            )
        force = float(self.pcac.applied_wrench[2])
        # held with the hand still: while it moves, the estimate also holds the joints'
        # sliding friction (a press read 9.9 N with the cap 1.4 of its 4 mm down, seed 9002)
        if force >= p.reached * self._force and self.settled(PRESS_STILL):
            now = self.ctx.now()
            self._held_since = self._held_since if self._held_since is not None else now
            if now - self._held_since >= p.hold_s:
                self.feedback_message = f"{force:.1f} N held {p.hold_s:g} s"
                return Status.SUCCESS
        else:
            self._held_since = None
        return Status.RUNNING


#: the hand rests on a surface once its depth stayed within this band for REST_S, m
REST_BAND = 0.0002
#: s: see REST_BAND
REST_S = 0.15
#: at rest, the estimated contact force has reached this fraction of the push
REST_FORCE = 0.7
#: s after the spiral's end for the hand to catch up with its set point before giving up
SPIRAL_SETTLE_S = 0.3


@dataclass(frozen=True)
class InsertParams(SkillParams):
    pcac: str = param("insert_key", doc=_PCAC_DOC)
    z_lim: float = param(
        0.01,
        doc="success once the hand is this much deeper along its z than at the start",
        unit="m",
        lo=0.0,
        open_lo=True,
    )
    t_lim: float = param(
        6.0,
        doc="failure when not inserted after this long (with a search: not counting the "
        "time spent searching)",
        unit="s",
        lo=0.0,
        open_lo=True,
    )
    search: Literal["none", "spiral"] = param(
        "none",
        doc="once the part rests on the surface short of z_lim: none (push on until t_lim), "
        "or spiral (move it over the surface on an Archimedean spiral until it drops in)",
    )
    search_radius: float | None = param(
        None,
        doc="the spiral's outer radius (left out: 3 sigma of the board_belief port at the "
        "hand's start combined with grip_sigma, clipped to "
        "search_radius_min..search_radius_max; without a belief, search_radius_max)",
        unit="m",
        lo=0.0,
        hi=0.02,
        open_lo=True,
    )
    search_radius_min: float = param(
        0.001, doc="the least radius taken from the board belief", unit="m", lo=0.0, hi=0.02
    )
    search_radius_max: float = param(
        0.004,
        doc="the largest radius taken from the board belief (and the radius without one)",
        unit="m",
        lo=0.0,
        hi=0.02,
        open_lo=True,
    )
    grip_sigma: float = param(
        0.0,
        doc="the part's own lateral uncertainty in the grip (1 sigma), added to the board "
        "belief's in quadrature for the spiral's radius: where the fingers do not centre the "
        "part, it keeps its place in the holder (a part anywhere within +-c of its holder's "
        "play: c / sqrt(3))",
        unit="m",
        lo=0.0,
        hi=0.01,
    )
    search_pitch: float = param(
        0.0005,
        doc="the spiral's distance between turns: below twice the largest miss the hole "
        "still takes in (its clearance, plus the part's lead-in)",
        unit="m",
        lo=0.0,
        hi=0.01,
        open_lo=True,
    )
    search_speed: float = param(
        0.005,
        doc="the set point's speed along the spiral",
        unit="m/s",
        lo=0.0,
        hi=0.05,
        open_lo=True,
    )
    search_force: float | None = param(
        None,
        doc="the push along the hand's z until the part is in (left out: the PCAC task's z "
        "force); lighter than the insertion's, so that the part slides over the surface "
        "behind the spiral instead of sticking by friction",
        unit="N",
        **_FORCE,
    )
    approach_force: float | None = param(
        None,
        doc="the push along the hand's z on the way down to the surface, before the search "
        "(left out: search_force). A light push may not move the arm at all: the joints' "
        "friction holds it, and the force observer takes the friction for a contact (a key "
        "held 1.5-2.7 mm below its start at 3 N, where the cylinder lies 2.5-9 mm below, was "
        "searched for in the air)",
        unit="N",
        **_FORCE,
    )
    drop: float = param(
        0.0015,
        doc="the part is in once the hand is this much deeper than where it first rested on "
        "the surface: the spiral stops where the hand is and the PCAC task's force pushes on "
        "to z_lim; more than any step the part may drop down short of its hole (the key's "
        "guide opening, 5 mm above the keyway)",
        unit="m",
        lo=0.0,
        hi=0.02,
        open_lo=True,
    )
    rest_from: float = param(
        0.0,
        doc="a rest counts as the part on the surface only this deep from the start: the "
        "pre-insertion pose's gap to the surface less its uncertainty (the part's place in "
        "the grip, the board belief). Shallower, the part is still in the air, held by the "
        "joints' friction while the push builds up (a plug 3.5 mm above its port was taken "
        "to rest at 0.3 mm, and the spiral dragged it off the mouth): the push goes on",
        unit="m",
        lo=0.0,
        hi=0.05,
    )
    in_from: float | None = param(
        None,
        doc="with a search: the part is in once the hand is this deep from the start "
        "without having rested (deeper than the surface can lie: the pre-insertion gap plus "
        "its uncertainty, plus drop), and the PCAC task's force pushes it on as after a "
        "found search. A part that slides straight in under the search's light push can "
        "stall in its hole's friction short of z_lim, never resting on the surface (a cell "
        "stopped at 24.4 of 26 mm at 3 N). Left out: only a rest and a drop tell",
        unit="m",
        lo=0.0,
        hi=0.1,
        open_lo=True,
    )
    press_s: float = param(
        0.0,
        doc="at a rest, first push this long with the PCAC task's force before searching: a "
        "part already in its hole's mouth (its nose wedged on the lead-in by friction, the "
        "plug's detent teeth on the port's walls), which the search's light push leaves "
        "where it is, goes in; a part on the surface stays, and the spiral starts (0: none)",
        unit="s",
        lo=0.0,
        hi=2.0,
    )
    seated_from: float | None = param(
        None,
        doc="with press_s: a rest this deep from the start that the press leaves where it is "
        "is the part at the bottom of its hole, seated short of z_lim: success instead of a "
        "spiral. The part's start height is only as good as its place in the grip along z and "
        "the board belief's depth (a plug seated 17.4 mm down where z_lim was 18 mm was "
        "searched for, pulled out and tried again). Deeper than any rest short of the seat "
        "(the plug's detent teeth: 9.5-10.8 mm). Left out: success only at z_lim",
        unit="m",
        lo=0.0,
        hi=0.1,
        open_lo=True,
    )
    timeout_s: float = timeout_field(10.0)

    def __post_init__(self) -> None:
        for name in ("in_from", "seated_from"):  # depths the search's phases act at
            depth = getattr(self, name)
            if depth is None:
                continue
            if self.search != "spiral":
                raise ValueError(f"{name} needs search: spiral (it acts in the search's phases)")
            if not self.rest_from < depth < self.z_lim:
                raise ValueError(
                    f"{name} ({depth:g} m) must lie between rest_from "
                    f"({self.rest_from:g} m) and z_lim ({self.z_lim:g} m)"
                )
        if self.seated_from is not None and self.press_s <= 0.0:
            raise ValueError("seated_from needs press_s: only a press tells the bottom")
        if self.search_radius_min > self.search_radius_max:
            raise ValueError(
                f"search_radius_min ({self.search_radius_min:g} m) is above "
                f"search_radius_max ({self.search_radius_max:g} m)"
            )
        if self.search == "spiral":
            # the largest it may be: 3 sigma of a belief is clipped to search_radius_max
            radius = self.search_radius_max if self.search_radius is None else self.search_radius
            spiral = ArchimedeanSpiral(self.search_pitch, self.search_speed, radius)
            search = self.press_s + spiral.duration + SPIRAL_SETTLE_S
            need = self.t_lim + search
            if self.timeout_s < need:
                raise ValueError(
                    f"timeout_s ({self.timeout_s:g} s) leaves no room for the search: t_lim "
                    f"{self.t_lim:g} s + the press and the spiral to r {radius * 1e3:.1f} mm "
                    f"{search:.1f} s; set timeout_s >= {need:.1f}"
                )


@register
class Insert(_PcacSkill):
    """Insert along the hand's z with the PCAC's force and wiggle (insertionTask): success
    once the hand has gone ``z_lim`` m deeper than at start, failure at ``t_lim`` s
    (Algorithm 1, lines 4-8).

    With ``search: spiral`` (a force-guided search, for a part that lands beside its hole
    when the board pose is a few mm off): it pushes with ``search_force``; once the hand has
    come to rest on the surface short of ``z_lim`` (its depth still for 0.15 s and the contact
    force reached), the PCAC's set point follows an Archimedean spiral in the task frame's
    x-y plane (the stiffness-controlled axes; z stays force-controlled). When the hand is
    ``drop`` deeper than where it rested, the tip is in: the set point stays at the hand, the
    task's force pushes on, and ``t_lim`` runs on. The time spent searching does not count
    towards ``t_lim`` (so ``timeout_s`` must hold t_lim plus the whole spiral: the parameters
    are refused otherwise). Failure once the spiral has reached its outer radius, naming it.
    Writes ``insert_pose`` (``base_T_ee`` at success).
    """

    Params = InsertParams
    summary = "PCAC insertion with wiggle (and spiral search): success at depth z_lim"
    INPUT_PORTS = {
        "board_belief": PortInformation(
            data_type=object,
            required=False,
            description="the board pose's belief (its lateral_sigma at the hand sizes the "
            "spiral search)",
        )
    }
    OUTPUT_PORTS = {
        "insert_pose": PortInformation(
            data_type=np.ndarray, description="base_T_ee (4x4) when inserted"
        )
    }
    FORCE_PARAMS = {"search_force": 2, "approach_force": 2}

    def start(self) -> None:
        p = self.params
        self._searching = p.search == "spiral"
        self._task_force = self.pcac_task().force[2]
        push = self._task_force
        if self._searching and p.search_force is not None:
            push = p.search_force
        self._push = push
        approach = push
        if self._searching and p.approach_force is not None:
            approach = p.approach_force
        self._start_pcac({2: approach} if approach != self._task_force else None)
        self._phase = "approach" if self._searching else "insert"
        self._rest_t, self._rest_depth = self.ctx.now(), 0.0
        self._search_t0: float | None = None
        self._search_s = 0.0  # time spent searching, s
        self._found_r: float | None = None
        self._spiral: ArchimedeanSpiral | None = None
        self._press_until: float | None = None  # the press before the spiral ends then
        self._radius_source = ""

    def _radius(self) -> float:
        """The spiral's outer radius, m, and (in ``_radius_source``) where it came from."""
        p = self.params
        if p.search_radius is not None:
            self._radius_source = "search_radius"
            return p.search_radius
        belief = self.optional_input("board_belief")
        sigma_of = getattr(belief, "lateral_sigma", None)
        if sigma_of is not None:
            sigma = float(sigma_of(self.T0[:3, 3].copy()))
            if math.isfinite(sigma) and sigma >= 0.0:
                self._radius_source = f"3 sigma of the board belief, sigma {sigma * 1e3:.2f} mm"
                if p.grip_sigma > 0.0:
                    self._radius_source += f", and of the grip, {p.grip_sigma * 1e3:.2f} mm"
                    sigma = math.hypot(sigma, p.grip_sigma)
                return min(max(3.0 * sigma, p.search_radius_min), p.search_radius_max)
        self._radius_source = "search_radius_max: no board belief"
        return p.search_radius_max

    def _lateral(self) -> float:
        """The hand's distance from its start position across its start z, m."""
        x, y, _ = self.travel()
        return math.hypot(float(x), float(y))

    def step(self) -> Status:
        p = self.params
        now = self.ctx.now()
        depth = float(self.travel()[2])
        if self._phase == "search":
            self._search_s = now - self._search_t0
        if depth >= p.z_lim:
            return self._inserted(depth)
        if self._phase == "approach":
            if p.in_from is not None and self._searching and depth >= p.in_from:
                self._in_without_rest(depth)
            else:
                self._watch_rest(depth, now)
        elif self._phase == "search":
            if depth - self._rest_depth >= p.drop:
                self._found()
            elif self._press_until is not None:
                if now >= self._press_until:
                    if p.seated_from is not None and self._rest_depth >= p.seated_from:
                        return self._bottomed(depth)
                    self._start_spiral()
            elif self._search_s >= p.press_s + self._spiral.duration + SPIRAL_SETTLE_S:
                return self.fail(
                    f"not found by a spiral search to r {self._spiral.radius * 1e3:.1f} mm "
                    f"({self._radius_source}) in {self._search_s:.1f} s: {depth * 1e3:.1f} of "
                    f"{p.z_lim * 1e3:.1f} mm"
                )
        if self._phase != "search" and self.elapsed - self._search_s >= p.t_lim:
            searched = ""
            if self._found_r is not None:
                searched = f" (found at r {self._found_r * 1e3:.1f} mm)"
            elif self._phase == "approach":
                searched = (
                    f" (no search: never at rest with {REST_FORCE * self._push:.1f} N on, "
                    f"{float(self.pcac.applied_wrench[2]):.1f} N now)"
                )
            return self.fail(
                f"not inserted after {p.t_lim:g} s: {depth * 1e3:.1f} of "
                f"{p.z_lim * 1e3:.1f} mm{searched}"
            )
        return Status.RUNNING

    def _watch_rest(self, depth: float, now: float) -> None:
        """Start the spiral once the hand has rested on the surface (depth still, force on)."""
        if abs(depth - self._rest_depth) > REST_BAND:
            self._rest_t, self._rest_depth = now, depth
            return
        force = float(self.pcac.applied_wrench[2])
        if now - self._rest_t >= REST_S and force >= REST_FORCE * self._push:
            p = self.params
            if depth < p.rest_from:
                return  # still in the air: the push goes on
            self._rest_depth = depth
            self._search_t0 = now
            self._phase = "search"
            rested = f"search: rested at {depth * 1e3:.1f} mm with {force:.1f} N"
            if p.press_s > 0.0:
                self._press_until = now + p.press_s
                self.pcac.set_force(2, self._task_force)
                self.event(f"{rested}; pressing with {self._task_force:g} N for {p.press_s:g} s")
            else:
                self._start_spiral(rested + "; ")

    def _start_spiral(self, prefix: str = "search: ") -> None:
        """Follow the spiral over the surface with the search's light push."""
        self._press_until = None
        if self.pcac.desired_force[2] != self._push:
            self.pcac.set_force(2, self._push)
        radius = self._radius()
        self._spiral = ArchimedeanSpiral(self.params.search_pitch, self.params.search_speed, radius)
        self.pcac.follow(self._spiral)
        self.event(
            f"{prefix}spiral to r {radius * 1e3:.1f} mm ({self._radius_source}), "
            f"{self._spiral.duration:.1f} s"
        )

    def _go_in(self) -> None:
        """The part is in its hole: the set point goes to the hand (no longer pulling it
        against the hole's wall), the task's force pushes on to z_lim."""
        self.pcac.hold_path(recentre=True)
        if self.pcac.desired_force[2] != self._task_force:
            self.pcac.set_force(2, self._task_force)
        self._found_r = self._lateral()
        self._phase = "insert"

    def _found(self) -> None:
        """The tip dropped in during the search."""
        self._go_in()
        if self._spiral is None:  # in while pressing, before the spiral
            self._press_until = None
            self.event(f"search: in at r {self._found_r * 1e3:.1f} mm while pressing")
            return
        spiral_s = self._search_s - self.params.press_s
        self.event(
            f"search: in at r {self._found_r * 1e3:.1f} mm after {self._search_s:.1f} s "
            f"(the spiral at r {self._spiral.radius_at(spiral_s) * 1e3:.1f} of "
            f"{self._spiral.radius * 1e3:.1f} mm)"
        )

    def _in_without_rest(self, depth: float) -> None:
        """The part went in on the way down, deeper than the surface can lie."""
        self._go_in()
        self.event(
            f"in at {depth * 1e3:.1f} mm without a rest (in_from "
            f"{self.params.in_from * 1e3:.1f} mm, r {self._found_r * 1e3:.1f} mm): pushing "
            f"with {self._task_force:g} N"
        )

    def _bottomed(self, depth: float) -> Status:
        """At rest deeper than seated_from, and the press moved it no deeper: seated."""
        p = self.params
        self._write_pose()
        self.feedback_message = (
            f"seated at {depth * 1e3:.1f} mm, short of z_lim {p.z_lim * 1e3:.1f} mm: "
            f"{self._task_force:g} N for {p.press_s:g} s took it "
            f"{(depth - self._rest_depth) * 1e3:.1f} mm deeper"
        )
        return Status.SUCCESS

    def _write_pose(self) -> None:
        """``insert_pose``: the hand now (built outside a tree, its ports never set up,
        nobody reads it)."""
        with contextlib.suppress(RuntimeError):
            self.output("insert_pose", self.hand_pose())

    def _inserted(self, depth: float) -> Status:
        self._write_pose()
        message = f"inserted {depth * 1e3:.1f} mm"
        if self._found_r is not None:
            message += f", found at r {self._found_r * 1e3:.1f} mm"
        elif self._searching:
            message += f", no search needed (r {self._lateral() * 1e3:.1f} mm)"
        self.feedback_message = message
        return Status.SUCCESS


@dataclass(frozen=True)
class TurnParams(SkillParams):
    pcac: str = param("turn_key", doc=_PCAC_DOC)
    angle_deg: float = param(
        90.0,
        doc="success once the hand has turned this far about its z (the sign: the direction)",
        unit="deg",
        lo=-180.0,
        hi=180.0,
    )
    torque: float | None = param(
        None,
        doc="the turning torque's size, its sign that of angle_deg (left out: the PCAC task's rz)",
        unit="Nm",
        lo=0.0,
        hi=3.0,
        open_lo=True,
    )
    timeout_s: float = timeout_field(8.0)


@register
class Turn(_PcacSkill):
    """Turn about the hand's z by ``angle_deg`` with a PCAC torque (the key)."""

    Params = TurnParams
    summary = "turn about the tool axis with a torque until an angle is reached"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}
    FORCE_PARAMS = {"torque": 5}

    def start(self) -> None:
        p = self.params
        torque = abs(self.pcac_task().force[5]) if p.torque is None else p.torque
        self._start_pcac({5: math.copysign(torque, p.angle_deg)})

    def step(self) -> Status:
        turned = math.degrees(self.turned())
        if abs(turned) >= abs(self.params.angle_deg) and turned * self.params.angle_deg > 0:
            self.feedback_message = f"turned {turned:.0f} deg"
            return Status.SUCCESS
        return Status.RUNNING


@dataclass(frozen=True)
class PullOutParams(SkillParams):
    pcac: str = param("pull_out", doc=_PCAC_DOC)
    distance: float = param(
        0.02,
        doc="success once the hand has moved this far back along its -z",
        unit="m",
        lo=0.0,
        open_lo=True,
    )
    force: float | None = param(
        None,
        doc="the pull's size along the hand's -z (left out: the PCAC task's z force)",
        unit="N",
        **_FORCE,
    )
    timeout_s: float = timeout_field(5.0)


@register
class PullOut(_PcacSkill):
    """Pull the held part out along the hand's -z with ``force`` N until it moved
    ``distance`` m (the plug, a cell)."""

    Params = PullOutParams
    summary = "pull a held part out with a force until it moved a distance"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {}
    FORCE_PARAMS = {"force": 2}

    def start(self) -> None:
        force = self.params.force
        self._start_pcac({2: -force} if force is not None else None)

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
