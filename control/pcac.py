"""The Parameterizable Compliant Assembly Controller: the paper's Algorithm 2, every 1 ms.

Line by line (paper numbering), in a task frame ``base_R_task`` fixed at start (the cycle's
arithmetic is compiled, in this order: control.kernels.pcac_torque):

1. f_err = f_des - f_ext, with f_ext the wrench the hand applies to the environment, from the
   momentum observer (tared at start: ``bias_window_s`` of pure impedance first);
2. f_err,I = integral of f_err (clamped: anti-windup);
3. f_err,D = second-order low-pass derivative of f_err (Butterworth, ``derivative_cutoff_hz``);
4. f_PID = K_P f_err + K_I f_err,I + K_D f_err,D, on the force-controlled axes only;
5. x_err = x_init - x_EE;
6.-9. p_des = p_init, turned by the wiggle about the hand's x and y axes when insertion_task
   (the paper's flag: ``wiggle.enabled`` of the task in configs/pcac.yaml);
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

Two more departures, both off unless asked for, for a search inside an insertion (a spiral
of the held part over the surface until it drops into the hole):

- a **set-point path**: ``path(t)``, a task-frame offset of p_init (m), moves the translational
  set point of line 5 on the stiffness-controlled axes (the force-controlled ones ignore it).
  The damping of line 12 then acts on the velocity error to the moving reference (the path's
  velocity, differenced over one cycle), as for the wiggle; no acceleration is fed forward (a
  search's is a few cm/s^2: Lambda times it is well under a newton). ``follow`` starts a path
  mid-run, ``hold_path`` freezes it (or re-centres it on the hand). Without a path the
  controller's arithmetic is exactly the paper's above, bit for bit;
- ``set_force`` changes one force-controlled axis's desired force while running (the same PID
  and integral carry on: a lighter push while searching, the task's force once in).

And one that is always on, a **speed limit** on the force-controlled axes: a force loop
pushing on something that gives way (a key whose tumbler has let go, a plug whose latch has)
winds its integral up and speeds the hand on, with nothing but ``free_damping`` to stop it: seed
9302's key turned at 2.97 rad/s, joint 7 at 1.14 of its velocity limit (real). Past
``SPEED_FADE_FROM`` of the axis's ``speed_limit`` the push in the direction of the motion
fades, to nothing at the limit, and its integral stops winding. Below that, the arithmetic is
the paper's.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from control.interfaces import RobotState
from control.kernels import (
    AX_D,
    AX_FADE_BAND,
    AX_FADE_FROM,
    AX_FORCE,
    AX_INT_HI,
    AX_INT_LO,
    AX_K,
    AX_KD_F,
    AX_KI,
    AX_KI_DT,
    AX_KI_F,
    AX_KP,
    AX_ROWS,
    AX_SPEED_LIMIT,
    AX_STIFF,
    pcac_torque,
    wiggle_reference,
)
from control.model import RobotModel
from control.observer import MomentumObserver
from control.pcac_config import PcacParams
from control.saturation import TorqueLimiter, check_state
from control.transforms import rpy_to_R

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]
#: a set-point path: time (s, since the path started) -> task-frame offset [x, y, z] of the
#: translational set point (m)
Path = Callable[[float], Vec]

#: the share of a force axis's ``speed_limit`` where its push starts to fade
SPEED_FADE_FROM = 0.8
#: the damping of the Jacobian's pseudo-inverse, (J J^T + _EPS I)^-1 J
_EPS = 1e-6
_ZERO3 = np.zeros(3)


@dataclass(frozen=True)
class ArchimedeanSpiral:
    """A search path: the spiral r = pitch theta / (2 pi) in the task frame's x-y plane,
    travelled from its centre at a constant ``speed`` along the curve out to ``radius``,
    where it stays. A ``Path`` for ``Pcac.follow``.

    Its arc length from the centre to angle theta is s = b/2 (theta sqrt(1 + theta^2) +
    asinh(theta)) with b = pitch / (2 pi); s = speed t is inverted by Newton's method, from
    above (s is convex), to 1e-9 rad.

    Args:
        pitch: the distance between turns, m (> 0).
        speed: along the curve, m/s (> 0).
        radius: the outer radius, m (>= 0).
        phase: the angle of its first direction about the task z, rad.
    """

    pitch: float
    speed: float
    radius: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        if not (self.pitch > 0.0 and self.speed > 0.0 and self.radius >= 0.0):
            raise ValueError(
                f"a spiral needs pitch > 0, speed > 0 and radius >= 0 m, got {self.pitch}, "
                f"{self.speed}, {self.radius}"
            )

    @property
    def _b(self) -> float:
        return self.pitch / (2.0 * math.pi)

    def _arc(self, theta: float) -> float:
        return 0.5 * self._b * (theta * math.sqrt(1.0 + theta * theta) + math.asinh(theta))

    @property
    def duration(self) -> float:
        """The time it takes to reach ``radius``, s."""
        return self._arc(self.radius / self._b) / self.speed

    def angle(self, t: float) -> float:
        """theta (rad from the phase) at time ``t`` (s); it stops at the outer radius."""
        b = self._b
        theta_end = self.radius / b
        s = self.speed * t
        if s <= 0.0:
            return 0.0
        if s >= self._arc(theta_end):
            return theta_end
        theta = min(math.sqrt(2.0 * s / b), theta_end)  # above the root: s(theta) > b theta^2/2
        for _ in range(50):
            step = (self._arc(theta) - s) / (b * math.sqrt(1.0 + theta * theta))
            theta -= step
            if abs(step) < 1e-9:
                break
        return theta

    def radius_at(self, t: float) -> float:
        """The spiral's radius at time ``t``, m."""
        return self._b * self.angle(t)

    def __call__(self, t: float) -> Vec:
        theta = self.angle(t)
        r = self._b * theta
        return np.array((r * math.cos(theta + self.phase), r * math.sin(theta + self.phase), 0.0))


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
        path: a set-point path from the controller's start (see ``follow``); None: the set
            point stays at the hand's start position, as in the paper.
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
        path: Path | None = None,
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
        self._f_des = np.asarray(p.force, dtype=float) * self._force_axes
        self._kp, self._ki, self._kd = (np.asarray(v) for v in (p.force_kp, p.force_ki, p.force_kd))
        i_bound = np.asarray(p.force_integral_limit) / np.maximum(self._ki, 1e-12)
        self._f_int_lo, self._f_int_hi = -i_bound, i_bound
        self._stiff_axes = ~self._force_axes
        self._speed_limit = np.asarray(p.speed_limit, dtype=float)
        fade_from = SPEED_FADE_FROM * self._speed_limit
        self._fade_band = self._speed_limit - fade_from
        # where a force axis's fade starts; never on a stiffness axis
        self._fade_from = np.where(self._force_axes, fade_from, np.inf)
        self._any_force = bool(self._force_axes.any())
        self._KI_dt_mask = (self._KI > 0.0) * dt
        self._wiggling = p.wiggle.enabled
        self._kn, self._dn = p.nullspace_stiffness, p.nullspace_damping
        self._wiggle_w = 2.0 * math.pi * p.wiggle.frequency_hz
        self._wiggle_a = math.radians(p.wiggle.amplitude_deg)
        self._wiggle_phase = math.radians(p.wiggle.phase_deg)
        self.started = False
        # the set-point path: none (the paper's fixed set point: _offset None), followed
        # (_path set) or held (_path None, _offset fixed)
        self._stiff3 = self._stiff_axes[:3].astype(float)
        self._path: Path | None = None
        self._offset: Vec | None = None
        self._path_base = np.zeros(3)
        self._path_t0 = 0.0
        self._path_fresh = False
        # telemetry for skills and logging (task frame)
        self.t = 0.0
        self.applied_wrench = np.zeros(6)
        #: cycles in which the speed limit faded a push (telemetry)
        self.speed_limited_cycles = 0
        self.pose_error = np.zeros(6)
        self.commanded_wrench = np.zeros(6)
        if path is not None:
            self.follow(path)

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
        self._e_int = np.zeros(6)
        self._f_int = np.zeros(6)
        self._task_R_init = self.base_R_task.T @ self.R_init
        self._Lambda_rot = np.ascontiguousarray(self._Lambda_task[:, 3:])
        axes = np.zeros((AX_ROWS, 6))
        axes[AX_K], axes[AX_D], axes[AX_KI] = self._K, self._D, self._KI
        axes[AX_KP], axes[AX_KI_F], axes[AX_KD_F] = self._kp, self._ki, self._kd
        axes[AX_INT_LO], axes[AX_INT_HI] = self._f_int_lo, self._f_int_hi
        axes[AX_FORCE], axes[AX_STIFF] = self._force_axes, self._stiff_axes
        axes[AX_SPEED_LIMIT], axes[AX_FADE_FROM] = self._speed_limit, self._fade_from
        axes[AX_FADE_BAND], axes[AX_KI_DT] = self._fade_band, self._KI_dt_mask
        self._axes = axes
        self.started = True

    # -- the set-point path and the force, while running ----------------------------------
    @property
    def path_offset(self) -> Vec:
        """The set point's task-frame offset from the hand's start position now, m (zero on
        the force-controlled axes; all zero without a path)."""
        return np.zeros(3) if self._offset is None else self._offset.copy()

    @property
    def following(self) -> bool:
        """A set-point path is being followed (not held, not none)."""
        return self._path is not None

    def follow(self, path: Path) -> None:
        """From the next cycle the set point moves by ``path(t)`` (task frame, m; t in s from
        now) from where it is now: ``path(0)`` should be zero so that it starts smoothly."""
        self._path = None  # the 1 kHz loop may run in its own thread: publish the path last
        self._path_base = self.path_offset
        self._path_t0 = self.t
        self._path_fresh = self._offset is None
        if self._offset is None:
            self._offset = np.zeros(3)
        self._path = path

    def hold_path(self, recentre: bool = False) -> None:
        """Stop following the path: the set point stays where it is now, or with
        ``recentre`` it moves to the hand's position now (so a part that dropped into a hole
        beside the set point is no longer pulled against the hole's wall)."""
        self._path = None
        offset = self.path_offset
        if recentre:
            # pose_error = set point - hand (task frame): the hand's offset is offset - error
            offset = offset - self.pose_error[:3] * self._stiff3
        self._offset = offset

    def set_force(self, axis: int, force: float) -> None:
        """The desired force (N) or torque (Nm) on force-controlled ``axis`` (0..5: x, y, z,
        rx, ry, rz of the task frame) from the next cycle.

        Raises:
            ValueError: the axis is stiffness-controlled (a force there would be dead).
        """
        if not self._force_axes[axis]:
            raise ValueError(f"axis {axis} is stiffness-controlled: a force there would be dead")
        f_des = self._f_des.copy()
        f_des[axis] = float(force)
        self._f_des = f_des

    @property
    def desired_force(self) -> Vec:
        """The desired task-frame wrench on the force-controlled axes now (N, Nm)."""
        return self._f_des.copy()

    # -- the 1 kHz cycle -------------------------------------------------------------------
    def compute(self, state: RobotState) -> Vec:
        check_state(state)
        q, dq = state.q, state.dq
        dyn = self.model.dynamics(q, dq, state.gripper_width)
        if not self.started:
            self._start(state, dyn)
            self.t0 = state.t
        t = state.t - self.t0
        self.t = t

        # External wrench from the observer; the hand applies the opposite to the world.
        tau_ext = self.observer.update(state, dyn.g, loaded=True)
        force_on = t >= self.params.bias_window_s
        if not force_on and t + self.dt >= self.params.bias_window_s:
            self.observer.remove_bias()

        # Lines 5-11's references: the wiggle and the set-point path.
        if self._wiggling:
            R_des, w_ref, dw_ref = wiggle_reference(
                t, self._wiggle_a, self._wiggle_w, self._wiggle_phase, self.R_init,
                self._task_R_init,
            )  # fmt: skip
        else:
            R_des, w_ref, dw_ref = self.R_init, _ZERO3, _ZERO3
        v_ref = _ZERO3
        if self._offset is None:
            x_des = self.x_init
        else:
            path = self._path
            if path is not None:
                offset = (self._path_base + path(t - self._path_t0)) * self._stiff3
                if self._path_fresh:
                    self._path_fresh = False
                else:
                    v_ref = (offset - self._offset) / self.dt
                self._offset = offset
            x_des = self.x_init + self.base_R_task.dot(self._offset)

        # Lines 1-13 in one compiled call (control.kernels.pcac_torque)
        deriv = self._deriv
        tau_user, self.applied_wrench, self.pose_error, self.commanded_wrench, limited = (
            pcac_torque(
                dyn.J, dyn.p, dyn.R, dyn.eta, q, dq, tau_ext, self.base_R_task, x_des, R_des,
                self._axes, force_on, self._f_des, self._f_int, deriv.y, deriv.dy, deriv.w,
                deriv.zeta, self.dt, deriv._started, _EPS, self._e_int, self._Lambda_rot,
                w_ref, dw_ref, v_ref is not _ZERO3, v_ref, self._kn, self._dn, self._posture,
            )
        )  # fmt: skip
        if force_on and self._any_force:
            deriv._started = True
        self.speed_limited_cycles += limited
        return self.limiter(tau_user, dyn.g)
