"""A reflex of the robot, provoked on purpose, stops the run with its reason and is recovered
only on request.

franka-sim runs here with ``--enforce-motion-limits`` (as the real robot: a broken limit
aborts the motion), for this module alone; a noisy machine could trip it by chance in a
long run, this test trips it on purpose within a second. The provocation: a soft joint
impedance whose set point lies beyond joint 7's upper limit. Our guard checks the joint's
velocity against its fixed limit; the robot's limit shrinks near the joint's end (its
position-based velocity limit), so the robot's reflex comes first, and names the joint. On a
busy machine a late packet can make the robot judge a torque step first
(``controller_torque_discontinuity``, seen once in CI on the same joint): either is the robot's
reflex, which is what this test is about.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from control.executor import move_to_joints
from control.joint_impedance import JointImpedance
from control.motion_config import load_motion_config
from hardware.franka_config import load_franka_config
from hardware.franka_robot import FrankaRobot
from hardware.torque_guard import RobotFault

pytestmark = pytest.mark.hardware


@pytest.fixture(scope="module")
def sim(franka_sim_factory):
    return franka_sim_factory("--enforce-motion-limits", "--no-gripper")


def test_a_reflex_stops_the_run_names_the_joint_and_waits_for_recovery(sim) -> None:
    config = dataclasses.replace(load_franka_config(), realtime="ignore")
    robot = FrankaRobot(sim.host, config)
    try:
        q0 = robot.state().q.copy()
        beyond = q0.copy()
        beyond[6] = robot.model.q_upper[6] + 0.5
        stiffness = np.array([600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 3.0])
        damping = np.array([50.0, 50.0, 50.0, 20.0, 20.0, 20.0, 1.0])
        robot.set_controller(JointImpedance(robot.model, beyond, stiffness, damping))
        with pytest.raises(RobotFault) as caught:
            for _ in range(1000):  # 10 s at most; it trips in about 1.5 s
                robot.step(0.01)
        reason = str(caught.value)
        assert reason.startswith("robot reflex: ") and "(joint 7)" in reason, reason
        # nothing recovers by itself: the fault stays until asked
        robot.set_controller(JointImpedance(robot.model, q0, stiffness, damping))
        with pytest.raises(RobotFault):
            robot.step(0.01)
        robot.recover()
        assert robot.fault is None
        move_to_joints(robot, robot.model, q0, load_motion_config())
        # and holds it: 0.2 s after the trajectory joint 7 (50 Nm/rad) is still coming back
        # (0.011 rad, 0.08 rad/s at the hold integral's 10/s); 0.5 s later within 1.5 mrad
        robot.step(0.5)
        assert np.abs(robot.state().q - q0).max() < 0.01
        assert robot.fault is None
    finally:
        robot.set_controller(None)
        robot.close()
