"""The Panda's limits and the hand's parameters (configs/robot.yaml), validated on load."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from configs import config_path
from configs.schema import bounds, load

Vec7 = tuple[float, float, float, float, float, float, float]
Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class ArmConfig:
    """Franka Panda arm limits; see configs/robot.yaml for units."""

    home_q: Vec7
    torque_limit: Vec7 = field(metadata=bounds(lo=0.0, open_lo=True))
    torque_rate_limit: float = field(metadata=bounds(lo=0.0, open_lo=True))
    velocity_limit: Vec7 = field(metadata=bounds(lo=0.0, open_lo=True))
    acceleration_limit: Vec7 = field(metadata=bounds(lo=0.0, open_lo=True))
    jerk_limit: Vec7 = field(metadata=bounds(lo=0.0, open_lo=True))
    armature: Vec7 = field(default=(0.0,) * 7, metadata=bounds(lo=0.0))
    brake_torque: float = field(default=200.0, metadata=bounds(lo=0.0, open_lo=True))


@dataclass(frozen=True)
class PadConfig:
    """A fingertip pad: box size (m), height of its centre in the finger frame, friction."""

    size: Vec3 = field(metadata=bounds(lo=0.0, open_lo=True))
    center_z: float
    friction: Vec3 = field(metadata=bounds(lo=0.0))
    condim: int = 6
    solref: tuple[float, float] = (0.003, 1.0)
    solimp: tuple[float, float, float, float, float] = (0.99, 0.999, 0.0005, 0.5, 2.0)

    def __post_init__(self) -> None:
        if self.solref[0] < 0.002:
            raise ValueError("pad.solref time constant must be >= 0.002 s (two 1 ms steps)")
        if self.condim not in (1, 3, 4, 6):
            raise ValueError(f"condim must be 1, 3, 4 or 6, got {self.condim}")


@dataclass(frozen=True)
class HandConfig:
    """The Franka Hand (libfranka Gripper semantics); see configs/robot.yaml."""

    max_width: float = field(metadata=bounds(lo=0.0, open_lo=True))
    max_speed: float = field(metadata=bounds(lo=0.0, open_lo=True))
    continuous_force: float = field(metadata=bounds(lo=0.0, open_lo=True))
    peak_force: float = field(metadata=bounds(lo=0.0, open_lo=True))
    position_gain: float = field(metadata=bounds(lo=0.0, open_lo=True))
    velocity_gain: float = field(metadata=bounds(lo=0.0))
    finger_armature: float = field(metadata=bounds(lo=0.0))
    move_force: float = field(metadata=bounds(lo=0.0, open_lo=True))
    stall_speed: float = field(metadata=bounds(lo=0.0, open_lo=True))
    pad: PadConfig

    def __post_init__(self) -> None:
        if self.continuous_force > self.peak_force:
            raise ValueError("continuous_force must not exceed peak_force")


@dataclass(frozen=True)
class RobotConfig:
    """configs/robot.yaml."""

    arm: ArmConfig
    hand: HandConfig


def load_robot_config(path: str | Path | None = None) -> RobotConfig:
    """Load and validate configs/robot.yaml (or ``path``)."""
    return load(RobotConfig, path or config_path("robot.yaml"))
