"""UpdateWorld and the world state on fakes: a shape switched on is in the planner's way from
then on, the planner cache tells world states apart, unknown shape names are refused when a
tree is loaded (one line, naming the shape) and when the skill starts; with the open lid in
the world, the approaches that the tree plans past it still find their goals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from py_trees.blackboard import Blackboard
from py_trees.common import Status

from configs.errors import ConfigError
from configs.schema import build
from control.environment import EnvironmentConfig
from control.ik import solve_ik
from control.transforms import make_T, rot_x, rot_z
from skills.context import SkillConfigs
from skills.motion import MoveToTaskPose
from skills.world_model import UpdateWorld, UpdateWorldParams
from trees.spec import parse_tree_file

from .fakes import follow_joint_trajectory, make_cell, tick

#: base_T_board: where the board lies, yawed 20 deg, its top face 4 cm above the table
BOARD = make_T(rot_z(np.radians(20.0)), [0.50, 0.05, 0.04])
#: the hinge of the battery lid (board frame) and the lid's angle once open
HINGE = np.array([0.040, 0.0, 0.0255])
OPEN_DEG = 110.0


def _update(cell, name: str = "world", **params) -> Status:
    node = UpdateWorld(name, cell.ctx, **params)
    return tick(node, cell.robot, max_ticks=3)


def _hand_in_the_open_lid(model, cell) -> np.ndarray:
    """An arm configuration whose fingers close on the open lid near its front edge, looking
    down (the lid's tab grip): the lid's frame point 65 mm from the hinge, 9 mm out of its
    top face."""
    board_T_lid = make_T(rot_x(-np.radians(OPEN_DEG)), HINGE)
    p = (BOARD @ board_T_lid @ np.array([0.0, -0.065, 0.009, 1.0]))[:3]
    goal = make_T(BOARD[:3, :3] @ rot_z(-np.pi / 2) @ rot_x(np.pi), p)
    rng = np.random.default_rng(0)
    q = solve_ik(model, goal, model.home_q, cell.ctx.motion.ik, rng=rng).q
    assert np.linalg.norm(model.fk(q)[:3, 3] - p) < 1e-4
    return q


def test_a_hand_in_the_open_lid_collides_only_once_update_world_added_it(model, configs) -> None:
    cell = make_cell(model, configs)
    q = _hand_in_the_open_lid(model, cell)
    closed = cell.ctx.planner(BOARD)
    assert closed.checker.colliding_pair(q, 0.03) is None

    assert _update(cell, "lid is open", add=("lid_open",)) == Status.SUCCESS
    assert "lid_open" in cell.ctx.world
    pair = cell.ctx.planner(BOARD).checker.colliding_pair(q, 0.03)
    assert pair is not None and pair[1] == "lid_open"
    assert pair[0].startswith(("panda_leftfinger", "panda_rightfinger", "panda_hand"))
    rec = cell.ctx.records["lid is open"]
    assert rec.message == "world: added lid_open"
    assert cell.observer.texts == ["start (attempt 1)", "SUCCESS world: added lid_open"]
    # it took no robot time beyond its one tick
    assert rec.t_end == rec.t_start

    # taken away again (the lid closed): the same configuration is free, by the first planner
    assert _update(cell, "lid is closed", remove=("lid_open",)) == Status.SUCCESS
    assert cell.ctx.planner(BOARD) is closed
    assert cell.ctx.records["lid is closed"].message == "world: removed lid_open"


def test_the_planner_cache_tells_board_poses_and_world_states_apart(model, configs) -> None:
    cell = make_cell(model, configs)
    ctx = cell.ctx
    start = ctx.planner(BOARD)
    assert ctx.planner(BOARD.copy()) is start
    moved = make_T(BOARD[:3, :3], BOARD[:3, 3] + [0.002, 0.0, 0.0])
    assert ctx.planner(moved) is not start
    assert start.checker.active == configs.environment.default_active

    assert _update(cell, "plug moved", add=("plug_target",), remove=("plug_start",)) == (
        Status.SUCCESS
    )
    moved_plug = ctx.planner(BOARD)
    assert moved_plug is not start
    assert moved_plug.checker.active == (ctx.environment.default_active - {"plug_start"}) | {
        "plug_target"
    }
    names = {
        moved_plug.checker.geom_model.geometryObjects[i].name
        for i in moved_plug.checker.obstacle_ids
    }
    assert "plug_target" in names and "plug_start" not in names
    assert ctx.planner(BOARD) is moved_plug
    # the same state reached again finds the same planner
    ctx.update_world(add=["plug_start"], remove=["plug_target"])
    assert ctx.planner(BOARD) is start


def test_attaching_a_part_to_the_hand_adds_it_to_the_robot(model, configs) -> None:
    cell = make_cell(model, configs)
    assert _update(cell, "cell in hand", add=("cell_in_hand",)) == Status.SUCCESS
    checker = cell.ctx.planner(BOARD).checker
    held = [g for g in checker.geom_model.geometryObjects if g.name == "cell_in_hand"]
    assert len(held) == 1 and held[0].parentJoint == 7  # the hand's joint
    assert _update(cell, "cell stored", add=("cell_in_storage_1",), remove=("cell_in_hand",)) == (
        Status.SUCCESS
    )
    names = [g.name for g in cell.ctx.planner(BOARD).checker.geom_model.geometryObjects]
    assert "cell_in_hand" not in names and "cell_in_storage_1" in names
    assert cell.ctx.records["cell stored"].message == (
        "world: added cell_in_storage_1; removed cell_in_hand"
    )


def test_a_shape_already_there_is_no_change(model, configs) -> None:
    cell = make_cell(model, configs)
    assert _update(cell, add=("battery_box",), remove=("lid_open",)) == Status.SUCCESS
    assert cell.ctx.world == configs.environment.default_active
    assert (
        cell.ctx.records["world"].message
        == "world unchanged (battery_box already there, lid_open already gone)"
    )


def test_check_refuses_an_unknown_shape_in_one_line_naming_it() -> None:
    configs = SkillConfigs.load()
    assert UpdateWorld.check(UpdateWorldParams(add=("lid_open",)), configs) is None
    key, problem = UpdateWorld.check(
        UpdateWorldParams(add=("lid_open",), remove=("plug_strat",)), configs
    )
    assert key == "remove" and "\n" not in problem
    assert problem.startswith(
        "unknown shape 'plug_strat' in configs/environment.yaml; did you mean plug_start"
    )


def test_a_tree_naming_an_unknown_shape_is_refused_when_loaded(tmp_path: Path) -> None:
    line = "          - UpdateWorld: {name: lid, params: {add: [lid_opne]}}"
    text = (
        "main: t\ntrees:\n  t:\n    root:\n      sequence:\n        children:\n"
        f"          - GripperMove: {{}}\n{line}\n"
    )
    path = tmp_path / "lid.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as err:
        parse_tree_file(path)
    message = str(err.value)
    assert "\n" not in message
    assert message.startswith(f"{path}:8:")
    assert "UpdateWorld: add: unknown shape 'lid_opne'" in message
    assert "did you mean lid_open?" in message
    path.write_text(text.replace("lid_opne", "lid_open"))
    parse_tree_file(path)


def test_a_shape_both_added_and_removed_is_refused() -> None:
    with pytest.raises(ConfigError, match="remove: lid_open is also in add"):
        build(UpdateWorldParams, {"add": ["lid_open"], "remove": ["lid_open"]}, "skill w")


def test_a_shape_the_run_s_environment_lacks_fails_the_skill_with_the_name(model, configs) -> None:
    cell = make_cell(model, configs)
    cell.ctx.environment = EnvironmentConfig(obstacles=list(configs.environment.obstacles[:2]))
    assert _update(cell, add=("lid_open",)) == Status.FAILURE
    message = cell.ctx.records["world"].message
    assert message.startswith("precondition: unknown shape 'lid_open' in configs/environment.yaml")


@pytest.mark.parametrize(
    ("task", "height", "width"),
    [("battery_1", 0.08, 0.024), ("battery_2", 0.08, 0.024), ("button_red", 0.05, 0.0)],
)
def test_with_the_lid_open_the_approaches_past_it_reach_their_goals_clear_of_it(
    model, configs, task: str, height: float, width: float
) -> None:
    # as the trees approach them once the lid is open (the fingers as the trees open them)
    cell = make_cell(model, configs)
    cell.robot.gripper_width = width
    cell.ctx.update_world(add=["lid_open"])
    node = MoveToTaskPose("approach", cell.ctx, task=task, height=height, symmetric=True)
    node.setup_ports({"board_pose": "/board_pose", "offset": "/offset"})
    Blackboard.set("/board_pose", np.array(BOARD))
    cell.robot.motion = follow_joint_trajectory
    assert tick(node, cell.robot, max_ticks=1500) == Status.SUCCESS
    checker = cell.ctx.planner(BOARD).checker
    assert "lid_open" in checker.active
    jtc = cell.observer.controllers[0]
    assert not any(checker.in_collision(q, width) for q in jtc.trajectory.q[::10])
