"""RRT-Connect finds a way around an obstacle, and the robot follows it without touching it;
shapes switched on and off; the robot's collision geometry, built once per model, answers as
the checker built from the URDF each time did."""

from __future__ import annotations

import dataclasses

import coal
import mujoco
import numpy as np
import pinocchio as pin
import pytest

from configs.assets import panda_description
from control.environment import (
    EnvironmentConfig,
    ShapeConfig,
    UnknownShapeError,
    load_environment,
)
from control.joint_controller import JointTrajectoryController
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.planner import CollisionChecker, Planner, PlanningError, _shape, plan_motion
from control.pose import Pose
from control.transforms import make_T, rot_z
from sim.physics import set_contact_group
from sim.world import World

OBSTACLE = ShapeConfig(
    name="pillar", type="box", size=(0.10, 0.10, 0.60), pose=Pose(xyz=(0.30, 0.17, 0.30))
)
TABLE = ShapeConfig(
    name="table", type="box", size=(1.4, 1.2, 0.05), pose=Pose(xyz=(0.35, 0.0, -0.025))
)


def _pillar(spec: mujoco.MjSpec) -> None:
    body = spec.worldbody.add_body(name="pillar", pos=list(OBSTACLE.pose.xyz))
    g = body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[s / 2 for s in OBSTACLE.size])
    set_contact_group(g, "static")


@pytest.fixture(scope="module")
def setup():
    model = RobotModel()
    attached = load_environment().attached
    env = EnvironmentConfig(obstacles=[TABLE, OBSTACLE], attached=attached)
    cfg = load_motion_config()
    checker = CollisionChecker(model, env, None, cfg.planner.obstacle_padding)
    return model, checker, Planner(checker, cfg.planner), cfg


def _goal(model: RobotModel) -> np.ndarray:
    q = model.home_q.copy()
    q[0] += 1.2  # swing the arm to the left, through the pillar's place
    return q


def test_the_straight_joint_path_would_hit_the_obstacle(setup) -> None:
    model, checker, _, _ = setup
    q0, q1 = model.home_q, _goal(model)
    assert not checker.in_collision(q0) and not checker.in_collision(q1)
    assert any(checker.in_collision(q0 + s * (q1 - q0)) for s in np.linspace(0, 1, 50))


def test_planned_path_avoids_the_obstacle_in_simulation(setup) -> None:
    model, checker, planner, cfg = setup
    world = World(seed=0, with_board=False, extras=_pillar)
    q0 = world.robot.state().q
    path, traj = plan_motion(planner, q0, _goal(model), cfg.trajectory, seed=1)
    for a, b in zip(path.waypoints[:-1], path.waypoints[1:], strict=True):
        for s in np.linspace(0.0, 1.0, 40):
            assert not checker.in_collision(a + s * (b - a))
    pillar = world.model.body("pillar").id
    jtc = JointTrajectoryController(model, traj, cfg.joint_controller)
    world.robot.set_controller(jtc)
    touched = 0
    while not jtc.done or jtc.t < traj.duration + 0.2:
        world.robot.step(0.01)
        d = world.data
        touched += sum(
            pillar in (world.model.geom_bodyid[c.geom1], world.model.geom_bodyid[c.geom2])
            for c in d.contact[: d.ncon]
        )
    assert touched == 0
    assert np.allclose(world.robot.state().q, _goal(model), atol=2e-3)


def test_a_goal_inside_the_obstacle_is_refused_with_the_colliding_pair(setup) -> None:
    model, _, planner, _ = setup
    q = model.home_q.copy()
    q[0] += 0.5
    with pytest.raises(PlanningError, match=r"goal configuration is in collision: .*pillar"):
        planner.plan(model.home_q, q)


def _grazing(model: RobotModel, checker: CollisionChecker) -> np.ndarray:
    """Home swung towards the pillar until 0.01 rad past its padded model's first touch."""
    q = model.home_q.copy()
    while not checker.in_collision(q, 0.08):
        q[0] += 0.002
    q[0] += 0.01
    return q


def test_a_start_just_in_collision_is_left_to_a_free_configuration_nearby(setup) -> None:
    model, checker, planner, _ = setup
    q = _grazing(model, checker)
    path = planner.plan(q, model.home_q)
    np.testing.assert_allclose(path.waypoints[0], q)  # from where the arm stands
    free = path.waypoints[1]
    assert not checker.in_collision(free, 0.08)
    assert np.abs(free - q).max() <= planner.params.start_escape
    assert all(not checker.in_collision(w, 0.08) for w in path.waypoints[1:])


def test_a_start_deep_in_collision_or_with_no_escape_is_refused(setup) -> None:
    model, checker, planner, cfg = setup
    q = model.home_q.copy()
    q[0] += 0.5  # well inside the pillar
    with pytest.raises(
        PlanningError, match=r"start configuration is in collision: .*pillar.*no free"
    ):
        planner.plan(q, model.home_q)
    strict = Planner(checker, dataclasses.replace(cfg.planner, start_escape=0.0))
    with pytest.raises(PlanningError, match=r"start configuration is in collision: .*pillar$"):
        strict.plan(_grazing(model, checker), model.home_q)


# -- the world state and the cached robot geometry ---------------------------------------------

#: where the board lies in these tests (as tests/skills' BOARD)
BOARD = make_T(rot_z(np.radians(20.0)), [0.50, 0.05, 0.04])


def _checker_as_before(model: RobotModel, env: EnvironmentConfig, base_T_board, padding):
    """A collision model built as CollisionChecker built it before its robot part was cached:
    the URDF parsed, every shape of ``env`` added (geometry model, collision pairs)."""
    m = model.model
    panda = panda_description()
    gm = pin.buildGeomFromUrdf(
        m, str(panda.urdf), pin.COLLISION, package_dirs=[str(panda.root.parents[2])]
    )
    for g in gm.geometryObjects:
        if isinstance(g.geometry, coal.BVHModelBase):
            g.geometry.buildConvexRepresentation(False)
            g.geometry = g.geometry.convex
    for shape in env.attached:
        frame = m.getFrameId(shape.link)
        f = m.frames[frame]
        placement = f.placement * pin.SE3(shape.pose.T[:3, :3], shape.pose.T[:3, 3])
        gm.addGeometryObject(
            pin.GeometryObject(shape.name, f.parentJoint, frame, placement, _shape(shape, 0.0))
        )
    robot = list(range(gm.ngeoms))
    gm.addAllCollisionPairs()
    pin.removeCollisionPairs(m, gm, str(panda.srdf))
    names = {s.name for s in env.attached}
    for k in reversed(range(len(gm.collisionPairs))):
        p = gm.collisionPairs[k]
        a, b = gm.geometryObjects[p.first], gm.geometryObjects[p.second]
        if (a.name in names or b.name in names) and (
            a.parentJoint == b.parentJoint or {a.parentJoint, b.parentJoint} <= {7, 8, 9}
        ):
            gm.removeCollisionPair(p)
    for shape in env.obstacles:
        T = base_T_board @ shape.pose.T if shape.frame == "board" else shape.pose.T
        gid = gm.addGeometryObject(
            pin.GeometryObject(
                shape.name, 0, 0, pin.SE3(T[:3, :3], T[:3, 3]), _shape(shape, padding)
            )
        )
        for r in robot:
            if gm.geometryObjects[r].parentJoint > 1:
                gm.addCollisionPair(pin.CollisionPair(r, gid))
    return gm, pin.GeometryData(gm)


def _pairs(gm: pin.GeometryModel) -> list[tuple[str, str]]:
    names = [g.name for g in gm.geometryObjects]
    return [(names[p.first], names[p.second]) for p in gm.collisionPairs]


#: world states: the shipped file's flags; the board after the plug and the lid, a cell held
WORLDS = {
    "start": None,
    "later": {"table", "board_housing", "battery_box", "lid_open", "plug_target", "key_in_lock"}
    | {"wrist_camera", "cell_in_hand"},
}


@pytest.mark.parametrize("world", sorted(WORLDS))
def test_the_cached_robot_geometry_gives_the_same_answers_as_before(setup, world: str) -> None:
    # before: a file holding just the shapes there now, the URDF parsed for each checker
    model = setup[0]
    env = load_environment()
    active = env.default_active if WORLDS[world] is None else WORLDS[world]
    as_file = EnvironmentConfig(
        obstacles=[s for s in env.obstacles if s.name in active],
        attached=[s for s in env.attached if s.name in active],
    )
    padding = load_motion_config().planner.obstacle_padding
    gm, gd = _checker_as_before(model, as_file, BOARD, padding)
    # a checker for another board pose first: the second one reuses the robot's part
    CollisionChecker(model, env, make_T(np.eye(3), [0.4, -0.1, 0.04]), padding, WORLDS[world])
    checker = CollisionChecker(model, env, BOARD, padding, WORLDS[world])
    assert [g.name for g in checker.geom_model.geometryObjects] == [
        g.name for g in gm.geometryObjects
    ]
    for a, b in zip(checker.geom_model.geometryObjects, gm.geometryObjects, strict=True):
        assert a.parentJoint == b.parentJoint
        np.testing.assert_allclose(a.placement.homogeneous, b.placement.homogeneous, atol=1e-12)
    assert _pairs(checker.geom_model) == _pairs(gm)

    rng = np.random.default_rng(12)
    data, q = model.model.createData(), pin.neutral(model.model)
    hits = 0
    for _ in range(400):
        # around home (the board's neighbourhood) and anywhere within the limits
        if rng.random() < 0.5:
            q_arm = model.home_q + rng.normal(0.0, 0.6, 7)
        else:
            q_arm = rng.uniform(model.q_lower, model.q_upper)
        width = float(rng.uniform(0.0, 0.08))
        q[:7], q[7:] = q_arm, 0.5 * width
        before = bool(pin.computeCollisions(model.model, data, gm, gd, q, True))
        assert checker.in_collision(q_arm, width) == before
        if before:
            hits += 1
            first = next(k for k, r in enumerate(gd.collisionResults) if r.isCollision())
            assert checker.colliding_pair(q_arm, width) == _pairs(gm)[first]
    assert 40 < hits < 360  # both answers were asked for


def test_the_urdf_is_parsed_once_per_robot_model(monkeypatch) -> None:
    calls = []
    build = pin.buildGeomFromUrdf

    def counting(*args, **kwargs):
        calls.append(args)
        return build(*args, **kwargs)

    monkeypatch.setattr(pin, "buildGeomFromUrdf", counting)
    model, env = RobotModel(), load_environment()
    CollisionChecker(model, env, BOARD)
    for k in range(4):
        active = env.default_active | ({"lid_open"} if k % 2 else {"cell_in_hand"})
        CollisionChecker(model, env, make_T(np.eye(3), [0.5, 0.01 * k, 0.04]), active=active)
    assert len(calls) == 1


def test_a_shape_switched_on_collides_and_one_switched_off_does_not(setup) -> None:
    model = setup[0]
    env = EnvironmentConfig(
        obstacles=[TABLE, dataclasses.replace(OBSTACLE, active=False)],
        attached=load_environment().attached,
    )
    q = model.home_q.copy()
    q[0] += 0.5  # the arm in the pillar's place (the goal refused above)
    assert CollisionChecker(model, env).colliding_pair(q) is None
    with_pillar = CollisionChecker(model, env, active={"table", "wrist_camera", "pillar"})
    assert "pillar" in with_pillar.colliding_pair(q)
    # a long part held in the hand at home reaches down to the table: only once attached
    down = model.home_q.copy()
    held = dataclasses.replace(
        env.shape("wrist_camera"),
        name="long_part",
        size=(0.02, 0.02, 0.60),
        pose=Pose(xyz=(0, 0, 0.30)),
        active=False,
    )
    env = dataclasses.replace(env, attached=[*env.attached, held])
    assert not CollisionChecker(model, env).in_collision(down)
    assert CollisionChecker(model, env, active=env.default_active | {"long_part"}).colliding_pair(
        down
    ) == ("long_part", "table")


def test_an_unknown_active_shape_is_refused_naming_it(setup) -> None:
    model = setup[0]
    with pytest.raises(UnknownShapeError, match=r"^unknown shape 'tabel' .*did you mean table\?"):
        CollisionChecker(model, load_environment(), BOARD, active={"tabel", "lid_open"})
