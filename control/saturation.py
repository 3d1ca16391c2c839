"""What every torque controller does last: refuse bad numbers, respect Franka's limits.

The rate limit (1000 Nm/s on a Franka) applies to the torque the controller adds on top of
gravity: a Franka compensates gravity itself, so only that part is what libfranka rate-limits.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from configs.errors import RgcError
from control.interfaces import RobotState
from control.kernels import limit_torque

Vec = NDArray[np.float64]


class ControlError(RgcError):
    """A controller got or produced a non-finite number; nothing was sent to the robot."""


try:  # numpy's own gufuncs, without the wrapper's checks (a third of the cost at 6x6)
    from numpy.linalg._umath_linalg import solve as _solve
    from numpy.linalg._umath_linalg import solve1 as _solve1
except ImportError:  # pragma: no cover - a numpy without them
    _solve = _solve1 = np.linalg.solve


def solve(A: NDArray[np.float64], B: NDArray[np.float64]) -> NDArray[np.float64]:
    """A^-1 B for a small, well-conditioned square A and a matrix B (the 1 kHz path)."""
    return _solve(A, B)


def solve_vector(A: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """A^-1 b for a small, well-conditioned square A and a vector b (the 1 kHz path)."""
    return _solve1(A, b)


def check_state(state: RobotState) -> None:
    """Raise ControlError unless q, dq, the torques and the finger width are all finite."""
    # One sum is non-finite iff some element is (inf - inf is nan): a cheap 1 kHz check
    # (the sums of Python lists: a sixth of the cost of ndarray.sum at 7 elements).
    total = (
        sum(state.q.tolist())
        + sum(state.dq.tolist())
        + sum(state.tau_measured.tolist())
        + state.gripper_width
    )
    if math.isfinite(total):
        return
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
        keep_direction: where a joint's step passes the rate limit, scale the whole step
            down to it (every joint by the same factor) instead of clipping each joint on its
            own. Clipping turns the torque the arm gets away from the one asked for: the
            joints whose change is small arrive, the others lag, and their difference drives
            whatever mode it falls on, however light. A step within the limit is the same
            either way.
    """

    def __init__(
        self,
        tau_max: Vec,
        rate_max: float,
        dt: float,
        initial: Vec | None = None,
        keep_direction: bool = False,
    ) -> None:
        self.tau_max = np.asarray(tau_max, dtype=float)
        self.step_max = rate_max * dt
        self.keep_direction = keep_direction
        self.previous = np.zeros(7) if initial is None else np.asarray(initial, dtype=float)
        #: the last total torque returned (None: none yet), to tell whether the robot still
        #: runs it
        self.last: Vec | None = None

    def __call__(self, tau_user: Vec, g: Vec) -> Vec:
        """Total torque g + tau_user after rate and magnitude limits; raises on non-finite."""
        tau, self.previous, finite = limit_torque(
            tau_user, g, self.previous, self.tau_max, self.step_max, self.keep_direction
        )
        if not finite:
            raise ControlError(f"controller produced non-finite torques: {tau_user}")
        self.last = tau
        return tau
