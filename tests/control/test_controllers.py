"""Controllers in simulation, judged by what a test bench would measure."""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from control.cartesian import CartesianLineController
from control.gravity import GravityCompensation
from control.interfaces import RobotState
from control.joint_controller import DAMPING_PERIOD, JointTrajectoryController, modal_damping
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.pcac import Pcac
from control.pcac_config import load_pcac_config
from control.saturation import ControlError, TorqueLimiter
from control.trajectory import plan_trajectory
from sim.physics import set_contact_group
from sim.world import World

SURFACE_GAP = 0.004  # m between the fingertips and the surface at the start


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def world() -> World:
    return World(seed=0, with_board=False)


def _rigid_surface(spec: mujoco.MjSpec) -> None:
    """A stiff static block whose top is SURFACE_GAP below the fingertips at home."""
    tip_z = 0.4869 - 0.011  # TCP height at home minus half a pad: the pads' lower edge
    top = tip_z - SURFACE_GAP
    body = spec.worldbody.add_body(name="surface", pos=[0.3069, 0.0, top / 2])
    g = body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.05, 0.05, top / 2])
    set_contact_group(g, "static")


@pytest.fixture(scope="module")
def surface_world() -> World:
    return World(seed=0, with_board=False, extras=_rigid_surface)


def run(world: World, controller, seconds: float, every: float = 0.01, probe=None) -> list:
    world.robot.set_controller(controller)
    out = []
    for _ in range(round(seconds / every)):
        world.robot.step(every)
        if probe is not None:
            out.append(probe())
    return out


def test_gravity_compensation_holds_the_hand_within_1_mm_over_5_s(world, model) -> None:
    world.reset()
    p0 = world.ee_pose()[:3, 3]
    drift = run(world, GravityCompensation(model), 5.0, probe=lambda: world.ee_pose()[:3, 3] - p0)
    assert max(np.linalg.norm(d) for d in drift) < 1e-3


def test_a_joint_trajectory_at_the_shipped_limits_is_tracked_within_2_mm(world, model) -> None:
    world.reset()
    cfg = load_motion_config()
    q0 = world.robot.state().q
    goal = q0 + np.array([0.6, 0.35, -0.4, 0.5, 0.5, -0.5, 0.6])
    traj = plan_trajectory(model, [q0, goal], cfg.trajectory)
    assert 0.4 < traj.duration < 1.5  # 0.56 s at motion.yaml's limits
    jtc = JointTrajectoryController(model, traj, cfg.joint_controller)
    errors = []

    def probe() -> float:
        q_d, _, _ = traj.sample(jtc.t)
        return float(np.linalg.norm(model.fk(q_d)[:3, 3] - world.ee_pose()[:3, 3]))

    errors = run(world, jtc, traj.duration + 0.3, probe=probe)
    assert max(errors) < 2e-3
    assert jtc.done
    assert np.linalg.norm(model.fk(goal)[:3, 3] - world.ee_pose()[:3, 3]) < 5e-4


def test_joint_damping_damps_every_mode_critically_near_the_shoulder_singularity(model) -> None:
    """At q2 = 0.05 joints 1 and 3 nearly align: their counter-rotation is a mode of little
    inertia, which damping per joint (2 zeta sqrt(K_i M_ii)) damps at 2.8 per 1 ms cycle, past
    the discrete loop's limit of 2 (seed 9320 saw joints 1 and 3 at 13-15 rad/s). The
    modal damping gives every mode its critical 2 sqrt(lambda), well inside that limit."""
    K = np.asarray(load_motion_config().joint_controller.stiffness)
    q = np.array([0.0, 0.05, 0.0, -2.4, 0.0, 2.5, 0.8])
    M = model.mass_matrix(q)
    L_inv = np.linalg.inv(np.linalg.cholesky(M))
    lam, V = np.linalg.eigh(L_inv @ np.diag(K) @ L_inv.T)

    def rates(D: np.ndarray) -> np.ndarray:  # damping per unit modal mass, 1/s
        return np.linalg.eigvalsh(L_inv @ D @ L_inv.T)

    D = modal_damping(M, K, 1.0)
    np.testing.assert_allclose(D, D.T, atol=1e-12)
    np.testing.assert_allclose(V.T @ L_inv @ D @ L_inv.T @ V, np.diag(2 * np.sqrt(lam)), atol=1e-9)
    dt = 0.001
    assert rates(D).max() * dt < 0.5
    assert rates(np.diag(2 * np.sqrt(K * np.diag(M)))).max() * dt > 2.0  # per joint: unstable


def test_the_joint_damping_follows_the_inertia_where_the_arm_is(model) -> None:
    """Seed 9411's motion from q2 = 1.72 to 0.15: D from its start damped its end at 2.6 per
    cycle; the controller's D is updated from the inertia where the arm is."""
    cfg = load_motion_config()
    q_a = np.array([-1.32, 1.719, 1.55, -2.228, -1.701, 1.501, -1.607])
    q_b = np.array([-0.363, 0.148, 0.275, -2.569, -0.086, 2.71, 0.619])
    jtc = JointTrajectoryController(
        model, plan_trajectory(model, [q_a, q_b], cfg.trajectory), cfg.joint_controller
    )
    K = np.asarray(cfg.joint_controller.stiffness)

    def state(t: float, q: np.ndarray) -> RobotState:
        z = np.zeros(7)
        return RobotState(t=t, q=q, dq=z, tau_measured=z, tau_commanded=z, gripper_width=0.0)

    jtc.compute(state(0.0, q_a))
    np.testing.assert_allclose(jtc.D, modal_damping(model.mass_matrix(q_a, 0.0), K, 1.0))
    for i in range(1, DAMPING_PERIOD + 1):
        jtc.compute(state(i * 0.001, q_b))
    D_b = modal_damping(model.mass_matrix(q_b, 0.0), K, 1.0)
    np.testing.assert_allclose(jtc.D, D_b)
    L_inv = np.linalg.inv(np.linalg.cholesky(model.mass_matrix(q_b, 0.0)))
    start_D = modal_damping(model.mass_matrix(q_a, 0.0), K, 1.0)
    assert np.linalg.eigvalsh(L_inv @ start_D @ L_inv.T).max() * 0.001 > 2.0  # unstable there
    assert np.linalg.eigvalsh(L_inv @ D_b @ L_inv.T).max() * 0.001 < 0.5


def test_pcac_presses_a_rigid_surface_with_the_desired_force(surface_world, model) -> None:
    w = surface_world
    w.reset()
    params = load_pcac_config()["press_button"]
    pcac = Pcac(model, params)
    samples = run(
        w,
        pcac,
        2.5,
        probe=lambda: (w.truth.contact_force("surface")[2], pcac.applied_wrench[2]),
    )
    settled = np.array(samples[-50:])  # the last 0.5 s
    true_force = -settled[:, 0].mean()  # the surface is pushed down
    assert true_force == pytest.approx(params.force[2], abs=0.5)
    assert abs(settled[:, 1].mean() - true_force) < 1.0


def test_pcac_impedance_yields_f_over_k_under_a_push(world, model) -> None:
    world.reset()
    params = load_pcac_config()["hold"]
    pcac = Pcac(model, params, base_R_task=np.eye(3))
    run(world, pcac, 0.3)
    p0 = world.ee_pose()[:3, 3].copy()
    tcp = world.model.body("panda_hand_tcp").id
    push = 10.0
    world.data.xfrc_applied[tcp, :3] = [push, 0.0, 0.0]
    try:
        run(world, pcac, 1.5)
    finally:
        world.data.xfrc_applied[tcp, :3] = 0.0
    dx = world.ee_pose()[0, 3] - p0[0]
    assert dx == pytest.approx(push / params.stiffness[0], rel=0.1)


def test_wiggle_oscillates_with_the_set_frequency_and_amplitude(world, model) -> None:
    world.reset()
    params = load_pcac_config()["insert_key"]
    params = dataclasses.replace(params, stiffness=(1500.0,) * 3 + (80.0,) * 3, force=(0.0,) * 6)
    pcac = Pcac(model, params)
    R0 = world.ee_pose()[:3, :3]
    angles = np.array(run(world, pcac, 3.0, every=0.002, probe=lambda: _xy_angles(R0, world)))
    t = np.arange(1, len(angles) + 1) * 0.002
    steady = t > 1.0
    amp = math.radians(params.wiggle.amplitude_deg)
    for axis in (0, 1):
        a = angles[steady, axis]
        assert (a.max() - a.min()) / 2 == pytest.approx(amp, rel=0.1)
        crossings = np.count_nonzero(np.diff(np.sign(a - a.mean())) != 0)
        freq = crossings / 2 / (t[steady][-1] - t[steady][0])
        assert freq == pytest.approx(params.wiggle.frequency_hz, rel=0.1)


def _xy_angles(R0: np.ndarray, world: World) -> tuple[float, float]:
    R = R0.T @ world.ee_pose()[:3, :3]
    return float(math.atan2(R[2, 1], R[2, 2])), float(-math.asin(np.clip(R[2, 0], -1, 1)))


def test_commanded_torques_never_exceed_limits_or_rate(surface_world, model) -> None:
    world = surface_world
    world.reset()
    params = load_pcac_config()["hold"]
    pcac = Pcac(model, params, base_R_task=np.eye(3))
    run(world, pcac, 0.05)
    # yank the set point 0.3 m into the rigid block below the fingers (in free space the
    # light wrist would pass its velocity limit, and the reflex stop the arm): saturation and
    # rate limits must hold every cycle
    pcac.x_init = pcac.x_init + np.array([0.0, 0.0, -0.3])
    world.robot.set_controller(pcac)
    taus, users = [], []
    for _ in range(300):
        world.robot.step(0.001)
        s = world.robot.state()
        taus.append(s.tau_commanded)
        users.append(s.tau_commanded - model.gravity(s.q, s.gripper_width))
    taus = np.array(taus)
    assert np.all(np.abs(taus) <= model.tau_max + 1e-9)
    assert np.any(np.abs(taus) >= model.tau_max - 1e-9)  # some joint saturated
    assert np.max(np.abs(np.diff(np.array(users), axis=0))) <= 1.0 + 0.05  # 1000 Nm/s at 1 ms
    world.robot.set_controller(None)


@pytest.mark.parametrize("field", ["q", "dq", "tau_measured"])
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_inputs_raise_before_reaching_the_robot(model, field: str, bad: float) -> None:
    state = RobotState(
        t=0.0,
        q=model.home_q.copy(),
        dq=np.zeros(7),
        tau_measured=np.zeros(7),
        tau_commanded=np.zeros(7),
        gripper_width=0.08,
    )
    getattr(state, field)[2] = bad
    for controller in (GravityCompensation(model), Pcac(model, load_pcac_config()["hold"])):
        with pytest.raises(ControlError, match="not finite"):
            controller.compute(state)


@pytest.mark.parametrize("rate", [0.0, 10.0])
def test_the_hold_integral_takes_out_the_error_joint_friction_leaves(
    model: RobotModel, rate: float
) -> None:
    from sim.robot_errors import RobotErrors

    friction = (0.27, 0.44, 0.32, 0.64, 0.42, 0.15, 0.28)  # Gaz et al. 2019, phi_1 / 2
    world = World(seed=0, with_board=False, robot_errors=RobotErrors(coulomb_friction=friction))
    try:
        cfg = load_motion_config()
        params = dataclasses.replace(cfg.joint_controller, hold_integral_rate=rate)
        q0 = world.robot.state().q
        q1 = q0 + np.array([0.15, -0.1, 0.1, 0.15, -0.2, 0.2, 0.3])
        traj = plan_trajectory(model, [q0, q1], cfg.trajectory)
        jtc = JointTrajectoryController(model, traj, params)
        run(world, jtc, traj.duration + 1.5)
        error = np.abs(q1 - world.robot.state().q)
        if rate == 0.0:  # stiffness alone stops short by about friction / K on some joint
            assert error.max() > 1e-3
        else:  # well within the skills' settle criterion (0.2 mm at the hand)
            assert error.max() < 2e-4
    finally:
        world.close()


@pytest.mark.parametrize("speed_limit", [2.0, 100.0])
def test_a_force_axis_that_gives_way_stays_under_its_speed_limit(world, model, speed_limit) -> None:
    """A turning torque on nothing (a key whose tumbler let go): the force loop alone spins the
    hand up to 3.5 rad/s, joint 7 past its 2.61 rad/s limit; the speed limit fades the push
    from 0.8 of it and the integral stops winding."""
    world.reset()
    params = load_pcac_config()["turn_key"]
    params = dataclasses.replace(
        params, force=(0.0,) * 5 + (-1.0,), speed_limit=(0.5,) * 3 + (speed_limit,) * 3
    )
    pcac = Pcac(model, params)

    def speeds() -> tuple[float, float]:
        s = world.robot.state()
        rz = float((model.dynamics(s.q, s.dq, s.gripper_width).J @ s.dq)[5])
        return abs(rz), abs(float(s.dq[6]))

    samples = np.array(run(world, pcac, 1.2, every=0.001, probe=speeds))
    world.robot.set_controller(None)
    peak, joint7 = samples.max(axis=0)
    if speed_limit == 2.0:
        assert 0.8 * speed_limit <= peak <= speed_limit
        assert joint7 < 0.8 * model.v_max[6]
    else:
        assert peak > 3.0 and joint7 > model.v_max[6]


@pytest.mark.parametrize("scale", [1.0, 0.5])
def test_a_fast_line_keeps_the_joints_within_their_share_of_the_velocity_limits(
    world, model, scale
) -> None:
    """A 0.34 m line at 1 m/s asks the joints for up to 0.94 of their limits; with a share of
    0.5 the profile plays slower (its rate falls to about 0.6) and the joints peak near 0.6
    (the impedance's tracking on top), and the line still ends at its goal."""
    world.reset()
    goal = world.ee_pose().copy()
    goal[:3, 3] += [0.0, 0.3, -0.15]
    line = CartesianLineController(
        model, goal, speed=1.0, acceleration=8.0, joint_velocity_scale=scale
    )

    def joint_speed() -> tuple[float, float]:
        return float((np.abs(world.robot.state().dq) / model.v_max).max()), line.rate

    samples = np.array(run(world, line, 1.2, every=0.001, probe=joint_speed))
    world.robot.set_controller(None)
    assert line.done
    assert np.linalg.norm(world.ee_pose()[:3, 3] - goal[:3, 3]) < 1e-3
    peak, slowest = samples[:, 0].max(), samples[:, 1].min()
    if scale == 1.0:  # nothing asked past the limits: the plain profile, bit for bit
        assert peak > 0.85 and slowest == 1.0 and line.lag == 0.0
    else:
        assert peak < 0.65 and slowest < 0.7 and line.lag > 0.1
        assert samples[-1, 1] == 1.0


def test_the_rate_limit_that_keeps_direction_scales_the_whole_step() -> None:
    """A step past the rate limit on one joint: clipped joint by joint, the small changes arrive
    whole and the torque turns away from the one asked for; kept in direction, every joint gets
    the same share of its change (the joint controller's: joints 1 and 3 near q2 = 0)."""
    g = np.zeros(7)
    ask = np.array([6.0, 0.0, 5.0, 0.5, 0.0, 0.0, 0.0])  # Nm in one 1 ms cycle: 6000 Nm/s
    clipped = TorqueLimiter(np.full(7, 87.0), 1000.0, 0.001)(ask, g)
    kept = TorqueLimiter(np.full(7, 87.0), 1000.0, 0.001, keep_direction=True)(ask, g)
    assert np.allclose(clipped, [1.0, 0.0, 1.0, 0.5, 0.0, 0.0, 0.0])
    assert np.allclose(kept, ask / 6.0)
    small = np.array([0.5, -0.2, 0.9, 0.0, 0.1, 0.0, 0.0])  # within the limit: the same
    assert np.array_equal(
        TorqueLimiter(np.full(7, 87.0), 1000.0, 0.001, keep_direction=True)(small, g),
        TorqueLimiter(np.full(7, 87.0), 1000.0, 0.001)(small, g),
    )


def test_a_line_with_a_final_stretch_arrives_slowly_after_a_fast_transit(world, model) -> None:
    """A 5 cm descent at 0.3 m/s whose last 1.5 cm run at 0.1 m/s: the hand passes 0.15 m/s in
    the transit, keeps under 0.1 m/s (and the impedance's lag) over the last 1.5 cm, ends at
    the goal, and takes under two thirds of the line all at 0.1 m/s on its default ramp."""
    world.reset()
    start = world.ee_pose().copy()
    goal = start.copy()
    goal[2, 3] -= 0.05
    line = CartesianLineController(
        model, goal, speed=0.3, acceleration=3.0, final_distance=0.015, final_speed=0.1
    )

    def hand() -> tuple[float, float]:
        s = world.robot.state()
        v = model.dynamics(s.q, s.dq, s.gripper_width).J @ s.dq
        return float(start[2, 3] - world.ee_pose()[2, 3]), float(np.linalg.norm(v[:3]))

    samples = np.array(run(world, line, 0.8, every=0.001, probe=hand))
    world.robot.set_controller(None)
    assert line.done
    assert np.linalg.norm(world.ee_pose()[:3, 3] - goal[:3, 3]) < 1e-3
    travelled, speed = samples[:, 0], samples[:, 1]
    assert speed[travelled < 0.035].max() > 0.15
    assert speed[travelled > 0.037].max() < 0.11  # 2 mm past the stretch's start: the lag
    # the set point comes to rest on a ramp, not a step: the hand is slowing in the last
    # 10 ms of the profile and ends the line still
    end = round(line.duration / 0.001)
    assert speed[end - 10] < 0.03 and speed[-1] < 0.005
    slow = CartesianLineController(model, goal, speed=0.1)  # its default ramp
    slow._start(world.robot.state(), start[:3, 3], start[:3, :3])
    assert line.duration < 0.65 * slow.duration


def test_a_final_stretch_needs_a_speed_and_a_line_too_short_for_it_runs_slow(model) -> None:
    with pytest.raises(ValueError, match="final_speed"):
        CartesianLineController(model, np.eye(4), speed=0.3, final_distance=0.01)
    line = CartesianLineController(
        model, np.eye(4), speed=0.3, acceleration=2.0, final_distance=0.004, final_speed=0.1
    )
    profile = line._make_profile(0.005, 0.3 / 0.005, 0.3 / 0.005 * 2.0 / 0.3)
    t = np.arange(0.0, profile.duration, 0.001)
    ds = np.array([profile.at_time(x)[1][0] for x in t]) * 0.005
    assert ds.max() <= 0.1 + 1e-9  # 1 mm of transit cannot reach 0.1 m/s and stop: all slow


def test_a_final_stretch_is_a_transit_into_a_slow_arrival_that_ends_at_rest(model) -> None:
    line = CartesianLineController(
        model, np.eye(4), speed=0.3, acceleration=3.0, final_distance=0.015, final_speed=0.1
    )
    length = 0.05
    profile = line._make_profile(length, 0.3 / length, 3.0 / length)
    t, dt = np.linspace(0.0, profile.duration, 1001, retstep=True)
    s, ds, dds = (np.array([profile.at_time(x)[i][0] for x in t]) for i in range(3))
    assert np.all(np.diff(s) >= 0.0) and abs(s[-1] - 1.0) < 1e-9
    assert ds.max() * length > 0.15 and ds[s > 0.7].max() * length <= 0.1 + 1e-9
    assert abs(ds[-1]) < 1e-9 and abs(dds[-1]) < 1e-6  # at rest, not stopped by a step
    assert np.abs(np.diff(ds)).max() * length < 3.0 * dt * 1.01  # within the acceleration
