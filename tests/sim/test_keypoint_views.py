"""The learned detector's training views: the labels are where the board's keypoints are
(checked against the SIFT Board Detector, which knows nothing of them), the views vary, and
a view is the same for the same seed."""

from __future__ import annotations

import numpy as np
import pytest

from perception.board_detector import BoardDetector
from perception.detector_config import load_detector_config
from sim.camera import load_camera_config
from sim.faults import draw_faults, load_fault_profile
from sim.keypoint_views import render_view

SEEDS = (3_000_000, 3_000_001)  # of no bench and of no training set


@pytest.fixture(scope="module")
def setup():
    config = load_detector_config()
    xy = np.array(list(config.learned.keypoints.values()))
    return config, np.column_stack([xy, np.zeros(len(xy))])


@pytest.mark.parametrize("seed", SEEDS)
def test_the_labels_are_where_the_board_detector_sees_the_keypoints(setup, seed: int) -> None:
    config, xyz = setup
    # the ideal cell: a nominal camera, so the refined method with the true mount (the camera
    # at the hand as configured) is accurate to a fraction of a pixel
    faults = draw_faults(load_fault_profile("ideal"), seed)
    view = render_view(seed, faults, xyz, config.overhead.T)
    ee_T_cam = load_camera_config().mount.T
    det = BoardDetector(config).detect(view.frame, ee_T_cam, "refined")
    cam = xyz @ det.cam_T_board[:3, :3].T + det.cam_T_board[:3, 3]
    uv = cam @ view.frame.intrinsics.K.T
    seen = uv[:, :2] / uv[:, 2:]
    gap = np.linalg.norm(seen - view.keypoints_px, axis=1)[view.visible]
    assert view.visible.sum() >= 6 and gap.max() < 1.5, gap


def test_views_vary_and_repeat(setup) -> None:
    config, xyz = setup
    faults = draw_faults(load_fault_profile("real"), SEEDS[0])
    a = render_view(SEEDS[0], faults, xyz, config.overhead.T)
    b = render_view(SEEDS[0], faults, xyz, config.overhead.T)
    c = render_view(SEEDS[1], draw_faults(load_fault_profile("real"), SEEDS[1]), xyz,
                    config.overhead.T)  # fmt: skip
    np.testing.assert_array_equal(a.frame.rgb, b.frame.rgb)
    np.testing.assert_array_equal(a.keypoints_px, b.keypoints_px)
    assert np.abs(a.keypoints_px - c.keypoints_px).max() > 20.0  # another board pose and view
