"""The PCAC's set-point path (a search inside an insertion): the hand follows it on the
stiffness-controlled axes without the damping's lag, stops where it is held, and without a
path the controller is the paper's, bit for bit; the spiral travels at its speed."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from control.interfaces import RobotState
from control.model import RobotModel
from control.pcac import ArchimedeanSpiral, Pcac
from control.pcac_config import load_pcac_config
from sim.world import World

SPEED = 0.005  # m/s


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def world() -> World:
    return World(seed=0, with_board=False)


def _line(t: float) -> np.ndarray:
    return np.array([SPEED * t, 0.0, 0.0])


def _recorded_states(world: World, controller: Pcac, seconds: float) -> list[RobotState]:
    states: list[RobotState] = []

    class Recorder:
        def compute(self, state: RobotState) -> np.ndarray:
            states.append(state)
            return controller.compute(state)

    world.robot.set_controller(Recorder())
    world.robot.step(seconds)
    world.robot.set_controller(None)
    return states


def test_without_a_path_the_torques_are_those_of_a_zero_path_bit_for_bit(world, model) -> None:
    """The wiggling, force-controlled insertion task, replayed on the same robot states."""
    world.reset()
    params = load_pcac_config()["insert_key"]
    states = _recorded_states(world, Pcac(model, params), 0.5)
    plain = Pcac(model, params)
    zero_path = Pcac(model, params, path=lambda t: np.zeros(3))
    held = Pcac(model, params)
    held.hold_path()
    moving = Pcac(model, params, path=_line)
    tau = [[c.compute(s) for s in states] for c in (plain, zero_path, held, moving)]
    assert all(np.array_equal(a, b) for a, b in zip(tau[0], tau[1], strict=True))
    assert all(np.array_equal(a, b) for a, b in zip(tau[0], tau[2], strict=True))
    assert not np.array_equal(tau[0][-1], tau[3][-1])  # a path that moves does change them


def test_the_hand_follows_a_path_without_the_dampings_lag(world, model) -> None:
    """At 5 mm/s a damping on the hand's velocity alone (D v / K) would leave it ~0.8 mm
    behind; on the velocity error to the moving set point it keeps up."""
    world.reset()
    pcac = Pcac(model, load_pcac_config()["hold"], base_R_task=np.eye(3), path=_line)
    world.robot.set_controller(pcac)
    lag = []
    for _ in range(150):
        world.robot.step(0.01)
        lag.append(pcac.x_init + pcac.path_offset - world.ee_pose()[:3, 3])
    steady = np.array(lag[50:])  # after 0.5 s
    assert pcac.path_offset[0] == pytest.approx(SPEED * 1.5, abs=2e-5)
    assert np.abs(steady).max() < 1e-4
    world.robot.set_controller(None)


def test_a_held_path_stops_the_set_point_where_it_is(world, model) -> None:
    world.reset()
    calls = []

    def path(t: float) -> np.ndarray:
        calls.append(t)
        return _line(t)

    pcac = Pcac(model, load_pcac_config()["hold"], base_R_task=np.eye(3), path=path)
    world.robot.set_controller(pcac)
    world.robot.step(0.5)
    assert pcac.following
    pcac.hold_path()
    held = pcac.path_offset
    n = len(calls)
    world.robot.step(0.5)
    assert len(calls) == n and not pcac.following
    np.testing.assert_array_equal(pcac.path_offset, held)
    hand = world.ee_pose()[:3, 3] - pcac.x_init
    np.testing.assert_allclose(hand, held, atol=2e-4)
    world.robot.set_controller(None)


def test_recentring_moves_the_set_point_to_the_hand(world, model) -> None:
    """A push holds the hand off its set point; recentred, the set point is where the hand
    is, so the hand stays there when the push ends instead of springing back."""
    world.reset()
    pcac = Pcac(model, load_pcac_config()["hold"], base_R_task=np.eye(3))
    world.robot.set_controller(pcac)
    world.robot.step(0.3)
    tcp = world.model.body("panda_hand_tcp").id
    world.data.xfrc_applied[tcp, 1] = 6.0  # ~4 mm along y at 1500 N/m
    try:
        world.robot.step(1.0)
    finally:
        world.data.xfrc_applied[tcp, :3] = 0.0
    pushed = world.ee_pose()[:3, 3] - pcac.x_init
    assert pushed[1] > 0.003
    pcac.hold_path(recentre=True)
    np.testing.assert_allclose(pcac.path_offset[:2], pushed[:2], atol=2e-5)
    world.robot.step(0.5)
    moved = world.ee_pose()[:3, 3] - pcac.x_init - pushed
    assert np.linalg.norm(moved) < 3e-4
    world.robot.set_controller(None)


def test_a_force_controlled_axis_ignores_the_path(model, world) -> None:
    world.reset()
    params = load_pcac_config()["insert_key"]  # z under force control
    pcac = Pcac(model, params, path=lambda t: np.array([0.001, 0.002, 0.003]) * t)
    world.robot.set_controller(pcac)
    world.robot.step(0.1)
    world.robot.set_controller(None)
    assert pcac.path_offset[2] == 0.0
    np.testing.assert_allclose(pcac.path_offset[:2], [0.001 * pcac.t, 0.002 * pcac.t], rtol=1e-12)


def test_set_force_changes_one_force_axis_and_refuses_a_stiff_one(model) -> None:
    params = load_pcac_config()["insert_plug"]
    pcac = Pcac(model, params)
    pcac.set_force(2, 3.0)
    np.testing.assert_array_equal(pcac.desired_force, [0.0, 0.0, 3.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="axis 0 is stiffness-controlled"):
        pcac.set_force(0, 1.0)
    assert dataclasses.replace(params) == pcac.params  # the task's parameters untouched


def test_the_spiral_runs_at_its_speed_out_to_its_radius() -> None:
    spiral = ArchimedeanSpiral(pitch=0.0005, speed=0.005, radius=0.003, phase=0.3)
    dt = 0.001
    t = np.arange(0.0, spiral.duration + 0.5, dt)
    points = np.array([spiral(x) for x in t])
    speed = np.linalg.norm(np.diff(points, axis=0), axis=1) / dt
    moving = t[1:] < spiral.duration - dt
    assert speed[moving] == pytest.approx(0.005, abs=5e-6)
    assert np.all(speed[t[1:] > spiral.duration + dt] == 0.0)  # it stays at the end
    r = np.linalg.norm(points[:, :2], axis=1)
    theta = np.array([spiral.angle(x) for x in t])
    np.testing.assert_allclose(r, 0.0005 * theta / (2.0 * math.pi), atol=1e-12)
    assert r[-1] == pytest.approx(0.003)
    assert np.all(points[:, 2] == 0.0)
    # the area it sweeps over its pitch: duration ~ pi R^2 / (pitch v)
    assert spiral.duration == pytest.approx(math.pi * 0.003**2 / (0.0005 * 0.005), rel=0.01)
    np.testing.assert_allclose(spiral(1e-5)[:2] / np.linalg.norm(spiral(1e-5)[:2]),
                               [math.cos(0.3), math.sin(0.3)], atol=1e-3)  # fmt: skip


def test_a_spiral_refuses_a_pitch_or_speed_that_is_not_positive() -> None:
    with pytest.raises(ValueError, match="pitch > 0"):
        ArchimedeanSpiral(pitch=0.0, speed=0.005, radius=0.003)
    with pytest.raises(ValueError, match="speed > 0"):
        ArchimedeanSpiral(pitch=0.001, speed=-1.0, radius=0.003)
