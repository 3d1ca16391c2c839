"""The robot model from the robot: its served URDF and the end effector Desk configured."""

from __future__ import annotations

import numpy as np

from control.description import RobotDescription
from control.model import RobotModel
from hardware.franka_config import HandConfig


def describe(urdf: str, raw_state: object, hand: HandConfig) -> tuple[RobotDescription, str]:
    """The robot's description from its URDF and a libfranka state, with a line that says
    where the end effector's parameters came from.

    A robot whose Desk configures an end effector reports its mass and pose (``m_ee``,
    ``F_T_EE``, ``F_x_Cee``, ``I_ee``); one that reports none (no end effector set, or
    franka-sim) gets the Franka Hand of configs/franka.yaml, and the line says so.
    """
    if raw_state.m_ee > 0.0:
        description = RobotDescription.from_libfranka(
            urdf, raw_state.F_T_EE, raw_state.m_ee, raw_state.F_x_Cee, raw_state.I_ee
        )
        tcp = description.flange_T_ee[:3, 3] * 1e3
        return description, (
            f"end effector: the robot's (Desk): {raw_state.m_ee:.2f} kg, TCP at "
            f"({tcp[0]:.1f}, {tcp[1]:.1f}, {tcp[2]:.1f}) mm in the flange"
        )
    c, s = np.cos(hand.flange_T_ee_yaw), np.sin(hand.flange_T_ee_yaw)
    flange_T_ee = np.eye(4)
    flange_T_ee[:2, :2] = [[c, -s], [s, c]]
    flange_T_ee[:3, 3] = hand.flange_T_ee_xyz
    description = RobotDescription(
        urdf=urdf,
        flange_frame="link8",
        flange_T_ee=flange_T_ee,
        ee_mass=hand.mass,
        ee_com=np.asarray(hand.com),
        ee_inertia=np.diag(hand.inertia),
    )
    return description, (
        "end effector: the robot reports none (no end effector in Desk, or franka-sim); the "
        f"Franka Hand of configs/franka.yaml ({hand.mass:.2f} kg, TCP "
        f"{hand.flange_T_ee_xyz[2] * 1e3:.1f} mm out of the flange)"
    )


def model_from_robot(urdf: str, raw_state: object, hand: HandConfig) -> tuple[RobotModel, str]:
    """``RobotModel`` of the described robot, and the end effector's line."""
    description, line = describe(urdf, raw_state, hand)
    return RobotModel(description=description), line
