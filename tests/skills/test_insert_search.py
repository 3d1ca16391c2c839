"""Insert's spiral search: on fakes, where its radius comes from (the tree, 3 sigma of the
board belief, the bound), when it starts (the part at rest on the surface), what it reports;
in physics, a plug brought 3 mm beside the target port is seated, and latched by the judge,
with the search, and is not without it."""

from __future__ import annotations

import numpy as np
import py_trees
import pytest
from py_trees.blackboard import Blackboard
from py_trees.common import Status

from configs.errors import ConfigError
from configs.schema import build
from control.ik import solve_ik
from control.pcac import Pcac
from sim.world import World
from skills.contact import REST_S, Insert, InsertParams, PullOut
from skills.context import SkillConfigs, SkillContext
from skills.gripper import Grasp, GripperMove
from skills.hooks import RunHooks
from skills.motion import MoveLinear, MoveToTaskPose
from skills.task_poses import base_T_task

from .fakes import RecordingObserver, make_cell, tick

Z = 2
#: the plug's pre-insertion pose misses the port by this, in the task frame (m)
MISS = (0.003, 0.0, 0.0)
#: the plug's search (measured on seed 0 at misses of 3 mm in four directions: in at
#: r 1.8-2.0 mm after 2.2-4.6 s); the insertion's 14 N would hold the plug by friction
PLUG_SEARCH = {
    "search": "spiral",
    "search_force": 3.0,
    "search_pitch": 0.0015,
    "search_speed": 0.005,
    "timeout_s": 15.0,
}


class FakeBelief:
    """A board belief whose lateral 1-sigma is the same everywhere; records where it was asked."""

    def __init__(self, sigma: float) -> None:
        self.sigma = sigma
        self.asked: list[np.ndarray] = []

    def lateral_sigma(self, base_point: np.ndarray) -> float:
        self.asked.append(np.array(base_point))
        return self.sigma


def _insert(cell, **params) -> Insert:
    node = Insert("insert", cell.ctx, **params)
    node.setup_ports({"board_belief": "/board_belief", "insert_pose": "/insert_pose"})
    return node


def _pressing(robot) -> None:
    """A ``motion`` script: the arm stays put and the observer reads a contact of 3 N."""
    c = robot.controller
    if isinstance(c, Pcac):
        c.applied_wrench[Z] = 3.0


def _at_depth(cell, model, configs, node, depth: float) -> None:
    T = node.T0.copy()
    T[:3, 3] += depth * T[:3, 2]
    cell.robot.arrive(solve_ik(model, T, cell.robot.q, configs.motion.ik).q)


def _searching(cell, node) -> str:
    """Tick until the search starts; its event line."""
    cell.robot.motion = _pressing
    for _ in range(60):
        tick(node, cell.robot, max_ticks=1)
        started = [t for t in cell.observer.texts if t.startswith("search: rested")]
        if started:
            return started[0]
    raise AssertionError(f"no search started: {cell.observer.texts}")


@pytest.mark.parametrize(
    ("sigma", "params", "radius", "source"),
    [
        (0.0008, {}, "2.4", "3 sigma of the board belief, sigma 0.80 mm"),
        (0.01, {}, "4.0", "3 sigma of the board belief, sigma 10.00 mm"),  # clipped
        (0.0001, {"search_radius_min": 0.0015}, "1.5", "3 sigma of the board belief"),
        (None, {}, "4.0", "search_radius_max: no board belief"),
        (0.0008, {"search_radius": 0.002}, "2.0", "search_radius"),  # the tree's wins
        # the grip's sigma adds in quadrature: 3 sqrt(0.3^2 + 0.4^2) = 1.5 mm
        (
            0.0003,
            {"grip_sigma": 0.0004},
            "1.5",
            "3 sigma of the board belief, sigma 0.30 mm, and of the grip, 0.40 mm",
        ),
        (0.01, {"grip_sigma": 0.0004}, "4.0", "3 sigma of the board belief"),  # still clipped
        (None, {"grip_sigma": 0.0004}, "4.0", "search_radius_max: no board belief"),
    ],
)
def test_the_spiral_radius_is_the_trees_or_3_sigma_of_the_belief(
    model, configs, sigma, params, radius, source
) -> None:
    cell = make_cell(model, configs)
    belief = None if sigma is None else FakeBelief(sigma)
    if belief is not None:
        Blackboard.set("/board_belief", belief)
    node = _insert(cell, search="spiral", search_force=3.0, timeout_s=40.0, **params)
    text = _searching(cell, node)
    assert f"spiral to r {radius} mm ({source}" in text
    assert cell.robot.controller.following
    if belief is not None and "search_radius" not in params:
        np.testing.assert_allclose(belief.asked[0], node.T0[:3, 3])  # the hand at start


def test_the_search_starts_once_the_part_rests_with_the_lighter_push(model, configs) -> None:
    """The fake arm stands still under its push, as on a surface: the spiral starts once the
    depth has stayed put for REST_S with the contact force on."""
    cell = make_cell(model, configs)
    node = _insert(cell, pcac="insert_plug", search="spiral", search_force=3.0, timeout_s=30.0)
    node.tick_once()
    pcac = cell.robot.controller
    assert pcac.desired_force[Z] == 3.0  # the task's 14 N only once the part is in
    assert not pcac.following
    text = _searching(cell, node)
    assert text.startswith("search: rested at 0.0 mm with 3.0 N; spiral to r 4.0 mm")
    (t_rest,) = [t for t, _, x in cell.observer.of("event") if x == text]
    assert t_rest - cell.ctx.records["insert"].t_start >= REST_S
    assert pcac.following


def test_an_approach_force_pushes_on_the_way_down_and_the_search_force_in_the_spiral(
    model, configs
) -> None:
    """The key's way down at 6 N (a light push left the arm held by its joints' friction in
    the air), its spiral at 3 N once it rests on the surface."""
    cell = make_cell(model, configs)
    node = _insert(cell, search="spiral", search_force=3.0, approach_force=6.0, timeout_s=40.0)
    node.tick_once()
    pcac = cell.robot.controller
    assert pcac.desired_force[Z] == 6.0
    text = _searching(cell, node)
    assert text.startswith("search: rested at 0.0 mm with 3.0 N; spiral to r")
    assert pcac.following
    assert pcac.desired_force[Z] == 3.0


def test_a_drop_ends_the_search_and_the_task_force_pushes_home(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _insert(
        cell, pcac="insert_plug", z_lim=0.01, search="spiral", search_force=3.0, timeout_s=30.0
    )
    _searching(cell, node)
    pcac = cell.robot.controller
    tick(node, cell.robot, max_ticks=50)  # 0.5 s along the spiral
    _at_depth(cell, model, configs, node, 0.002)  # 2 mm below the rest: past the 1.5 mm drop
    assert tick(node, cell.robot, max_ticks=1) == Status.RUNNING
    (found,) = [t for t in cell.observer.texts if t.startswith("search: in at r")]
    assert found.startswith("search: in at r 0.0 mm after 0.5 s (the spiral at r ")
    assert not pcac.following
    assert pcac.desired_force[Z] == configs.pcac["insert_plug"].force[Z]
    _at_depth(cell, model, configs, node, 0.0105)
    assert tick(node, cell.robot, max_ticks=1) == Status.SUCCESS
    assert cell.ctx.records["insert"].message == "inserted 10.5 mm, found at r 0.0 mm"
    np.testing.assert_allclose(Blackboard.get("/insert_pose"), model.fk(cell.robot.q))


def test_a_rest_shallower_than_rest_from_is_the_part_in_the_air(model, configs) -> None:
    """Held still by friction while the push builds up, 0.5 mm down: no search; rested again
    3 mm down (past rest_from), the search starts there."""
    cell = make_cell(model, configs)
    node = _insert(cell, search="spiral", search_force=3.0, rest_from=0.002, timeout_s=40.0)
    node.tick_once()
    _at_depth(cell, model, configs, node, 0.0005)
    cell.robot.motion = _pressing
    tick(node, cell.robot, max_ticks=60)  # 0.6 s still, 4 REST_S
    assert not [t for t in cell.observer.texts if t.startswith("search:")]
    assert not cell.robot.controller.following
    _at_depth(cell, model, configs, node, 0.003)
    text = _searching(cell, node)
    assert text.startswith("search: rested at 3.0 mm with 3.0 N; spiral to r")


def test_a_part_deeper_than_in_from_without_a_rest_is_in(model, configs) -> None:
    """Slid straight in under the light push, never resting: 11 mm down it is still the
    approach, 12.5 mm down (past in_from) the task's force pushes it home, no spiral."""
    cell = make_cell(model, configs)
    node = _insert(
        cell,
        pcac="insert_battery",
        z_lim=0.026,
        search="spiral",
        search_force=3.0,
        rest_from=0.002,
        in_from=0.012,
        timeout_s=40.0,
    )
    node.tick_once()
    pcac = cell.robot.controller
    _at_depth(cell, model, configs, node, 0.011)
    tick(node, cell.robot, max_ticks=1)
    assert pcac.desired_force[Z] == 3.0
    _at_depth(cell, model, configs, node, 0.0125)
    assert tick(node, cell.robot, max_ticks=1) == Status.RUNNING
    (text,) = [t for t in cell.observer.texts if t.startswith("in at")]
    assert text == "in at 12.5 mm without a rest (in_from 12.0 mm, r 0.0 mm): pushing with 8 N"
    assert pcac.desired_force[Z] == configs.pcac["insert_battery"].force[Z] == 8.0
    cell.robot.motion = _pressing
    tick(node, cell.robot, max_ticks=60)  # still, pressing: no rest, no spiral now
    assert not pcac.following
    assert not [t for t in cell.observer.texts if t.startswith("search:")]
    _at_depth(cell, model, configs, node, 0.0265)
    assert tick(node, cell.robot, max_ticks=1) == Status.SUCCESS
    assert cell.ctx.records["insert"].message == "inserted 26.5 mm, found at r 0.0 mm"


def test_press_s_pushes_with_the_task_force_before_the_spiral(model, configs) -> None:
    """At rest, 0.3 s with the task's 14 N first; a part that does not go in gets the spiral
    with the light push."""
    cell = make_cell(model, configs)
    node = _insert(
        cell, pcac="insert_plug", search="spiral", search_force=3.0, press_s=0.3, timeout_s=40.0
    )
    text = _searching(cell, node)
    assert text == "search: rested at 0.0 mm with 3.0 N; pressing with 14 N for 0.3 s"
    pcac = cell.robot.controller
    assert pcac.desired_force[Z] == 14.0
    assert not pcac.following
    tick(node, cell.robot, max_ticks=35)
    assert pcac.following  # stayed put: on the surface
    assert pcac.desired_force[Z] == 3.0
    assert [t for t in cell.observer.texts if t.startswith("search: spiral to r")]


def test_a_part_that_goes_in_under_the_press_needs_no_spiral(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _insert(
        cell,
        pcac="insert_plug",
        z_lim=0.01,
        search="spiral",
        search_force=3.0,
        press_s=0.3,
        timeout_s=40.0,
    )
    _searching(cell, node)
    tick(node, cell.robot, max_ticks=10)
    _at_depth(cell, model, configs, node, 0.002)  # past the 1.5 mm drop, within the press
    tick(node, cell.robot, max_ticks=1)
    assert "search: in at r 0.0 mm while pressing" in cell.observer.texts
    pcac = cell.robot.controller
    tick(node, cell.robot, max_ticks=40)  # past the press's end: no spiral now
    assert not pcac.following
    assert pcac.desired_force[Z] == 14.0
    _at_depth(cell, model, configs, node, 0.0105)
    assert tick(node, cell.robot, max_ticks=1) == Status.SUCCESS


@pytest.mark.parametrize(("rest", "seated"), [(0.0155, True), (0.0145, False)])
def test_a_deep_rest_the_press_leaves_there_is_seated(model, configs, rest, seated) -> None:
    """At rest 15.5 mm down (past seated_from), the 0.3 s press takes it no deeper: seated,
    success short of z_lim, no spiral; 14.5 mm down, the spiral starts as before."""
    cell = make_cell(model, configs)
    node = _insert(
        cell,
        pcac="insert_plug",
        z_lim=0.018,
        search="spiral",
        search_force=3.0,
        rest_from=0.0015,
        press_s=0.3,
        seated_from=0.015,
        timeout_s=40.0,
    )
    node.tick_once()
    _at_depth(cell, model, configs, node, rest)
    text = _searching(cell, node)
    assert text.startswith(f"search: rested at {rest * 1e3:.1f} mm with 3.0 N; pressing with 14")
    status = tick(node, cell.robot, max_ticks=40)  # past the press's end
    if seated:
        assert status == Status.SUCCESS
        assert cell.ctx.records["insert"].message == (
            "seated at 15.5 mm, short of z_lim 18.0 mm: 14 N for 0.3 s took it 0.0 mm deeper"
        )
        np.testing.assert_allclose(Blackboard.get("/insert_pose"), model.fk(cell.robot.q))
    else:
        assert status == Status.RUNNING
        assert cell.robot.controller.following
        assert [t for t in cell.observer.texts if t.startswith("search: spiral to r")]


def test_a_search_that_finds_nothing_fails_naming_the_radius(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _insert(
        cell,
        search="spiral",
        search_force=3.0,
        search_radius=0.001,
        search_pitch=0.0005,
        t_lim=1.0,
        timeout_s=5.0,
    )
    _searching(cell, node)
    assert tick(node, cell.robot, max_ticks=200) == Status.FAILURE
    # the spiral takes ~pi R^2 / (pitch v) = 1.26 s, and the hand 0.3 s more to catch up
    assert cell.ctx.records["insert"].message == (
        "not found by a spiral search to r 1.0 mm (search_radius) in 1.6 s: 0.0 of 10.0 mm"
    )


def test_searching_time_does_not_count_towards_t_lim(model, configs) -> None:
    """t_lim 0.5 s: the search alone takes longer, and the skill still fails only when the
    spiral has run out."""
    cell = make_cell(model, configs)
    node = _insert(
        cell, search="spiral", search_force=3.0, search_radius=0.0015, t_lim=0.5, timeout_s=5.0
    )
    _searching(cell, node)
    assert tick(node, cell.robot, max_ticks=500) == Status.FAILURE
    rec = cell.ctx.records["insert"]
    assert rec.message.startswith("not found by a spiral search to r 1.5 mm")
    assert rec.t_end - rec.t_start > 3.0  # the 2.8 s spiral and its 0.3 s, past t_lim


def test_search_params_that_leave_no_time_for_the_spiral_are_refused() -> None:
    with pytest.raises(ConfigError, match=r"timeout_s \(10 s\) leaves no room for the search"):
        build(InsertParams, {"search": "spiral"}, "tree.yaml", "insert")
    with pytest.raises(ValueError, match="search_radius_min"):
        InsertParams(search_radius_min=0.005, search_radius_max=0.004)
    with pytest.raises(ValueError, match=r"in_from \(0.001 m\) must lie between rest_from"):
        InsertParams(search="spiral", timeout_s=40.0, rest_from=0.002, in_from=0.001)
    with pytest.raises(ValueError, match="and z_lim"):
        InsertParams(search="spiral", timeout_s=40.0, z_lim=0.01, in_from=0.012)
    with pytest.raises(ValueError, match="in_from needs search: spiral"):
        InsertParams(z_lim=0.018, in_from=0.012)
    with pytest.raises(ValueError, match="seated_from needs search: spiral"):
        InsertParams(z_lim=0.018, press_s=0.3, seated_from=0.015)
    with pytest.raises(ValueError, match="seated_from needs press_s"):
        InsertParams(search="spiral", timeout_s=40.0, z_lim=0.018, seated_from=0.015)
    with pytest.raises(ValueError, match=r"seated_from \(0.02 m\) must lie between"):
        InsertParams(search="spiral", timeout_s=40.0, z_lim=0.018, press_s=0.3, seated_from=0.02)
    InsertParams(search="spiral", timeout_s=40.0)  # room for 6 s plus a 20 s spiral
    problem = Insert.check(InsertParams(pcac="insert_plug", search_force=3.0), SkillConfigs.load())
    assert problem is None


# -- in physics ------------------------------------------------------------------------------


def _run(world: World, root: py_trees.behaviour.Behaviour, limit_s: float) -> Status:
    for _ in range(round(limit_s / 0.01)):
        world.robot.step(0.01)
        root.tick_once()
        if root.status != Status.RUNNING:
            break
    return root.status


def _sequence(*nodes) -> py_trees.composites.Sequence:
    for n in nodes:
        n.setup_ports({p: "/" + p for p in {**n.INPUT_PORTS, **n.OUTPUT_PORTS}})
    return py_trees.composites.Sequence("seq", memory=True, children=list(nodes))


def test_a_plug_3_mm_beside_the_port_is_seated_by_the_spiral_and_not_without() -> None:
    """From one snapshot of the hand at the pre-insertion pose 3 mm off: today's insertion
    ends on the board's top face; the search finds the port (~7 s of robot time, ~10 s of
    wall time here) and the judge latches the plug."""
    world = World(seed=0)
    blue = world.model.body("button_blue_cap").id
    world.data.xfrc_applied[blue, 2] = -10.0  # start the trial (the board's firmware)
    world.robot.step(0.3)
    world.data.xfrc_applied[blue, 2] = 0.0
    assert world.judge.started
    observer = RecordingObserver()
    ctx = SkillContext(
        robot=world.robot,
        gripper=world.gripper,
        camera=world.camera,
        hooks=RunHooks([observer]),
    )
    # the test knows the board's true pose; the skills get it as a tree would from vision,
    # and the pre-insertion pose misses the port by MISS
    Blackboard.set("/board_pose", world.truth.base_T_board)
    Blackboard.set("/board_belief", FakeBelief(0.0012))  # 3 sigma: a 3.6 mm spiral
    take = _sequence(
        GripperMove("open", ctx, width=0.03),
        MoveToTaskPose(
            "over plug", ctx, task="plug_start", height=0.06, symmetric=True, nearest="home"
        ),
        MoveLinear("down to plug", ctx, axis="z", frame="board", distance=-0.06),
        Grasp("grasp plug", ctx, width=0.012, force=60.0, eps=0.002),
        PullOut("pull plug", ctx, distance=0.02),
        MoveLinear("lift plug", ctx, axis="z", frame="board", distance=0.04),
        MoveToTaskPose(
            "pre-insertion",
            ctx,
            task="plug_target",
            height=0.019,
            planned=False,
            symmetric=True,
            shift=MISS,
        ),
    )
    assert _run(world, take, 20.0) == Status.SUCCESS
    before = world.snapshot()

    plain = Insert("insert", ctx, pcac="insert_plug", z_lim=0.0165, t_lim=3.0)
    assert _run(world, _sequence(plain), 5.0) == Status.FAILURE
    assert ctx.records["insert"].message.startswith("not inserted after 3 s: ")
    assert not world.truth.switches().plug_in_target

    world.restore(before)  # the brakes on: the pre-insertion pose's hold back first
    again = MoveToTaskPose(
        "pre-insertion again",
        ctx,
        task="plug_target",
        height=0.019,
        planned=False,
        symmetric=True,
        shift=MISS,
    )
    assert _run(world, _sequence(again), 5.0) == Status.SUCCESS
    search = Insert(
        "insert with search", ctx, pcac="insert_plug", z_lim=0.0165, t_lim=3.0, **PLUG_SEARCH
    )
    assert _run(world, _sequence(search, GripperMove("release", ctx, width=0.03)), 16.0) == (
        Status.SUCCESS
    )
    world.robot.step(0.3)
    assert world.truth.switches().plug_in_target
    assert world.judge.report(world.time)["events"]["plug"] is not None
    message = ctx.records["insert with search"].message
    assert message.startswith("inserted ") and ", found at r " in message
    r_mm = float(message.split("found at r ")[1].split()[0])
    assert 1.0 <= r_mm <= 3.5  # the port's mouth and the plug's nose take in the rest
    texts = [
        t
        for who, t in ((c[2], c[3]) for c in observer.calls if c[0] == "event")
        if who == "insert with search"
    ]
    assert any(t.startswith("search: rested") and "spiral to r 3.6 mm (3 sigma" in t for t in texts)
    assert any(t.startswith(f"search: in at r {r_mm:.1f} mm after ") for t in texts)
    # where it went in: over the port as it really is, not where the hand was sent
    base_T_port = base_T_task(world.truth.base_T_board, ctx.task_poses.tb_T("plug_target"))
    inserted = Blackboard.get("/insert_pose")
    lateral = base_T_port[:3, :3].T @ (inserted[:3, 3] - base_T_port[:3, 3])
    assert np.hypot(lateral[0], lateral[1]) < 0.001
