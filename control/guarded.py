"""A guarded move: a straight hand motion under Cartesian impedance that stops where it feels
contact (the force observer, no force sensor), and records where that was.

The set point moves at constant speed along the line. Once it cruises (``tare_s`` after the
start, so that the arm's acceleration and its joints' sliding friction are in the estimate),
the momentum observer is tared; from then on, the force the hand applies along the motion,
``-F_ext . u``, is watched. When it exceeds ``force`` N with the hand stopped (slower than a
quarter of the set speed: the estimate also holds the joints' friction, which near the base
is newtons at the hand and slows the hand without stopping it) for ``confirm_s`` s, the
controller records the hand pose of the first of those cycles (``contact_pose``, from the
encoders) and holds the set point where the hand is: the push ends, the hand rests on the
contact with the little force the hold leaves.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from control.cartesian import CartesianLineController
from control.interfaces import RobotState
from control.kernels import along_line
from control.model import RobotModel
from control.observer import MomentumObserver

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

#: the hand counts as stopped below this fraction of the set speed
_STOPPED = 0.25
#: the damping of the wrench's least squares (MomentumObserver.wrench's)
_WRENCH_DAMPING = 1e-6


class GuardedLineController(CartesianLineController):
    """Moves the hand towards ``base_T_goal`` until it meets something; a `Controller`.

    Args:
        model: the robot model.
        base_T_goal: where the line ends if nothing is met.
        speed: m/s along the line.
        force: the applied force along the motion that counts as contact, N.
        tare_s: when the observer is tared after the start, s.
        confirm_s: the force must stay above ``force`` this long, s.
        stiffness, previous_user_torque, dt, joint_velocity_scale: as CartesianLineController.
    """

    def __init__(
        self,
        model: RobotModel,
        base_T_goal: Mat,
        speed: float = 0.01,
        force: float = 3.0,
        tare_s: float = 0.4,
        confirm_s: float = 0.005,
        stiffness: tuple[float, float] = (1500.0, 100.0),
        previous_user_torque: Vec | None = None,
        dt: float = 0.001,
        joint_velocity_scale: float = 0.8,
    ) -> None:
        super().__init__(
            model,
            base_T_goal,
            speed,
            stiffness,
            previous_user_torque,
            dt,
            joint_velocity_scale=joint_velocity_scale,
        )
        self.threshold = force
        self.tare_s = tare_s
        self.confirm_s = confirm_s
        self.observer = MomentumObserver(model, dt=dt)
        self._tared = False
        self._above_since: float | None = None
        self._candidate: Mat | None = None
        #: base_T_ee where contact began (None: none yet)
        self.contact_pose: Mat | None = None
        #: the force applied along the motion, N (0 until tared)
        self.applied_force = 0.0
        self._hold: tuple[Vec, Mat] | None = None
        self._u: Vec | None = None  # the unit direction of the line, once started

    @property
    def in_contact(self) -> bool:
        return self.contact_pose is not None

    def reference(self, s: float, ds: float) -> tuple[Vec, Mat, Vec]:
        if self._hold is not None:
            return self._hold[0], self._hold[1], np.zeros(6)
        return super().reference(s, ds)

    def compute(self, state: RobotState) -> Vec:
        tau = super().compute(state)
        dyn = self.dyn  # the line's, of this cycle: the model still holds this state
        assert dyn is not None
        tau_ext = self.observer.update(state, dyn.g, loaded=True)
        if not self._tared:
            if self.t >= self.tare_s:
                self.observer.remove_bias()
                self._tared = True
            return tau
        if self._u is None:
            self._u = self.dp / max(float(np.linalg.norm(self.dp)), 1e-9)
        u = self._u
        self.applied_force, speed = along_line(dyn.J, tau_ext, state.dq, u, _WRENCH_DAMPING)
        if self.contact_pose is not None:
            return tau
        # a contact stops the hand while the set point goes on. The force alone is not
        # enough: the estimate also holds the joints' friction (near the base, many newtons at
        # the hand), which only slows the hand. The contact is where the hand stopped.
        if self.applied_force < self.threshold or speed >= _STOPPED * self.speed:
            self._above_since = None
        elif self._above_since is None:
            self._above_since = self.t
            self._candidate = np.eye(4)
            self._candidate[:3, :3], self._candidate[:3, 3] = dyn.R, dyn.p
        elif self.t - self._above_since >= self.confirm_s - 1e-9:
            self.contact_pose = self._candidate
            self._hold = (dyn.p.copy(), dyn.R.copy())
        return tau
