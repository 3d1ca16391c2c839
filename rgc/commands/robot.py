"""`rgc robot check HOST` and `rgc robot recover HOST`: a real (or protocol-simulated) Franka.

check: connect, read the state, load the model from the robot, hold the current pose for a
few seconds under a joint impedance, and print the loop's rate and jitter and any error.
recover: clear a reflex with libfranka's automatic error recovery, on request only.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from configs.errors import RgcError
from control.joint_impedance import JointImpedance
from hardware.franka_config import FrankaConfig, load_franka_config
from hardware.franka_robot import FrankaRobot
from hardware.torque_guard import RobotFault


def franka_config(args: argparse.Namespace) -> FrankaConfig:
    """configs/franka.yaml with the command line's ``--realtime``."""
    config = load_franka_config()
    if getattr(args, "realtime", None):
        config = dataclasses.replace(config, realtime=args.realtime)
    return config


def run(args: argparse.Namespace) -> int:
    config = franka_config(args)
    if args.action == "recover":
        return _recover(args.host, config)
    return _check(args.host, config, args.hold if args.hold is not None else config.check.hold_s)


def _recover(host: str, config: FrankaConfig) -> int:
    import pylibfranka as pf

    try:
        robot = pf.Robot(host, _realtime(config))
        state = robot.read_once()
    except (pf.NetworkException, pf.RealtimeException) as exc:
        raise RobotFault(f"robot {host}: {exc}") from None
    print(f"robot {host}: mode {state.robot_mode.name}, errors {state.current_errors}")
    try:
        robot.automatic_error_recovery()
    except (pf.CommandException, pf.NetworkException) as exc:
        raise RobotFault(f"robot {host}: error recovery failed: {exc}") from None
    state = robot.read_once()
    print(f"recovered: mode {state.robot_mode.name}, errors {state.current_errors}")
    return 0


def _realtime(config: FrankaConfig) -> object:
    import pylibfranka as pf

    return pf.RealtimeConfig.kEnforce if config.realtime == "enforce" else pf.RealtimeConfig.kIgnore


def _check(host: str, config: FrankaConfig, hold_s: float) -> int:
    robot = FrankaRobot(host, config)
    try:
        model, state = robot.model, robot.state()
        print(f"robot {host}: connected, robot clock {state.t:.3f} s")
        print(f"  q [rad]: {np.array2string(state.q, precision=3)}")
        print(f"  tau_J [Nm]: {np.array2string(state.tau_measured, precision=2)}")
        print(
            f"  model: the robot's URDF, {model.model.nq} joints; q limits "
            f"{np.array2string(model.q_lower, precision=3)} .. "
            f"{np.array2string(model.q_upper, precision=3)} rad; velocity limits "
            f"{np.array2string(model.v_max, precision=2)} rad/s; torque limits "
            f"{np.array2string(model.tau_max, precision=0)} Nm"
        )
        print(f"  {robot.end_effector}")
        source = (
            "the robot's own model"
            if robot.gravity_source == "robot"
            else "ours (the robot serves no gravity vector: it compensates gravity itself)"
        )
        print(f"  gravity compensation subtracted: {source}")
        print(f"  1 kHz loop thread: {robot.priority_note}")
        p = model.fk(state.q, state.gripper_width)[:3, 3]
        print(f"  ee at ({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m in the base frame")
        print(f"holding the pose for {hold_s:.1f} s under a joint impedance ...")
        hold = JointImpedance(
            model, state.q, np.array(config.check.stiffness), np.array(config.check.damping)
        )
        robot.set_controller(hold)
        t0 = robot.state().t
        try:
            while robot.state().t - t0 < hold_s:
                robot.step(0.01)
        finally:
            robot.set_controller(None)
        drift = np.abs(robot.state().q - state.q).max()
        report = robot.loop_report()
        print(f"loop: {report.line() if report else 'no cycles ran'}")
        print(f"  largest joint drift while holding: {drift * 1e3:.2f} mrad")
        print(f"errors: none (robot mode {robot.mode()})")
        return 0
    except RobotFault as exc:
        report = robot.loop_report()
        if report is not None:
            print(f"loop: {report.line()}")
        raise RgcError(f"{exc}; once the cause is cleared: rgc robot recover {host}") from None
    finally:
        robot.close()
