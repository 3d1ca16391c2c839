"""The learned Board Detector without its network's learning: belief-map peaks, the pose from
keypoints (PnP, the depth plane, outliers, failures) on synthetic frames, and the shipped ONNX
network's interface (it loads in OpenCV's DNN module and gives one map per keypoint)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from configs.errors import AssetError
from perception.board_detector import BoardDetector, DetectionError, Reason
from perception.detector_config import DetectorConfig
from perception.geometry import pose_error
from perception.learned_keypoints import MAP_STRIDE, KeypointNetwork, peaks, scale_px

EE_T_CAM = np.eye(4)
K = np.array([[615.0, 0.0, 319.5], [0.0, 615.0, 239.5], [0.0, 0.0, 1.0]])  # conftest's camera


class _Network:
    """Stands in for the keypoint network: gives the pixels it was handed."""

    def __init__(self, px: np.ndarray) -> None:
        self.px = px

    def find(self, rgb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        found = np.isfinite(self.px[:, 0])
        return self.px.copy(), np.where(found, 0.9, 0.0)


def _keypoints(config: DetectorConfig) -> np.ndarray:
    return np.array(list(config.learned.keypoints.values()), dtype=float)


def _project(cam_T_board: np.ndarray, xy: np.ndarray) -> np.ndarray:
    p = np.column_stack([xy, np.zeros(len(xy))]) @ cam_T_board[:3, :3].T + cam_T_board[:3, 3]
    uv = p @ K.T
    return uv[:, :2] / uv[:, 2:]


def _detector(config: DetectorConfig, px: np.ndarray, depth: bool = True) -> BoardDetector:
    learned = dataclasses.replace(config.learned, depth=depth)
    det = BoardDetector(dataclasses.replace(config, learned=learned))
    det._network = _Network(px)  # type: ignore[assignment]
    return det


def test_a_peak_is_placed_to_a_fraction_of_a_cell() -> None:
    h, w = 60, 80
    v, u = np.mgrid[0:h, 0:w]
    truth = np.array([[31.3, 17.8], [5.6, 50.2]])
    maps = np.stack([np.exp(-((u - x) ** 2 + (v - y) ** 2) / (2 * 1.5**2)) for x, y in truth])
    maps = np.concatenate([maps, 0.1 * maps[:1]]).astype(np.float32)  # a third, faint map
    cells, top = peaks(maps, min_belief=0.3)
    assert np.abs(cells[:2] - truth).max() < 0.05
    assert np.isnan(cells[2]).all() and top[2] == pytest.approx(0.1 * top[0], rel=1e-3)


def test_pixels_scale_about_pixel_centres() -> None:
    # pixel 0 of an image is the first quarter of pixel 0 of the image at 1/4: left of its
    # centre by 3/8
    np.testing.assert_allclose(scale_px(np.array([[0.0, 0.0]]), 0.25), [[-0.375, -0.375]])
    uv = np.array([[12.3, 45.6], [0.0, 479.0]])
    np.testing.assert_allclose(scale_px(scale_px(uv, MAP_STRIDE), 1 / MAP_STRIDE), uv)


@pytest.mark.parametrize("depth", [True, False])
def test_the_pose_from_keypoints_with_an_outlier(
    detector_config: DetectorConfig, synthetic_frame, looking_down, depth: bool
) -> None:
    truth = looking_down(0.03, -0.02, 0.65, 0.6, tilt=np.radians(8.0))
    frame = synthetic_frame(truth, seed=3)
    px = _project(truth, _keypoints(detector_config))
    px += np.random.default_rng(0).normal(0.0, 1.0, px.shape)  # 1 px: a good network's error
    px[6] += (40.0, -25.0)  # one keypoint 47 px off
    det = _detector(detector_config, px, depth).detect(frame, EE_T_CAM, "learned")
    t, r = pose_error(det.cam_T_board, truth)
    assert det.method == "learned" and det.n_matches == len(px) and det.n_inliers == len(px) - 1
    # PnP on ten points of ~1 px is weakest at the tilt (1.4 deg here): the depth plane's
    limit = (2.0, 0.3) if depth else (3.0, 2.5)
    assert t * 1e3 < limit[0] and np.degrees(r) < limit[1], (t * 1e3, np.degrees(r))


def test_too_few_keypoints_is_no_board(detector_config, synthetic_frame, looking_down) -> None:
    truth = looking_down(0.0, 0.0, 0.7, 0.2)
    px = _project(truth, _keypoints(detector_config))
    px[: len(px) - 4] = np.nan
    with pytest.raises(DetectionError) as exc:
        _detector(detector_config, px).detect(synthetic_frame(truth), EE_T_CAM, "learned")
    assert exc.value.reason is Reason.NO_BOARD and "4 of the board's 10" in str(exc.value)


def test_a_board_half_out_of_the_image_is_a_partial_view(
    detector_config, synthetic_frame, looking_down
) -> None:
    truth = looking_down(0.35, 0.0, 0.7, 0.0)  # the print's +x part past the image's edge
    px = _project(truth, _keypoints(detector_config))
    px[px[:, 0] > 639.0] = np.nan  # the network finds only what is in the image: six
    assert np.isfinite(px[:, 0]).sum() == 6
    with pytest.raises(DetectionError) as exc:
        _detector(detector_config, px).detect(synthetic_frame(truth), EE_T_CAM, "learned")
    assert exc.value.reason is Reason.PARTIAL_VIEW and "55% of the print" in str(exc.value)
    t, _ = pose_error(exc.value.estimate, truth)  # where to look again
    assert t < 0.005


def test_keypoints_on_one_half_of_a_board_in_view_are_enough(
    detector_config, synthetic_frame, looking_down
) -> None:
    truth = looking_down(0.0, 0.0, 0.7, 0.2)
    xy = _keypoints(detector_config)
    px = _project(truth, xy)
    px[xy[:, 0] > 0.0] = np.nan  # the -x half's six: the network missed the others
    det = _detector(detector_config, px).detect(synthetic_frame(truth), EE_T_CAM, "learned")
    t, r = pose_error(det.cam_T_board, truth)
    assert det.coverage > 0.99 and t < 0.002 and np.degrees(r) < 0.3, (t, np.degrees(r))


def test_keypoints_that_disagree_fail(detector_config, synthetic_frame, looking_down) -> None:
    truth = looking_down(0.0, 0.0, 0.7, 0.2)
    px = _project(truth, _keypoints(detector_config))
    px += np.random.default_rng(1).normal(0.0, 40.0, px.shape)
    with pytest.raises(DetectionError) as exc:
        _detector(detector_config, px).detect(synthetic_frame(truth), EE_T_CAM, "learned")
    assert exc.value.reason is Reason.TOO_FEW_MATCHES


def test_the_shipped_network_loads_in_opencv(detector_config: DetectorConfig) -> None:
    net = KeypointNetwork(detector_config.learned)
    w, h = detector_config.learned.input_size
    maps = net.belief(np.zeros((480, 640, 3), np.uint8))
    assert maps.shape == (len(detector_config.learned.keypoints), h // 2, w // 2)
    assert maps.dtype == np.float32 and maps.min() >= 0.0 and maps.max() <= 1.0
    px, belief = net.find(np.zeros((480, 640, 3), np.uint8))
    assert px.shape == (len(detector_config.learned.keypoints), 2) and belief.shape == (10,)


def test_a_network_for_other_keypoints_is_refused(detector_config: DetectorConfig) -> None:
    fewer = dict(list(detector_config.learned.keypoints.items())[:6])
    with pytest.raises(AssetError, match=r"belief maps of shape \(10, 60, 80\).*\(6, 60, 80\)"):
        KeypointNetwork(dataclasses.replace(detector_config.learned, keypoints=fewer))


def test_a_missing_network_says_how_to_make_one(detector_config, tmp_path) -> None:
    config = dataclasses.replace(detector_config.learned, model=str(tmp_path / "none.onnx"))
    with pytest.raises(AssetError, match="rgc train-detector"):
        KeypointNetwork(config)
    (tmp_path / "bad.onnx").write_bytes(b"not a network")
    with pytest.raises(AssetError, match="cannot read"):
        KeypointNetwork(dataclasses.replace(config, model=str(tmp_path / "bad.onnx")))


def test_the_other_methods_never_load_the_network(
    detector_config, synthetic_frame, looking_down, tmp_path
) -> None:
    learned = dataclasses.replace(detector_config.learned, model=str(tmp_path / "none.onnx"))
    det = BoardDetector(dataclasses.replace(detector_config, learned=learned))
    truth = looking_down(0.0, 0.0, 0.7, 0.2)
    assert det.detect(synthetic_frame(truth), EE_T_CAM, "refined").method == "refined"
    with pytest.raises(AssetError, match="no learned detector model"):
        det.detect(synthetic_frame(truth), EE_T_CAM, "learned")
