"""The controllers' per-cycle arithmetic, compiled (numba): one call where NumPy took dozens.

A 1 kHz controller's work after Pinocchio is some 40 operations on 6- and 7-vectors and 6x7
matrices. In NumPy each costs about a microsecond of call overhead, whatever its size, so the
Cartesian line controller spent 50-100 us a cycle where a bare physics step of the whole scene
takes 10-12 (benchmarks/run_speed.py). Here that arithmetic is written as plain loops and
compiled by numba to machine code: a call costs about 0.1 us per argument.

Everything is compiled when this module is imported (explicit signatures, ``cache=True``: from
numba's cache in ``__pycache__`` after the first time), never in a control cycle: a compile in
the middle of a real robot's 1 kHz loop would stop it. The functions hold the GIL throughout
(numba's default), as the NumPy they replace did at these sizes (control.ik says why that
matters to a 1 kHz thread beside the tree's IK).

The arithmetic is the NumPy code's, in the same order where it matters (clips, the rate
limit's branches); sums and products are summed in another order than NumPy's BLAS, so results
agree to rounding, not bit for bit: tests/control/test_kernels.py runs each controller beside
its NumPy arithmetic for hundreds of cycles and finds them equal to 1e-9.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import types

__all__ = [
    "along_line",
    "arc_reference",
    "exp3",
    "ik_step",
    "joint_torque",
    "limit_torque",
    "line_reference",
    "line_torque",
    "log3",
    "observer_step",
    "pcac_torque",
    "pinv_t",
    "pose_error",
    "symmetric_from_upper",
    "upper_symmetric_product",
    "wiggle_reference",
]

_F = types.float64
_V = types.float64[:]
_M = types.float64[:, :]
_B = types.boolean
_JIT = {"cache": True, "nogil": False, "error_model": "numpy"}

# -- rotations (Pinocchio's exp3 and log3) --------------------------------------------------

#: below this angle the series of exp3's and log3's coefficients are used, rad
_SMALL_ANGLE = 1e-4
#: within this of pi log3 takes the axis from the diagonal (sin theta is too small), rad
_NEAR_PI = 1e-3


@numba.njit(_M(_V), **_JIT)
def exp3(w: np.ndarray) -> np.ndarray:
    """The rotation matrix of rotation vector ``w`` (Rodrigues' formula)."""
    x, y, z = w[0], w[1], w[2]
    t2 = x * x + y * y + z * z
    t = math.sqrt(t2)
    if t < _SMALL_ANGLE:
        a = 1.0 - t2 / 6.0
        b = 0.5 - t2 / 24.0
    else:
        a = math.sin(t) / t
        b = (1.0 - math.cos(t)) / t2
    R = np.empty((3, 3))
    R[0, 0] = 1.0 - b * (y * y + z * z)
    R[1, 1] = 1.0 - b * (x * x + z * z)
    R[2, 2] = 1.0 - b * (x * x + y * y)
    R[0, 1] = b * x * y - a * z
    R[1, 0] = b * x * y + a * z
    R[0, 2] = b * x * z + a * y
    R[2, 0] = b * x * z - a * y
    R[1, 2] = b * y * z - a * x
    R[2, 1] = b * y * z + a * x
    return R


@numba.njit(_V(_M), **_JIT)
def log3(R: np.ndarray) -> np.ndarray:
    """The rotation vector of rotation matrix ``R``, angle in [0, pi]."""
    c = 0.5 * (R[0, 0] + R[1, 1] + R[2, 2] - 1.0)
    c = min(1.0, max(-1.0, c))
    out = np.empty(3)
    vx, vy, vz = R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]
    # the angle from its sine and cosine both (acos alone loses digits near 0 and pi)
    theta = math.atan2(0.5 * math.sqrt(vx * vx + vy * vy + vz * vz), c)
    if theta < _SMALL_ANGLE:
        k = 0.5 + theta * theta / 12.0  # theta / (2 sin theta)
    elif theta < math.pi - _NEAR_PI:
        k = 0.5 * theta / math.sin(theta)
    else:  # the axis from the diagonal: R_ii - cos = (1 - cos) a_i^2
        beta = theta * theta / (1.0 - c)
        out[0] = math.copysign(math.sqrt(max((R[0, 0] - c) * beta, 0.0)), vx)
        out[1] = math.copysign(math.sqrt(max((R[1, 1] - c) * beta, 0.0)), vy)
        out[2] = math.copysign(math.sqrt(max((R[2, 2] - c) * beta, 0.0)), vz)
        return out
    out[0], out[1], out[2] = k * vx, k * vy, k * vz
    return out


# -- small linear algebra --------------------------------------------------------------------


@numba.njit(_M(_M, _F), **_JIT)
def pinv_t(J: np.ndarray, eps: float) -> np.ndarray:
    """(J J^T + eps I)^-1 J for a 6xn Jacobian: its damped (J^T)^+ (the transpose is J^+).

    By Cholesky: J J^T + eps I is symmetric positive definite.
    """
    m, n = J.shape
    A = np.empty((m, m))
    for i in range(m):
        for j in range(i + 1):
            s = 0.0
            for k in range(n):
                s += J[i, k] * J[j, k]
            A[i, j] = s
    for i in range(m):
        A[i, i] += eps
    L = np.zeros((m, m))
    for i in range(m):
        for j in range(i + 1):
            s = A[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = math.sqrt(s) if i == j else s / L[j, j]
    X = np.empty((m, n))
    for c in range(n):  # L L^T x = J[:, c]
        for i in range(m):
            s = J[i, c]
            for k in range(i):
                s -= L[i, k] * X[k, c]
            X[i, c] = s / L[i, i]
        for i in range(m - 1, -1, -1):
            s = X[i, c]
            for k in range(i + 1, m):
                s -= L[k, i] * X[k, c]
            X[i, c] = s / L[i, i]
    return X


# -- Franka's torque limits (control.saturation.TorqueLimiter) -------------------------------


@numba.njit(types.Tuple((_V, _V, _B))(_V, _V, _V, _V, _F, _B), **_JIT)
def limit_torque(
    tau_user: np.ndarray,
    g: np.ndarray,
    previous: np.ndarray,
    tau_max: np.ndarray,
    step_max: float,
    keep_direction: bool,
) -> tuple[np.ndarray, np.ndarray, bool]:
    """(g + tau_user after the gravity-free part's rate limit and the torque limit, the new
    gravity-free torque, whether ``tau_user`` was finite); see TorqueLimiter."""
    n = tau_user.shape[0]
    total = 0.0
    for i in range(n):
        total += tau_user[i]
    if not math.isfinite(total):
        return tau_user.copy(), previous.copy(), False
    delta = np.empty(n)
    largest = 0.0
    for i in range(n):
        delta[i] = tau_user[i] - previous[i]
        largest = max(largest, abs(delta[i]))
    tau = np.empty(n)
    new_previous = np.empty(n)
    scale = step_max / largest if keep_direction and largest > step_max else 1.0
    for i in range(n):
        d = delta[i]
        if keep_direction:
            if scale != 1.0:
                d = d * scale
        else:
            d = min(max(d, -step_max), step_max)
        t = min(max(g[i] + previous[i] + d, -tau_max[i]), tau_max[i])
        tau[i] = t
        new_previous[i] = t - g[i]
    return tau, new_previous, True


@numba.njit(_V(_M, _M, _V, _V, _V, _V, _V, _F, _F), **_JIT)
def _with_nullspace(
    J: np.ndarray,
    X: np.ndarray,
    F: np.ndarray,
    eta: np.ndarray,
    q: np.ndarray,
    dq: np.ndarray,
    posture: np.ndarray,
    kn: float,
    dn: float,
) -> np.ndarray:
    """The torque of wrench ``F`` (base frame) with a nullspace posture term: eta + J^T (F -
    X tau_null) + tau_null, tau_null = kn (posture - q) - dn dq, X = (J^T)^+. ``F`` is
    scratch: it is changed."""
    n = J.shape[1]
    tau_null = np.empty(n)
    for j in range(n):
        tau_null[j] = kn * (posture[j] - q[j]) - dn * dq[j]
    for i in range(6):  # F - X tau_null
        s = 0.0
        for j in range(n):
            s += X[i, j] * tau_null[j]
        F[i] -= s
    tau = np.empty(n)
    for j in range(n):
        s = 0.0
        for i in range(6):
            s += F[i] * J[i, j]
        tau[j] = eta[j] + s + tau_null[j]
    return tau


# -- the Cartesian line controller (control.cartesian) ---------------------------------------


@numba.njit(types.Tuple((_V, _M, _V))(_V, _V, _M, _V, _F, _F), **_JIT)
def line_reference(
    p0: np.ndarray, dp: np.ndarray, R0: np.ndarray, w: np.ndarray, s: float, ds: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A line's set point at path parameter ``s`` moving at ``ds`` 1/s: (p, R, twist in the
    base frame): p0 + s dp, R0 exp3(s w), (ds dp, R0 ds w)."""
    sw = np.empty(3)
    for i in range(3):
        sw[i] = s * w[i]
    E = exp3(sw)
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = R0[i, 0] * E[0, j] + R0[i, 1] * E[1, j] + R0[i, 2] * E[2, j]
    p = np.empty(3)
    v = np.empty(6)
    for i in range(3):
        p[i] = p0[i] + s * dp[i]
        v[i] = ds * dp[i]
        v[3 + i] = R0[i, 0] * (ds * w[0]) + R0[i, 1] * (ds * w[1]) + R0[i, 2] * (ds * w[2])
    return p, R, v


@numba.njit(_V(_V, _M, _V, _M), **_JIT)
def pose_error(p_ref: np.ndarray, R_ref: np.ndarray, p: np.ndarray, R: np.ndarray) -> np.ndarray:
    """The 6-vector from the hand (p, R) to the set point, base frame: (p_ref - p,
    R log3(R^T R_ref))."""
    E = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            E[i, j] = R[0, i] * R_ref[0, j] + R[1, i] * R_ref[1, j] + R[2, i] * R_ref[2, j]
    r = log3(E)
    e = np.empty(6)
    for i in range(3):
        e[i] = p_ref[i] - p[i]
        e[3 + i] = R[i, 0] * r[0] + R[i, 1] * r[1] + R[i, 2] * r[2]
    return e


@numba.njit(
    types.Tuple((_V, _V, _F, _F, _V))(
        _M, _V, _M, _V, _V, _V, _V, _M, _V, _V, _V, _V, _F,
        _B, _F, _F, _V, _F, _F, _B, _B, _V, _F, _V,
    ),
    **_JIT,
)  # fmt: skip
def line_torque(
    J: np.ndarray,
    p: np.ndarray,
    R: np.ndarray,
    eta: np.ndarray,
    q: np.ndarray,
    dq: np.ndarray,
    p_ref: np.ndarray,
    R_ref: np.ndarray,
    v_ref: np.ndarray,
    K: np.ndarray,
    D: np.ndarray,
    posture: np.ndarray,
    eps: float,
    moving: bool,
    rate: float,
    share: float,
    inv_v_max: np.ndarray,
    rate_down: float,
    rate_up: float,
    holding: bool,
    integrating: bool,
    integral: np.ndarray,
    ki_dt: float,
    i_limit: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, float, float, np.ndarray]:
    """One cycle of CartesianLineController.compute after the model's dynamics: (gravity-free
    torque, pose error, the profile's rate, the time it lost this cycle, the hold's integral).

    ``rate_down``/``rate_up`` are the rate's largest change in a cycle; the lost time is in
    cycles of the rate (times dt by the caller). ``holding``: the set point has arrived and the
    hold integral acts (``integrating``: it accumulates, ``ki_dt`` times K e a cycle).
    """
    X = pinv_t(J, eps)  # (J^T)^+, 6x7; its transpose is J^+
    n = J.shape[1]
    v = v_ref.copy()
    lost = 0.0
    if moving:
        need = 0.0  # the largest |J^+ v_ref| as a share of the joint's limit
        for j in range(n):
            s = 0.0
            for i in range(6):
                s += v_ref[i] * X[i, j]
            need = max(need, abs(s) * inv_v_max[j])
        target = share / need if need > share else 1.0
        if target != rate:
            rate = min(max(target, rate - rate_down), rate + rate_up)
        if rate != 1.0:
            lost = 1.0 - rate
            for i in range(6):
                v[i] = v_ref[i] * rate
    else:
        rate = 1.0
    e = pose_error(p_ref, R_ref, p, R)
    F = np.empty(6)
    new_integral = integral.copy()
    for i in range(6):
        jdq = 0.0
        for j in range(n):
            jdq += J[i, j] * dq[j]
        F[i] = K[i] * e[i] + D[i] * (v[i] - jdq)
    if holding:
        if integrating:
            for i in range(6):
                x = integral[i] + ki_dt * K[i] * e[i]
                new_integral[i] = min(max(x, -i_limit[i]), i_limit[i])
        for i in range(6):
            F[i] = F[i] + new_integral[i]
    tau = _with_nullspace(J, X, F, eta, q, dq, posture, 10.0, 2.0)
    return tau, e, rate, lost, new_integral


# -- the PCAC (control.pcac) -----------------------------------------------------------------

#: rows of the PCAC's per-axis constants (``Pcac._axes``, task frame), set at its start
AX_K, AX_D, AX_KI, AX_KP, AX_KI_F, AX_KD_F, AX_INT_LO, AX_INT_HI = range(8)
AX_FORCE, AX_STIFF, AX_SPEED_LIMIT, AX_FADE_FROM, AX_FADE_BAND, AX_KI_DT = range(8, 14)
AX_ROWS = 14


@numba.njit(types.Tuple((_M, _V, _V))(_F, _F, _F, _F, _M, _M), **_JIT)
def wiggle_reference(
    t: float,
    amplitude: float,
    omega: float,
    phase: float,
    R_init: np.ndarray,
    task_R_init: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The wiggle's reference at ``t``: (R_init Rx(a) Ry(b), its angular velocity and
    acceleration in the task frame), a = A sin(wt), b = A sin(wt - phase)."""
    wt = omega * t
    sa_, ca_ = math.sin(wt), math.cos(wt)
    sb_, cb_ = math.sin(wt - phase), math.cos(wt - phase)
    a, b = amplitude * sa_, amplitude * sb_
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    Rxy = np.empty((3, 3))
    Rxy[0, 0], Rxy[0, 1], Rxy[0, 2] = cb, 0.0, sb
    Rxy[1, 0], Rxy[1, 1], Rxy[1, 2] = sa * sb, ca, -sa * cb
    Rxy[2, 0], Rxy[2, 1], Rxy[2, 2] = -ca * sb, sa, ca * cb
    da, db = amplitude * omega * ca_, amplitude * omega * cb_
    dda, ddb = -omega * omega * a, -omega * omega * b
    local_w = (da, db * ca, db * sa)
    local_a = (dda, ddb * ca, ddb * sa)
    w_ref = np.empty(3)
    dw_ref = np.empty(3)
    for i in range(3):  # local.dot(task_R_init.T): each row turned into the task frame
        w_ref[i] = (
            local_w[0] * task_R_init[i, 0] + local_w[1] * task_R_init[i, 1]
            + local_w[2] * task_R_init[i, 2]
        )  # fmt: skip
        dw_ref[i] = (
            local_a[0] * task_R_init[i, 0] + local_a[1] * task_R_init[i, 1]
            + local_a[2] * task_R_init[i, 2]
        )  # fmt: skip
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = R_init[i, 0] * Rxy[0, j] + R_init[i, 1] * Rxy[1, j] + R_init[i, 2] * Rxy[2, j]
    return R, w_ref, dw_ref


@numba.njit(_V(_M, _V), **_JIT)
def _to_task(Rt: np.ndarray, x: np.ndarray) -> np.ndarray:
    """A base-frame 6-vector in the task frame: each 3-block turned by Rt^T."""
    out = np.empty(6)
    for b in range(0, 6, 3):
        for i in range(3):
            out[b + i] = Rt[0, i] * x[b] + Rt[1, i] * x[b + 1] + Rt[2, i] * x[b + 2]
    return out


@numba.njit(
    types.Tuple((_V, _V, _V, _V, _B))(
        _M, _V, _M, _V, _V, _V, _V, _M, _V, _M, _M,
        _B, _V, _V, _V, _V, _F, _F, _F, _B, _F,
        _V, _M, _V, _V, _B, _V, _F, _F, _V,
    ),
    **_JIT,
)  # fmt: skip
def pcac_torque(
    J: np.ndarray,
    p: np.ndarray,
    R: np.ndarray,
    eta: np.ndarray,
    q: np.ndarray,
    dq: np.ndarray,
    tau_ext: np.ndarray,
    Rt: np.ndarray,
    x_des: np.ndarray,
    R_des: np.ndarray,
    axes: np.ndarray,
    force_on: bool,
    f_des: np.ndarray,
    f_int: np.ndarray,
    deriv: np.ndarray,
    deriv_yd: np.ndarray,
    deriv_omega: float,
    deriv_zeta: float,
    dt: float,
    deriv_started: bool,
    eps: float,
    e_int: np.ndarray,
    Lambda_rot: np.ndarray,
    w_ref: np.ndarray,
    dw_ref: np.ndarray,
    has_v_ref: bool,
    v_ref: np.ndarray,
    kn: float,
    dn: float,
    posture: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool]:
    """One cycle of Pcac.compute after the model's dynamics, the observer and the references
    (Algorithm 2, lines 1-13; see control.pcac): (gravity-free torque, the wrench the hand
    applies, the pose error, the commanded wrench, whether the speed limit faded a push), all
    task-frame but the torque.

    ``axes`` holds the per-axis constants (rows ``AX_*``). Updated in place: ``f_int`` (the
    force integral), ``e_int`` (the impedance's integral), ``deriv``/``deriv_yd`` (the force
    error derivative's filter state, y and dy). ``Lambda_rot`` is the task-frame Cartesian
    inertia's last three columns (the wiggle's feed-forward; ``w_ref``/``dw_ref`` all zero
    without a wiggle); ``v_ref`` is the set point's task-frame velocity (``has_v_ref``).
    """
    n = J.shape[1]
    X = pinv_t(J, eps)
    xt = np.empty(6)
    jdq = np.empty(6)
    for i in range(6):
        s = 0.0
        s2 = 0.0
        for j in range(n):
            s += X[i, j] * tau_ext[j]
            s2 += J[i, j] * dq[j]
        xt[i] = s
        jdq[i] = s2
    f_applied = _to_task(Rt, xt)
    for i in range(6):
        f_applied[i] = -f_applied[i]
    v_task = _to_task(Rt, jdq)

    # Lines 1-4: PID force control on the force axes.
    f_task = np.zeros(6)
    limited = False
    any_force = False
    for i in range(6):
        any_force = any_force or axes[AX_FORCE, i] != 0.0
    if force_on and any_force:
        f_err = np.empty(6)
        f_int_old = f_int.copy()
        for i in range(6):
            f_err[i] = (f_des[i] - f_applied[i]) * axes[AX_FORCE, i]
            x = f_int[i] + f_err[i] * dt
            f_int[i] = min(max(x, axes[AX_INT_LO, i]), axes[AX_INT_HI, i])
        if not deriv_started:
            for i in range(6):
                deriv[i] = f_err[i]
        w2, zw = deriv_omega * deriv_omega, 2.0 * deriv_zeta * deriv_omega
        for i in range(6):  # the Butterworth derivative, semi-implicit Euler
            ddy = w2 * (f_err[i] - deriv[i]) - zw * deriv_yd[i]
            deriv_yd[i] += ddy * dt
            deriv[i] += deriv_yd[i] * dt
        for i in range(6):
            f_task[i] = (
                axes[AX_KP, i] * f_err[i] + axes[AX_KI_F, i] * f_int[i]
                + axes[AX_KD_F, i] * deriv_yd[i]
            )  # fmt: skip
        for i in range(6):  # the speed limit: a push along a fast motion fades
            speed = abs(v_task[i])
            if speed > axes[AX_FADE_FROM, i] and f_task[i] * v_task[i] > 0.0:
                fade = (axes[AX_SPEED_LIMIT, i] - speed) / axes[AX_FADE_BAND, i]
                fade = min(max(fade, 0.0), 1.0)
                limited = True
                f_int[i] = f_int_old[i]
                f_task[i] = f_task[i] * fade

    # Lines 5-11: the pose error in the task frame.
    e = _to_task(Rt, pose_error(x_des, R_des, p, R))

    # Line 12: impedance (P, I, D) on the stiffness axes, damping on all.
    for i in range(6):
        if axes[AX_KI, i] > 0.0:
            e_int[i] += e[i] * axes[AX_KI_DT, i]
            f_task[i] += axes[AX_KI, i] * e_int[i]
    for i in range(6):
        f_task[i] += axes[AX_K, i] * e[i] - axes[AX_D, i] * v_task[i]
    for i in range(6):  # the wiggle's feed-forward (zero without one)
        ff = (
            Lambda_rot[i, 0] * dw_ref[0] + Lambda_rot[i, 1] * dw_ref[1]
            + Lambda_rot[i, 2] * dw_ref[2]
        )  # fmt: skip
        if i >= 3:
            ff += axes[AX_D, i] * w_ref[i - 3]
        f_task[i] += ff * axes[AX_STIFF, i]
    if has_v_ref:
        for i in range(3):
            f_task[i] += axes[AX_D, i] * v_ref[i]

    # Line 13, with the nullspace posture term.
    F = np.empty(6)
    for b in range(0, 6, 3):
        for i in range(3):
            F[b + i] = Rt[i, 0] * f_task[b] + Rt[i, 1] * f_task[b + 1] + Rt[i, 2] * f_task[b + 2]
    tau = _with_nullspace(J, X, F, eta, q, dq, posture, kn, dn)
    return tau, f_applied, e, f_task, limited


# -- the momentum observer (control.observer) ------------------------------------------------


@numba.njit(types.Tuple((_V, _V))(_V, _V, _M, _V, _V, _V, _V, _V, _V, _F, _F), **_JIT)
def observer_step(
    tau_measured: np.ndarray,
    dq: np.ndarray,
    C: np.ndarray,
    g: np.ndarray,
    p: np.ndarray,
    p0: np.ndarray,
    integral: np.ndarray,
    tau_ext: np.ndarray,
    bias: np.ndarray,
    gain: float,
    dt: float,
) -> tuple[np.ndarray, np.ndarray]:
    """One cycle of the momentum observer: (tau_ext, tau_ext - bias), with ``integral`` of
    tau + C^T dq - g + r updated in place (C: the Coriolis matrix, at least n x n)."""
    n = dq.shape[0]
    out = np.empty(n)
    unbiased = np.empty(n)
    for j in range(n):
        s = 0.0
        for i in range(n):
            s += dq[i] * C[i, j]
        integral[j] += (tau_measured[j] + s - g[j] + tau_ext[j]) * dt
        out[j] = gain * (p[j] - p0[j] - integral[j])
        unbiased[j] = out[j] - bias[j]
    return out, unbiased


@numba.njit(_V(_M, _V), **_JIT)
def upper_symmetric_product(M: np.ndarray, x: np.ndarray) -> np.ndarray:
    """M x for the symmetric matrix whose upper triangle is ``M``'s (Pinocchio's CRBA fills
    only that), over the first len(x) rows and columns."""
    n = x.shape[0]
    out = np.empty(n)
    for i in range(n):
        s = 0.0
        for j in range(n):
            s += (M[i, j] if j >= i else M[j, i]) * x[j]
        out[i] = s
    return out


@numba.njit(_M(_M, types.int64), **_JIT)
def symmetric_from_upper(M: np.ndarray, n: int) -> np.ndarray:
    """The symmetric n x n matrix whose upper triangle is ``M``'s (a copy, exact)."""
    out = np.empty((n, n))
    for i in range(n):
        for j in range(i, n):
            out[i, j] = out[j, i] = M[i, j]
    return out


# -- the joint trajectory controller (control.joint_controller) ------------------------------


@numba.njit(
    types.Tuple((_V, _V, _V))(_V, _V, _V, _V, _V, _V, _V, _M, _B, _B, _V, _V, _F, _F),
    **_JIT,
)
def joint_torque(
    tau_id: np.ndarray,
    g: np.ndarray,
    q_d: np.ndarray,
    q: np.ndarray,
    dq_d: np.ndarray,
    dq: np.ndarray,
    K: np.ndarray,
    D: np.ndarray,
    holding: bool,
    integrating: bool,
    integral: np.ndarray,
    K_I: np.ndarray,
    dt: float,
    i_limit: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One cycle of JointTrajectoryController.compute after the inverse dynamics: (gravity-free
    torque tau_id - g + K e + D (dq_d - dq) [+ the hold's integral], the tracking error e, the
    integral). ``holding``: past the trajectory's end, where the integral acts; with
    ``integrating`` it accumulates K_I e dt, clipped to +-``i_limit``."""
    n = q.shape[0]
    e = np.empty(n)
    for j in range(n):
        e[j] = q_d[j] - q[j]
    tau = np.empty(n)
    for j in range(n):
        s = 0.0
        for k in range(n):
            s += D[j, k] * (dq_d[k] - dq[k])
        tau[j] = tau_id[j] - g[j] + K[j] * e[j] + s
    new_integral = integral.copy()
    if holding:
        for j in range(n):
            if integrating:
                x = integral[j] + K_I[j] * e[j] * dt
                new_integral[j] = min(max(x, -i_limit), i_limit)
            tau[j] = tau[j] + new_integral[j]
    return tau, e, new_integral


# -- the guarded move (control.guarded) ------------------------------------------------------


@numba.njit(types.UniTuple(_F, 2)(_M, _V, _V, _V, _F), **_JIT)
def along_line(
    J: np.ndarray, tau_ext: np.ndarray, dq: np.ndarray, u: np.ndarray, damping: float
) -> tuple[float, float]:
    """(the force the hand applies along unit ``u``, -F_ext . u with F_ext the damped least
    squares of tau_ext = J^T F_ext; the hand's speed along ``u``), N and m/s."""
    X = pinv_t(J, damping)
    n = J.shape[1]
    force = 0.0
    speed = 0.0
    for i in range(3):
        f = 0.0
        v = 0.0
        for j in range(n):
            f += X[i, j] * tau_ext[j]
            v += J[i, j] * dq[j]
        force -= f * u[i]
        speed += v * u[i]
    return force, speed


@numba.njit(types.Tuple((_V, _M, _V))(_V, _V, _F, _V, _M, _F, _F, _B), **_JIT)
def arc_reference(
    pivot: np.ndarray,
    axis: np.ndarray,
    angle: float,
    p0: np.ndarray,
    R0: np.ndarray,
    s: float,
    ds: float,
    turn_hand: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """An arc's set point at path parameter ``s`` moving at ``ds`` 1/s: (p, R, twist in the
    base frame), the start (p0, R0) turned by s angle about ``axis`` through ``pivot`` (the
    orientation only with ``turn_hand``)."""
    w = np.empty(3)
    omega = np.empty(3)
    for i in range(3):
        w[i] = s * angle * axis[i]
        omega[i] = ds * angle * axis[i]
    Rs = exp3(w)
    p = np.empty(3)
    r = np.empty(3)
    for i in range(3):
        x = 0.0
        for k in range(3):
            x += Rs[i, k] * (p0[k] - pivot[k])
        p[i] = pivot[i] + x
        r[i] = p[i] - pivot[i]
    v = np.empty(6)
    v[0] = omega[1] * r[2] - omega[2] * r[1]
    v[1] = omega[2] * r[0] - omega[0] * r[2]
    v[2] = omega[0] * r[1] - omega[1] * r[0]
    R = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            R[i, j] = Rs[i, 0] * R0[0, j] + Rs[i, 1] * R0[1, j] + Rs[i, 2] * R0[2, j]
    if not turn_hand:
        R[:, :] = R0
    for i in range(3):
        v[3 + i] = omega[i] if turn_hand else 0.0
    return p, R, v


# -- the damped least squares of the IK (control.ik) -----------------------------------------


@numba.njit(types.Tuple((_V, _F))(_V, _M, _M, _F, _V, _V, _V), **_JIT)
def ik_step(
    err: np.ndarray,
    Jlog: np.ndarray,
    J: np.ndarray,
    damping: float,
    q: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
) -> tuple[np.ndarray, float]:
    """One Levenberg-Marquardt-like step of the IK: (the joint positions after it, the
    largest joint motion in it, rad).

    With the error's Jacobian Je = -Jlog J: dq = -Je^T A^-1 err, A = Je Je^T + (damping +
    1e-3 |err|^2) I (the damping grows with the error), at most 0.5 rad on any joint, and the
    result clipped to [lo, hi].
    """
    n = J.shape[1]
    Je = np.empty((6, n))
    for i in range(6):
        for j in range(n):
            s = 0.0
            for k in range(6):
                s += Jlog[i, k] * J[k, j]
            Je[i, j] = -s
    e2 = 0.0
    for i in range(6):
        e2 += err[i] * err[i]
    X = pinv_t(Je, damping + 1e-3 * e2)  # A^-1 Je
    dq = np.empty(n)
    largest = 0.0
    for j in range(n):
        s = 0.0
        for i in range(6):
            s += X[i, j] * err[i]  # (A^-1 Je)^T err = Je^T A^-1 err (A symmetric)
        dq[j] = -s
        largest = max(largest, abs(dq[j]))
    step = min(1.0, 0.5 / max(largest, 1e-12))
    q_next = np.empty(n)
    moved = 0.0
    for j in range(n):
        x = min(max(q[j] + step * dq[j], lo[j]), hi[j])
        moved = max(moved, abs(x - q[j]))
        q_next[j] = x
    return q_next, moved
