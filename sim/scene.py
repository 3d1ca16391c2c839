"""Assemble the whole scene in MjSpec: table, Panda with wrist camera, task board, lights."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
from numpy.typing import NDArray

from configs import config_path
from configs.schema import bounds, load
from control.robot_config import RobotConfig, load_robot_config
from control.transforms import pose_xyz_yaw
from sim.camera import CameraConfig, add_wrist_camera, load_camera_config
from sim.panda import EE_BODY, panda_spec
from sim.physics import apply_physics_options, set_contact_group
from sim.taskboard import TaskBoardConfig, add_taskboard, load_taskboard_config

Range = tuple[float, float]


def _ordered(name: str, r: Range) -> None:
    if r[0] > r[1]:
        raise ValueError(f"{name}: lower bound {r[0]} exceeds upper bound {r[1]}")


@dataclass(frozen=True)
class TableConfig:
    size: tuple[float, float, float] = field(metadata=bounds(lo=0.0, open_lo=True))
    center_xy: tuple[float, float] = (0.35, 0.0)
    friction: tuple[float, float, float] = field(
        default=(0.8, 0.005, 0.0001), metadata=bounds(lo=0.0)
    )


@dataclass(frozen=True)
class PlacementConfig:
    """The region the board's pose is drawn from (base frame)."""

    x: Range
    y: Range
    yaw_deg: Range = field(metadata=bounds(lo=-180.0, hi=180.0))

    def __post_init__(self) -> None:
        _ordered("x", self.x)
        _ordered("y", self.y)
        _ordered("yaw_deg", self.yaw_deg)


@dataclass(frozen=True)
class CellConfig:
    """configs/world.yaml."""

    table: TableConfig
    placement: PlacementConfig
    settle_time: float = field(default=0.3, metadata=bounds(lo=0.0))


@dataclass(frozen=True)
class WorldConfig:
    """Everything a World is built from; each part loaded from its configs/ file."""

    robot: RobotConfig
    camera: CameraConfig
    board: TaskBoardConfig
    cell: CellConfig


def load_world_config(config_dir: str | Path | None = None) -> WorldConfig:
    """Load robot.yaml, camera.yaml, taskboard.yaml and world.yaml (shipped, or from a dir)."""

    def path(name: str) -> Path:
        return Path(config_dir) / name if config_dir else config_path(name)

    return WorldConfig(
        robot=load_robot_config(path("robot.yaml")),
        camera=load_camera_config(path("camera.yaml")),
        board=load_taskboard_config(path("taskboard.yaml")),
        cell=load(CellConfig, path("world.yaml")),
    )


def sample_board_pose(
    rng: np.random.Generator, placement: PlacementConfig, top_height: float
) -> NDArray[np.float64]:
    """``base_T_board`` drawn uniformly from the placement region; the board on the table."""
    x = rng.uniform(*placement.x)
    y = rng.uniform(*placement.y)
    yaw = np.radians(rng.uniform(*placement.yaw_deg))
    return pose_xyz_yaw(x, y, top_height, yaw)


SceneExtras = Callable[[mujoco.MjSpec], None]


def build_scene_spec(
    cfg: WorldConfig,
    base_T_board: NDArray[np.float64] | None,
    extras: SceneExtras | None = None,
) -> mujoco.MjSpec:
    """The full scene; the robot base is the world frame (DESIGN.md: world = base).

    Args:
        base_T_board: where the board stands; ``None`` leaves it out (robot and table only).
        extras: adds more to the spec (test fixtures: obstacles, probes, calibration targets).
    """
    spec = panda_spec(cfg.robot)
    apply_physics_options(spec)
    spec.modelname = "rgc_taskboard_cell"
    _add_environment(spec, cfg.cell.table)
    add_wrist_camera(spec, cfg.camera, EE_BODY)
    if base_T_board is not None:
        add_taskboard(spec, cfg.board, base_T_board)
    if extras is not None:
        extras(spec)
    return spec


def _add_environment(spec: mujoco.MjSpec, table: TableConfig) -> None:
    spec.add_texture(
        name="sky",
        type=mujoco.mjtTexture.mjTEXTURE_SKYBOX,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
        rgb1=[0.55, 0.65, 0.75],
        rgb2=[0.1, 0.1, 0.12],
        width=256,
        height=256,
    )
    spec.add_texture(
        name="floor_tex",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.32, 0.33, 0.35],
        rgb2=[0.26, 0.27, 0.29],
        width=256,
        height=256,
    )
    floor_mat = spec.add_material(name="floor_mat", texrepeat=[6, 6], reflectance=0.05)
    floor_mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "floor_tex"
    table_mat = spec.add_material(
        name="table_mat", rgba=[0.55, 0.48, 0.40, 1.0], specular=0.05, shininess=0.1
    )
    spec.visual.headlight.ambient = [0.25, 0.25, 0.25]
    spec.visual.headlight.diffuse = [0.3, 0.3, 0.3]
    spec.visual.headlight.specular = [0.05, 0.05, 0.05]
    world = spec.worldbody
    world.add_light(
        name="key_light",
        pos=[0.5, -0.6, 2.0],
        dir=[-0.1, 0.3, -1.0],
        diffuse=[0.45, 0.45, 0.45],
        specular=[0.1, 0.1, 0.1],
        castshadow=True,
    )
    world.add_light(
        name="fill_light",
        pos=[0.2, 0.8, 1.6],
        dir=[0.1, -0.4, -1.0],
        diffuse=[0.2, 0.2, 0.2],
        specular=[0.0, 0.0, 0.0],
        castshadow=False,
    )
    floor = world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[3.0, 3.0, 0.05],
        pos=[0.0, 0.0, -0.75],
        material=floor_mat.name,
    )
    set_contact_group(floor, "static")
    sx, sy, sz = table.size
    top = world.add_geom(
        name="table",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[sx / 2, sy / 2, sz / 2],
        pos=[table.center_xy[0], table.center_xy[1], -sz / 2],
        friction=list(table.friction),
        material=table_mat.name,
    )
    set_contact_group(top, "static")
