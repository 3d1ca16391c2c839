"""External wrench estimation from joint signals, as a Franka does (no force sensor).

A generalized-momentum observer (De Luca et al., 2003): with p = M(q) dq,

    r = K_O (p - p(0) - integral(tau + C(q, dq)^T dq - g(q) + r) dt)

converges to the external joint torque tau_ext with first-order dynamics of bandwidth K_O,
without joint accelerations. The end-effector wrench follows from tau_ext = J^T F_ext by least
squares. A bias (model error, a payload that is not in the model) is taken at start and removed.
It reads only q, dq and the measured joint torques; never simulator contacts.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.kernels import observer_step, upper_symmetric_product
from control.model import N_ARM, RobotModel
from control.saturation import solve_vector

Vec = NDArray[np.float64]
_DIAG6 = np.diag_indices(6)


class MomentumObserver:
    """Estimates tau_ext (Nm) and the wrench F_ext (N, Nm; base frame, about the ee origin)
    that the environment exerts on the robot.

    Args:
        model: the robot model.
        gain: K_O, 1/s (bandwidth of the estimate).
        dt: control period, s.
    """

    def __init__(self, model: RobotModel, gain: float = 150.0, dt: float = 0.001) -> None:
        if gain <= 0.0 or gain * dt >= 1.0:
            raise ValueError(f"observer gain must be in (0, 1/dt), got {gain} 1/s")
        self._m = model
        self.gain = gain
        self.dt = dt
        self._zero_v = np.zeros(model.model.nv)
        self._started = False
        self._p0 = np.zeros(N_ARM)
        self._integral = np.zeros(N_ARM)
        self.tau_ext = np.zeros(N_ARM)
        self.bias = np.zeros(N_ARM)

    def reset(self) -> None:
        """Start afresh at the next update (r = 0, no bias)."""
        self._started = False
        self.tau_ext[:] = 0.0
        self.bias[:] = 0.0

    def remove_bias(self) -> None:
        """Take the current estimate as the zero of the external torque (a tare)."""
        self.bias = self.tau_ext.copy()

    def update(self, state: RobotState, g: Vec, loaded: bool = False) -> Vec:
        """One cycle; returns tau_ext minus the bias, Nm.

        Args:
            state: the robot state of this cycle.
            g: gravity torques at ``state.q`` (already computed by the caller).
            loaded: the model already holds this state (``RobotModel.dynamics`` was just
                called with it, and left its mass matrix), so it need not be written again.
        """
        m, d = self._m.model, self._m.data
        if loaded:  # p = M dq, M from the dynamics' pass (its upper triangle in data.M)
            q, v = self._m._q, self._m._v
            p = upper_symmetric_product(d.M, state.dq)
        else:  # p = M dq (RNEA with zero velocity and dq as acceleration, minus gravity)
            q, v = self._m.load(state.q, state.gripper_width, state.dq)
            p = pin.rnea(m, d, q, self._zero_v, v)[:N_ARM] - g
        C = pin.computeCoriolisMatrix(m, d, q, v)
        if not self._started:
            self._p0 = p.copy()
            self._integral[:] = 0.0
            self.tau_ext[:] = 0.0
            self._started = True
        # integral of tau + C^T dq - g + r, and r = K_O (p - p0 - integral), compiled
        self.tau_ext, unbiased = observer_step(
            state.tau_measured, state.dq, C, g, p, self._p0, self._integral, self.tau_ext,
            self.bias, self.gain, self.dt,
        )  # fmt: skip
        return unbiased

    @staticmethod
    def wrench(J: NDArray[np.float64], tau_ext: Vec, damping: float = 1e-6) -> Vec:
        """F_ext (6) from tau_ext = J^T F_ext, damped least squares; J is 6x7."""
        A = J.dot(J.T)
        A[_DIAG6] += damping
        return solve_vector(A, J.dot(tau_ext))
