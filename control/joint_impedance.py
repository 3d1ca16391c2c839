"""A joint impedance about a fixed posture: the arm holds where it is, compliantly."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.model import RobotModel
from control.saturation import TorqueLimiter, check_state

Vec = NDArray[np.float64]


class JointImpedance:
    """tau = g(q) + C(q, dq) dq + K (q_d - q) - D dq, rate- and torque-limited; a `Controller`.

    Args:
        model: the robot model.
        q_d: the posture held, rad.
        stiffness: K per joint, Nm/rad.
        damping: D per joint, Nm s/rad.
        previous_user_torque: gravity-free torque of the controller this one replaces, Nm
            (the limiter ramps from it).
    """

    def __init__(
        self,
        model: RobotModel,
        q_d: Vec,
        stiffness: Vec,
        damping: Vec,
        previous_user_torque: Vec | None = None,
        dt: float = 0.001,
    ) -> None:
        self.model = model
        self.q_d = np.asarray(q_d, dtype=float).copy()
        self.K = np.asarray(stiffness, dtype=float)
        self.D = np.asarray(damping, dtype=float)
        self.limiter = TorqueLimiter(
            model.tau_max, model.arm.torque_rate_limit, dt, previous_user_torque
        )

    def compute(self, state: RobotState) -> Vec:
        check_state(state)
        dyn = self.model.dynamics(state.q, state.dq, state.gripper_width)
        tau = dyn.eta + self.K * (self.q_d - state.q) - self.D * state.dq
        return self.limiter(tau, dyn.g)
