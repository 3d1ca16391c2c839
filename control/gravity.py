"""Gravity compensation alone: the arm floats where it is (a Franka's guiding mode)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.model import RobotModel
from control.saturation import TorqueLimiter, check_state


class GravityCompensation:
    """tau = g(q) + C(q, dq) dq; a `Controller`."""

    def __init__(self, model: RobotModel, dt: float = 0.001) -> None:
        self.model = model
        self.limiter = TorqueLimiter(model.tau_max, model.arm.torque_rate_limit, dt)

    def compute(self, state: RobotState) -> NDArray[np.float64]:
        check_state(state)
        dyn = self.model.dynamics(state.q, state.dq, state.gripper_width)
        return self.limiter(dyn.eta, dyn.g)
