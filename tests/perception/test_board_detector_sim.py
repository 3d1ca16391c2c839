"""The Board Detector on frames rendered by the simulated wrist RealSense (noise on, the
shipped camera unit with its true lens and depth errors), from the overhead pose of
configs/detector.yaml, with the calibrated camera of configs/camera_calibration.yaml and the
calibrated mount of configs/hand_eye.yaml: accuracy across the placement region (yaw
included), the failure reasons, `rgc detect`."""

from __future__ import annotations

import dataclasses
import json

import mujoco
import numpy as np
import pytest

from control.executor import move_to_pose
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.transforms import R_to_quat, pose_xyz_yaw
from perception.board_detector import BoardDetector, DetectionError, Reason
from perception.camera_calibration import load_camera_model
from perception.camera_model import CameraModel
from perception.geometry import pose_error
from perception.hand_eye_config import load_hand_eye
from perception.interfaces import RgbdFrame
from perception.localizer import CalibratedBoardDetector
from rgc.cli import main
from sim.physics import make_visual_only
from sim.world import World

LIMITS = {"paper": (5.0, 0.5), "refined": (1.5, 0.2)}  # mm, deg


@pytest.fixture(scope="module")
def mount() -> np.ndarray:
    return load_hand_eye().ee_T_cam.T


@pytest.fixture(scope="module")
def camera() -> CameraModel:
    model = load_camera_model()
    assert model is not None, "configs/camera_calibration.yaml is missing: run `rgc calibrate`"
    return model


@pytest.fixture(scope="module")
def motion():
    return RobotModel(), load_motion_config()


def overhead_frame(world: World, motion, detector: BoardDetector) -> RgbdFrame:
    model, cfg = motion
    move_to_pose(world.robot, model, detector.config.overhead.T, cfg)
    frame = world.camera.capture()
    world.close()
    return frame


# corners of configs/world.yaml's placement region at its yaw limits and beyond (±180°),
# and two drawn placements
PLACEMENTS = [
    pytest.param((0.40, -0.20, -45.0), id="near-right-yaw-45"),
    pytest.param((0.60, 0.20, 45.0), id="far-left-yaw+45"),
    pytest.param((0.40, 0.20, 180.0), id="near-left-yaw180"),
    pytest.param((0.60, -0.20, -135.0), id="far-right-yaw-135"),
    pytest.param(7, id="seed7"),
    pytest.param(11, id="seed11"),
]


@pytest.mark.parametrize("placement", PLACEMENTS)
def test_both_methods_localise_the_rendered_board_within_their_limits(
    detector: BoardDetector, mount, camera, motion, placement
) -> None:
    if isinstance(placement, int):
        world = World(seed=placement)
    else:
        x, y, yaw = placement
        world = World(seed=1, base_T_board=pose_xyz_yaw(x, y, 0.04, np.radians(yaw)))
    assert world.config.camera.noise.enabled
    assert not world.config.camera.unit.nominal_lens  # a real unit, not the datasheet
    frame = overhead_frame(world, motion, detector)
    for method, (mm, deg) in LIMITS.items():
        det = detector.detect(frame, mount, method, camera=camera)
        t, r = pose_error(det.base_T_board, world.truth.base_T_board)
        assert t * 1e3 <= mm and np.degrees(r) <= deg, (method, t * 1e3, np.degrees(r))


def _placed(placement) -> World:
    if isinstance(placement, int):
        return World(seed=placement)
    x, y, yaw = placement
    return World(seed=1, base_T_board=pose_xyz_yaw(x, y, 0.04, np.radians(yaw)))


@pytest.mark.parametrize(
    "placement",
    [p for p in PLACEMENTS if p.id in ("near-right-yaw-45", "far-left-yaw+45", "seed7", "seed11")],
)
def test_the_learned_method_localises_boards_of_its_training_range(
    detector: BoardDetector, mount, camera, motion, placement
) -> None:
    """The shipped network was trained on yaws within ±55° (rgc train-detector's views): the
    placement region's ±45° and its corners, two of them with the board's corner out of view."""
    world = _placed(placement)
    frame = overhead_frame(world, motion, detector)
    det = detector.detect(frame, mount, "learned", camera=camera)
    t, r = pose_error(det.base_T_board, world.truth.base_T_board)
    assert t * 1e3 <= 3.0 and np.degrees(r) <= 0.5, (t * 1e3, np.degrees(r))


def test_the_learned_method_refuses_a_board_turned_past_its_training(
    detector: BoardDetector, mount, camera, motion
) -> None:
    world = _placed((0.40, 0.20, 180.0))
    frame = overhead_frame(world, motion, detector)
    with pytest.raises(DetectionError):  # never a confident wrong pose
        detector.detect(frame, mount, "learned", camera=camera)


def test_no_board_in_view(detector: BoardDetector, mount, camera, motion) -> None:
    frame = overhead_frame(World(seed=2, with_board=False), motion, detector)
    with pytest.raises(DetectionError, match="no board in view") as err:
        detector.detect(frame, mount, camera=camera)
    assert err.value.reason is Reason.NO_BOARD


def _cover_half(base_T_board: np.ndarray):
    """A plain sheet 3 cm above the board's -x half (visual only)."""

    def extras(spec: mujoco.MjSpec) -> None:
        centre = base_T_board @ np.array([-0.08, 0.0, 0.03, 1.0])
        body = spec.worldbody.add_body(
            name="sheet", pos=centre[:3].tolist(), quat=R_to_quat(base_T_board[:3, :3]).tolist()
        )
        geom = body.add_geom(
            type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.082, 0.125, 0.001], rgba=[0.5, 0.5, 0.5, 1]
        )
        make_visual_only(geom)

    return extras


def test_half_occluded_board_is_a_partial_view(
    detector: BoardDetector, mount, camera, motion
) -> None:
    board = pose_xyz_yaw(0.5, 0.05, 0.04, np.radians(20.0))
    world = World(seed=3, base_T_board=board, extras=_cover_half(board))
    frame = overhead_frame(world, motion, detector)
    with pytest.raises(DetectionError, match="partly occluded") as err:
        detector.detect(frame, mount, camera=camera)
    assert err.value.reason is Reason.PARTIAL_VIEW
    t, _ = pose_error(err.value.estimate, board)
    assert t < 0.02  # a rough pose to look again from


def test_all_invalid_depth_fails_with_invalid_depth(
    detector: BoardDetector, mount, camera, motion
) -> None:
    frame = overhead_frame(World(seed=4), motion, detector)
    blind = dataclasses.replace(frame, depth=np.zeros_like(frame.depth))
    for method in ("paper", "refined"):
        with pytest.raises(DetectionError, match="valid depth") as err:
            detector.detect(blind, mount, method, camera=camera)
        assert err.value.reason is Reason.INVALID_DEPTH


def test_the_localizer_uses_the_calibrated_camera(mount, camera, motion, detector) -> None:
    """CalibratedBoardDetector.from_configs (what a run's cell uses) reads the calibrated
    camera; with the intrinsics the camera reports instead, the estimate is millimetres off."""
    localizer = CalibratedBoardDetector.from_configs()
    assert localizer.camera == camera
    assert np.array_equal(localizer.ee_T_cam, mount)
    world = World(seed=7)
    frame = overhead_frame(world, motion, detector)
    t, _ = pose_error(localizer.locate(frame).base_T_board, world.truth.base_T_board)
    blind = CalibratedBoardDetector(localizer.detector, mount, camera=None)
    t_blind, _ = pose_error(blind.locate(frame).base_T_board, world.truth.base_T_board)
    assert t * 1e3 <= LIMITS["refined"][0] < t_blind * 1e3, (t * 1e3, t_blind * 1e3)


@pytest.mark.parametrize(("profile", "calibrated"), [("ideal", False), ("real", True)])
def test_rgc_detect_reports_errors_and_time(tmp_path, capsys, profile, calibrated) -> None:
    report = tmp_path / "detect.json"
    args = ["detect", "--seed", "5", "--method", "paper", "--faults", profile]
    assert main([*args, "--report", str(report)]) == 0
    out = capsys.readouterr().out
    assert "SUCCESS" in out and "mm" in out and "ms" in out
    r = json.loads(report.read_text())
    assert r["status"] == "SUCCESS" and r["method"] == "paper" and r["failure"] is None
    assert r["trans_error_mm"] <= 5.0 and r["rot_error_deg"] <= 0.5
    assert 0.0 < r["detection_time_s"] < 2.0
    assert set(r["true_pose"]) == set(r["estimated_pose"]) == {"xyz", "yaw_deg"}
    # the ideal cell's detector is told the datasheet camera; the real one has its calibration
    assert r["calibrated_camera"] is calibrated and r["profile"]["name"] == profile


def test_rgc_detect_bad_report_folder_is_exit_2(tmp_path, capsys) -> None:
    assert main(["detect", "--report", str(tmp_path / "missing" / "r.json")]) == 2
    assert "does not exist" in capsys.readouterr().err
