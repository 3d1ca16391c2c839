"""Touch localization: the board belief's fusion on exact geometry, and RefineBoard in
physics, where it recovers a board pose the camera got several millimetres wrong (a hand-eye
calibration error) to well under a millimetre."""

from __future__ import annotations

import numpy as np
import pytest

from control.transforms import make_T, rot_z, rotation_angle
from perception.board_belief import BoardBelief, Observation, perturbed
from rgc.runner import RunOptions, run_tree
from sim.faults import draw_faults, load_fault_profile
from skills.touch_config import load_touch_config
from trees.paths import TREES_DIR

TRUE = make_T(rot_z(0.4), [0.52, -0.08, 0.04])
#: board-frame error of the camera's estimate: 4 mm, 3 mm, 2 mm; 0.3, 0.2, 0.4 deg
ERROR = np.array([0.004, -0.003, 0.002, 0.005, -0.0035, 0.007])


def _touches(rng: np.random.Generator, noise: float) -> list[Observation]:
    """The touches of configs/touch.yaml as exact contacts on the true board (+ noise)."""
    cfg = load_touch_config()
    out = []
    for name, t in cfg.touches.items():
        if t.kind == "surface":
            f, n = np.array([*t.xy, 0.0]), np.array([0.0, 0.0, 1.0])
        else:
            f, n = np.array([*t.xy, -cfg.depth]), np.array([*t.normal, 0.0])
        p = TRUE[:3, :3] @ (f + n * rng.normal(0.0, noise)) + TRUE[:3, 3]
        out.append(Observation(name, p, f, [n], [max(noise, 1e-4)]))
    return out


def test_the_touches_of_touch_yaml_recover_the_board_pose_from_the_camera_prior() -> None:
    cfg = load_touch_config().prior
    prior = BoardBelief.from_estimate(perturbed(TRUE, -ERROR), cfg.sigma_xyz, cfg.sigma_rpy)
    belief = prior.update(_touches(np.random.default_rng(0), 2e-4), "touch")
    D = np.linalg.inv(TRUE) @ belief.base_T_board
    assert np.linalg.norm(D[:3, 3]) < 5e-4
    assert np.degrees(rotation_angle(D[:3, :3])) < 0.15
    # every axis is observed: the uncertainty shrinks on all six
    assert np.all(belief.sigma < 0.5 * prior.sigma)
    assert belief.lateral_sigma(TRUE[:3, 3]) < 0.25 * prior.lateral_sigma(TRUE[:3, 3])


def test_a_contact_far_from_the_prediction_is_an_outlier() -> None:
    cfg = load_touch_config()
    prior = BoardBelief.from_estimate(TRUE, cfg.prior.sigma_xyz, cfg.prior.sigma_rpy)
    good, *_ = _touches(np.random.default_rng(1), 1e-4)
    wrong = Observation(good.name, good.point + TRUE[:3, 2] * 0.015, good.feature,
                        good.directions, good.sigma)  # fmt: skip
    assert prior.mahalanobis(good) < 1.0
    assert prior.mahalanobis(wrong) > cfg.gate


def test_an_observation_along_one_axis_moves_the_belief_along_that_axis_only() -> None:
    prior = BoardBelief.from_estimate(TRUE, [0.003] * 3, np.radians([0.3, 0.3, 0.4]))
    f = np.array([-0.055, -0.05, 0.0])
    seen = TRUE[:3, :3] @ (f + np.array([0.0, 0.002, 0.0])) + TRUE[:3, 3]  # 2 mm along board y
    after = prior.update([Observation("keyhole", seen, f, [[0.0, 1.0, 0.0]], [4e-4])], "key")
    moved = np.linalg.inv(TRUE) @ after.base_T_board
    at_f = moved[:3, :3] @ f + moved[:3, 3] - f
    assert at_f[1] == pytest.approx(0.002, abs=2e-4)
    assert abs(at_f[0]) < 2e-4 and abs(at_f[2]) < 2e-4


@pytest.mark.slow
def test_refine_board_recovers_a_camera_error_of_several_millimetres() -> None:
    # seed 7000 of the calibration profile: a 1-3 mm, 0.1-0.5 deg hand-eye error puts the
    # camera's estimate 4.3 mm and 0.44 deg off
    faults = draw_faults(load_fault_profile("calibration"), 7000)
    tree = TREES_DIR / "tasks" / "localize.yaml"
    report = run_tree(tree, RunOptions(seed=7000, quiet=True, faults=faults))
    board = report.board
    assert report.status == "SUCCESS", report.failure
    assert board.vision_trans_error_mm is not None and board.vision_trans_error_mm > 3.0
    assert board.trans_error_mm is not None and board.trans_error_mm < 1.0
    assert board.rot_error_deg is not None and board.rot_error_deg < 0.25
    assert [u.who for u in board.updates] == ["locate board", "refine by touch"]


def test_no_touch_starts_where_the_arm_was_stopped_on_its_way() -> None:
    # seed 6037 of the real profile: the camera's estimate 0.5 mm off; the configuration by IK
    # above the touch "edge -x right" had the elbow 0.007 rad from its limit when the line
    # down to the touch's start stopped 15 mm short, and the probe slid over the housing's
    # edge (the fit 5.7 mm and 3.1 deg off). A touch is now planned only where its lines stay
    # in reach, and one whose descent stops short is skipped.
    faults = draw_faults(load_fault_profile("real"), 6037)
    tree = TREES_DIR / "tasks" / "localize.yaml"
    report = run_tree(tree, RunOptions(seed=6037, quiet=True, faults=faults, profile="real"))
    board = report.board
    assert report.status == "SUCCESS", report.failure
    assert board.trans_error_mm is not None and board.trans_error_mm < 1.0
    assert board.rot_error_deg is not None and board.rot_error_deg < 0.3
