"""Training views for a learned Board Detector: a randomized cell, one wrist-camera frame, and
where the board's keypoints truly are in it.

Each view is the cell of its own seed, built as a bench run builds it (the fault profile's
camera unit with its lens, intrinsics and noise, the board's print, the board's mount), with
the board drawn from a wider region than the placement region, lights of random strength and
direction, and the hand at the detector's overhead pose jittered in position and attitude.
The arm is POSED there (joint positions set, nothing stepped): this is a still picture for a
data set, never a motion of a run. The labels are the simulator's truth, the true hand pose,
the true camera mount and the unit's true lens, which is what a supervised data set needs and
what no skill or run ever reads.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import mujoco
import numpy as np
from numpy.typing import NDArray

from control.ik import IkError, solve_ik
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.transforms import rot_x, rot_y, rot_z
from perception.interfaces import RgbdFrame
from sim.faults import Faults
from sim.panda import EE_BODY
from sim.scene import PlacementConfig, load_world_config
from sim.world import World

Arr = NDArray[np.float64]


@dataclass(frozen=True)
class ViewRandomization:
    """How the views vary (uniform draws in these ranges).

    Attributes:
        placement: where the board's top-face centre (base frame, m) and yaw (deg) are drawn
            from: wider than configs/world.yaml's region, so that the network has seen boards
            at and past its edges.
        view_xyz_m: half range of the hand's offset from the overhead pose, per base axis, m.
        view_deg: half range of the hand's rotation about each of its axes, deg.
        light_gain: range of the factor on every light's diffuse colour.
        light_tilt_deg: half range of the key light's direction change about base x and y.
    """

    placement: PlacementConfig = field(
        default_factory=lambda: PlacementConfig(
            x=(0.37, 0.63), y=(-0.23, 0.23), yaw_deg=(-55.0, 55.0)
        )
    )
    view_xyz_m: tuple[float, float, float] = (0.03, 0.03, 0.05)
    view_deg: float = 5.0
    light_gain: tuple[float, float] = (0.55, 1.5)
    light_tilt_deg: float = 25.0


@dataclass(frozen=True)
class KeypointView:
    """One frame and its labels.

    Attributes:
        frame: the RGB-D frame as the camera delivers it (lens, noise).
        keypoints_px: where each board keypoint appears in the colour image (K, 2), px.
        visible: whether each keypoint is inside the image and in front of the camera.
        base_T_board: the board's true pose (for evaluation only).
    """

    frame: RgbdFrame
    keypoints_px: Arr
    visible: NDArray[np.bool_]
    base_T_board: Arr


def pose_arm(world: World, q: Arr) -> None:
    """Put ``world``'s arm at joint positions ``q``, at rest, without stepping the physics."""
    m, d = world.model, world.data
    d.qpos[world.robot._qadr] = q
    d.qvel[world.robot._vadr] = 0.0
    mujoco.mj_forward(m, d)


def _light_scene(world: World, rng: np.random.Generator, r: ViewRandomization) -> None:
    m = world.model
    m.light_diffuse[:] *= rng.uniform(*r.light_gain)
    m.vis.headlight.diffuse[:] *= rng.uniform(*r.light_gain)
    tilt = np.radians(rng.uniform(-r.light_tilt_deg, r.light_tilt_deg, 2))
    key = m.light("key_light").id
    direction = rot_y(tilt[1]) @ rot_x(tilt[0]) @ m.light_dir[key]
    m.light_dir[key] = direction / np.linalg.norm(direction)


def _view_pose(overhead: Arr, rng: np.random.Generator, r: ViewRandomization) -> Arr:
    a = np.radians(rng.uniform(-r.view_deg, r.view_deg, 3))
    turn = rot_z(a[2]) @ rot_y(a[1]) @ rot_x(a[0])
    T = overhead.copy()
    T[:3, :3] = overhead[:3, :3] @ turn
    T[:3, 3] += rng.uniform(-1.0, 1.0, 3) * np.asarray(r.view_xyz_m)
    return T


def _view_q(
    world: World,
    model: RobotModel,
    overhead: Arr,
    rng: np.random.Generator,
    r: ViewRandomization,
    tries: int = 20,
) -> Arr:
    """Joint positions of a jittered overhead view (drawn again where the IK finds none: the
    overhead view is near the wrist's limits, and some jitters are out of reach)."""
    ik = load_motion_config().ik
    q0 = world.robot.state().q
    for _ in range(tries):
        try:
            return solve_ik(model, _view_pose(overhead, rng, r), q0, ik, rng=rng).q
        except IkError:
            continue
    return solve_ik(model, overhead, q0, ik, rng=rng).q


def render_view(
    seed: int,
    faults: Faults,
    keypoints_board: Arr,
    overhead: Arr,
    randomization: ViewRandomization | None = None,
    model: RobotModel | None = None,
) -> KeypointView:
    """The view of ``seed``: its cell under ``faults``, the board drawn from the wider region.

    Args:
        keypoints_board: the keypoints in the board frame (K, 3), m.
        overhead: the detector's overhead hand pose, base frame.
        model: the controller's kinematic model for the IK (default: a fresh one).
    """
    randomization = randomization or ViewRandomization()
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0x6B7076,)))
    config = load_world_config()
    config = dataclasses.replace(
        config, cell=dataclasses.replace(config.cell, placement=randomization.placement)
    )
    world = faults.make_world(seed, config)
    try:
        pose_arm(world, _view_q(world, model or RobotModel(), overhead, rng, randomization))
        _light_scene(world, rng, randomization)
        frame = world.camera.capture()
        truth = world.truth
        base_T_cam = truth.body_pose(EE_BODY) @ truth.ee_T_cam
        base_T_board = truth.base_T_board
        cam_T_board = np.linalg.inv(base_T_cam) @ base_T_board
        pts = np.asarray(keypoints_board, dtype=float).reshape(-1, 3)
        cam = pts @ cam_T_board[:3, :3].T + cam_T_board[:3, 3]
        px = world.config.camera.true_model.project(cam)
        h, w = frame.rgb.shape[:2]
        visible = (
            (cam[:, 2] > 0.05)
            & (px[:, 0] >= 0)
            & (px[:, 0] <= w - 1)
            & (px[:, 1] >= 0)
            & (px[:, 1] <= h - 1)
        )
        return KeypointView(frame, px, visible, base_T_board)
    finally:
        world.close()
