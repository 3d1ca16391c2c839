"""The paper's Follow Joint Trajectory Controller: joint impedance with feed-forward dynamics.

    tau = M(q) ddq_d + C(q, dq) dq + g(q) + K (q_d - q) + D (dq_d - dq) [+ K_I int (q_d - q)]

The feed-forward term is computed by recursive Newton-Euler at the measured state; D damps
every mode of the arm's inertia and K with ``zeta`` (``modal_damping``), from the inertia where
the arm is, every ``DAMPING_PERIOD`` cycles. Damping per joint, D_i = 2 zeta sqrt(K_i M_ii),
gives a mode whose inertia is far below the diagonal's a rate past what the loop can apply:
near q2 = 0, where joints 1 and 3 align, their counter-rotation got 1.8-2.8 per 1 ms cycle
(the discrete limit is 2) and oscillated at 13-15 rad/s (seed 9320, `real`). After the
trajectory's end it holds the last point; there an integral term (``hold_integral_rate`` times
K, clamped to ``hold_integral_limit``) takes out the steady error that joint friction and a
model's mass errors leave (K e alone must exceed the friction: 0.3 Nm on joint 7 at 50 Nm/rad
is a 6 mrad error). The integral is not active while the trajectory plays, so a motion's
transient tracking error does not wind it up.

The torque's rate limit keeps the torque's direction (``TorqueLimiter(keep_direction=True)``):
the feed-forward M ddq_d of a fast trajectory changes faster than the 1000 Nm/s the arm takes
(6.5 Nm per cycle on joint 1 where the acceleration turns, seed 9301, `real`), and near q2 = 0
it asks joints 1 and 3 for nearly the same change (M13 / sqrt(M11 M33) = 0.96-0.97). Clipped
joint by joint, joint 3's smaller change arrived while joint 1's lagged 25-30 Nm behind: that
difference drove their counter-rotation, whose inertia is a few percent of theirs, to joint 1
at 1.01-1.09 of its velocity limit (2.21 rad/s against 1.41 asked, joint 3 at -0.05 against
0.74). Scaled as a whole, the step lags along the torque asked for, which the arm's inertia
turns into a lag along the path (the same seed: 0.80 of a limit, as with no rate limit).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.kernels import joint_torque
from control.model import N_ARM, RobotModel
from control.motion_config import JointControllerParams
from control.saturation import TorqueLimiter, check_state
from control.trajectory import JointTrajectory

Vec = NDArray[np.float64]


#: cycles between the damping's updates from the arm's inertia where it is: D from a motion's
#: start damped its end 2.6 times past what the 1 kHz loop can (seed 9411: from q2 = 1.72 to
#: 0.15, joints 1 and 3 at 7-10 rad/s); an update costs about 80 us (20 the mass matrix)
DAMPING_PERIOD = 20


def modal_damping(M: NDArray[np.float64], K: Vec, zeta: float) -> NDArray[np.float64]:
    """The damping matrix that damps every mode of (M, diag K) with ratio ``zeta``.

    With M = L L^T and L^-1 K L^-T = V Lambda V^T, the modes q = L^-T V z have unit mass and
    stiffness Lambda, and D = L V (2 zeta sqrt(Lambda)) V^T L^T gives each its 2 zeta
    sqrt(lambda) (Albu-Schaeffer et al., ICRA 2003, "Cartesian impedance control of redundant
    robots": the factorization design).
    """
    L = np.linalg.cholesky(M)
    A = np.linalg.solve(L, np.linalg.solve(L, np.diag(K)).T)  # L^-1 K L^-T (symmetric)
    lam, V = np.linalg.eigh(0.5 * (A + A.T))
    B = L @ V
    return (B * (2.0 * zeta * np.sqrt(np.maximum(lam, 0.0)))) @ B.T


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
        self.K = np.asarray(params.stiffness, dtype=float)
        self._zeta = params.damping_ratio
        self.D: Vec | None = None
        self.limiter = TorqueLimiter(
            model.tau_max,
            model.arm.torque_rate_limit,
            trajectory.dt,
            previous_user_torque,
            keep_direction=True,
        )
        self.t0: float | None = None
        self._cycles = 0
        self.t = 0.0
        self._a = np.zeros(model.model.nv)
        self.tracking_error = np.zeros(N_ARM)
        self.K_I = self.K * params.hold_integral_rate
        self._i_limit = params.hold_integral_limit
        self._integral = np.zeros(N_ARM)  # of K_I e over the hold, Nm
        self._holds_at_end = self._i_limit > 0.0 and bool(self.K_I.any())
        #: the integral accumulates while True; the skill that started the motion clears it
        #: when it ends (whatever comes next may push the hand on purpose: a grasp, a press)
        self.integrating = True

    @property
    def done(self) -> bool:
        """The trajectory's time has run out (the controller now holds its end)."""
        return self.t >= self.trajectory.duration

    def compute(self, state: RobotState) -> Vec:
        check_state(state)
        if self.t0 is None:
            self.t0 = state.t
        if self._cycles % DAMPING_PERIOD == 0:
            M = self.model.mass_matrix(state.q, state.gripper_width)
            self.D = modal_damping(M, self.K, self._zeta)
        self._cycles += 1
        self.t = state.t - self.t0
        q_d, dq_d, ddq_d = self.trajectory.sample(self.t)
        m, d = self.model.model, self.model.data
        q, v = self.model.load(state.q, state.gripper_width, state.dq)
        self._a[:N_ARM] = ddq_d
        tau_id = pin.rnea(m, d, q, v, self._a)[:N_ARM]
        g = pin.computeGeneralizedGravity(m, d, q)[:N_ARM]
        tau_user, self.tracking_error, self._integral = joint_torque(
            tau_id, g, q_d, state.q, dq_d, state.dq, self.K, self.D,
            self.done and self._holds_at_end, self.integrating, self._integral, self.K_I,
            self.trajectory.dt, self._i_limit,
        )  # fmt: skip
        return self.limiter(tau_user, g)
