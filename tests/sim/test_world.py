"""The World: brakes, torque limits, faults, the friction grasp, determinism, snapshots."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from configs.errors import InputError
from control.interfaces import RobotState
from sim.physics import set_contact_group
from sim.world import RobotFault, SimulationUnstable, World

CELL_RADIUS, CELL_HALF_LENGTH, CELL_MASS = 0.00725, 0.02525, 0.023  # an AA cell, m and kg


class ConstantTorque:
    def __init__(self, tau) -> None:
        self.tau = np.asarray(tau, dtype=float)

    def compute(self, state: RobotState) -> np.ndarray:
        return self.tau


@pytest.fixture(scope="module")
def world() -> World:
    return World(seed=0, with_board=False)


def test_brakes_hold_the_arm_without_a_controller(world: World) -> None:
    world.reset()
    p0 = world.ee_pose()[:3, 3]
    world.robot.step(2.0)
    assert np.linalg.norm(world.ee_pose()[:3, 3] - p0) < 1e-4


def test_commanded_torques_are_saturated_at_frankas_limits(world: World) -> None:
    world.reset()
    world.robot.set_controller(ConstantTorque([500.0, -500.0, 500.0, -500.0, 50.0, -50.0, 50.0]))
    world.robot.step(0.005)
    tau = world.robot.state().tau_measured
    assert np.allclose(np.abs(tau), [87.0] * 4 + [12.0] * 3)
    world.robot.set_controller(None)


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_torques_never_reach_the_robot(world: World, bad: float) -> None:
    world.reset()
    tau = np.zeros(7)
    tau[3] = bad
    world.robot.set_controller(ConstantTorque(tau))
    with pytest.raises(RobotFault, match="invalid torques"):
        world.robot.step(0.01)
    assert world.robot.brakes_engaged
    assert np.all(np.isfinite(world.data.qpos))


def test_a_diverging_simulation_stops_the_run_naming_the_joint() -> None:
    """A joint whose acceleration is no longer finite: MuJoCo resets the world to its initial
    state (its clock to 0); the robot stops with the joint's name instead of running on."""
    w = World(seed=0, with_board=False)
    w.robot.step(0.05)
    t = w.time
    w.data.qvel[w.robot._vadr[3]] = np.inf  # joint 4 diverges
    with pytest.raises(SimulationUnstable, match=r"unstable at panda_joint4 .* reset the world"):
        w.robot.step(0.01)
    assert w.robot.brakes_engaged and w.time < t  # it was reset: nothing it did still stands
    w.close()


def _cell_on_a_lift(spec: mujoco.MjSpec) -> None:
    """An AA cell standing on a mocap lift, its middle between the open fingertips at home.

    Sleeping is off here: a sleeping body does not notice a kinematic (mocap) support moving
    away, and this fixture's point is to take the support away.
    """
    spec.option.enableflags &= ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    tcp = np.array([0.3069, 0.0, 0.4869])  # panda_hand_tcp at the home pose
    lift = spec.worldbody.add_body(name="lift", mocap=True, pos=[*tcp[:2], 0.0])
    top = tcp[2] - CELL_HALF_LENGTH
    g = lift.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.02, 0.02, top / 2], pos=[0, 0, top / 2]
    )
    set_contact_group(g, "static")
    cell = spec.worldbody.add_body(name="cell", pos=[*tcp[:2], tcp[2]])
    cell.add_freejoint()
    g = cell.add_geom(
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        size=[CELL_RADIUS, CELL_HALF_LENGTH, 0.0],
        mass=CELL_MASS,
        friction=[0.8, 0.005, 0.0001],
        condim=4,
    )
    set_contact_group(g, "object")


@pytest.fixture(scope="module")
def cell_world() -> World:
    return World(seed=0, with_board=False, extras=_cell_on_a_lift)


def _lower_lift(w: World, depth: float, duration: float) -> None:
    lift = w.model.body("lift").mocapid[0]
    z0 = w.data.mocap_pos[lift, 2]
    steps = round(duration / 0.01)
    for i in range(1, steps + 1):
        w.data.mocap_pos[lift, 2] = z0 - depth * min(1.0, 2.0 * i / steps)
        w.robot.step(0.01)


def test_a_friction_grasp_holds_an_aa_cell_when_its_support_drops(cell_world: World) -> None:
    w = cell_world
    w.reset()
    w.gripper.grasp(2 * CELL_RADIUS, force=20.0, eps=0.002, speed=0.05)
    for _ in range(300):
        w.robot.step(0.01)
        if not w.gripper.state().busy:
            break
    state = w.gripper.state()
    assert state.is_grasped and state.last_ok
    assert state.width == pytest.approx(2 * CELL_RADIUS, abs=0.001)
    z0 = w.truth.body_pose("cell")[2, 3]
    _lower_lift(w, 0.05, 1.0)
    assert w.truth.body_pose("cell")[2, 3] == pytest.approx(z0, abs=0.001)
    assert w.gripper.state().is_grasped


def test_without_a_grasp_the_cell_falls_with_its_support(cell_world: World) -> None:
    w = cell_world
    w.reset()
    z0 = w.truth.body_pose("cell")[2, 3]
    _lower_lift(w, 0.05, 1.0)
    assert w.truth.body_pose("cell")[2, 3] < z0 - 0.04


def test_grasping_nothing_closes_the_fingers_and_reports_no_grasp(world: World) -> None:
    world.reset()
    world.gripper.grasp(0.03, force=10.0, eps=0.005)
    for _ in range(300):
        world.robot.step(0.01)
        if not world.gripper.state().busy:
            break
    state = world.gripper.state()
    assert not state.busy and not state.is_grasped and not state.last_ok
    assert state.width < 0.002


def test_gripper_move_reaches_the_width_at_the_commanded_speed(world: World) -> None:
    world.reset()
    world.gripper.move(0.03, 0.05)
    t0 = world.time
    while world.gripper.state().busy and world.time - t0 < 3.0:
        world.robot.step(0.01)
    assert world.gripper.state().last_ok
    assert world.gripper.width() == pytest.approx(0.03, abs=0.001)
    assert world.time - t0 == pytest.approx(0.05 / 0.05, abs=0.15)  # 5 cm at 5 cm/s


def test_same_seed_same_world() -> None:
    a, b = World(seed=5), World(seed=5)
    assert np.array_equal(a.truth.base_T_board, b.truth.base_T_board)
    assert not np.array_equal(a.truth.base_T_board, World(seed=6).truth.base_T_board)
    for w in (a, b):
        w.robot.step(1.0)
    assert np.array_equal(a.data.qpos, b.data.qpos)
    assert np.array_equal(a.data.qvel, b.data.qvel)


def test_a_board_shim_raises_the_seeds_own_board_pose_and_what_rests_on_it() -> None:
    nominal, shimmed = World(seed=5), World(seed=5, board_shim=0.004)
    rise = shimmed.truth.base_T_board - nominal.truth.base_T_board
    assert rise[2, 3] == pytest.approx(0.004, abs=1e-12)
    rise[2, 3] = 0.0
    assert not rise.any()  # the seed's own x, y and yaw
    plug_rise = shimmed.truth.body_pose("plug")[:3, 3] - nominal.truth.body_pose("plug")[:3, 3]
    assert plug_rise == pytest.approx([0.0, 0.0, 0.004], abs=2e-4)
    assert shimmed.truth.switches().plug_in_start


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"board_shim": -0.001}, "finite height"),
        ({"board_shim": float("nan")}, "finite height"),
        ({"board_shim": 0.001, "base_T_board": np.eye(4)}, "not with base_T_board"),
    ],
)
def test_a_board_shim_is_a_height_under_a_drawn_pose(kwargs: dict, message: str) -> None:
    with pytest.raises(InputError, match=message):
        World(seed=5, **kwargs)


def test_snapshot_restore_replays_exactly(world: World) -> None:
    world.reset()
    world.gripper.move(0.05, 0.05)
    world.robot.step(0.2)
    snap = world.snapshot()
    world.robot.step(0.3)
    qpos, t = world.data.qpos.copy(), world.time
    world.restore(snap)
    world.robot.step(0.3)
    assert world.time == t
    assert np.array_equal(world.data.qpos, qpos)
