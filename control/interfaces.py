"""The interfaces between behavioral control and a robot, simulated or real (DESIGN.md).

A hardware backend implements them on libfranka; ``sim.world`` implements them on MuJoCo.
Skills and controllers see only these, never the simulator.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class RobotState:
    """What a Franka reports each 1 ms cycle.

    Attributes:
        t: time of the sample, s (simulated time in simulation).
        q: joint positions, rad, shape (7,).
        dq: joint velocities, rad/s, shape (7,).
        tau_measured: measured link-side joint torques (libfranka ``tau_J``), Nm, shape (7,).
        tau_commanded: the torques commanded in the previous cycle after saturation, Nm.
        gripper_width: distance between the fingers, m.
    """

    t: float
    q: Vec
    dq: Vec
    tau_measured: Vec
    tau_commanded: Vec
    gripper_width: float


@runtime_checkable
class Controller(Protocol):
    """A 1 kHz torque controller.

    ``compute`` returns the total joint torques, Nm, shape (7,), gravity included (the
    simulated robot, unlike a Franka, adds no gravity compensation of its own; a hardware
    backend subtracts the robot's own gravity model before sending).
    """

    def compute(self, state: RobotState) -> Vec: ...


@runtime_checkable
class Robot(Protocol):
    """A torque-controlled 7-DoF arm."""

    def state(self) -> RobotState:
        """The latest state sample."""
        ...

    def set_controller(self, controller: Controller | None) -> None:
        """Make ``controller`` the active 1 kHz controller; ``None`` engages the brakes."""
        ...

    def step(self, dt: float) -> None:
        """Advance the world by ``dt`` s, calling the active controller every 1 ms."""
        ...


@dataclass(frozen=True, slots=True)
class GripperState:
    """Like libfranka's ``GripperState``.

    Attributes:
        width: current finger distance, m.
        max_width: fully open distance, m.
        is_grasped: an object is held within the last grasp's width ± epsilon.
        busy: a move or grasp command is still executing.
        last_ok: whether the last finished command succeeded (libfranka's return value).
    """

    width: float
    max_width: float
    is_grasped: bool
    busy: bool
    last_ok: bool


@runtime_checkable
class Gripper(Protocol):
    """The Franka Hand. Commands start a motion and return at once; poll ``state()``."""

    def move(self, width: float, speed: float) -> None:
        """Move the fingers to ``width`` m at ``speed`` m/s."""
        ...

    def grasp(self, width: float, force: float, eps: float = 0.005, speed: float = 0.05) -> None:
        """Close at ``speed`` m/s until blocked, then squeeze with ``force`` N.

        The grasp succeeds if the fingers stop within ``width`` ± ``eps`` m.
        """
        ...

    def stop(self) -> None:
        """Stop the current command and release the squeeze."""
        ...

    def width(self) -> float:
        """Current finger distance, m."""
        ...

    def state(self) -> GripperState: ...
