"""The compiled per-cycle arithmetic (control.kernels) against Pinocchio and the NumPy code it
replaced: the same numbers to rounding, cycle after cycle."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pinocchio as pin
import pytest

from control import kernels
from control.cartesian import CartesianLineController
from control.interfaces import RobotState
from control.joint_controller import (
    DAMPING_PERIOD,
    JointTrajectoryController,
    modal_damping,
)
from control.model import N_ARM, Dynamics, RobotModel
from control.motion_config import load_motion_config
from control.observer import MomentumObserver
from control.pcac import ArchimedeanSpiral, Pcac
from control.pcac_config import load_pcac_config
from control.saturation import TorqueLimiter
from control.trajectory import plan_trajectory

TOL = {"rtol": 1e-9, "atol": 1e-9}


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def _rotations(rng: np.random.Generator) -> list[np.ndarray]:
    """Rotation vectors: random ones, tiny ones and ones within a hair of pi."""
    angles = [*rng.uniform(0.0, math.pi - 1e-3, 200), 0.0, 1e-12, 1e-6, 9e-5, 2e-4]
    angles += [math.pi - gap for gap in (5e-4, 1e-5, 1e-7)]
    axes = rng.normal(size=(len(angles), 3))
    return [a * u / np.linalg.norm(u) for a, u in zip(angles, axes, strict=True)]


def test_exp3_and_log3_are_pinocchios() -> None:
    rng = np.random.default_rng(0)
    for w in _rotations(rng):
        R = kernels.exp3(w)
        np.testing.assert_allclose(R, pin.exp3(w), rtol=0.0, atol=1e-14)
        theta = float(np.linalg.norm(w))
        # near pi the angle is ill-conditioned in R (d theta ~ dR / sqrt(pi - theta)) for both
        tol = 1e-12 if theta < math.pi - 1e-3 else 1e-6
        np.testing.assert_allclose(kernels.log3(R), pin.log3(pin.exp3(w)), rtol=0.0, atol=tol)
        np.testing.assert_allclose(kernels.exp3(kernels.log3(R)), R, rtol=0.0, atol=1e-12)


def test_the_damped_pseudo_inverse_is_numpys(model: RobotModel) -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        q = rng.uniform(model.q_lower, model.q_upper)
        J = model.dynamics(q, np.zeros(7), 0.08).J
        expected = np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), J)
        np.testing.assert_allclose(kernels.pinv_t(J, 1e-6), expected, rtol=1e-9, atol=1e-12)


def _numpy_limit(tau_user, g, previous, tau_max, step_max, keep_direction):
    """TorqueLimiter's arithmetic as it was in NumPy."""
    delta = tau_user - previous
    if keep_direction:
        largest = float(np.abs(delta).max())
        if largest > step_max:
            delta = delta * (step_max / largest)
    else:
        delta = np.clip(delta, -step_max, step_max)
    tau = np.clip(g + previous + delta, -tau_max, tau_max)
    return tau, tau - g


@pytest.mark.parametrize("keep_direction", [False, True])
def test_the_torque_limits_are_the_numpy_ones(keep_direction: bool) -> None:
    rng = np.random.default_rng(2)
    tau_max = np.array([87.0] * 4 + [12.0] * 3)
    for _ in range(200):
        tau_user, g, previous = (rng.normal(0.0, s, 7) for s in (20.0, 10.0, 20.0))
        tau, prev, finite = kernels.limit_torque(
            tau_user, g, previous, tau_max, 1.0, keep_direction
        )
        expected = _numpy_limit(tau_user, g, previous, tau_max, 1.0, keep_direction)
        assert finite
        np.testing.assert_array_equal(tau, expected[0])  # no sums: bit for bit
        np.testing.assert_array_equal(prev, expected[1])
    bad = np.zeros(7)
    bad[3] = np.nan
    assert not kernels.limit_torque(bad, g, previous, tau_max, 1.0, keep_direction)[2]


def test_the_symmetric_matrices_are_numpys(model: RobotModel) -> None:
    q = model.home_q + 0.2
    full = pin.crba(model.model, model.data, model.load(q, 0.05)[0])
    M = np.triu(full) + np.triu(full, 1).T
    np.testing.assert_array_equal(kernels.symmetric_from_upper(full, N_ARM), M[:N_ARM, :N_ARM])
    x = np.arange(1.0, 8.0)
    np.testing.assert_allclose(
        kernels.upper_symmetric_product(full, x), M[:N_ARM, :N_ARM] @ x, rtol=1e-12
    )


# -- whole controllers, cycle after cycle, against their NumPy arithmetic --------------------


def _states(model: RobotModel, n: int, speed: float) -> list[RobotState]:
    """A smooth joint motion about home with measured torques that hold a push."""
    rng = np.random.default_rng(3)
    amp, freq = rng.uniform(0.05, 0.2, 7), rng.uniform(0.5, 2.0, 7)
    push = rng.normal(0.0, 2.0, 7)
    out = []
    for k in range(n):
        t = k * 0.001
        q = model.home_q + amp * np.sin(freq * t * speed)
        dq = amp * freq * speed * np.cos(freq * t * speed)
        tau = model.gravity(q) + push * min(1.0, t / 0.1)
        out.append(RobotState(t, q, dq, tau, tau.copy(), 0.04))
    return out


def _numpy_observer(obs, state: RobotState, g: np.ndarray) -> np.ndarray:
    """MomentumObserver.update as it was in NumPy (RNEA momentum, C^T dq)."""
    m, d = obs._m.model, obs._m.data
    q, v = obs._m.load(state.q, state.gripper_width, state.dq)
    p = pin.rnea(m, d, q, obs._zero_v, v)[:N_ARM] - g
    C = pin.computeCoriolisMatrix(m, d, q, v)[:N_ARM, :N_ARM]
    if not obs._started:
        obs._p0 = p.copy()
        obs._integral[:] = 0.0
        obs.tau_ext[:] = 0.0
        obs._started = True
    obs._integral += (state.tau_measured + state.dq.dot(C) - g + obs.tau_ext) * obs.dt
    obs.tau_ext = obs.gain * (p - obs._p0 - obs._integral)
    return obs.tau_ext - obs.bias


def _numpy_limiter(limiter: TorqueLimiter, tau_user: np.ndarray, g: np.ndarray) -> np.ndarray:
    tau, limiter.previous = _numpy_limit(
        tau_user, g, limiter.previous, limiter.tau_max, limiter.step_max, limiter.keep_direction
    )
    return tau


def _numpy_pcac(pc: Pcac, state: RobotState) -> np.ndarray:
    """Pcac.compute as it was in NumPy (its dynamics from Pinocchio's separate passes)."""
    m = pc.model
    q, dq = state.q, state.dq
    J = pin.computeFrameJacobian(
        m.model, m.data, m.load(q, state.gripper_width)[0], m.ee_frame, pin.LOCAL_WORLD_ALIGNED
    )[:, :N_ARM]
    T = m.fk(q, state.gripper_width)
    p, R = T[:3, 3], T[:3, :3]
    g = m.gravity(q, state.gripper_width)
    eta = m.coriolis(q, dq, state.gripper_width)
    if not pc.started:
        pc._start(state, Dynamics(p=p, R=R, J=J, g=g, eta=eta))
        pc.t0 = state.t
    t = state.t - pc.t0
    pc.t = t
    Rt = pc.base_R_task
    tau_ext = _numpy_observer(pc.observer, state, g)
    X = np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), J)
    f_applied = -(X.dot(tau_ext).reshape(2, 3).dot(Rt)).ravel()
    pc.applied_wrench = f_applied
    force_on = t >= pc.params.bias_window_s
    v_task = J.dot(dq).reshape(2, 3).dot(Rt).ravel()
    if force_on and pc._any_force:
        f_err = (pc._f_des - f_applied) * pc._force_axes
        f_int = pc._f_int
        pc._f_int = np.clip(f_int + f_err * pc.dt, pc._f_int_lo, pc._f_int_hi)
        f_task = pc._kp * f_err + pc._ki * pc._f_int + pc._kd * pc._deriv(f_err)
        speed = np.abs(v_task)
        fast = speed > pc._fade_from
        if fast.any():
            fade = np.clip((pc._speed_limit - speed) / pc._fade_band, 0.0, 1.0)
            along = fast & (f_task * v_task > 0.0)
            pc.speed_limited_cycles += bool(along.any())
            pc._f_int = np.where(along, f_int, pc._f_int)
            f_task = np.where(along, f_task * fade, f_task)
    else:
        if not force_on and t + pc.dt >= pc.params.bias_window_s:
            pc.observer.remove_bias()
        f_task = np.zeros(6)
    if pc._wiggling:
        R_des, w_ref, dw_ref = _numpy_wiggle(pc, t)
    else:
        R_des = pc.R_init
    v_ref = None
    if pc._offset is None:
        x_des = pc.x_init
    else:
        path = pc._path
        if path is not None:
            offset = (pc._path_base + path(t - pc._path_t0)) * pc._stiff3
            if pc._path_fresh:
                pc._path_fresh = False
            else:
                v_ref = (offset - pc._offset) / pc.dt
            pc._offset = offset
        x_des = pc.x_init + Rt.dot(pc._offset)
    e = np.concatenate((x_des - p, R.dot(pin.log3(R.T.dot(R_des)))))
    e = e.reshape(2, 3).dot(Rt).ravel()
    pc.pose_error = e
    if (pc._KI > 0.0).any():
        pc._e_int += e * pc._KI_dt_mask
        f_task += pc._KI * pc._e_int
    f_task += pc._K * e - pc._D * v_task
    if pc._wiggling:
        ff = pc._Lambda_task[:, 3:].dot(dw_ref)
        ff[3:] += pc._D[3:] * w_ref
        f_task += ff * pc._stiff_axes
    if v_ref is not None:
        f_task[:3] += pc._D[:3] * v_ref
    F = f_task.reshape(2, 3).dot(Rt.T).ravel()
    tau_null = pc._kn * (pc._posture - q) - pc._dn * dq
    tau_user = eta + (F - X.dot(tau_null)).dot(J) + tau_null
    return _numpy_limiter(pc.limiter, tau_user, g)


def _numpy_wiggle(pc: Pcac, t: float):
    A, w = pc._wiggle_a, pc._wiggle_w
    wt = w * t
    sa_, ca_ = math.sin(wt), math.cos(wt)
    sb_, cb_ = math.sin(wt - pc._wiggle_phase), math.cos(wt - pc._wiggle_phase)
    a, b = A * sa_, A * sb_
    ca, sa, cb, sb = math.cos(a), math.sin(a), math.cos(b), math.sin(b)
    Rxy = np.array([[cb, 0.0, sb], [sa * sb, ca, -sa * cb], [-ca * sb, sa, ca * cb]])
    da, db = A * w * ca_, A * w * cb_
    dda, ddb = -w * w * a, -w * w * b
    local = np.array([[da, db * ca, db * sa], [dda, ddb * ca, ddb * sa]])
    twist = local.dot(pc._task_R_init.T)
    return pc.R_init.dot(Rxy), twist[0], twist[1]


@pytest.mark.parametrize("task", ["insert_key", "insert_plug"])
def test_the_pcac_is_its_numpy_arithmetic(model: RobotModel, task: str) -> None:
    params = load_pcac_config()[task]
    # a speed limit the motion passes on the force axes, so that the fade is in the test too
    limit = tuple(
        0.004 if f else s for f, s in zip(params.force_axes, params.speed_limit, strict=True)
    )
    params = dataclasses.replace(params, speed_limit=limit)
    compiled, reference = Pcac(model, params), Pcac(model, params)
    states = _states(model, 600, speed=8.0)
    for k, state in enumerate(states):
        if k == 300:  # a search spiral from the middle on
            for pc in (compiled, reference):
                pc.follow(ArchimedeanSpiral(pitch=0.002, speed=0.01, radius=0.004))
        expected = _numpy_pcac(reference, state)
        got = compiled.compute(state)
        np.testing.assert_allclose(got, expected, **TOL, err_msg=f"cycle {k}")
        for name in ("applied_wrench", "pose_error"):
            np.testing.assert_allclose(getattr(compiled, name), getattr(reference, name), **TOL)
    assert compiled.speed_limited_cycles == reference.speed_limited_cycles > 0


def _numpy_line(c: CartesianLineController, state: RobotState) -> np.ndarray:
    """CartesianLineController.compute as it was in NumPy."""
    m = c.model
    dyn = m.dynamics(state.q, state.dq, state.gripper_width)
    if not c.started:
        c._start(state, dyn.p, dyn.R)
    c.t = state.t - c.t0 - c.lag
    s, ds, _ = c._profile.at_time(min(c.t, c.duration))
    s, ds = s[0], (ds[0] if c.t < c.duration else 0.0)
    p_ref, R_ref = c.p0 + s * c.dp, c.R0.dot(pin.exp3(s * c.w))
    v_ref = np.concatenate((ds * c.dp, c.R0.dot(ds * c.w)))
    J = dyn.J
    X = np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), J)
    if ds != 0.0:
        need = float((np.abs(v_ref.dot(X)) * c._inv_v_max).max())
        target = c._share / need if need > c._share else 1.0
        if target != c.rate:
            c.rate = min(max(target, c.rate - 20.0 * c.dt), c.rate + 5.0 * c.dt)
        if c.rate != 1.0:
            c.lag += (1.0 - c.rate) * c.dt
            v_ref = v_ref * c.rate
    else:
        c.rate = 1.0
    e = np.concatenate((p_ref - dyn.p, dyn.R.dot(pin.log3(dyn.R.T.dot(R_ref)))))
    c.error = e
    F = c.K * e + c.D * (v_ref - J.dot(state.dq))
    if c.t >= c.duration and c.K_I_rate > 0.0:
        if c.integrating:
            c._integral = np.clip(
                c._integral + c.K_I_rate * c.K * e * c.dt, -c._i_limit, c._i_limit
            )
        F = F + c._integral
    tau_null = 10.0 * (c.posture - state.q) - 2.0 * state.dq
    tau_user = dyn.eta + (F - X.dot(tau_null)).dot(J) + tau_null
    return _numpy_limiter(c.limiter, tau_user, dyn.g)


def test_the_line_controller_is_its_numpy_arithmetic(model: RobotModel) -> None:
    states = _states(model, 4000, speed=1.0)
    goal = model.fk(states[0].q)
    goal[:3, 3] += (0.03, -0.02, -0.05)
    goal[:3, :3] = goal[:3, :3] @ pin.exp3(np.array([0.0, 0.1, 0.3]))

    def line() -> CartesianLineController:  # slow joints: the governor holds the line back
        c = CartesianLineController(model, goal, speed=0.2, hold_integral_rate=10.0)
        c._inv_v_max = c._inv_v_max * 20.0
        return c

    compiled, reference = line(), line()
    for k, state in enumerate(states):
        expected = _numpy_line(reference, state)
        np.testing.assert_allclose(compiled.compute(state), expected, **TOL, err_msg=f"cycle {k}")
        np.testing.assert_allclose(compiled.error, reference.error, **TOL)
        assert compiled.rate == pytest.approx(reference.rate, abs=1e-12)
        if compiled.t > compiled.duration + 0.2:  # and a hold's integral
            break
    assert compiled.lag == pytest.approx(reference.lag, abs=1e-12) and compiled.lag > 0.0
    assert compiled.done and np.any(compiled._integral != 0.0)
    np.testing.assert_allclose(compiled._integral, reference._integral, **TOL)


def test_the_joint_controller_is_its_numpy_arithmetic(model: RobotModel) -> None:
    cfg = load_motion_config()
    q0 = model.home_q
    traj = plan_trajectory(model, [q0, q0 + 0.05], cfg.trajectory)
    states = _states(model, int(traj.duration * 1000) + 200, speed=0.5)
    compiled = JointTrajectoryController(model, traj, cfg.joint_controller)
    reference = JointTrajectoryController(model, traj, cfg.joint_controller)
    for k, state in enumerate(states):
        got = compiled.compute(state)
        # the NumPy arithmetic, on the reference's own D and integral
        c = reference
        if c.t0 is None:
            c.t0 = state.t
        if c._cycles % DAMPING_PERIOD == 0:
            M = model.mass_matrix(state.q, state.gripper_width)
            c.D = modal_damping(M, c.K, c._zeta)
        c._cycles += 1
        c.t = state.t - c.t0
        q_d, dq_d, ddq_d = traj.sample(c.t)
        tau_id = model.inverse_dynamics(state.q, state.dq, ddq_d, state.gripper_width)
        g = model.gravity(state.q, state.gripper_width)
        e = q_d - state.q
        tau_user = tau_id - g + c.K * e + c.D.dot(dq_d - state.dq)
        if c.done:
            c._integral = np.clip(c._integral + c.K_I * e * traj.dt, -c._i_limit, c._i_limit)
            tau_user = tau_user + c._integral
        expected = _numpy_limiter(c.limiter, tau_user, g)
        np.testing.assert_allclose(got, expected, **TOL, err_msg=f"cycle {k}")
    assert compiled.done and np.any(compiled._integral != 0.0)


def test_the_arc_reference_is_its_numpy_arithmetic() -> None:
    rng = np.random.default_rng(4)
    for turn_hand in (True, False):
        pivot, p0 = rng.normal(size=3), rng.normal(size=3)
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        R0 = pin.exp3(rng.normal(size=3))
        for s, ds in ((0.0, 0.0), (0.3, 0.7), (1.0, 0.0)):
            p, R, v = kernels.arc_reference(pivot, axis, 0.8, p0, R0, s, ds, turn_hand)
            Rs = pin.exp3(s * 0.8 * axis)
            p_ref = pivot + Rs @ (p0 - pivot)
            omega = ds * 0.8 * axis
            np.testing.assert_allclose(p, p_ref, **TOL)
            np.testing.assert_allclose(R, Rs @ R0 if turn_hand else R0, **TOL)
            twist = np.concatenate((np.cross(omega, p_ref - pivot), omega * turn_hand))
            np.testing.assert_allclose(v, twist, **TOL)


def test_the_guard_measures_are_the_observers_wrench(model: RobotModel) -> None:
    rng = np.random.default_rng(5)
    for _ in range(20):
        q = rng.uniform(model.q_lower, model.q_upper)
        J = model.dynamics(q, np.zeros(7), 0.08).J
        tau_ext, dq, u = rng.normal(size=7), rng.normal(size=7), rng.normal(size=3)
        u /= np.linalg.norm(u)
        force, speed = kernels.along_line(J, tau_ext, dq, u, 1e-6)
        F_ext = MomentumObserver.wrench(J, tau_ext)
        assert force == pytest.approx(-F_ext[:3] @ u, rel=1e-9, abs=1e-9)
        assert speed == pytest.approx((J[:3] @ dq) @ u, rel=1e-12, abs=1e-12)
