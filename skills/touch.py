"""Touch: find by contact what the camera got wrong.

- ``GuardedMove``: a straight move that stops at contact (the force observer) and writes where.
- ``RefineBoard``: touches of the top face (height, tilt) and of the housing's sides (x, y,
  yaw), chosen in configs/touch.yaml, fused with the camera's estimate into the board belief.
- ``ObserveFeature``: after a success that put the hand on a known feature (a button bottomed
  out, a part in its hole), that feature's position along chosen axes refines the belief.

The belief (``perception.board_belief.BoardBelief``) is a declared port, ``board_belief``;
every update also writes its mean to ``board_pose``, which the motions read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from py_trees.common import Status
from py_trees.ports import PortInformation

from configs.errors import RgcError
from configs.schema import param
from control.cartesian import CartesianLineController
from control.guarded import GuardedLineController
from control.ik import IkError, solve_ik
from control.line_reach import line_in_limits
from control.planner import CollisionChecker
from control.transforms import make_T, rot_z, rotation_angle, rpy_to_R
from perception.board_belief import BoardBelief, Observation
from skills.base import Skill, SkillFailure, SkillParams, as_pose, timeout_field
from skills.context import SkillConfigs
from skills.joint_motion import JointMotion
from skills.motion import APPROACH_LIMIT_MARGIN_RAD, POSE_PORT
from skills.registry import register
from skills.touch_config import TouchConfig

Mat = NDArray[np.float64]

#: a touch starts and ends this far above its start (m): clear of the planner's padded
#: keep-out volumes even with the few mm a line under impedance may sag
_ABOVE = 0.04
#: m/s of the lines between the touches
_LINE_SPEED = 0.1
#: the descent to a touch's start arrives once the hand is this close to it (m) and the arm
#: still: its hold's integral takes out what the joints' friction leaves (without it, seen
#: 1.2-5.2 mm in the `real` cell), so that every probe starts where it was planned
_START_ARRIVED = 0.001
#: a descent that has not come this close (m) within the hold's wait was held on the way (a
#: joint at its limit) and its probe would start from where it stopped: the touch is skipped.
#: Seeds 6003 and 6037 (`real`), joint 7 and joint 4 at their limits, had ended 12 and 15 mm
#: short and touched in the air and over the housing's edge (1.2 deg and 5.7 mm in the fit)
_START_TOLERANCE = 0.003

BELIEF_PORT = PortInformation(
    data_type=BoardBelief,
    required=False,
    description="the board pose with its uncertainty (perception.board_belief.BoardBelief)",
)
BOARD_OUT = PortInformation(data_type=np.ndarray, description="base_T_board, the belief's mean")
ESTIMATE_PORT = PortInformation(
    data_type=np.ndarray, description="base_T_board so far (unwired: the key board_pose)"
)
PRIOR_PORT = PortInformation(
    data_type=BoardBelief,
    required=False,
    description="the belief so far (unwired: the key board_belief; none: the camera prior of "
    "configs/touch.yaml around the estimate)",
)
#: the keys a belief update reads and writes (its input ports' default keys)
UPDATE_KEYS = {"estimate": "board_pose", "prior": "board_belief"}


def current_belief(skill: Skill) -> BoardBelief:
    """The belief so far (port ``prior``) when it is that of the estimate (port ``estimate``);
    else the camera prior of configs/touch.yaml around the estimate."""
    belief = skill.optional_input("prior")
    board = as_pose(skill.input("estimate"))
    if isinstance(belief, BoardBelief) and np.allclose(belief.base_T_board, board, atol=1e-9):
        return belief
    # no belief yet, or the estimate is newer (a later LocateBoard): the camera prior
    prior = skill.ctx.touch.prior
    return BoardBelief.from_estimate(board, prior.sigma_xyz, prior.sigma_rpy)


def publish(skill: Skill, before: BoardBelief, after: BoardBelief, what: str) -> None:
    """Write the belief and its mean; log how far it moved and what is left."""
    skill.output("board_belief", after)
    skill.output("board_pose", after.base_T_board.copy())
    D = np.linalg.inv(before.base_T_board) @ after.base_T_board
    s = after.sigma
    skill.event(
        f"{what}: board moved {np.linalg.norm(D[:3, 3]) * 1e3:.2f} mm, "
        f"{math.degrees(rotation_angle(D[:3, :3])):.3f} deg; 1-sigma now "
        f"xy {max(s[0], s[1]) * 1e3:.2f} mm, z {s[2] * 1e3:.2f} mm, "
        f"yaw {math.degrees(s[5]):.3f} deg"
    )


def _line_done(skill: Skill, c: CartesianLineController, within: float | None = None) -> bool:
    """The line's set point has arrived and the arm is still (and, with ``within``, the hand
    that close to the set point, m), or ``cartesian.hold_wait_s`` has passed since."""
    if not c.done:
        return False
    if c.t - c.duration >= skill.ctx.motion.cartesian.hold_wait_s:
        return True
    return skill.settled() and (within is None or c.position_error() <= within)


def _guarded(skill: Skill, goal: Mat) -> GuardedLineController:
    g = skill.ctx.touch.guarded
    return GuardedLineController(
        skill.ctx.model,
        goal,
        speed=g.speed,
        force=g.force,
        tare_s=g.tare_s,
        confirm_s=g.confirm_s,
        stiffness=g.stiffness,
        previous_user_torque=skill.previous_user_torque(),
        joint_velocity_scale=skill.ctx.motion.trajectory.velocity_scale,
    )


# -- GuardedMove -------------------------------------------------------------------------------
@dataclass(frozen=True)
class GuardedMoveParams(SkillParams):
    axis: Literal["x", "y", "z"] = param("z", doc="the axis of the frame to move along")
    frame: Literal["tool", "board"] = param(
        "tool", doc="the frame whose axis it is: the hand's (tool) or the board's"
    )
    distance: float = param(
        0.03,
        doc="the signed length of the move: no contact within it is a failure",
        unit="m",
        lo=-0.3,
        hi=0.3,
    )
    timeout_s: float = timeout_field(15.0)

    def __post_init__(self) -> None:
        if self.distance == 0.0:
            raise ValueError("distance: a guarded move needs a signed, non-zero length, m")


@register
class GuardedMove(Skill):
    """Move straight along an axis at the guarded speed of configs/touch.yaml until the force
    observer feels contact; write the hand pose where contact began (``contact``)."""

    Params = GuardedMoveParams
    summary = "straight move until contact (force observer); the contact pose -> contact"
    INPUT_PORTS = {"board_pose": PortInformation(data_type=np.ndarray, required=False)}
    OUTPUT_PORTS = {"contact": POSE_PORT}

    def start(self) -> None:
        p = self.params
        T = self.hand_pose()
        if p.frame == "board":
            board = self.optional_input("board_pose")
            if board is None:
                raise SkillFailure("frame 'board' needs the board_pose port")
            R = as_pose(board)[:3, :3]
        else:
            R = T[:3, :3]
        goal = T.copy()
        goal[:3, 3] += p.distance * R[:, "xyz".index(p.axis)]
        self.controller = _guarded(self, goal)
        self.set_controller(self.controller)

    def step(self) -> Status:
        c = self.controller
        if c.contact_pose is not None:
            self.output("contact", c.contact_pose.copy())
            travel = np.linalg.norm(c.contact_pose[:3, 3] - c.p0)
            self.feedback_message = f"contact after {travel * 1e3:.1f} mm"
            return Status.SUCCESS
        if c.done and c.t - c.duration > 0.2:
            return self.fail(f"no contact within {abs(self.params.distance) * 1e3:.0f} mm")
        return Status.RUNNING


# -- RefineBoard -------------------------------------------------------------------------------
@dataclass(frozen=True)
class RefineBoardParams(SkillParams):
    touches: tuple[str, ...] = param(
        (),
        doc="the touches of configs/touch.yaml to make, in order (empty: all of them)",
    )
    min_touches: int = param(
        4, doc="fail when fewer touches than this found the board", lo=1, hi=50
    )
    start_from: Literal["belief", "camera"] = param(
        "belief",
        doc="the prior of the fit: the belief so far, or the camera's uncertainty of "
        "configs/touch.yaml around the present estimate (a re-localization after a failure, "
        "when the belief's confidence is in doubt)",
    )
    reach: float = param(
        0.012,
        doc="how far past the expected contact a touch goes before it counts as a miss",
        unit="m",
        lo=0.0,
        hi=0.05,
        open_lo=True,
    )
    timeout_s: float = timeout_field(90.0)


@dataclass
class _Touch:
    """One planned touch: the hand's poses (base frame) and what a contact will mean."""

    name: str
    config: TouchConfig
    above: Mat
    start: Mat
    end: Mat


@register
class RefineBoard(JointMotion):
    """Touch the board where configs/touch.yaml says (the top face from above, the housing's
    sides from outside), each by a guarded move, and fit the board pose to the contacts and
    the camera's estimate weighted by their uncertainties (``board_belief``, ``board_pose``).

    A touch out of reach is skipped; one that meets nothing within ``reach`` past where the
    belief expects the board is a miss (logged). Fails when fewer than ``min_touches`` found
    the board."""

    Params = RefineBoardParams
    summary = "touch the top face and sides (guarded moves), fit board_pose and board_belief"
    INPUT_PORTS = {"estimate": ESTIMATE_PORT, "prior": PRIOR_PORT}
    OUTPUT_PORTS = {"board_pose": BOARD_OUT, "board_belief": BELIEF_PORT}
    PORT_KEYS = UPDATE_KEYS

    @classmethod
    def check(cls, params: SkillParams, configs: SkillConfigs) -> tuple[str, str] | None:
        known = configs.touch.touches
        for name in params.touches:  # type: ignore[attr-defined]
            if name not in known:
                return "touches", f"no touch '{name}' in touch.yaml; known: {sorted(known)}"
        return None

    def start(self) -> None:
        cfg = self.ctx.touch
        names = self.params.touches or tuple(cfg.touches)
        self._prior = current_belief(self)
        if self.params.start_from == "camera":
            prior = cfg.prior
            self._prior = BoardBelief.from_estimate(
                self._prior.base_T_board, prior.sigma_xyz, prior.sigma_rpy
            )
        self._belief = self._prior
        self._plan_board = self._prior.base_T_board.copy()  # planning keeps one board pose
        self._todo = [n for n in names if n in cfg.touches]
        self._found: list[Observation] = []
        self._missed: list[str] = []
        self._outliers: list[str] = []
        self._phase = "idle"
        self._next_touch()

    # -- the touches -------------------------------------------------------------------------
    def _plan(self, name: str) -> list[_Touch]:
        """The poses of touch ``name`` from the belief so far (base frame)."""
        cfg = self.ctx.touch
        t = cfg.touches[name]
        board = self._belief.base_T_board
        width = self.ctx.robot.state().gripper_width
        x, y = t.xy
        if t.kind == "surface":
            start_b = np.array([x, y, cfg.clearance + cfg.probe.tip])
            end_b = start_b - np.array([0.0, 0.0, cfg.clearance + self.params.reach])
            above_b = start_b + np.array([0.0, 0.0, _ABOVE])
            yaws = [0.0, 90.0, 180.0, -90.0] if t.yaw_deg is None else [t.yaw_deg, t.yaw_deg + 180]
        else:
            n = np.array([*t.normal, 0.0])
            support = width / 2 + cfg.probe.pad_thickness  # the pads' face along the hand y
            start_b = np.array([x, y, cfg.probe.tip - cfg.depth]) + n * (cfg.clearance + support)
            end_b = start_b - n * (cfg.clearance + self.params.reach)
            above_b = start_b + np.array([0.0, 0.0, cfg.depth + _ABOVE])
            yaw = math.degrees(math.atan2(t.normal[0], -t.normal[1]))  # hand y along -normal
            yaws = [yaw, yaw + 180.0]
        R_now = self.hand_pose()[:3, :3]
        candidates = []
        for yaw in yaws:
            R_b = rot_z(math.radians(yaw)) @ rpy_to_R(math.pi, 0.0, 0.0)
            R = board[:3, :3] @ R_b
            candidates.append((rotation_angle(R_now.T @ R), R))
        candidates.sort(key=lambda c: c[0])

        def pose(p_b: np.ndarray, R: Mat) -> Mat:
            return make_T(R, board[:3, :3] @ p_b + board[:3, 3])

        return [
            _Touch(name, t, pose(above_b, R), pose(start_b, R), pose(end_b, R))
            for _, R in candidates
        ]

    def _next_touch(self) -> None:
        state = self.ctx.robot.state()
        checker = self.ctx.planner(self._plan_board).checker
        while self._todo:
            name = self._todo.pop(0)
            reasons = []
            for touch in self._plan(name):
                try:
                    with self.computing("ik"):
                        q = solve_ik(
                            self.ctx.model,
                            touch.above,
                            state.q,
                            self.ctx.motion.ik,
                            rng=np.random.default_rng(round(state.t * 1000)),
                            accept=lambda q, touch=touch: self._can_touch(q, touch, checker),
                        ).q
                except IkError as exc:
                    reasons.append(str(exc))
                    continue
                try:
                    self.go(q, self._plan_board, True)
                except RgcError as exc:  # no collision-free path there: the next candidate
                    reasons.append(str(exc))
                    continue
                self._touch = touch
                self.goal_pose = touch.above
                self._phase = "approach"
                return
            self.event(f"{name}: out of reach, skipped ({'; '.join(reasons)})")
        self._phase = "done"

    def _can_touch(self, q: Mat, touch: _Touch, checker: CollisionChecker) -> bool:
        """``q`` above the touch is clear of collisions, and the touch's lines from it (down
        to its start, then on past the expected contact to its end) keep every joint inside
        its limits by the margin the approaches keep."""
        width = self.ctx.robot.state().gripper_width
        if checker.in_collision(q, width):
            return False
        return line_in_limits(
            self.ctx.model, q, [touch.start, touch.end], APPROACH_LIMIT_MARGIN_RAD, width
        )

    def _back_off(self) -> None:
        """After a touch: an edge's back out to where it started, a surface's straight up."""
        if self._touch.config.kind == "surface":
            self._phase = "lift"
            self._line(self._touch.above)
        else:
            self._phase = "retreat"
            self._line(self._touch.start)

    def _line(self, goal: Mat, hold: bool = False) -> None:
        """A line to ``goal``; ``hold``: with the hold's integral at its end (motion.yaml)."""
        cartesian = self.ctx.motion.cartesian
        self.controller = CartesianLineController(
            self.ctx.model,
            goal,
            speed=_LINE_SPEED,
            previous_user_torque=self.previous_user_torque(),
            joint_velocity_scale=self.ctx.motion.trajectory.velocity_scale,
            hold_integral_rate=cartesian.hold_integral_rate if hold else 0.0,
            hold_integral_limit=cartesian.hold_integral_limit,
        )
        self.set_controller(self.controller)

    def _observe(self, contact: Mat) -> Observation:
        """What the contact at hand pose ``contact`` says about the board."""
        cfg = self.ctx.touch
        t = self._touch.config
        R_board = self._belief.base_T_board[:3, :3]
        width = self.ctx.robot.state().gripper_width
        if t.kind == "surface":
            # the pads' lowest corner: the hand under impedance is tilted a little
            up = R_board[:, 2]
            R = contact[:3, :3]
            corner = [
                -np.sign(up @ R[:, 0]) * cfg.probe.half_x,
                -np.sign(up @ R[:, 1]) * (width / 2 + cfg.probe.pad_thickness),
                cfg.probe.tip,
            ]
            point = contact[:3, 3] + R @ corner
            return Observation(
                self._touch.name, point, [t.xy[0], t.xy[1], 0.0], [[0, 0, 1]], [cfg.sigma.surface]
            )
        n = np.array([*t.normal, 0.0])
        u = -(R_board @ n)  # the touch's direction, base frame
        reach = cfg.probe.support(contact[:3, :3].T @ u, width)
        point = contact[:3, 3] + reach * u
        return Observation(self._touch.name, point, [t.xy[0], t.xy[1], 0.0], [n], [cfg.sigma.edge])

    def step(self) -> Status:
        phase = self._phase
        if phase == "done":
            return self._fit()
        if phase == "approach":
            if super().step() == Status.SUCCESS:
                self._phase = "descend"
                self._line(self._touch.start, hold=True)
        elif phase == "descend":
            if _line_done(self, self.controller, within=_START_ARRIVED):
                short = float(np.linalg.norm(self.hand_pose()[:3, 3] - self._touch.start[:3, 3]))
                if short > _START_TOLERANCE:
                    self._missed.append(self._touch.name)
                    self.event(
                        f"{self._touch.name}: the arm stopped {short * 1e3:.1f} mm from the "
                        "touch's start (held on the way), skipped"
                    )
                    self._phase = "lift"
                    self._line(self._touch.above)
                    return Status.RUNNING
                self._phase = "probe"
                self._touch_expected = self.ctx.touch.clearance
                self.controller = _guarded(self, self._touch.end)
                self.set_controller(self.controller)
        elif phase == "probe":
            c = self.controller
            if c.contact_pose is not None:
                obs = self._observe(c.contact_pose)
                before = self._belief
                # gated against the camera's prior, not the belief so far: a prior too sure
                # of the tilt would make the touches that correct it look like outliers
                distance = self._prior.mahalanobis(obs)
                if distance > self.ctx.touch.gate:
                    self._outliers.append(self._touch.name)
                    self.event(
                        f"{obs.name}: contact {distance:.1f} sigma from the expected surface: "
                        "something else was touched, left out"
                    )
                    self._back_off()
                    return Status.RUNNING
                self._found.append(obs)
                self._belief = self._prior.update(self._found, "touch")
                shift = np.linalg.norm(
                    self._belief.base_T_board[:3, 3] - before.base_T_board[:3, 3]
                )
                travel = float(np.linalg.norm(c.contact_pose[:3, 3] - c.p0))
                self.event(
                    f"{obs.name}: contact after {travel * 1e3:.1f} mm (expected "
                    f"{self._touch_expected * 1e3:.1f}), belief moved {shift * 1e3:.2f} mm"
                )
                self._back_off()
            elif c.done and c.t - c.duration > 0.2:
                self._missed.append(self._touch.name)
                self.event(
                    f"{self._touch.name}: no contact within {self.params.reach * 1e3:.0f} "
                    "mm past the expected surface (missed)"
                )
                self._back_off()
        elif phase == "retreat":
            if _line_done(self, self.controller):
                self._phase = "lift"
                self._line(self._touch.above)
        elif phase == "lift" and _line_done(self, self.controller):
            self._next_touch()
        return Status.RUNNING

    def _fit(self) -> Status:
        n = len(self._found)
        if n < self.params.min_touches:
            missed = f"; missed: {', '.join(self._missed)}" if self._missed else ""
            if self._outliers:
                missed += f"; outliers: {', '.join(self._outliers)}"
            return self.fail(
                f"{n} touches found the board, {self.params.min_touches} needed{missed}"
            )
        publish(self, self._prior, self._belief, f"refined by {n} touches")
        D = np.linalg.inv(self._prior.base_T_board) @ self._belief.base_T_board
        self.feedback_message = (
            f"{n} touches: {np.linalg.norm(D[:3, 3]) * 1e3:.1f} mm, "
            f"{math.degrees(rotation_angle(D[:3, :3])):.2f} deg from the camera's estimate"
        )
        return Status.SUCCESS

    def finish(self, status: Status) -> None:
        super().finish(status)
        if isinstance(getattr(self, "controller", None), CartesianLineController):
            self.controller.integrating = False

    def postcondition(self) -> str | None:
        return None


# -- ObserveFeature ----------------------------------------------------------------------------
@dataclass(frozen=True)
class ObserveFeatureParams(SkillParams):
    task: str = param(
        "", doc="the task pose (configs/task_poses.yaml) the hand is now at", required=True
    )
    shift: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0),
        doc="where the hand is relative to the task pose, task frame (a button bottomed out: "
        "its travel below the pose)",
        unit="m",
    )
    axes: tuple[Literal["x", "y", "z"], ...] = param(
        ("x", "y"),
        doc="the task-frame axes along which the hand's position tells where the feature is "
        "(a part centred by the fingers: their closing axis y)",
    )
    sigma: float = param(
        0.0005,
        doc="1-sigma of the hand's position along each axis (the feature's clearance)",
        unit="m",
        lo=0.0,
        hi=0.02,
        open_lo=True,
    )
    timeout_s: float = timeout_field(1.0)

    def __post_init__(self) -> None:
        if not self.task:
            raise ValueError("task: the name of a pose in configs/task_poses.yaml is required")
        if not self.axes:
            raise ValueError("axes: at least one of x, y, z")


@register
class ObserveFeature(Skill):
    """The hand has just succeeded at a feature (a button bottomed out, a key or a cell in its
    hole): where the hand is, from the encoders, is where that feature is, along ``axes``.
    Update the board belief with it (``board_belief``, ``board_pose``)."""

    Params = ObserveFeatureParams
    summary = "learn from a success: the hand's position at a feature refines board_belief"
    INPUT_PORTS = {"estimate": ESTIMATE_PORT, "prior": PRIOR_PORT}
    OUTPUT_PORTS = {"board_pose": BOARD_OUT, "board_belief": BELIEF_PORT}
    PORT_KEYS = UPDATE_KEYS

    @classmethod
    def check(cls, params: SkillParams, configs: SkillConfigs) -> tuple[str, str] | None:
        task = params.task  # type: ignore[attr-defined]
        if task not in configs.task_poses.tasks:
            known = sorted(configs.task_poses.tasks)
            return "task", f"unknown task pose '{task}' in task_poses.yaml; known: {known}"
        return None

    def step(self) -> Status:
        p = self.params
        before = current_belief(self)
        tb_T = self.ctx.task_poses.tb_T(p.task) @ make_T(np.eye(3), p.shift)
        directions = [tb_T[:3, "xyz".index(a)] for a in p.axes]
        obs = Observation(
            p.task, self.hand_pose()[:3, 3], tb_T[:3, 3], directions, [p.sigma] * len(p.axes)
        )
        after = before.update([obs], p.task)
        publish(self, before, after, f"{p.task} observed along {''.join(p.axes)}")
        self.feedback_message = f"{p.task} along {''.join(p.axes)}"
        return Status.SUCCESS
