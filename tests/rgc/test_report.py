"""The run report: typed values, their JSON, the compute a real cell would wait for."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from rgc.cli import main
from rgc.provenance import source_commit
from rgc.report import BoardReport, ComputeCall, ComputeReport, JudgeReport
from trees.paths import TREES_DIR


def test_effective_trial_time_adds_the_compute_spent_during_the_trial() -> None:
    judge = JudgeReport(started=True, stopped=True, trial_time_s=40.0,
                        events={"start_button": 5.0, "stop_button": 45.0})  # fmt: skip
    compute = ComputeReport((
        ComputeCall("locate", 1.0, "detection", 0.08),   # before the trial: not counted
        ComputeCall("key/over key", 10.0, "ik", 0.03),
        ComputeCall("key/over key", 10.0, "planning", 0.2),
        ComputeCall("home", 46.0, "planning", 0.5),     # after the stop: not counted
    ))  # fmt: skip
    assert judge.with_compute(compute).effective_trial_time_s == pytest.approx(40.23)
    assert compute.total_s == pytest.approx(0.81)
    assert compute.to_json() == pytest.approx(
        {"detection_s": 0.08, "ik_s": 0.03, "planning_s": 0.7, "calls": 4}
    )
    # no trial, no effective trial time
    assert JudgeReport().with_compute(compute).effective_trial_time_s is None


def test_board_errors_come_from_the_true_and_estimated_poses() -> None:
    true = np.eye(4)
    est = np.eye(4)
    est[:3, 3] = [0.003, 0.004, 0.0]
    c, s = np.cos(np.radians(0.5)), np.sin(np.radians(0.5))
    est[:2, :2] = [[c, -s], [s, c]]
    board = BoardReport(true, est)
    assert board.trans_error_mm == pytest.approx(5.0)
    assert board.rot_error_deg == pytest.approx(0.5)
    assert board.to_json()["estimated_pose"]["yaw_deg"] == pytest.approx(0.5)
    assert BoardReport(true, None).trans_error_mm is None


def test_a_run_report_has_compute_profile_and_commit(tmp_path: Path) -> None:
    report = tmp_path / "r.json"
    tree = TREES_DIR / "tasks" / "buttons.yaml"
    args = ["run", str(tree), "--seed", "1", "--quiet", "--faults", "calibration",
            "--report", str(report)]  # fmt: skip
    main(args)
    r = json.loads(report.read_text())
    assert r["profile"]["name"] == "calibration"
    assert 1.0 <= float(np.linalg.norm(r["profile"]["values"]["hand_eye_mm"])) <= 3.0
    assert r["compute"]["detection_s"] > 0 and r["compute"]["planning_s"] > 0
    assert r["compute_time_s"] == pytest.approx(
        r["compute"]["detection_s"] + r["compute"]["ik_s"] + r["compute"]["planning_s"]
    )
    # every detector method on the run's first frame: the run's own (refined) is its vision
    methods = r["board"]["methods"]
    assert list(methods) == ["paper", "refined", "learned"]
    assert methods["refined"]["pose"] == r["board"]["vision"]["pose"]
    assert all(m["failure"] is None and m["trans_error_mm"] < 5.0 for m in methods.values())
    judge = r["judge"]
    assert judge["started"] and judge["effective_trial_time_s"] >= judge["trial_time_s"]
    assert r["commit"] == source_commit()
