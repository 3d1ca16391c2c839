"""Free-space motion skills: to a task pose (eq. (1), IK, RRT-Connect, Ruckig, joint control),
straight approach and retreat lines, and back home."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray
from py_trees.common import Status
from py_trees.ports import PortInformation

from configs.schema import param
from control.cartesian import CartesianArcController, CartesianLineController
from control.ik import IkError, solve_ik
from control.joint_controller import JointTrajectoryController
from control.transforms import make_T, rot_z, rotation_angle
from skills.base import Skill, SkillFailure, SkillParams, as_pose, timeout_field
from skills.context import SkillConfigs
from skills.joint_motion import JointMotion
from skills.registry import register
from skills.task_poses import base_T_task

#: how far (rad, any joint) the approach's end may be from the goal configuration by IK
APPROACH_STEP_RAD = 0.5
#: and how far from every joint limit it must stay: seed 3's end by IK at the elbow's limit
#: less 0.01 rad stopped 4 mm short, the encoders reading 0.09 rad inside the limit (their
#: offsets, the limit's soft contact)
APPROACH_LIMIT_MARGIN_RAD = 0.1

POSE_PORT = PortInformation(data_type=np.ndarray, description="4x4 pose (base frame)")
OFFSET_PORT = PortInformation(
    data_type=np.ndarray, required=False, description="task-frame offset [x, y, z], m"
)


def stop_learning(skill: Skill) -> None:
    """The motion's hold keeps what its integral has learnt but stops learning once the skill
    ends: the next skill may push the hand on purpose (a grasp closing on a part)."""
    controller = getattr(skill, "controller", None)
    if controller is not None:
        controller.integrating = False


def held_set_point(skill: Skill) -> NDArray[np.float64] | None:
    """``base_T_ee`` where the controller that runs holds the hand: a joint trajectory's end
    once it has played, a line's or arc's end once its profile has; None for any other (a
    contact skill's, the brakes)."""
    c = skill.ctx.controller
    if isinstance(c, JointTrajectoryController) and c.done:
        return skill.ctx.model.fk(c.trajectory.q[-1], skill.ctx.robot.state().gripper_width)
    if isinstance(c, CartesianLineController) and c.done:
        return c.goal.copy()
    return None


def arrived(skill: Skill, c: CartesianLineController) -> bool:
    """A line or arc has arrived: its set point at the end, the arm still, and the hand
    within half the skill's tolerance of the goal (the hold's integral takes the friction's
    error out) or ``cartesian.hold_wait_s`` spent waiting for it."""
    if not c.done:
        return False
    if c.t - c.duration >= skill.ctx.motion.cartesian.hold_wait_s:
        return True  # the postcondition judges where the hand ended
    close = c.position_error() <= skill.params.tolerance / 2  # type: ignore[attr-defined]
    return close and (not getattr(skill.params, "settle", True) or skill.settled())


@dataclass(frozen=True)
class MoveToTaskPoseParams(SkillParams):
    task: str = param(
        "", doc="the task pose to reach, a name of configs/task_poses.yaml", required=True
    )
    height: float = param(
        0.0, doc="how far above the task pose, along the board's normal", unit="m", lo=0.0, hi=1.0
    )
    shift: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0),
        doc="a fixed shift [x, y, z] of the goal in the task frame (the offset port adds to it)",
        unit="m",
    )
    planned: bool = param(
        True,
        doc="plan a collision-free path (RRT-Connect around the environment); "
        "false: a straight joint-space segment",
    )
    symmetric: bool = param(
        False,
        doc="the grip is symmetric under a half turn about the tool z: both ways are candidates",
    )
    turns_deg: tuple[float, ...] = param(
        (),
        doc="further candidate turns of the grip about the tool z (a round part: any turn)",
        unit="deg",
    )
    symmetric_policy: Literal["least_turn", "fallback"] = param(
        "least_turn",
        doc="with several candidates: least_turn takes the one turned least from the hand's "
        "present orientation; fallback the first in order (nominal, turns_deg, half turn) "
        "that is in reach",
    )
    wrist_room_deg: float = param(
        0.0,
        doc="travel joint 7 (the tool roll) must keep after arriving; negative is towards its "
        "lower limit (a later turn of the tool about -z needs it)",
        unit="deg",
        lo=-300.0,
        hi=300.0,
    )
    approach: float = param(
        0.0,
        doc="the straight line along the board's normal that follows (MoveLinear down to the "
        "part): a configuration is taken only if the pose this much lower is in reach from it "
        "too, by IK within 0.5 rad of it and 0.1 rad of the joint limits (a button 29 cm from "
        "the base took the elbow to its limit 6.6 mm above the cap); 0: no check",
        unit="m",
        lo=0.0,
        hi=0.5,
    )
    nearest: Literal["current", "home"] = param(
        "current",
        doc="the arm configuration the IK solution should be nearest: the present one, or the "
        "home posture (a task then starts the same way whatever came before it)",
    )
    settle: bool = param(
        True,
        doc="arrive only once the arm is still and the hand within 0.2 mm and 0.1 deg of the "
        "trajectory's end (0.2-0.4 s after it, joint 7's friction lag); false: once the "
        "trajectory has played and the hand is within the goal's 1 mm and 0.5 deg (0-0.05 s "
        "after it), for a motion that a line from its set point follows (MoveLinear start: "
        "set_point), which takes the hand the rest of the way",
    )
    timeout_s: float = timeout_field(30.0)

    def __post_init__(self) -> None:
        if not self.task:
            raise ValueError("task: the name of a pose in configs/task_poses.yaml is required")


@register
class MoveToTaskPose(JointMotion):
    """Move the hand to a task pose of the board (eq. (1)), ``height`` above it along the
    board's normal, collision-free; an ``offset`` port (Algorithm 1) shifts it in the task
    frame."""

    Params = MoveToTaskPoseParams
    summary = "collision-free motion to board_T_task (+height along board z, + offset)"
    INPUT_PORTS = {"board_pose": POSE_PORT, "offset": OFFSET_PORT}
    OUTPUT_PORTS = {}

    @classmethod
    def check(cls, params: SkillParams, configs: SkillConfigs) -> tuple[str, str] | None:
        task = params.task  # type: ignore[attr-defined]
        if task not in configs.task_poses.tasks:
            known = sorted(configs.task_poses.tasks)
            return "task", f"unknown task pose '{task}' in task_poses.yaml; known: {known}"
        return None

    def precondition(self) -> str | None:
        try:
            self.ctx.task_poses.tb_T(self.params.task)
        except Exception as exc:
            return str(exc)
        return None

    def start(self) -> None:
        p = self.params
        board = as_pose(self.input("board_pose"))
        offset = np.asarray(p.shift, dtype=float)
        adapted = self.optional_input("offset")
        if adapted is not None:
            offset = offset + np.asarray(adapted, dtype=float)
        lift = make_T(np.eye(3), [0.0, 0.0, p.height])
        tb_T = lift @ self.ctx.task_poses.tb_T(p.task)
        goal = base_T_task(board, tb_T, make_T(np.eye(3), offset))
        turns = [0.0, *p.turns_deg] + ([180.0] if p.symmetric else [])
        candidates = [goal @ make_T(rot_z(np.radians(t)), [0.0, 0.0, 0.0]) for t in turns]
        with self.computing("ik"):
            q_goal, self.goal_pose = self._best_goal(board, candidates)
        self.go(q_goal, board, p.planned)

    def _best_goal(
        self, board: np.ndarray, candidates: list[np.ndarray]
    ) -> tuple[np.ndarray, np.ndarray]:
        """The arm configuration and hand pose of the candidate goal to go to: reachable by
        IK, clear of collisions (when planned), with the wrist room asked for, and turned least
        from the hand's present orientation (or the first feasible, by ``symmetric_policy``)."""
        p = self.params
        state = self.ctx.robot.state()
        model = self.ctx.model
        room = np.radians(p.wrist_room_deg)
        R_now = model.fk(state.q, state.gripper_width)[:3, :3]
        best, reasons = None, []
        q_ref = model.home_q if p.nearest == "home" else state.q
        if p.nearest == "home":
            R_now = model.fk(model.home_q)[:3, :3]
        checks: list[Callable[[np.ndarray, np.ndarray], bool]] = []
        if p.planned:
            checker = self.ctx.planner(board).checker
            checks.append(lambda q, _, w=state.gripper_width: not checker.in_collision(q, w))
        if p.approach > 0.0:
            checks.append(lambda q, pose: self._approach_in_reach(q, pose, board))
        if room != 0.0:
            # the IK searches on (its seeds, the closed form's q7 samples) for a configuration
            # with the room: checked only after it, seed 9302's key goal was refused twice
            # (joint 7 at -1.37 and -1.81 rad) where one with room existed
            lo7, hi7 = model.q_lower[6] + 0.05, model.q_upper[6] - 0.05
            checks.append(lambda q, _: lo7 <= q[6] + room <= hi7)
        for pose in candidates:
            rng = np.random.default_rng(round(state.t * 1000))
            accept = None
            if checks:

                def accept(q, pose=pose):
                    return all(check(q, pose) for check in checks)

            try:
                q = solve_ik(model, pose, q_ref, self.ctx.motion.ik, rng=rng, accept=accept).q
            except IkError as exc:
                asked = (
                    f" (each needs {p.wrist_room_deg:g} deg of joint 7's travel)" if room else ""
                )
                reasons.append(str(exc) + asked)
                continue
            if not model.q_lower[6] + 0.05 <= q[6] + room <= model.q_upper[6] - 0.05:
                reasons.append(f"joint 7 at {q[6]:.2f} rad leaves no {p.wrist_room_deg:g} deg")
                continue
            if p.planned:
                pair = self.ctx.planner(board).checker.colliding_pair(q, state.gripper_width)
                if pair is not None:
                    reasons.append(f"the goal configuration collides: {pair[0]} with {pair[1]}")
                    continue
            # the candidate turned least from the hand's present orientation: a part held in
            # the fingers keeps its offset in the same direction from attempt to attempt
            turn = rotation_angle(R_now.T @ pose[:3, :3])
            if best is None or turn < best[2] - 1e-6:
                best = (q, pose, turn)
            if p.symmetric_policy == "fallback":
                break  # the nominal way is feasible: keep it
        if best is None:
            raise SkillFailure("no reachable goal: " + "; ".join(reasons))
        return best[0], best[1]

    def _approach_in_reach(self, q: np.ndarray, pose: np.ndarray, board: np.ndarray) -> bool:
        """The pose ``approach`` m lower along the board's normal has an IK solution near ``q``
        (the line that follows moves the arm continuously from it)."""
        end = pose.copy()
        end[:3, 3] -= self.params.approach * board[:3, 2]
        params = dataclasses.replace(
            self.ctx.motion.ik,
            seeds=1,
            extra_seeds=0,
            q7_samples=0,
            joint_limit_margin=APPROACH_LIMIT_MARGIN_RAD,
        )
        try:
            q_end = solve_ik(self.ctx.model, end, q, params).q
        except IkError:
            return False
        return float(np.max(np.abs(q_end - q))) <= APPROACH_STEP_RAD


@dataclass(frozen=True)
class MoveHomeParams(SkillParams):
    timeout_s: float = timeout_field(30.0)


@register
class MoveHome(JointMotion):
    """Back to the home posture of configs/robot.yaml (planned around the environment)."""

    Params = MoveHomeParams
    summary = "collision-free motion to the home posture"
    INPUT_PORTS = {"board_pose": PortInformation(data_type=np.ndarray, required=False)}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        board = self.optional_input("board_pose")
        q = self.ctx.model.home_q
        self.goal_pose = self.ctx.model.fk(q)
        self.go(q, None if board is None else as_pose(board), True)


@dataclass(frozen=True)
class MoveLinearParams(SkillParams):
    axis: Literal["x", "y", "z"] = param("z", doc="the axis of the frame to move along")
    frame: Literal["tool", "board"] = param(
        "board", doc="the frame whose axis it is: the hand's (tool) or the board's"
    )
    distance: float | None = param(
        None,
        doc="the signed length of the line",
        unit="m",
        lo=-0.5,
        hi=0.5,
        required=True,
    )
    speed: float = param(
        0.05, doc="peak speed along the line", unit="m/s", lo=0.0, hi=0.5, open_lo=True
    )
    acceleration: float | None = param(
        None,
        doc="peak acceleration along the line, its jerk ten times that per second (left out: "
        "4 x speed, the speed reached in 0.25 s); Franka's Cartesian limits are 13 m/s^2 and "
        "6500 m/s^3",
        unit="m/s^2",
        lo=0.0,
        hi=13.0,
        open_lo=True,
    )
    tolerance: float = param(
        0.003,
        doc="the hand must end this close to the line's end (else: blocked)",
        unit="m",
        lo=0.0,
        open_lo=True,
    )
    hold_integral: bool = param(
        True,
        doc="at the end, integral action takes out the error friction and mass errors leave "
        "(motion.yaml cartesian); false for a line that ends in contact (a button's cap)",
    )
    settle: bool = param(
        True,
        doc="arrive only once the arm is still (every joint under 0.02 rad/s); false for a "
        "line into free space that a joint motion follows, which starts from wherever the "
        "arm is (after a 0.25 m/s retreat the wrist still turns at 0.08 rad/s, and stilling "
        "it took 0.2 s of the line's 0.75 s)",
    )
    start: Literal["hand", "set_point"] = param(
        "hand",
        doc="where the line's distance is measured from: the hand as the encoders have it, or "
        "where the motion before it holds the hand (a joint motion's end once played, a line's "
        "end): the line then also takes out that motion's last error (a MoveToTaskPose with "
        "settle: false need not wait for it); the hand where the controller that runs has no "
        "set point",
    )
    final_distance: float = param(
        0.0,
        doc="the line's last this many m at final_speed: a fast transit, a slow arrival where "
        "the hand may meet what the board estimate got wrong (0: the whole line at speed)",
        unit="m",
        lo=0.0,
        hi=0.5,
    )
    final_speed: float | None = param(
        None,
        doc="the speed of the line's last final_distance m, below speed",
        unit="m/s",
        lo=0.0,
        hi=0.5,
        open_lo=True,
    )
    timeout_s: float = timeout_field(10.0)

    def __post_init__(self) -> None:
        # a line of no length is never what a tree means: 0 m was the silent old default
        if self.distance is None:
            raise ValueError("distance: required, the signed length of the line, m")
        if self.final_distance > 0.0 and self.final_speed is None:
            raise ValueError("final_distance: needs final_speed, the arrival's speed, m/s")
        if self.final_speed is not None and self.final_speed >= self.speed:
            raise ValueError(
                f"final_speed: {self.final_speed} m/s is not below the line's speed {self.speed}"
            )


@register
class MoveLinear(Skill):
    """A straight hand motion of ``distance`` m along an axis of the tool or the board frame
    (approach, retreat), under Cartesian impedance."""

    Params = MoveLinearParams
    summary = "straight approach/retreat along a tool or board axis"
    INPUT_PORTS = {"board_pose": PortInformation(data_type=np.ndarray, required=False)}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        p = self.params
        T = held_set_point(self) if p.start == "set_point" else None
        if T is None:
            if p.start == "set_point":
                self.event("no set point held: the line starts from the hand")
            T = self.hand_pose()
        if p.frame == "board":
            board = self.optional_input("board_pose")
            if board is None:
                raise SkillFailure("frame 'board' needs the board_pose port")
            R = as_pose(board)[:3, :3]
        else:
            R = T[:3, :3]
        direction = R[:, "xyz".index(p.axis)]
        goal = T.copy()
        goal[:3, 3] += p.distance * direction
        self.goal_pose = goal
        hold = self.ctx.motion.cartesian
        self.controller = CartesianLineController(
            self.ctx.model,
            goal,
            speed=p.speed,
            previous_user_torque=self.previous_user_torque(),
            joint_velocity_scale=self.ctx.motion.trajectory.velocity_scale,
            hold_integral_rate=hold.hold_integral_rate if p.hold_integral else 0.0,
            hold_integral_limit=hold.hold_integral_limit,
            acceleration=p.acceleration,
            final_distance=p.final_distance,
            final_speed=p.final_speed,
        )
        self.set_controller(self.controller)

    def step(self) -> Status:
        return Status.SUCCESS if arrived(self, self.controller) else Status.RUNNING

    def finish(self, status: Status) -> None:
        stop_learning(self)

    def postcondition(self) -> str | None:
        dp = float(np.linalg.norm(self.hand_pose()[:3, 3] - self.goal_pose[:3, 3]))
        if dp > self.params.tolerance:
            return f"hand stopped {dp * 1e3:.1f} mm short of the line's end (blocked?)"
        return None


@dataclass(frozen=True)
class MoveArcParams(SkillParams):
    pivot: tuple[float, float, float] = param(
        (0.0, 0.0, 0.0), doc="a point [x, y, z] of the turning axis in the board frame", unit="m"
    )
    axis: tuple[float, float, float] = param(
        (1.0, 0.0, 0.0), doc="the turning axis's direction in the board frame (normalised)"
    )
    angle_deg: float = param(
        90.0, doc="the turn about the axis (right hand)", unit="deg", lo=-180.0, hi=180.0
    )
    speed: float = param(
        0.04, doc="peak speed of the hand along the arc", unit="m/s", lo=0.0, hi=0.3, open_lo=True
    )
    tolerance: float = param(
        0.01,
        doc="the hand must end this close to the arc's end (else: blocked)",
        unit="m",
        lo=0.0,
        open_lo=True,
    )
    turn_hand: bool = param(
        True,
        doc="turn the hand with the arc; false keeps its orientation (the handle pivots in the "
        "grip)",
    )
    holding: bool = param(
        False,
        doc="the arc carries what the fingers grasp (the lid's tab): it fails at its end "
        "unless the gripper still holds it. A tab that slips out lets the hand finish the arc "
        "without the lid (which falls back shut)",
    )
    timeout_s: float = timeout_field(15.0)


@register
class MoveArc(Skill):
    """Turn the hand about an axis of the board, compliantly: a handle on a hinge (the lid)."""

    Params = MoveArcParams
    summary = "turn the hand about a board axis through a pivot (open a hinged lid)"
    INPUT_PORTS = {"board_pose": POSE_PORT}
    OUTPUT_PORTS = {}

    def start(self) -> None:
        p = self.params
        board = as_pose(self.input("board_pose"))
        pivot = board[:3, :3] @ np.asarray(p.pivot) + board[:3, 3]
        axis = board[:3, :3] @ np.asarray(p.axis)
        self.controller = CartesianArcController(
            self.ctx.model,
            pivot,
            axis,
            np.radians(p.angle_deg),
            speed=p.speed,
            previous_user_torque=self.previous_user_torque(),
            joint_velocity_scale=self.ctx.motion.trajectory.velocity_scale,
            turn_hand=p.turn_hand,
            hold_integral_rate=self.ctx.motion.cartesian.hold_integral_rate,
            hold_integral_limit=self.ctx.motion.cartesian.hold_integral_limit,
        )
        self.set_controller(self.controller)

    def step(self) -> Status:
        return Status.SUCCESS if arrived(self, self.controller) else Status.RUNNING

    def finish(self, status: Status) -> None:
        stop_learning(self)

    def postcondition(self) -> str | None:
        dp = float(np.linalg.norm(self.hand_pose()[:3, 3] - self.controller.goal[:3, 3]))
        if dp > self.params.tolerance:
            return f"hand stopped {dp * 1e3:.1f} mm short of the arc's end (blocked?)"
        if self.params.holding:
            grip = self.ctx.gripper.state()
            if not grip.is_grasped:
                return (
                    f"the grasp was lost on the way: the fingers at {grip.width * 1e3:.1f} mm "
                    "hold nothing"
                )
        return None
