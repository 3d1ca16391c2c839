"""Parameters of trajectories, the joint controller, IK and the planner (configs/motion.yaml)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from configs import config_path
from configs.schema import bounds, load

Vec7 = tuple[float, float, float, float, float, float, float]


@dataclass(frozen=True)
class TrajectoryParams:
    velocity_scale: float = field(default=0.8, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    acceleration_scale: float = field(default=0.6, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))
    jerk_scale: float = field(default=0.3, metadata=bounds(lo=0.0, hi=1.0, open_lo=True))


@dataclass(frozen=True)
class JointControllerParams:
    stiffness: Vec7 = field(
        default=(600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0), metadata=bounds(lo=0.0)
    )
    damping_ratio: float = field(default=1.0, metadata=bounds(lo=0.0, open_lo=True))
    #: integral action once the trajectory has ended (holding its last point), 1/s: the
    #: integral gain is this times the stiffness; 0: none
    hold_integral_rate: float = field(default=0.0, metadata=bounds(lo=0.0, hi=100.0))
    #: the integral torque's limit per joint, Nm (anti-windup)
    hold_integral_limit: float = field(default=2.0, metadata=bounds(lo=0.0))


@dataclass(frozen=True)
class IkParams:
    seeds: int = field(default=8, metadata=bounds(lo=1))
    extra_seeds: int = field(default=32, metadata=bounds(lo=0))
    max_iterations: int = field(default=300, metadata=bounds(lo=1))
    position_tolerance: float = field(default=1e-5, metadata=bounds(lo=0.0, open_lo=True))
    rotation_tolerance: float = field(default=1e-4, metadata=bounds(lo=0.0, open_lo=True))
    joint_limit_margin: float = field(default=0.01, metadata=bounds(lo=0.0))
    damping: float = field(default=1e-6, metadata=bounds(lo=0.0))
    #: q7 values the closed form sweeps on a Franka arm where the seeds found nothing
    #: (control.analytic_ik); 0: none, damped least squares only
    q7_samples: int = field(default=60, metadata=bounds(lo=0, hi=10000))


@dataclass(frozen=True)
class PlannerParams:
    timeout: float = field(default=2.0, metadata=bounds(lo=0.0, open_lo=True))
    range: float = field(default=0.3, metadata=bounds(lo=0.0, open_lo=True))
    check_resolution: float = field(default=0.004, metadata=bounds(lo=0.0, hi=0.1, open_lo=True))
    obstacle_padding: float = field(default=0.01, metadata=bounds(lo=0.0))
    joint_limit_margin: float = field(default=0.01, metadata=bounds(lo=0.0))
    #: a start in collision (by the padded model) is left to the nearest free configuration
    #: within this many rad of every joint, straight; 0: refused
    start_escape: float = field(default=0.05, metadata=bounds(lo=0.0, hi=0.5))


@dataclass(frozen=True)
class CartesianParams:
    """The Cartesian line and arc controllers' hold (control.cartesian)."""

    #: integral action once the set point has arrived, 1/s (integral gain = this x K)
    hold_integral_rate: float = field(default=0.0, metadata=bounds(lo=0.0, hi=100.0))
    #: the integral force's limit, N (torque: a tenth of it, Nm)
    hold_integral_limit: float = field(default=10.0, metadata=bounds(lo=0.0))
    #: how long a motion may wait at its end for the hand to reach its goal, s
    hold_wait_s: float = field(default=1.0, metadata=bounds(lo=0.0))


@dataclass(frozen=True)
class MotionConfig:
    """configs/motion.yaml."""

    trajectory: TrajectoryParams = field(default_factory=TrajectoryParams)
    joint_controller: JointControllerParams = field(default_factory=JointControllerParams)
    cartesian: CartesianParams = field(default_factory=CartesianParams)
    ik: IkParams = field(default_factory=IkParams)
    planner: PlannerParams = field(default_factory=PlannerParams)


def load_motion_config(path: str | Path | None = None) -> MotionConfig:
    return load(MotionConfig, path or config_path("motion.yaml"))
