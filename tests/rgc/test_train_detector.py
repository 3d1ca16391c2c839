"""`rgc train-detector` end to end on a tiny rendered set: it renders, trains, holds views
out, exports an ONNX network that OpenCV runs, records how it was made, and trains the same
network again from the saved set; bad input is one line and exit 2."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from perception.detector_config import load_detector_config
from perception.learned_keypoints import KeypointNetwork
from rgc.cli import main
from rgc.learn.dataset import KeypointSet

pytest.importorskip("torch", reason="the learn extra (rgc[learn]) is not installed")

SEED_BASE = 2_000_000  # of no bench and of no shipped training set


def test_training_runs_end_to_end_on_a_tiny_set(tmp_path, capsys) -> None:
    out = tmp_path / "net"
    args = ["train-detector", "--out", str(out), "--epochs", "2", "--batch", "2"]
    assert main([*args, "--views", "4", "--workers", "1", "--seed-base", str(SEED_BASE)]) == 0
    assert "trained on 3 views, held out 1" in capsys.readouterr().out
    record = json.loads((out / "board_keypoints.json").read_text())
    assert record["views"] == 4 and record["seeds"] == [SEED_BASE, SEED_BASE + 3]
    assert (record["train_views"], record["held_out_views"]) == (3, 1)
    assert record["keypoints"] == list(load_detector_config().learned.keypoints)
    assert len(record["loss_per_epoch"]) == 2 and record["held_out"]["views"] == 1

    data = KeypointSet.load(out / "views.npz")
    assert data.images.shape == (4, 120, 160, 3) and data.frame_px == (640, 480)
    inside = data.keypoints[data.visible]
    assert data.visible.sum() >= 24 and inside.min() >= -0.5 and inside[:, 0].max() <= 159.5

    learned = load_detector_config().learned
    net = KeypointNetwork(dataclasses.replace(learned, model=str(out / "board_keypoints.onnx")))
    assert net.belief(np.zeros((480, 640, 3), np.uint8)).shape == (10, 60, 80)

    again = tmp_path / "again"
    data_arg = ["--data", str(out / "views.npz")]
    assert (
        main(["train-detector", "--out", str(again), "--epochs", "2", "--batch", "2", *data_arg])
        == 0
    )
    second = json.loads((again / "board_keypoints.json").read_text())
    assert second["loss_per_epoch"] == record["loss_per_epoch"]  # seeded: the same training


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--views", "1"], "--views: at least 2, got 1"),
        (["--val-fraction", "1.5"], "--val-fraction: between 0 and 1"),
        (["--data", "no/such.npz"], "--data no/such.npz: no such file"),
    ],
)
def test_bad_input_is_one_line(tmp_path, capsys, extra: list[str], message: str) -> None:
    assert main(["train-detector", "--out", str(tmp_path), *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err and "Traceback" not in err
