"""A real Franka cell's settings (configs/franka.yaml), validated on load."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from configs import config_path
from configs.schema import bounds, load

Vec7 = tuple[float, float, float, float, float, float, float]
Vec6 = tuple[float, float, float, float, float, float]
Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class CollisionConfig:
    """libfranka's ``set_collision_behavior`` thresholds (Nm per joint; N, Nm of the ee)."""

    lower_torque: Vec7 = field(metadata=bounds(lo=0.0, open_lo=True))
    upper_torque: Vec7 = field(metadata=bounds(lo=0.0, open_lo=True))
    lower_force: Vec6 = field(metadata=bounds(lo=0.0, open_lo=True))
    upper_force: Vec6 = field(metadata=bounds(lo=0.0, open_lo=True))

    def __post_init__(self) -> None:
        pairs = (
            zip(self.lower_torque, self.upper_torque, strict=True),
            zip(self.lower_force, self.upper_force, strict=True),
        )
        if any(lo > hi for pair in pairs for lo, hi in pair):
            raise ValueError("each lower threshold must not exceed its upper one")


@dataclass(frozen=True)
class GuardConfig:
    """What share of the robot's limits a command or a measured velocity may reach."""

    velocity_fraction: float = field(default=0.95, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    torque_fraction: float = field(default=1.0, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    torque_rate_fraction: float = field(default=1.0, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    state_timeout: float = field(default=0.5, metadata=bounds(lo=0.0, open_lo=True))


@dataclass(frozen=True)
class HandConfig:
    """The Franka Hand's parameters as Desk configures them by default."""

    flange_T_ee_xyz: Vec3
    flange_T_ee_yaw: float
    mass: float = field(metadata=bounds(lo=0.0))
    com: Vec3 = (0.0, 0.0, 0.0)
    inertia: Vec3 = field(default=(0.0, 0.0, 0.0), metadata=bounds(lo=0.0))


@dataclass(frozen=True)
class CheckConfig:
    """``rgc robot check``: a joint-impedance hold of the current pose."""

    hold_s: float = field(metadata=bounds(lo=0.0, open_lo=True))
    stiffness: Vec7 = field(metadata=bounds(lo=0.0))
    damping: Vec7 = field(metadata=bounds(lo=0.0))


@dataclass(frozen=True)
class FrankaConfig:
    """configs/franka.yaml."""

    realtime: Literal["enforce", "ignore"]
    switch_interval: float = field(metadata=bounds(lo=1e-5, hi=0.005))
    loop_priority: int = field(metadata=bounds(lo=0, hi=99))
    collision: CollisionConfig
    guard: GuardConfig
    franka_hand: HandConfig
    check: CheckConfig


def load_franka_config(path: str | Path | None = None) -> FrankaConfig:
    """Load and validate configs/franka.yaml (or ``path``)."""
    return load(FrankaConfig, path or config_path("franka.yaml"))
