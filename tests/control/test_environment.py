"""The environment model (configs/environment.yaml): named, switchable shapes; bad flags and
unknown names are refused with messages that name the place or the shape; the open lid's
keep-out volume holds the simulated lid."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from configs.errors import ConfigError
from control.environment import (
    EnvironmentConfig,
    ShapeConfig,
    UnknownShapeError,
    attached_shapes,
    load_environment,
    obstacle_poses,
)
from control.pose import Pose
from control.transforms import make_T, rot_z
from sim.world import World

#: the shapes there when a run starts: as before the world state existed, and the closed lid's
#: tab (issue 15)
STARTING = {
    "table",
    "board_housing",
    "battery_box",
    "lid_tab",
    "key_in_holder",
    "plug_start",
    "wrist_camera",
}
#: what the tasks put there, off at the start
SWITCHED_ON_BY_TREES = {
    "lid_open",
    "key_in_lock",
    "plug_target",
    "cell_in_storage_1",
    "cell_in_storage_2",
    "key_in_hand",
    "plug_in_hand",
    "cell_in_hand",
}


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "environment.yaml"
    path.write_text(text)
    return path


def test_the_shipped_file_starts_with_the_fixed_shapes_and_the_task_shapes_off() -> None:
    env = load_environment()
    assert env.default_active == STARTING
    assert set(env.names) == STARTING | SWITCHED_ON_BY_TREES
    held = {"key_in_hand", "plug_in_hand", "cell_in_hand"}
    assert {s.name for s in env.attached} == {"wrist_camera", *held}
    assert all(s.link == "panda_hand_tcp" for s in env.attached)


def test_an_active_flag_that_is_not_a_boolean_is_refused_naming_its_place(tmp_path) -> None:
    path = _write(
        tmp_path,
        "obstacles:\n"
        "  - {name: a, type: sphere, size: [0.1]}\n"
        "  - {name: b, type: sphere, size: [0.1], active: 'no'}\n",
    )
    with pytest.raises(ConfigError) as err:
        load_environment(path)
    assert str(err.value) == f"{path}: obstacles[1].active: expected true or false, got 'no'"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "obstacles:\n  - {name: a, type: sphere, size: [0.1]}\n"
            "attached:\n  - {name: a, type: sphere, link: panda_hand_tcp, size: [0.1]}\n",
            "shape names must be unique, repeated: ['a']",
        ),
        (
            "attached:\n  - {name: held, type: sphere, size: [0.1]}\n",
            "attached shape held needs a link",
        ),
        (
            "attached:\n  - {name: held, type: sphere, link: panda_hand_tcp, frame: board, "
            "size: [0.1]}\n",
            "attached shape held has frame 'board'",
        ),
        (
            "obstacles:\n  - {name: post, type: sphere, link: panda_hand_tcp, size: [0.1]}\n",
            "obstacle post has a link ('panda_hand_tcp')",
        ),
        ("obstacles:\n  - {name: ' ', type: sphere, size: [0.1]}\n", "a shape needs a name"),
    ],
)
def test_an_inconsistent_shape_is_refused_when_loaded(tmp_path, text: str, message: str) -> None:
    with pytest.raises(ConfigError, match=re.escape(message)):
        load_environment(_write(tmp_path, text))


def test_an_unknown_shape_name_is_refused_in_one_line_with_the_closest_and_the_known() -> None:
    env = load_environment()
    assert env.unknown_shape("lid_open") is None
    problem = env.unknown_shape("lid_opne")
    assert problem is not None and "\n" not in problem
    assert problem.startswith(
        "unknown shape 'lid_opne' in configs/environment.yaml; did you mean lid_open?"
    )
    for name in env.names:
        assert name in problem
    with pytest.raises(UnknownShapeError) as err:
        obstacle_poses(env, np.eye(4), {"table", "lid_opne"})
    assert err.value.name == "lid_opne" and str(err.value) == problem
    with pytest.raises(UnknownShapeError, match="unknown shape 'gripper_cam'"):
        env.shape("gripper_cam")


def test_obstacle_poses_and_attached_shapes_follow_the_active_set() -> None:
    env = load_environment()
    board = make_T(rot_z(0.3), [0.5, 0.0, 0.04])
    default = [s.name for s, _ in obstacle_poses(env, board)]
    assert default == [
        "table",
        "board_housing",
        "battery_box",
        "lid_tab",
        "key_in_holder",
        "plug_start",
    ]
    assert [s.name for s in attached_shapes(env)] == ["wrist_camera"]
    # the batteries tree: the open lid replaces its closed tab
    now = env.default_active - {"plug_start", "lid_tab"} | {
        "lid_open",
        "plug_target",
        "cell_in_hand",
    }
    poses = {s.name: T for s, T in obstacle_poses(env, board, now)}
    assert list(poses) == [
        "table",
        "board_housing",
        "battery_box",
        "key_in_holder",
        "lid_open",
        "plug_target",
    ]
    np.testing.assert_allclose(poses["lid_open"], board @ env.shape("lid_open").pose.T)
    assert [s.name for s in attached_shapes(env, now)] == ["wrist_camera", "cell_in_hand"]
    # without a board pose, only the base's shapes
    assert [s.name for s, _ in obstacle_poses(env, None, now)] == ["table"]


def test_a_shape_is_active_by_default() -> None:
    shape = ShapeConfig(name="post", type="box", size=(0.1, 0.1, 0.1), pose=Pose(xyz=(0, 0, 0)))
    assert shape.active
    env = EnvironmentConfig(obstacles=[shape])
    assert env.default_active == {"post"}


def _lid_corners_in_box(world: World, angle_deg: float, box: ShapeConfig) -> float:
    """The largest distance (m) by which a corner of the simulated lid's plate, latch slider,
    tab and nose lies outside ``box`` (negative: all inside) with the lid at ``angle_deg``."""
    m, d = world.model, world.data
    d.qpos[m.joint("battery_lid").qposadr[0]] = np.radians(angle_deg)
    mujoco.mj_forward(m, d)
    box_T_base = np.linalg.inv(world.base_T_board @ box.pose.T)
    worst = -np.inf
    for name in ("battery_lid_plate", "battery_lid_slider", "battery_lid_tab", "battery_lid_nose"):
        g = m.geom(name)
        R, p, half = d.geom_xmat[g.id].reshape(3, 3), d.geom_xpos[g.id], m.geom_size[g.id]
        for signs in itertools.product((-1.0, 1.0), repeat=3):
            corner = box_T_base @ np.r_[p + R @ (half * np.array(signs)), 1.0]
            worst = max(worst, float(np.max(np.abs(corner[:3]) - np.array(box.size) / 2)))
    return worst


@pytest.mark.parametrize("angle_deg", [108.0, 110.0, 112.0])
def test_the_open_lid_keep_out_holds_the_simulated_lid_from_108_to_112_deg(angle_deg) -> None:
    # 108 deg: the end of the tree's arc; 110 deg: the lid's stop, where it rests once let go
    world = World(seed=0)
    box = load_environment().shape("lid_open")
    assert _lid_corners_in_box(world, angle_deg, box) < 0.0
    # closed, the lid is not in it (battery_box holds it)
    assert _lid_corners_in_box(world, 0.0, box) > 0.02
