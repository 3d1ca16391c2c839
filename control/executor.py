"""Blocking motion helpers for command-line tools, calibration and tests (not for skills).

Skills never block (they start a controller and watch it tick by tick); a tool that only wants
the arm somewhere can call these, which step the robot until the motion is done.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from configs.errors import RgcError
from control.ik import solve_ik
from control.interfaces import Robot
from control.joint_controller import JointTrajectoryController
from control.model import RobotModel
from control.motion_config import MotionConfig
from control.planner import Planner, plan_motion
from control.trajectory import plan_trajectory

Vec = NDArray[np.float64]


class MotionTimeout(RgcError):
    """A blocking motion did not finish in time."""


def follow(robot: Robot, controller: JointTrajectoryController, settle: float = 0.2) -> None:
    """Step ``robot`` until ``controller`` has played its trajectory, plus ``settle`` s."""
    robot.set_controller(controller)
    limit = controller.trajectory.duration + settle + 5.0
    t0 = robot.state().t
    while controller.t < controller.trajectory.duration + settle:
        robot.step(0.01)
        if robot.state().t - t0 > limit:
            raise MotionTimeout(f"trajectory of {controller.trajectory.duration:.2f} s not done")


def move_to_joints(
    robot: Robot,
    model: RobotModel,
    q_goal: Vec,
    config: MotionConfig,
    planner: Planner | None = None,
    seed: int = 0,
) -> JointTrajectoryController:
    """Move to ``q_goal`` (planned around obstacles if a planner is given); returns the
    controller, which keeps holding the goal."""
    state = robot.state()
    if planner is not None:
        _, traj = plan_motion(
            planner, state.q, q_goal, config.trajectory, seed=seed, width=state.gripper_width
        )
    else:
        traj = plan_trajectory(model, [state.q, q_goal], config.trajectory)
    previous = state.tau_commanded - model.gravity(state.q, state.gripper_width)
    jtc = JointTrajectoryController(model, traj, config.joint_controller, previous)
    follow(robot, jtc)
    return jtc


def move_to_pose(
    robot: Robot,
    model: RobotModel,
    base_T_goal: NDArray[np.float64],
    config: MotionConfig,
    planner: Planner | None = None,
    seed: int = 0,
) -> JointTrajectoryController:
    """IK for the hand goal pose, then ``move_to_joints``. Raises IkError if unreachable."""
    q_goal = solve_ik(
        model, base_T_goal, robot.state().q, config.ik, rng=np.random.default_rng(seed)
    ).q
    return move_to_joints(robot, model, q_goal, config, planner, seed)
