"""The base of the skills that move in joint space: follow a joint trajectory to a goal
configuration (planned around the environment, or straight), then check the hand pose."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from py_trees.common import Status

from control.joint_controller import JointTrajectoryController
from control.planner import plan_motion
from control.trajectory import plan_trajectory
from control.transforms import rotation_angle
from skills.base import Skill

#: the hand this close to its pose at the trajectory's final set point, m and rad, with the
#: arm still: arrived. Measured on seed 9303's 57 joint motions (`real` profile): at the
#: trajectory's end the hand is 0.3-1.2 mm and 0.1-0.4 deg off, nearly all of it joint 7's 4-5
#: mrad lag behind its set point (friction at its 50 Nm/rad), which the hold's integral takes
#: out at about 0.17 s per e-fold; the hand is within these at 0.2-0.3 s after the end, where
#: the old rule (every joint within 2e-4 rad: 0.01 deg of the hand's roll) waited 0.55 s. A
#: following line or insertion starts from where the hand is, so 0.2 mm is what it inherits,
#: under the board belief's 0.35-0.6 mm.
SETTLED_POSITION_M = 2e-4
SETTLED_ROTATION_RAD = float(np.radians(0.1))
#: the hand must end this close to the goal pose, m and rad
GOAL_TOLERANCE_M = 0.001
GOAL_TOLERANCE_RAD = float(np.radians(0.5))


class JointMotion(Skill):
    """Subclasses set ``goal_pose`` (``base_T_ee``) and call ``go`` from ``start``."""

    goal_pose: NDArray[np.float64]
    jtc: JointTrajectoryController

    def go(
        self, q_goal: NDArray[np.float64], board: NDArray[np.float64] | None, planned: bool
    ) -> None:
        """Start the motion to ``q_goal``: RRT-Connect around the environment (with the board
        at ``board``) when ``planned``, else a straight joint-space segment; Ruckig timing."""
        ctx, state = self.ctx, self.ctx.robot.state()
        with self.computing("planning"):
            if planned:
                _, traj = plan_motion(
                    ctx.planner(board),
                    state.q,
                    q_goal,
                    ctx.motion.trajectory,
                    seed=int(state.t * 1000),
                    width=state.gripper_width,
                )
            else:
                traj = plan_trajectory(ctx.model, [state.q, q_goal], ctx.motion.trajectory)
        self.jtc = JointTrajectoryController(
            ctx.model, traj, ctx.motion.joint_controller, self.previous_user_torque()
        )
        self.set_controller(self.jtc)

    def step(self) -> Status:
        if self.jtc.done and (
            self.jtc.t - self.jtc.trajectory.duration >= self.ctx.motion.cartesian.hold_wait_s
        ):
            # as a line's: the postcondition judges where the hand ended. A motion that never
            # arrived (seed 9415's over-hole motion, its controller gone unstable) had run on
            # for its whole 30 s timeout and left the arm beyond a joint limit, where every
            # retry refused to start
            return Status.SUCCESS
        if self.jtc.done and not getattr(self.params, "settle", True):
            # a line from this motion's set point follows (MoveLinear start: set_point): it
            # takes the hand the rest of the way, so the trajectory played and the hand within
            # the goal's tolerance is arrived
            return Status.SUCCESS if self.postcondition() is None else Status.RUNNING
        # settled: the trajectory played, the arm still and the hand on the trajectory's
        # final set point (a following contact skill starts its impedance where the hand is,
        # so it must be there)
        if self.jtc.done and self.settled():
            s = self.ctx.robot.state()
            T = self.ctx.model.fk(s.q, s.gripper_width)
            T_end = self.ctx.model.fk(self.jtc.trajectory.q[-1], s.gripper_width)
            dp = float(np.linalg.norm(T[:3, 3] - T_end[:3, 3]))
            if dp <= SETTLED_POSITION_M:
                dr = rotation_angle(T[:3, :3].T @ T_end[:3, :3])
                if dr <= SETTLED_ROTATION_RAD:
                    return Status.SUCCESS
        return Status.RUNNING

    def finish(self, status: Status) -> None:
        # the hold keeps what its integral has learnt but stops learning: the next skill may
        # push the hand on purpose (a grasp closing on a part)
        if getattr(self, "jtc", None) is not None:
            self.jtc.integrating = False

    def postcondition(self) -> str | None:
        T = self.hand_pose()
        dp = float(np.linalg.norm(T[:3, 3] - self.goal_pose[:3, 3]))
        dr = rotation_angle(T[:3, :3].T @ self.goal_pose[:3, :3])
        if dp > GOAL_TOLERANCE_M or dr > GOAL_TOLERANCE_RAD:
            return f"hand {dp * 1e3:.1f} mm and {np.degrees(dr):.2f} deg from the goal"
        return None
