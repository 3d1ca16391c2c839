"""The Board Detector on synthetic frames (the print warped by an exact homography): pose
recovery for both methods, the failure reasons, and the checks on the homography."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from configs.errors import ConfigError
from configs.paths import config_path
from configs.schema import load_yaml
from perception.board_detector import (
    BoardDetector,
    DetectionError,
    Reason,
    homography_problem,
)
from perception.camera_model import CameraModel
from perception.detector_config import load_detector_config
from perception.geometry import pose_error
from perception.interfaces import CameraIntrinsics

EE_T_CAM = np.eye(4)  # synthetic frames put the camera at the hand


def _errors(det, true_cam_T_board) -> tuple[float, float]:
    t, r = pose_error(det.cam_T_board, true_cam_T_board)
    return t * 1e3, float(np.degrees(r))


@pytest.mark.parametrize("yaw_deg", [0.0, 37.0, -90.0, 135.0, 180.0])
@pytest.mark.parametrize("method", ["paper", "refined"])
def test_both_methods_recover_the_pose_at_any_yaw(
    detector: BoardDetector, synthetic_frame, looking_down, method: str, yaw_deg: float
) -> None:
    truth = looking_down(0.03, -0.02, 0.65, np.radians(yaw_deg), tilt=np.radians(8.0))
    det = detector.detect(synthetic_frame(truth, seed=int(yaw_deg) % 7), EE_T_CAM, method)
    trans_mm, rot_deg = _errors(det, truth)
    limit = (5.0, 0.5) if method == "paper" else (1.5, 0.2)
    assert trans_mm <= limit[0] and rot_deg <= limit[1], (trans_mm, rot_deg)
    assert det.method == method
    assert det.n_inliers >= 100 and det.n_inliers <= det.n_matches
    assert det.live_px.shape == det.board_xy.shape == (det.n_inliers, 2)


def test_a_resized_live_image_finds_the_same_pose_in_the_full_images_pixels(
    detector_config, synthetic_frame, looking_down
) -> None:
    truth = looking_down(0.02, 0.01, 0.68, 0.4, tilt=np.radians(5.0))
    frame = synthetic_frame(truth, seed=3)
    poses = {}
    for scale in (1.0, 0.7):
        cfg = dataclasses.replace(
            detector_config, sift=dataclasses.replace(detector_config.sift, live_scale=scale)
        )
        det = BoardDetector(cfg).detect(frame, EE_T_CAM, "refined")
        poses[scale] = det.cam_T_board
        assert _errors(det, truth)[0] < 1.5
        # the inliers' pixels are the full image's: the homography maps the print onto them
        px = det.board_xy @ det.homography[:2, :2].T + det.homography[:2, 2]
        px /= (det.board_xy @ det.homography[2, :2] + det.homography[2, 2])[:, None]
        assert np.median(np.linalg.norm(px - det.live_px, axis=1)) < 1.0
    # 0.01 mm apart; a mapping half a pixel off (no pixel-centre shift) puts them 0.3 mm apart
    t, r = pose_error(poses[1.0], poses[0.7])
    assert t < 1e-4 and np.degrees(r) < 0.05


def test_refined_ignores_a_part_standing_on_the_print(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    truth = looking_down(0.0, 0.0, 0.7, 0.3)
    # a 2.5 cm tall box over a sixth of the print, as the battery box stands on the board
    frame = synthetic_frame(truth, box=(0.02, -0.09, 0.08, 0.0, 0.025))
    trans_mm, rot_deg = _errors(detector.detect(frame, EE_T_CAM, "refined"), truth)
    assert trans_mm < 1.0 and rot_deg < 0.1, (trans_mm, rot_deg)


def test_refined_beats_the_paper_method_on_rotation(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    paper, refined = [], []
    for seed in range(4):
        truth = looking_down(0.02 * seed, -0.01, 0.7, 0.8 * seed, tilt=np.radians(5.0))
        frame = synthetic_frame(truth, seed=seed)
        paper.append(_errors(detector.detect(frame, EE_T_CAM, "paper"), truth)[1])
        refined.append(_errors(detector.detect(frame, EE_T_CAM, "refined"), truth)[1])
    assert np.mean(refined) < 0.5 * np.mean(paper), (refined, paper)


# a colour lens unlike the datasheet's pinhole: focal lengths off by 0.7 %, the principal
# point 5 px off the centre, a D435i-like small distortion (1-2 px at the corners)
LENS = CameraModel(
    CameraIntrinsics(640, 480, 610.7, 609.8, 314.9, 241.7), (0.015, -0.01, 4e-4, -3e-4, 0.0)
)


@pytest.mark.parametrize("method", ["paper", "refined"])
def test_the_calibrated_lens_model_gives_back_the_accuracy_of_a_nominal_camera(
    detector: BoardDetector, synthetic_frame, looking_down, method: str
) -> None:
    """Colour through a non-nominal lens, depth aligned with the reported pinhole: with the
    lens's model the detector is as accurate as on a nominal camera; with the reported
    intrinsics alone it is not."""
    limit = (5.0, 0.5) if method == "paper" else (1.5, 0.2)
    for i, (x, y, yaw) in enumerate([(0.03, -0.02, 0.4), (-0.12, 0.08, 2.0), (0.1, 0.09, -1.0)]):
        truth = looking_down(x, y, 0.65, yaw, tilt=np.radians(6.0))
        frame = synthetic_frame(truth, seed=i, lens=LENS)
        trans_mm, rot_deg = _errors(detector.detect(frame, EE_T_CAM, method, camera=LENS), truth)
        assert trans_mm <= limit[0] and rot_deg <= limit[1], (i, trans_mm, rot_deg)
        if method == "refined":
            blind_mm, _ = _errors(detector.detect(frame, EE_T_CAM, method), truth)
            assert blind_mm > 2.0 * limit[0], blind_mm


def test_without_a_lens_model_the_detection_is_as_before(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    frame = synthetic_frame(looking_down(0.03, -0.02, 0.65, 0.4, tilt=np.radians(8.0)))
    pinhole = CameraModel.pinhole(frame.intrinsics)
    a, b = detector.detect(frame, EE_T_CAM), detector.detect(frame, EE_T_CAM, camera=pinhole)
    assert np.array_equal(a.cam_T_board, b.cam_T_board)
    assert np.array_equal(a.live_px, b.live_px)


def test_base_pose_is_eq_1_with_the_given_mount(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    frame = dataclasses.replace(
        synthetic_frame(looking_down(0.0, 0.0, 0.7, 0.2)), base_T_ee=np.diag([1.0, -1, -1, 1])
    )
    frame.base_T_ee[:3, 3] = [0.5, 0.1, 0.74]
    ee_T_cam = np.eye(4)
    ee_T_cam[:3, 3] = [0.065, 0.0, -0.06]
    det = detector.detect(frame, ee_T_cam)
    assert np.allclose(det.base_T_board, frame.base_T_ee @ ee_T_cam @ det.cam_T_board)
    assert det.method == "refined"  # the shipped default


def test_image_without_the_board_is_no_board(detector: BoardDetector, synthetic_frame) -> None:
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 0.7]  # the print lies outside the image
    with pytest.raises(DetectionError, match="no board in view") as err:
        detector.detect(synthetic_frame(far), EE_T_CAM)
    assert err.value.reason is Reason.NO_BOARD


def test_all_invalid_depth_is_invalid_depth(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    frame = synthetic_frame(looking_down(0.0, 0.0, 0.7, 0.0))
    blind = dataclasses.replace(frame, depth=np.zeros_like(frame.depth))
    for method in ("paper", "refined"):
        with pytest.raises(DetectionError, match="valid depth") as err:
            detector.detect(blind, EE_T_CAM, method)
        assert err.value.reason is Reason.INVALID_DEPTH


def test_depth_that_disagrees_with_the_image_is_invalid_depth(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    truth = looking_down(0.0, 0.0, 0.7, 0.4)
    tilted = looking_down(0.0, 0.0, 0.7, 0.4, tilt=np.radians(25.0))
    with pytest.raises(DetectionError, match=r"normal is .* off the image") as err:
        detector.detect(synthetic_frame(truth, depth_pose=tilted), EE_T_CAM, "refined")
    assert err.value.reason is Reason.INVALID_DEPTH


def test_half_the_print_out_of_view_is_a_partial_view_with_a_rough_estimate(
    detector: BoardDetector, synthetic_frame, looking_down
) -> None:
    truth = looking_down(0.29, 0.0, 0.55, 0.0)  # the print's +x half is right of the image
    with pytest.raises(DetectionError, match="partly occluded or out of view") as err:
        detector.detect(synthetic_frame(truth), EE_T_CAM)
    assert err.value.reason is Reason.PARTIAL_VIEW
    assert err.value.estimate is not None
    assert np.linalg.norm(err.value.estimate[:3, 3] - truth[:3, 3]) < 0.01


def test_mirrored_or_collapsed_homographies_are_degenerate() -> None:
    size = (0.32, 0.22)
    K = np.array([[615.0, 0, 319.5], [0, 615.0, 239.5], [0, 0, 1]])
    front = K @ np.column_stack([[1.0, 0, 0], [0, -1.0, 0], [0, 0, 0.7]])  # board faces cam
    assert homography_problem(front, size, 640, 480) is None
    mirrored = K @ np.column_stack([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 0.7]])
    assert "mirrored" in homography_problem(mirrored, size, 640, 480)
    tiny = K @ np.column_stack([[1.0, 0, 0], [0, -1.0, 0], [0, 0, 70.0]])
    assert "cover only" in homography_problem(tiny, size, 640, 480)
    assert "not finite" in homography_problem(np.full((3, 3), np.nan), size, 640, 480)
    behind = K @ np.column_stack([[1.0, 0, 1.0], [0, -1.0, 0], [0, 0, 0.05]])
    assert "behind the camera" in homography_problem(behind, size, 640, 480)


def test_unknown_method_is_refused(detector: BoardDetector, synthetic_frame, looking_down):
    frame = synthetic_frame(looking_down(0.0, 0.0, 0.7, 0.0))
    with pytest.raises(ValueError, match="unknown method"):
        detector.detect(frame, EE_T_CAM, "magic")


def test_reference_size_agrees_with_the_board_geometry(detector_config) -> None:
    board_image = load_yaml(config_path("taskboard.yaml"))["image"]
    assert tuple(detector_config.reference.size_m) == tuple(board_image["size_m"])
    # the reference is a capture of the board's print (`rgc reference`), not its texture file
    assert detector_config.reference_path.is_file()
    assert detector_config.reference_path.name != board_image["file"]


def test_bad_detector_config_names_file_and_key(tmp_path) -> None:
    text = config_path("detector.yaml").read_text().replace("method: refined", "method: best")
    bad = tmp_path / "detector.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"detector.yaml: method: expected one of"):
        load_detector_config(bad)


def test_a_detector_is_the_same_whatever_the_process_drew_before(
    detector_config, synthetic_frame, looking_down
) -> None:
    """FLANN randomises its k-d trees from OpenCV's global generator when the detector is
    made: a detector made after other draws must still match as one made first."""
    import cv2

    frame = synthetic_frame(looking_down(0.02, -0.01, 0.68, 0.4), seed=5)
    poses = []
    for seed in (0, 12345):
        cv2.setRNGSeed(seed)
        cv2.randu(np.zeros(100), 0, 1)  # whatever came before
        det = BoardDetector(detector_config).detect(frame, EE_T_CAM, "refined")
        poses.append(det.cam_T_board)
    np.testing.assert_array_equal(poses[0], poses[1])
