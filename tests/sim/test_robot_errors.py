"""The simulated arm's errors (sim.robot_errors): each one measured as a test bench would."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from configs.errors import InputError
from control.gravity import GravityCompensation
from control.interfaces import RobotState
from control.model import RobotModel
from sim.panda import PAYLOAD_BODIES
from sim.physics import TIMESTEP
from sim.robot_errors import RobotErrors
from sim.world import NOISE_BLOCK, World

DT = 0.001
# Franka's joint impedance example gains: stiff enough to hold, stable at 1 kHz.
K = np.array([600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0])
D = np.array([50.0, 50.0, 50.0, 20.0, 20.0, 20.0, 10.0])
OFFSET_NM = (0.3, -0.2, 0.1, 0.4, -0.1, 0.2, -0.3)
NOISE_NM = (0.05, 0.1, 0.05, 0.1, 0.02, 0.05, 0.08)
EVERY_ERROR = RobotErrors(
    tau_noise_nm=NOISE_NM,
    tau_offset_nm=OFFSET_NM,
    actuator_lag_s=0.002,
    viscous_friction=(0.1,) * 7,
    coulomb_friction=(0.4,) * 7,
    link_mass_scale=(1.03, 0.97, 1.04, 0.96, 1.02, 0.98, 1.05),
    payload_mass_scale=1.05,
    com_offset_m=tuple((0.003, -0.002, 0.004) for _ in range(7)),
    joint_offset_rad=(3e-4, -2e-4, 4e-4, -3e-4, 2e-4, -4e-4, 1e-4),
    latency_cycles=1,
)


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def arm_world(errors: RobotErrors | None = None, seed: int = 0) -> World:
    return World(seed=seed, with_board=False, robot_errors=errors)


class Hold:
    """Joint impedance around ``q0`` on top of the model's gravity (URDF masses)."""

    def __init__(self, model: RobotModel, q0: np.ndarray) -> None:
        self.model, self.q0 = model, np.array(q0)

    def compute(self, state: RobotState) -> np.ndarray:
        g = self.model.gravity(state.q, state.gripper_width)
        return g + K * (self.q0 - state.q) - D * state.dq


class Constant:
    def __init__(self, tau) -> None:
        self.tau = np.asarray(tau, dtype=float)

    def compute(self, state: RobotState) -> np.ndarray:
        return self.tau


class Plus:
    """Another controller's torques plus a constant, Nm."""

    def __init__(self, inner, extra) -> None:
        self.inner, self.extra = inner, np.asarray(extra, dtype=float)

    def compute(self, state: RobotState) -> np.ndarray:
        return self.inner.compute(state) + self.extra


class Probe:
    """Records every state it is handed (and the World's clock then) around a controller."""

    def __init__(self, world: World, inner=None) -> None:
        self.world, self.inner = world, inner
        self.states: list[RobotState] = []
        self.clock: list[float] = []

    def compute(self, state: RobotState) -> np.ndarray:
        self.states.append(state)
        self.clock.append(self.world.time)
        return np.zeros(7) if self.inner is None else self.inner.compute(state)


def braked_torques(world: World, cycles: int) -> np.ndarray:
    out = np.empty((cycles, 7))
    for i in range(cycles):
        world.robot.step(DT)
        out[i] = world.robot.state().tau_measured
    return out


# -- no error is no change --------------------------------------------------------------------
def test_no_errors_runs_bit_identically_to_no_robot_errors(model: RobotModel) -> None:
    a, b = World(seed=3), World(seed=3, robot_errors=RobotErrors())
    assert np.array_equal(a.truth.base_T_board, b.truth.base_T_board)
    for w in (a, b):
        w.robot.set_controller(Hold(model, w.robot.state().q))
        w.gripper.move(0.04, 0.05)
        w.robot.step(0.3)
        w.robot.set_controller(None)
        w.robot.step(0.05)
    for name in ("qpos", "qvel", "qacc", "ctrl", "qfrc_actuator", "act"):
        assert np.array_equal(getattr(a.data, name), getattr(b.data, name)), name
    sa, sb = a.robot.state(), b.robot.state()
    for name in ("q", "dq", "tau_measured", "tau_commanded"):
        assert np.array_equal(getattr(sa, name), getattr(sb, name)), name
    assert a.rng.bit_generator.state == b.rng.bit_generator.state


def test_torque_noise_leaves_the_camera_noise_stream_as_it_is() -> None:
    plain, noisy = arm_world(seed=4), arm_world(RobotErrors(tau_noise_nm=NOISE_NM), seed=4)
    for w in (plain, noisy):
        w.robot.step(0.05)
    assert plain.rng.bit_generator.state == noisy.rng.bit_generator.state
    assert not np.array_equal(plain.robot.state().tau_measured, noisy.robot.state().tau_measured)


# -- the torque sensors -----------------------------------------------------------------------
def test_torque_offset_appears_in_the_measured_torque_at_rest(model: RobotModel) -> None:
    w = arm_world(RobotErrors(tau_offset_nm=OFFSET_NM, tau_noise_nm=NOISE_NM))
    cycles = 2000
    noise_of_mean = 5.0 * np.asarray(NOISE_NM) / math.sqrt(cycles)
    # Braked, the motors give nothing: the sensors read their offsets alone (the brake's
    # holding torque does not pass through the simulated sensor).
    braked = braked_torques(w, cycles)
    assert np.all(np.abs(braked.mean(axis=0) - OFFSET_NM) < noise_of_mean)
    # Held still by the model's gravity: they read gravity plus their offsets.
    probe = Probe(w, Hold(model, w.robot.state().q))
    w.robot.set_controller(probe)
    w.robot.step(0.2)  # the brakes let go; the arm settles
    del probe.states[:]
    w.robot.step(cycles * DT)
    q = np.mean([s.q for s in probe.states], axis=0)
    measured = np.mean([s.tau_measured for s in probe.states], axis=0)
    gravity = model.gravity(q, probe.states[-1].gripper_width)
    assert np.all(np.abs(measured - (gravity + OFFSET_NM)) < noise_of_mean + 1e-4)
    # The commanded torque stays what the controller commanded.
    commanded = np.mean([s.tau_commanded for s in probe.states], axis=0)
    assert commanded == pytest.approx(gravity, abs=1e-4)


def test_torque_noise_is_white_with_the_configured_rms() -> None:
    w = arm_world(RobotErrors(tau_noise_nm=NOISE_NM))
    noise = braked_torques(w, 4000)  # braked: the true motor torque is exactly 0
    rms = np.sqrt(np.mean(noise**2, axis=0))
    assert rms == pytest.approx(NOISE_NM, rel=0.05)
    lag1 = [np.corrcoef(noise[:-1, j], noise[1:, j])[0, 1] for j in range(7)]
    assert np.all(np.abs(lag1) < 0.06)  # a new sample every cycle


# -- friction ---------------------------------------------------------------------------------
def test_viscous_friction_slows_a_spinning_joint_at_the_rate_it_implies(model: RobotModel) -> None:
    """Joint 1 spinning at 1 rad/s under gravity compensation: b slows it as exp(-b M^-1_11 t)."""
    b, t = 0.5, 0.3
    speed = {}
    for viscous in (0.0, b):
        w = arm_world(RobotErrors(viscous_friction=(viscous, 0, 0, 0, 0, 0, 0)))
        w.robot.set_controller(GravityCompensation(model))
        w.data.qvel[w.robot._vadr[0]] = 1.0
        w.robot.step(t)
        speed[viscous] = w.robot.state().dq[0]
    M_inv = np.linalg.inv(model.mass_matrix(model.home_q))
    assert speed[0.0] > 0.99  # without it, the joint keeps spinning
    assert speed[b] / speed[0.0] == pytest.approx(math.exp(-b * M_inv[0, 0] * t), rel=0.01)


@pytest.mark.parametrize("torque", [0.3, 0.8])
def test_coulomb_friction_holds_a_joint_below_it_and_slips_above(
    model: RobotModel, torque: float
) -> None:
    coulomb, t = 0.5, 0.5

    def turn(errors: RobotErrors, tau: float) -> float:
        w = arm_world(errors)
        q0 = w.data.qpos[w.robot._qadr[0]]
        w.robot.set_controller(Plus(GravityCompensation(model), [tau, 0, 0, 0, 0, 0, 0]))
        w.robot.step(t)
        return w.data.qpos[w.robot._qadr[0]] - q0

    moved = turn(RobotErrors(coulomb_friction=(coulomb, 0, 0, 0, 0, 0, 0)), torque)
    if torque < coulomb:
        assert abs(moved) < 1e-5
    else:  # it slips as a frictionless joint under what is left of the torque
        assert moved > 0.05
        assert moved == pytest.approx(turn(RobotErrors(), torque - coulomb), rel=1e-3)


def test_engaged_brakes_keep_their_holding_torque_with_coulomb_friction() -> None:
    w = arm_world(RobotErrors(coulomb_friction=(0.4,) * 7))
    vadr = w.robot._vadr
    assert np.all(w.model.dof_frictionloss[vadr] == w.config.robot.arm.brake_torque)
    w.robot.set_controller(Probe(w))
    assert np.all(w.model.dof_frictionloss[vadr] == 0.4)
    w.robot.set_controller(None)
    assert np.all(w.model.dof_frictionloss[vadr] == w.config.robot.arm.brake_torque)


# -- masses -----------------------------------------------------------------------------------
def _payload_gravity(w: World, scale: float) -> np.ndarray:
    """The joint torques holding the payload's nominal mass against gravity, Nm."""
    m, d = w.model, w.data
    jacp = np.zeros((3, m.nv))
    tau = np.zeros(7)
    for name in PAYLOAD_BODIES:
        body = m.body(name).id
        mujoco.mj_jacBodyCom(m, d, jacp, None, body)
        tau += jacp[:, w.robot._vadr].T @ (-m.opt.gravity * m.body_mass[body] / scale)
    return tau


def test_a_heavier_payload_needs_the_extra_torque_its_mass_implies(model: RobotModel) -> None:
    """5 % more hand than the model knows: a stiff hold gives 5 % of its gravity torque more."""
    scale = 1.05
    w = arm_world(RobotErrors(payload_mass_scale=scale))
    q0 = w.robot.state().q
    w.robot.set_controller(Hold(model, q0))
    w.robot.step(1.0)
    s = w.robot.state()
    assert np.abs(s.dq).max() < 1e-5  # still
    extra = s.tau_commanded - model.gravity(s.q, s.gripper_width)
    expected = (scale - 1.0) * _payload_gravity(w, scale)
    assert np.abs(expected).max() > 0.1  # joints 2 and 4 carry the hand
    assert extra == pytest.approx(expected, abs=1e-4)
    assert np.abs(s.q - q0).max() > 1e-4  # it sags until the stiffness makes up the rest


def test_gravity_compensation_lets_a_heavier_payload_sink(model: RobotModel) -> None:
    drop = {}
    for scale in (1.0, 1.05):
        w = arm_world(RobotErrors(payload_mass_scale=scale))
        z0 = w.ee_pose()[2, 3]
        w.robot.set_controller(GravityCompensation(model))
        w.robot.step(0.5)
        drop[scale] = z0 - w.ee_pose()[2, 3]
    assert abs(drop[1.0]) < 1e-4  # the model is the arm: it floats
    assert drop[1.05] > 5e-3  # the model is 5 % light on the hand: it sinks


def test_link_masses_and_centres_of_mass_change_only_the_simulated_arm() -> None:
    errors = RobotErrors(
        link_mass_scale=(1.0, 1.05, 1.0, 1.0, 1.0, 1.0, 0.95),
        com_offset_m=((0.0, 0.0, 0.0), (0.005, 0.0, -0.002), *((0.0, 0.0, 0.0),) * 5),
    )
    plain, w = arm_world(), arm_world(errors)
    link2, link7 = w.model.body("panda_link2").id, w.model.body("panda_link7").id
    assert w.model.body_mass[link2] == pytest.approx(1.05 * plain.model.body_mass[link2])
    assert w.model.body_mass[link7] == pytest.approx(0.95 * plain.model.body_mass[link7])
    assert np.allclose(w.model.body_inertia[link2], 1.05 * plain.model.body_inertia[link2])
    shift = w.model.body_ipos[link2] - plain.model.body_ipos[link2]
    assert shift == pytest.approx([0.005, 0.0, -0.002], abs=1e-12)
    others = [i for i in range(w.model.nbody) if i not in (link2, link7)]
    assert np.array_equal(w.model.body_mass[others], plain.model.body_mass[others])
    for name in ("actuator_gainprm", "actuator_ctrlrange", "dof_frictionloss", "dof_damping"):
        assert np.array_equal(getattr(w.model, name), getattr(plain.model, name)), name


# -- encoders, actuators, latency -------------------------------------------------------------
def test_joint_offsets_shift_the_reported_angles_and_not_the_truth() -> None:
    offsets = (3e-4, -2e-4, 4e-4, -5e-4, 2e-4, -4e-4, 1e-4)
    plain, w = arm_world(), arm_world(RobotErrors(joint_offset_rad=offsets))
    reported = w.robot.state().q
    true = w.data.qpos[w.robot._qadr]
    assert reported - true == pytest.approx(offsets, abs=1e-15)
    assert np.array_equal(true, plain.data.qpos[plain.robot._qadr])
    assert np.array_equal(w.ee_pose(), plain.ee_pose())  # the truth is the true arm's


def test_actuator_lag_rises_to_a_step_like_one_minus_exp() -> None:
    lag, step = 0.002, np.array([2.0, -1.0, 0.5, 1.0, 0.3, -0.2, 0.1])
    w = arm_world(RobotErrors(actuator_lag_s=lag))
    probe = Probe(w, Constant(step))  # a torque step from the brakes' zero
    w.robot.set_controller(probe)
    w.robot.step(0.01)
    for k, s in enumerate(probe.states):  # cycle k sees what the joints got after k steps
        assert s.tau_measured == pytest.approx(step * (1.0 - math.exp(-k * DT / lag)), abs=1e-12)
        if k:
            assert np.array_equal(s.tau_commanded, step)
    assert probe.states[-1].tau_measured == pytest.approx(step * (1 - math.exp(-4.5)), rel=1e-9)


def test_latency_of_one_cycle_hands_the_controller_the_previous_state() -> None:
    w = arm_world(RobotErrors(latency_cycles=1))
    probe = Probe(w)
    w.robot.set_controller(probe)
    w.robot.step(0.02)
    assert len(probe.states) == 20
    lags = np.array(probe.clock) - [s.t for s in probe.states]
    assert lags == pytest.approx(DT, abs=1e-12)
    for before, seen in zip(probe.states, probe.states[1:], strict=False):
        assert seen.t == pytest.approx(before.t + DT, abs=1e-12)
    prompt_world = arm_world()
    prompt = Probe(prompt_world)
    prompt_world.robot.set_controller(prompt)
    prompt_world.robot.step(0.005)
    assert prompt.clock == [s.t for s in prompt.states]  # without latency: this cycle's state


def test_snapshot_restore_replays_exactly_with_every_error_on(model: RobotModel) -> None:
    w = arm_world(EVERY_ERROR)
    q0 = w.robot.state().q
    w.robot.set_controller(Hold(model, q0))
    w.gripper.move(0.05, 0.05)
    w.robot.step(0.2)
    snap = w.snapshot()

    def run() -> tuple[list[np.ndarray], np.ndarray]:
        probe = Probe(w, Hold(model, q0))
        w.robot.set_controller(probe)
        w.robot.step(NOISE_BLOCK * TIMESTEP + 0.2)  # past a block of the torque noise's
        return [np.concatenate([s.q, s.tau_measured, [s.t]]) for s in probe.states], w.data.qpos

    first, qpos = run()
    qpos = qpos.copy()
    w.restore(snap)
    again, qpos_again = run()
    assert np.array_equal(np.array(first), np.array(again))
    assert np.array_equal(qpos, qpos_again)
    w.reset()
    assert w.time == 0.0


# -- the dataclass ----------------------------------------------------------------------------
def test_robot_errors_take_sequences_and_compare_by_value() -> None:
    e = RobotErrors(tau_offset_nm=np.full(7, 0.2), com_offset_m=[[0.0, 0.0, 0.001]] * 7)
    assert e.tau_offset_nm == (0.2,) * 7 and isinstance(e.com_offset_m[0], tuple)
    assert e == RobotErrors(tau_offset_nm=[0.2] * 7, com_offset_m=((0.0, 0.0, 0.001),) * 7)
    assert RobotErrors().is_nominal and not e.is_nominal
    assert set(e.as_dict()) == {"tau_offset_nm", "com_offset_m"}
    assert e.changes_dynamics  # the centres of mass
    assert not RobotErrors(tau_offset_nm=(0.2,) * 7, latency_cycles=1).changes_dynamics


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"tau_noise_nm": (0.1,) * 6}, "tau_noise_nm must have 7"),
        ({"tau_noise_nm": (-0.1,) * 7}, "tau_noise_nm must be >= 0"),
        ({"coulomb_friction": (0.1,) * 6 + (-0.1,)}, "coulomb_friction must be >= 0"),
        ({"viscous_friction": (float("nan"),) * 7}, "finite"),
        ({"actuator_lag_s": -0.001}, "actuator_lag_s must be >= 0"),
        ({"link_mass_scale": (1.0,) * 6 + (0.0,)}, "link_mass_scale must be > 0"),
        ({"payload_mass_scale": 0.0}, "payload_mass_scale must be > 0"),
        ({"com_offset_m": ((0.0, 0.0),) * 7}, r"com_offset_m\[0\] must have 3"),
        ({"joint_offset_rad": 0.001}, "sequence of 7"),
        ({"latency_cycles": 2}, "latency_cycles must be 0 or 1"),
        ({"latency_cycles": True}, "latency_cycles must be 0 or 1"),
    ],
)
def test_robot_errors_refuse_impossible_values(kwargs: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        RobotErrors(**kwargs)


def test_a_world_refuses_robot_errors_of_another_type() -> None:
    with pytest.raises(InputError, match="RobotErrors"):
        World(seed=0, with_board=False, robot_errors={"latency_cycles": 1})  # type: ignore[arg-type]


def test_a_camera_frame_is_stamped_with_the_pose_the_encoders_report() -> None:
    from sim.robot_errors import RobotErrors
    from sim.world import World

    offsets = (0.0, 4e-4, 0.0, -3e-4, 0.0, 2e-4, 0.0)
    world = World(seed=3, robot_errors=RobotErrors(joint_offset_rad=offsets))
    clean = World(seed=3)
    try:
        frame = world.camera.capture()
        # the true hand is where the clean world's is; the frame carries the reported pose
        assert np.allclose(world.ee_pose(), clean.ee_pose(), atol=1e-12)
        shift = np.linalg.norm(frame.base_T_ee[:3, 3] - world.ee_pose()[:3, 3])
        assert 5e-5 < shift < 1e-3  # a few tenths of a mrad over the arm's reach
        assert np.allclose(frame.base_T_ee, world.reported_ee_pose())
        assert np.array_equal(clean.camera.capture().base_T_ee, clean.ee_pose())
    finally:
        world.close()
        clean.close()
