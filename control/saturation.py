"""What every torque controller does last: refuse bad numbers, respect Franka's limits.

The rate limit (1000 Nm/s on a Franka) applies to the torque the controller adds on top of
gravity: a Franka compensates gravity itself, so only that part is what libfranka rate-limits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from configs.errors import RgcError
from control.interfaces import RobotState

Vec = NDArray[np.float64]


class ControlError(RgcError):
    """A controller got or produced a non-finite number; nothing was sent to the robot."""


def check_state(state: RobotState) -> None:
    """Raise ControlError unless q, dq and the torques are all finite."""
    for name in ("q", "dq", "tau_measured"):
        value = getattr(state, name)
        if not np.all(np.isfinite(value)):
            raise ControlError(f"robot state {name} is not finite: {value}")
    if not np.isfinite(state.gripper_width):
        raise ControlError(f"gripper width is not finite: {state.gripper_width}")


class TorqueLimiter:
    """Clips torques to ``tau_max`` and the gravity-free part's rate to ``rate_max``.

    Args:
        tau_max: per-joint torque limit, Nm.
        rate_max: torque rate limit, Nm/s.
        dt: control period, s.
        initial: the gravity-free torque of the previous controller, Nm (0 from the brakes).
    """

    def __init__(
        self, tau_max: Vec, rate_max: float, dt: float, initial: Vec | None = None
    ) -> None:
        self.tau_max = np.asarray(tau_max, dtype=float)
        self.step_max = rate_max * dt
        self.previous = np.zeros(7) if initial is None else np.asarray(initial, dtype=float)

    def __call__(self, tau_user: Vec, g: Vec) -> Vec:
        """Total torque g + tau_user after rate and magnitude limits; raises on non-finite."""
        if not np.all(np.isfinite(tau_user)):
            raise ControlError(f"controller produced non-finite torques: {tau_user}")
        delta = np.clip(tau_user - self.previous, -self.step_max, self.step_max)
        tau = np.clip(g + self.previous + delta, -self.tau_max, self.tau_max)
        self.previous = tau - g
        return tau
