"""The paper's Follow Joint Trajectory Controller: joint impedance with feed-forward dynamics.

    tau = M(q) ddq_d + C(q, dq) dq + g(q) + K (q_d - q) + D (dq_d - dq)

The feed-forward term is computed by recursive Newton-Euler at the measured state; D is
critically damped per joint from the inertia at start, D_i = 2 zeta sqrt(K_i M_ii). After the
trajectory's end it holds the last point.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.model import N_ARM, RobotModel
from control.motion_config import JointControllerParams
from control.saturation import TorqueLimiter, check_state
from control.trajectory import JointTrajectory

Vec = NDArray[np.float64]


class JointTrajectoryController:
    """Tracks a JointTrajectory; a `Controller` (see control.interfaces).

    Args:
        model: the robot model.
        trajectory: what to follow; time 0 is the first ``compute`` call.
        params: gains (configs/motion.yaml).
        previous_user_torque: gravity-free torque of the controller this one replaces, Nm.
    """

    def __init__(
        self,
        model: RobotModel,
        trajectory: JointTrajectory,
        params: JointControllerParams,
        previous_user_torque: Vec | None = None,
    ) -> None:
        self.model = model
        self.trajectory = trajectory
        self.K = np.asarray(params.stiffness)
        self._zeta = params.damping_ratio
        self.D: Vec | None = None
        self.limiter = TorqueLimiter(
            model.tau_max, model.arm.torque_rate_limit, trajectory.dt, previous_user_torque
        )
        self.t0: float | None = None
        self.t = 0.0
        self._a = np.zeros(model.model.nv)
        self.tracking_error = np.zeros(N_ARM)

    @property
    def done(self) -> bool:
        """The trajectory's time has run out (the controller now holds its end)."""
        return self.t >= self.trajectory.duration

    def compute(self, state: RobotState) -> Vec:
        check_state(state)
        if self.t0 is None:
            self.t0 = state.t
            M = self.model.mass_matrix(state.q, state.gripper_width)
            self.D = 2.0 * self._zeta * np.sqrt(self.K * np.diag(M))
        self.t = state.t - self.t0
        q_d, dq_d, ddq_d = self.trajectory.sample(self.t)
        m, d = self.model.model, self.model.data
        q, v = self.model.load(state.q, state.gripper_width, state.dq)
        self._a[:N_ARM] = ddq_d
        tau_id = pin.rnea(m, d, q, v, self._a)[:N_ARM]
        g = pin.computeGeneralizedGravity(m, d, q)[:N_ARM]
        e = q_d - state.q
        self.tracking_error = e
        tau_user = tau_id - g + self.K * e + self.D * (dq_d - state.dq)
        return self.limiter(tau_user, g)
