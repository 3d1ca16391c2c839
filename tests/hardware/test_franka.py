"""The real client code against franka-sim: state, model, a joint motion, a PCAC hold, the
gripper, and ``rgc robot check``."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
import time
from collections.abc import Iterator

import numpy as np
import pytest

from control.executor import move_to_joints, move_to_pose
from control.joint_impedance import JointImpedance
from control.motion_config import load_motion_config
from control.pcac import Pcac
from control.pcac_config import load_pcac_config
from hardware.franka_config import load_franka_config
from hardware.franka_gripper import FrankaGripper
from hardware.franka_robot import FrankaRobot
from hardware.torque_guard import RobotFault

pytestmark = pytest.mark.hardware

OBJECT_WIDTH = 0.03  # m: franka-sim's virtual object between the fingers


@pytest.fixture(scope="module")
def sim(franka_sim_factory):
    return franka_sim_factory("--gripper-object-width", str(OBJECT_WIDTH))


@pytest.fixture
def robot(sim) -> Iterator[FrankaRobot]:
    config = dataclasses.replace(load_franka_config(), realtime="ignore")
    r = FrankaRobot(sim.host, config)
    yield r
    r.set_controller(None)
    r.close()


def test_state_and_the_model_come_from_the_robot(robot) -> None:
    state = robot.state()
    assert state.q.shape == (7,) and np.all(np.isfinite(state.q))
    # the FR3's own limits, from the URDF it served (a Panda's joint 4 ends at -0.0698 rad
    # and its joint 6 at 3.7525 rad; the FR3's at -0.1458 and 4.5205)
    assert robot.model.model.nq == 7
    assert robot.model.q_upper[3] == pytest.approx(-0.1458)
    assert robot.model.q_upper[5] == pytest.approx(4.5205)
    assert robot.model.v_max[5] == pytest.approx(4.18)
    # franka-sim cancels gravity in its physics and serves no gravity vector
    assert robot.gravity_source == "model"
    # under a controller the state comes at 1 kHz and step() waits for the robot's clock
    check = load_franka_config().check
    robot.set_controller(
        JointImpedance(robot.model, state.q, np.array(check.stiffness), np.array(check.damping))
    )
    robot.step(0.01)
    t0 = robot.state().t
    robot.step(0.05)  # on the tree's schedule: up to one tick less if the last one ran late
    assert t0 + 0.039 <= robot.state().t <= t0 + 0.053


def test_a_joint_motion_reaches_its_goal(robot) -> None:
    q0 = robot.state().q.copy()
    goal = q0 + np.array([0.3, -0.2, 0.2, 0.3, 0.2, -0.2, 0.4])
    motion = load_motion_config()
    move_to_joints(robot, robot.model, goal, motion)
    robot.step(0.3)
    assert np.abs(robot.state().q - goal).max() < 0.01
    report = robot.loop_report()
    assert report is not None and report.cycles > 500
    move_to_joints(robot, robot.model, q0, motion)
    assert robot.fault is None


def test_a_pcac_hold_keeps_the_hand_still(robot) -> None:
    model = robot.model
    state = robot.state()
    T0 = model.fk(state.q, state.gripper_width)
    robot.set_controller(Pcac(model, load_pcac_config()["hold"]))
    for _ in range(150):  # 1.5 s
        robot.step(0.01)
    s = robot.state()
    T = model.fk(s.q, s.gripper_width)
    assert np.linalg.norm(T[:3, 3] - T0[:3, 3]) < 1e-3
    assert np.abs(s.dq).max() < 0.01
    assert robot.fault is None


def test_the_gripper_moves_and_grasps(sim) -> None:
    gripper = FrankaGripper(sim.host)
    try:
        gripper.move(0.05, 0.1)
        assert gripper.state().busy  # the command is under way at once
        _wait(gripper)
        assert gripper.width() == pytest.approx(0.05, abs=1e-3) and gripper.state().last_ok
        gripper.grasp(OBJECT_WIDTH, force=20.0)
        _wait(gripper)
        s = gripper.state()
        assert s.last_ok and s.is_grasped and s.width == pytest.approx(OBJECT_WIDTH, abs=1e-3)
        gripper.grasp(0.01, force=20.0)  # nothing of 1 cm there: the grasp fails
        _wait(gripper)
        assert not gripper.state().last_ok and not gripper.state().is_grasped
        gripper.move(0.08, 0.1)
        _wait(gripper)
    finally:
        gripper.close()


def _wait(gripper: FrankaGripper, timeout: float = 5.0) -> None:
    deadline = time.monotonic() + timeout
    while gripper.state().busy:
        assert time.monotonic() < deadline, "the gripper's command did not end"
        time.sleep(0.01)
    time.sleep(0.05)  # the state stream catches up


def test_rgc_robot_check_reports_the_loop(sim) -> None:
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "rgc.cli",
            "robot",
            "check",
            sim.host,
            "--realtime",
            "ignore",
            "--hold",
            "1.5",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert "cycles at" in done.stdout and "Hz" in done.stdout
    assert "errors: none" in done.stdout


def test_a_robot_that_is_not_there_is_one_line(tmp_path) -> None:
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "rgc.cli",
            "robot",
            "check",
            "no-such-robot.invalid",
            "--realtime",
            "ignore",
        ],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode != 0
    assert "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "no-such-robot.invalid" in lines[0]


def test_the_guard_stops_a_command_beyond_the_torque_limit(robot) -> None:
    class Push:  # a controller that asks for more than joint 7 may take
        def compute(self, state):
            tau = robot.model.gravity(state.q, state.gripper_width)
            tau[6] = 30.0
            return tau

    robot.set_controller(Push())
    with pytest.raises(RobotFault, match="joint 7: commanded torque"):
        for _ in range(100):
            robot.step(0.01)
    assert robot.fault is not None  # held until an explicit recovery
    with pytest.raises(RobotFault):
        robot.step(0.01)
    robot.recover()
    assert robot.fault is None


LOCATE_TREE = """\
main: locate
trees:
  locate:
    root:
      sequence:
        name: locate
        children:
          - LocateBoard: {name: locate board}
          - GripperMove: {name: close fingers, params: {width: 0.0}}
"""


def test_rgc_run_on_the_robot_locates_the_board_in_a_recording(sim, tmp_path, move_slowly) -> None:
    import json

    from control.model import RobotModel
    from hardware.realsense_recorder import write_recording
    from perception.detector_config import load_detector_config
    from perception.hand_eye_config import load_hand_eye
    from perception.localizer import CalibratedBoardDetector
    from rgc.backend import SimCell

    # the camera: the simulated overhead view of seed 3's board (the ideal cell), recorded
    cell = SimCell(3)
    try:
        move_to_pose(cell.robot, RobotModel(), cell.overhead, load_motion_config())
        frame = cell.camera.capture()
    finally:
        cell.close()
    # located as the hardware cell does: with the intrinsics the camera reports
    localizer = CalibratedBoardDetector.from_configs(
        load_detector_config(), load_hand_eye().ee_T_cam.T, calibrated_camera=False
    )
    direct = localizer.locate(frame).base_T_board
    frames = [dataclasses.replace(frame, t=frame.t + 0.1 * k) for k in range(20)]
    write_recording(tmp_path / "overhead.db3", frames)
    tree = tmp_path / "locate.yaml"
    tree.write_text(LOCATE_TREE)
    # the arm over the board first, slowly: the run's own move there is then a short one (on
    # these 2 cores the loop can fall to 300 Hz, and a long joint motion under the per-joint
    # damping then oscillates into the velocity guard; test_a_joint_motion_reaches_its_goal
    # covers the motion itself). Of the arm's ways to hold the hand there, one with joints 1
    # and 3 well out of line (|q2| >= 0.3): the nearest ones have q2 = 0.1, where the per-joint
    # damping's counter-rotation of the two, under franka-sim's loop delay, held the hand in
    # 2 of 3 runs and oscillated into joint 3's velocity limit in the third (README: Running on
    # a real Franka); the run's IK then stays in that way, nearest the present configuration.
    # (With issue 15's modal damping the run's own move there from the ready pose, q2 = 0.1,
    # held in 8 runs of 8 without this pre-move; it stays for the slow loop's sake.)
    from control.analytic_ik import franka_ik

    overhead = load_detector_config().overhead.T

    def out_of_line(model, q):
        closed_form = franka_ik(model)
        assert closed_form is not None, "franka-sim's FR3 has a Franka's kinematics"
        ways = closed_form.candidates(overhead, model.home_q, 60, 0.05, (1e-5, 1e-4))
        return next(c for c, _, _ in ways if abs(c[1]) >= 0.3)

    move_slowly(sim.host, out_of_line, softer=4.0)
    report = tmp_path / "report.json"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "rgc.cli",
            "run",
            str(tree),
            "--robot",
            sim.host,
            "--camera-file",
            str(tmp_path / "overhead.db3"),
            "--yes",
            "--realtime",
            "ignore",
            "--quiet",
            "--report",
            str(report),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr
    result = json.loads(report.read_text())
    assert result["status"] == "SUCCESS" and result["profile"]["name"] == "hardware"
    assert result["board"]["true_pose"] is None  # a real cell knows no truth
    assert "robot loop: " in done.stdout and " lost cycles" in done.stdout
    # the estimate is the recorded view placed at the FR3's own hand pose (where it still is)
    robot = FrankaRobot(sim.host, dataclasses.replace(load_franka_config(), realtime="ignore"))
    try:
        s = robot.state()
        base_T_ee = robot.model.fk(s.q, s.gripper_width)
    finally:
        robot.close()
    expected = base_T_ee @ np.linalg.inv(frame.base_T_ee) @ direct
    xyz = np.array(result["board"]["estimated_pose"]["xyz"])
    assert np.linalg.norm(xyz - expected[:3, 3]) < 1e-3
    # and that pose is the overhead view's, as the simulated Panda's was
    assert np.linalg.norm(base_T_ee[:3, 3] - frame.base_T_ee[:3, 3]) < 3e-3
    gripper = FrankaGripper(sim.host)
    try:
        assert gripper.width() < 0.035  # closed onto franka-sim's virtual 3 cm object
    finally:
        gripper.close()


def test_the_loop_thread_gets_real_time_priority_only_where_real_time_is_enforced(
    robot, monkeypatch
) -> None:
    import os
    import types

    # the test cell ignores real time: the loop keeps the normal scheduler
    assert robot.priority_note == "normal scheduling (realtime: ignore)"
    # enforced, the loop asks for SCHED_FIFO; a refusal stops the robot with the reason
    asked: list[tuple[int, int]] = []
    published: list[str | None] = []

    def refuse(pid: int, policy: int, param: os.sched_param) -> None:
        asked.append((policy, param.sched_priority))
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(os, "sched_setscheduler", refuse)
    enforced = types.SimpleNamespace(
        config=dataclasses.replace(robot.config, realtime="enforce", loop_priority=80),
        _state=robot.state(),
        _publish=lambda state, fault=None: published.append(fault),
    )
    FrankaRobot._prioritise(enforced)
    assert asked == [(os.SCHED_FIFO, 80)]
    assert published[0] is not None and "cannot run in real time" in published[0]
    assert "refused" in enforced.priority_note and "rtprio" in enforced.priority_note


def test_a_robot_that_falls_silent_stops_the_tree_with_the_reason(sim, robot) -> None:
    import os
    import signal

    state = robot.state()
    check = robot.config.check
    robot.set_controller(
        JointImpedance(robot.model, state.q, np.array(check.stiffness), np.array(check.damping))
    )
    robot.step(0.1)
    os.killpg(sim.process.pid, signal.SIGSTOP)  # the robot stops answering
    try:
        t0 = time.perf_counter()
        with pytest.raises(RobotFault, match=r"no state from (the )?robot .*for \d+ ms"):
            while time.perf_counter() - t0 < 5.0:
                robot.step(0.01)
        # the link's process waits for the robot, not the tree's (pylibfranka's readOnce holds
        # the GIL while it waits: in this process the tree would run again only at libfranka's
        # own 2 s receive timeout)
        assert time.perf_counter() - t0 < robot.config.guard.state_timeout + 0.5
    finally:
        os.killpg(sim.process.pid, signal.SIGCONT)
