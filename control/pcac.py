"""The Parameterizable Compliant Assembly Controller: the paper's Algorithm 2, every 1 ms.

Line by line (paper numbering), in a task frame ``base_R_task`` fixed at start:

1. f_err = f_des - f_ext, with f_ext the wrench the hand applies to the environment, from the
   momentum observer (tared at start: ``bias_window_s`` of pure impedance first);
2. f_err,I = integral of f_err (clamped: anti-windup);
3. f_err,D = second-order low-pass derivative of f_err (Butterworth, ``derivative_cutoff_hz``);
4. f_PID = K_P f_err + K_I f_err,I + K_D f_err,D, on the force-controlled axes only;
5. x_err = x_init - x_EE;
6.-9. p_des = p_init, turned by the wiggle about the hand's x and y axes when insertion_task;
10.-11. p_err = p_EE^-1 * p_des, w_err = R_EE log(p_err);
12. f_Imp = K_P,Imp e + K_I,Imp integral(e) - K_D,Imp J dq, on the stiffness-controlled axes,
    with K_D,Imp = 2 zeta sqrt(K_P,Imp Lambda) (critically damped for zeta = 1, Lambda the
    Cartesian inertia at start; the paper's sqrt(2) K_P is not dimensionally a damping), and a
    ``free_damping`` on the force-controlled axes. One addition to the paper: while wiggling,
    the damping acts on the velocity error to the moving reference and Lambda times the
    reference's angular acceleration is fed forward, so the hand wiggles with the set
    amplitude instead of a lagging, smaller one;
13. tau = g + eta + J^T (f_PID + f_Imp), plus a nullspace posture term, then Franka's torque
    and torque-rate limits.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.model import RobotModel
from control.observer import MomentumObserver
from control.pcac_config import PcacParams
from control.saturation import TorqueLimiter, check_state
from control.transforms import rot_x, rot_y, rpy_to_R

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]


class SecondOrderDerivative:
    """d/dt of a signal low-passed by a 2nd-order Butterworth filter (cut-off in Hz)."""

    def __init__(self, cutoff_hz: float, dt: float, n: int = 6) -> None:
        self.w = 2.0 * math.pi * cutoff_hz
        self.zeta = 1.0 / math.sqrt(2.0)
        self.dt = dt
        self.y = np.zeros(n)
        self.dy = np.zeros(n)
        self._started = False

    def __call__(self, u: Vec) -> Vec:
        if not self._started:
            self.y[:] = u
            self._started = True
        ddy = self.w * self.w * (u - self.y) - 2.0 * self.zeta * self.w * self.dy
        self.dy += ddy * self.dt  # semi-implicit Euler: stable for w dt < ~1
        self.y += self.dy * self.dt
        return self.dy


class Pcac:
    """Algorithm 2 as a `Controller` (see control.interfaces).

    Args:
        model: the robot model.
        params: one task of configs/pcac.yaml.
        base_R_task: the task frame; default: the hand frame at start turned by
            ``params.frame_rpy_deg``.
        posture: joint posture for the nullspace term; default: q at start.
        previous_user_torque: gravity-free torque of the controller this one replaces (for the
            torque-rate limit), Nm.
        dt: control period, s.
    """

    def __init__(
        self,
        model: RobotModel,
        params: PcacParams,
        *,
        base_R_task: Mat | None = None,
        posture: Vec | None = None,
        previous_user_torque: Vec | None = None,
        dt: float = 0.001,
    ) -> None:
        self.model = model
        self.params = params
        self.dt = dt
        self._base_R_task = None if base_R_task is None else np.array(base_R_task, dtype=float)
        self._posture = None if posture is None else np.asarray(posture, dtype=float)
        self.observer = MomentumObserver(model, dt=dt)
        self.limiter = TorqueLimiter(
            model.tau_max, model.arm.torque_rate_limit, dt, previous_user_torque
        )
        self._deriv = SecondOrderDerivative(params.derivative_cutoff_hz, dt)
        p = params
        self._K = np.asarray(p.stiffness)
        self._KI = np.asarray(p.stiffness_i)
        self._force_axes = np.asarray(p.force_axes)
        self._f_des = np.asarray(p.force) * self._force_axes
        self._kp, self._ki, self._kd = (np.asarray(v) for v in (p.force_kp, p.force_ki, p.force_kd))
        self._i_limit = np.asarray(p.force_integral_limit)
        self._wiggle_w = 2.0 * math.pi * p.wiggle.frequency_hz
        self._wiggle_a = math.radians(p.wiggle.amplitude_deg)
        self._wiggle_phase = math.radians(p.wiggle.phase_deg)
        self.started = False
        # telemetry for skills and logging (task frame)
        self.t = 0.0
        self.applied_wrench = np.zeros(6)
        self.pose_error = np.zeros(6)
        self.commanded_wrench = np.zeros(6)

    # -- start-up --------------------------------------------------------------------------
    def _start(self, state: RobotState, dyn) -> None:
        self.x_init = dyn.p.copy()
        self.R_init = dyn.R.copy()
        if self._base_R_task is None:
            self._base_R_task = self.R_init @ rpy_to_R(*np.radians(self.params.frame_rpy_deg))
        self.base_R_task = self._base_R_task
        if self._posture is None:
            self._posture = state.q.copy()
        # Cartesian inertia at start, in the task frame, for critical damping.
        M = self.model.mass_matrix(state.q, state.gripper_width)
        J = dyn.J
        Lambda = np.linalg.inv(J @ np.linalg.solve(M, J.T))
        R6 = np.zeros((6, 6))
        R6[:3, :3] = R6[3:, 3:] = self.base_R_task
        self._Lambda_task = R6.T @ Lambda @ R6
        self._lam = np.abs(np.diag(self._Lambda_task))
        D = 2.0 * self.params.damping_ratio * np.sqrt(self._K * self._lam)
        self._D = np.where(self._force_axes, np.asarray(self.params.free_damping), D)
        self._R6 = R6
        self._e_int = np.zeros(6)
        self._f_int = np.zeros(6)
        self.started = True

    def _wiggle(self, t: float) -> tuple[Mat, tuple[Vec, Vec]]:
        """R_des = R_init Rx(a) Ry(b) with a = A sin(wt), b = A sin(wt - phase), and the
        reference's twist and its derivative in the task frame (for the feed-forward)."""
        A, w, phase = self._wiggle_a, self._wiggle_w, self._wiggle_phase
        a = A * math.sin(w * t)
        b = A * math.sin(w * t - phase)
        da, db = A * w * math.cos(w * t), A * w * math.cos(w * t - phase)
        dda, ddb = -w * w * a, -w * w * b
        R_des = self.R_init @ rot_x(a) @ rot_y(b)
        ca, sa = math.cos(a), math.sin(a)
        omega = self.R_init @ np.array([da, db * ca, db * sa])  # base frame
        alpha = self.R_init @ np.array([dda, ddb * ca, ddb * sa])
        v_ref = np.zeros(6)
        a_ref = np.zeros(6)
        v_ref[3:] = self.base_R_task.T @ omega
        a_ref[3:] = self.base_R_task.T @ alpha
        return R_des, (v_ref, a_ref)

    # -- the 1 kHz cycle -------------------------------------------------------------------
    def compute(self, state: RobotState) -> Vec:
        check_state(state)
        dyn = self.model.dynamics(state.q, state.dq, state.gripper_width)
        if not self.started:
            self._start(state, dyn)
            self.t0 = state.t
        t = state.t - self.t0
        self.t = t
        R6, Rt = self._R6, self.base_R_task
        J = dyn.J

        # External wrench from the observer; the hand applies the opposite to the world.
        tau_ext = self.observer.update(state, dyn.g)
        A = J @ J.T
        A[np.diag_indices(6)] += 1e-6
        X = np.linalg.solve(A, J)  # (J^T)^+: 6x7
        f_applied = -(R6.T @ (X @ tau_ext))
        force_on = t >= self.params.bias_window_s
        if not force_on and t + self.dt >= self.params.bias_window_s:
            self.observer.remove_bias()
        self.applied_wrench = f_applied

        # Lines 1-4: PID force control on the force axes.
        if force_on:
            f_err = (self._f_des - f_applied) * self._force_axes
            self._f_int = np.clip(
                self._f_int + f_err * self.dt,
                -self._i_limit / np.maximum(self._ki, 1e-12),
                self._i_limit / np.maximum(self._ki, 1e-12),
            )
            f_d = self._deriv(f_err)
            f_pid = (self._kp * f_err + self._ki * self._f_int + self._kd * f_d) * self._force_axes
        else:
            f_pid = np.zeros(6)

        # Lines 5-11: pose error (with the wiggle) in the task frame.
        R_des = self.R_init
        ff = None
        if self.params.wiggle.enabled:
            R_des, ff = self._wiggle(t)
        e = np.empty(6)
        e[:3] = Rt.T @ (self.x_init - dyn.p)
        e[3:] = Rt.T @ (dyn.R @ pin.log3(dyn.R.T @ R_des))
        self.pose_error = e

        # Line 12: impedance (P, I, D) on the stiffness axes, damping on all.
        v_task = R6.T @ (J @ state.dq)
        self._e_int += e * self.dt * (self._KI > 0.0)
        f_imp = self._K * e + self._KI * self._e_int - self._D * v_task
        if ff is not None:
            v_ref, a_ref = ff
            stiff = ~self._force_axes
            f_imp += stiff * (self._D * v_ref + self._Lambda_task @ a_ref)
        f_task = f_pid + f_imp
        self.commanded_wrench = f_task

        # Line 13 and the nullspace posture term.
        F = R6 @ f_task
        tau_null = self.params.nullspace_stiffness * (self._posture - state.q) - (
            self.params.nullspace_damping * state.dq
        )
        tau_null -= J.T @ (X @ tau_null)
        tau_user = dyn.eta + J.T @ F + tau_null
        return self.limiter(tau_user, dyn.g)
