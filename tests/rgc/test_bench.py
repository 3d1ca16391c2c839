"""`rgc bench`: the tables are the per-run reports counted, a seed gives the same report on any
number of workers (and on Ray), a crash is a failed run that does not stop the bench, and the
fault profiles load, refuse bad values and perturb the world as drawn."""

from __future__ import annotations

import dataclasses
import json
import math
import statistics
import subprocess
import sys
import textwrap
from collections import deque
from pathlib import Path

import cv2
import numpy as np
import pytest

import rgc.trials.pool
import sim.faults
from configs.errors import ConfigError, InputError
from control.transforms import rotation_angle
from rgc.backend import SimCell
from rgc.cli import main
from rgc.trials import BenchSettings, run_bench
from rgc.trials.pool import BenchJob, _run_local
from rgc.trials.summary import TASKS
from sim.camera import CameraUnit
from sim.faults import Faults, draw_faults, load_fault_profile, load_fault_profiles
from sim.scene import load_world_config
from sim.world import World
from trees.paths import TREES_DIR

KEY_TREE = TREES_DIR / "tasks" / "key.yaml"  # locate, start button, key (with Algorithm 1)
BUTTONS_TREE = TREES_DIR / "tasks" / "buttons.yaml"
FAILING_TREE = """\
main: grasp_air
trees:
  grasp_air:
    root:
      Grasp: {name: grasp nothing, params: {width: 0.02}}
"""


#: what a report measures on the wall clock: it differs from run to run of the same seed
_WALL = ("wall_time_s", "compute_time_s", "compute")


def _without_wall(report: dict) -> dict:
    out = {k: v for k, v in report.items() if k not in _WALL}
    out["judge"] = {k: v for k, v in report["judge"].items() if k != "effective_trial_time_s"}
    return out


@pytest.fixture(scope="module")
def key_bench(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two runs of the key tree on one worker (in this process), through the CLI."""
    out = tmp_path_factory.mktemp("bench") / "out"
    args = ["bench", str(KEY_TREE), "--runs", "2", "--seed-base", "3", "--workers", "1"]
    code = main([*args, "--out", str(out)])
    assert code in (0, 1)
    return out


def test_a_two_run_bench_writes_tables_that_count_the_reports(key_bench: Path) -> None:
    results = json.loads((key_bench / "results.json").read_text())
    runs, s = results["runs"], results["summary"]
    assert [r["seed"] for r in runs] == s["seeds"] == [3, 4]
    for png in ("success.png", "trial_time.png", "pose_error.png"):
        img = cv2.imread(str(key_bench / png))
        assert img is not None and img.shape[2] == 3
    # Table II: the judge's events, counted per attempt
    t2 = s["table_ii"]
    for task, events in TASKS.items():
        latched = sum(r["judge"]["events"][e] is not None for r in runs for e in events)
        assert t2[task]["successes"] == latched
        assert t2[task]["attempts"] == len(events) * len(runs)
        assert t2[task]["rate_pct"] == pytest.approx(100 * latched / (len(events) * len(runs)))
    assert t2["Key"]["successes"] >= 1, "the key tree turns the key at least once in 2 runs"
    # Table I: mean and sample std of the runs' board errors
    trans = [r["board"]["trans_error_mm"] for r in runs]
    assert s["table_i"]["n"] == 2
    assert s["table_i"]["trans_mm"]["mean"] == pytest.approx(statistics.fmean(trans))
    assert s["table_i"]["trans_mm"]["std"] == pytest.approx(statistics.stdev(trans))
    # and every detector method on each run's first frame, the run's own (refined) among them
    methods = s["table_i"]["methods"]
    assert list(methods) == ["paper", "refined", "learned"]
    for name, m in methods.items():
        errors = [r["board"]["methods"][name]["trans_error_mm"] for r in runs]
        assert m["frames"] == 2 and m["n"] == sum(e is not None for e in errors)
    assert [r["board"]["methods"]["refined"]["pose"] for r in runs] == [
        r["board"]["vision"]["pose"] for r in runs
    ]
    # Algorithm 1: the key insertion node's attempts
    # (the first round's node: "insert again" runs a second one, "... #2", only after it)
    (retry,) = [
        row for row in s["retry_adapt"] if row["node"] == "key/insert/insert key (Algorithm 1)"
    ]
    attempts = [k["attempts"] for r in runs for k in r["skills"] if k["name"] == retry["node"]]
    assert retry["runs"] == 2 and retry["retries"] == sum(a - 1 for a in attempts)
    # skills against the judge: the key subtree's belief against the key switch
    key = s["agreement"]["events"]["key"]
    assert key["both"] + key["skills_only"] + key["judge_only"] + key["neither"] == 2
    assert s["agreement"]["run"] is None  # not a whole-board tree
    # summary.md shows the same numbers beside the paper's
    md = (key_bench / "summary.md").read_text()
    rates = " | ".join(f"{t2[task]['rate_pct']:.1f}" for task in TASKS)
    # real and random: the defaults; the key tree alone measures no row of the paper's
    assert f"| **this bench** (`tasks/key.yaml`, placement random, real, 2 runs) | {rates} |" in md
    assert s["placement"]["name"] == "random"
    assert "| paper: Framework (10 runs) | 100 | 90 | 100 | 85 | 153 |" in md
    assert "| paper: RGB-D | 9.8 ± 3.5 | 0.72 ± 0.32 | 8 |" in md
    assert "| this bench, first frame: learned keypoints (DOPE-style) |" in md
    t1 = s["table_i"]["trans_mm"]
    assert f"{t1['mean']:.2f} ± {t1['std']:.2f}" in md
    assert "![success per task](success.png)" in md and "All: 3, 4." in md
    # where the trial time goes: each run's skills inside its trial, in summary.md too
    tt = s["trial_time"]
    assert tt["runs"] == sum(r["judge"]["started"] for r in runs) > 0
    assert any(row["name"].startswith("key/") for row in tt["skills"])
    assert 0.5 < sum(row["share"] for row in tt["skills"]) <= 1.0 + 1e-9
    assert "## Where the trial time goes" in md


def test_the_same_seeds_give_the_same_reports_on_one_and_two_workers(
    key_bench: Path, tmp_path: Path
) -> None:
    out = tmp_path / "two"
    main(["bench", str(KEY_TREE), "--runs", "2", "--seed-base", "3", "--workers", "2",
          "--out", str(out)])  # fmt: skip
    one = json.loads((key_bench / "results.json").read_text())["runs"]
    two = json.loads((out / "results.json").read_text())["runs"]
    assert [_without_wall(r) for r in one] == [_without_wall(r) for r in two]


def test_a_run_that_crashes_is_a_failure_and_the_bench_goes_on(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    real_world = sim.faults.World

    def world(seed, *args, **kwargs):
        if seed == 1:
            raise RuntimeError("the scene would not compile")
        return real_world(seed, *args, **kwargs)

    monkeypatch.setattr(sim.faults, "World", world)
    out = tmp_path / "out"
    code = main(["bench", str(BUTTONS_TREE), "--runs", "3", "--workers", "1", "--out", str(out)])
    assert code == 1
    results = json.loads((out / "results.json").read_text())
    status = {r["seed"]: r["status"] for r in results["runs"]}
    assert status == {0: "SUCCESS", 1: "FAILURE", 2: "SUCCESS"}
    crashed = results["runs"][1]
    assert crashed["failure"]["reason"] == "crash: RuntimeError: the scene would not compile"
    assert "Traceback" in crashed["traceback"]
    assert results["summary"]["failed_seeds"] == [1]
    assert "crash: RuntimeError: the scene would not compile" in (out / "summary.md").read_text()


def test_a_worker_process_that_dies_is_a_failure_of_its_own_run(tmp_path: Path) -> None:
    helper = tmp_path / "bench_crash_helper.py"
    helper.write_text(
        textwrap.dedent(
            """
            import os
            from rgc.trials.pool import run_job

            def run_or_die(job):
                if job.seed == 1:
                    os._exit(3)
                return run_job(job)
            """
        )
    )
    sys.path.insert(0, str(tmp_path))  # spawned workers get this process's sys.path
    try:
        from bench_crash_helper import run_or_die

        profile = load_fault_profile("nominal")
        jobs = [BenchJob(str(BUTTONS_TREE), seed, "nominal", profile) for seed in (0, 1)]
        done: list[int] = []
        reports = _run_local(deque(jobs), 2, lambda r: done.append(r.seed), run=run_or_die)
    finally:
        sys.path.remove(str(tmp_path))
        sys.modules.pop("bench_crash_helper", None)
    assert sorted(done) == [0, 1]
    assert reports[0].status == "SUCCESS"
    assert reports[1].status == "FAILURE"
    assert "worker process died" in reports[1].failure.reason


def test_rrd_failures_records_each_failed_run(tmp_path: Path) -> None:
    pytest.importorskip("rgc.recording")
    tree = tmp_path / "grasp_air.yaml"
    tree.write_text(FAILING_TREE)
    out = tmp_path / "out"
    code = main(["bench", str(tree), "--runs", "1", "--workers", "1", "--rrd-failures",
                 "--out", str(out)])  # fmt: skip
    assert code == 1
    s = json.loads((out / "results.json").read_text())["summary"]
    assert s["recordings"] == [{"seed": 0, "rrd": "failures/seed_0.rrd", "reproduced": True}]
    assert (out / "failures" / "seed_0.rrd").stat().st_size > 0


def test_fault_profiles_load_and_a_bad_value_names_the_file_and_key(tmp_path: Path) -> None:
    profiles = load_fault_profiles()
    assert {"ideal", "perception", "calibration", "objects", "friction", "board_height"} <= set(
        profiles
    )
    bad = tmp_path / "faults.yaml"
    bad.write_text("profiles:\n  ideal: {}\n  p:\n    camera:\n      depth_dropout: [0.1, 2]\n")
    with pytest.raises(ConfigError) as err:
        load_fault_profiles(bad)
    assert str(bad) in str(err.value)
    assert "profiles.p.camera.depth_dropout[1]: must be <= 1.0, got 2" in str(err.value)
    bad.write_text("profiles:\n  ideal: {}\n  p:\n    board: {shim_mm: [5.0, 2.0]}\n")
    with pytest.raises(ConfigError, match=r"profiles\.p\.board: shim_mm: lower bound 5\.0"):
        load_fault_profiles(bad)
    bad.write_text("profiles:\n  ideal: {}\n  p:\n    fingerz: {}\n")
    with pytest.raises(ConfigError, match=r"profiles\.p\.fingerz: unknown key"):
        load_fault_profiles(bad)
    bad.write_text("profiles:\n  p: {}\n")
    with pytest.raises(ConfigError, match="'ideal' profile is required"):
        load_fault_profiles(bad)
    with pytest.raises(InputError, match=r"unknown fault profile 'nope'.*'perception'"):
        load_fault_profile("nope")
    assert main(["bench", str(BUTTONS_TREE), "--runs", "1", "--faults", "nope",
                 "--out", str(tmp_path / "x")]) == 2  # fmt: skip


def test_faults_are_drawn_per_seed_and_ideal_draws_none() -> None:
    profiles = load_fault_profiles()
    # the ideal cell: the datasheet camera, and the detector told exactly that
    assert draw_faults(profiles["ideal"], 5) == Faults(
        camera_unit=CameraUnit(), camera_calibrated=False, artwork_print=True
    )
    assert load_fault_profile("nominal") == profiles["ideal"]  # the old name still works
    for profile in profiles.values():
        assert draw_faults(profile, 5) == draw_faults(profile, 5)
    assert draw_faults(profiles["perception"], 5) != draw_faults(profiles["perception"], 6)


def test_fault_profiles_perturb_the_world_as_drawn() -> None:
    profiles, seed = load_fault_profiles(), 2
    nominal = World(seed)
    try:
        # perception: the camera noise replaced by the drawn values
        f = draw_faults(profiles["perception"], seed)
        cfg = f.world_config(load_world_config())
        assert cfg.camera.noise.depth.subpixel == f.depth_subpixel_px
        assert cfg.camera.noise.color.gain == f.color_gain
        r = profiles["perception"].camera.color_gain
        assert r[0] <= f.color_gain <= r[1]
        # friction: the pads' sliding friction in the compiled model
        f = draw_faults(profiles["friction"], seed)
        world = f.make_world(seed)
        pads = [i for i in range(world.model.ngeom) if world.model.geom(i).name.startswith("pad_")]
        assert pads
        assert world.model.geom_friction[pads, 0] == pytest.approx(1.2 * f.pad_friction_scale)
        world.close()
        # board_height: the real board as the seed draws it, raised by the shim
        f = draw_faults(profiles["board_height"], seed)
        world, flat = f.make_world(seed), dataclasses.replace(f, shim_mm=0.0).make_world(seed)
        rise = world.truth.base_T_board - flat.truth.base_T_board
        assert rise[2, 3] == pytest.approx(f.shim_mm * 1e-3, abs=2e-5)  # the mount's sag
        rise[2, 3] = 0.0
        assert np.abs(rise).max() < 1e-4
        world.close()
        flat.close()
        # objects: each free body displaced in the board frame, inside its holder's clearance
        f = draw_faults(profiles["objects"], seed)
        world = f.make_world(seed)
        board = world.config.board
        R = nominal.truth.base_T_board[:3, :3]
        clearance = {"key": board.key.holder_clearance, "plug": board.ethernet.clearance}
        for name, (dx, dy, yaw) in f.objects.items():
            moved = R.T @ (world.model.body(name).pos - nominal.model.body(name).pos)
            assert moved == pytest.approx([dx * 1e-3, dy * 1e-3, 0.0], abs=1e-9)
            c = clearance.get(name, board.battery.hole_clearance)
            assert max(abs(dx), abs(dy)) * 1e-3 <= 0.7 * c + 1e-12
            assert name.startswith("battery") or abs(yaw) > 0.0
        world.close()
    finally:
        nominal.close()


def test_calibration_faults_move_the_detector_mount_by_the_drawn_error() -> None:
    from perception.hand_eye_config import load_hand_eye

    f = draw_faults(load_fault_profile("calibration"), 4)
    assert 1.0 <= float(np.linalg.norm(f.hand_eye_mm)) <= 3.0
    assert 0.1 <= float(np.linalg.norm(f.hand_eye_deg)) <= 0.5
    calibrated = load_hand_eye().ee_T_cam.T
    used = f.detector_mount(calibrated)
    error = np.linalg.inv(calibrated) @ used
    assert error[:3, 3] * 1e3 == pytest.approx(f.hand_eye_mm)
    angle = math.degrees(rotation_angle(error[:3, :3]))
    assert angle == pytest.approx(float(np.linalg.norm(f.hand_eye_deg)), rel=1e-6)
    # the simulated cell hands that mount to the Board Detector; the true mount stays
    cell = SimCell(4, f)
    try:
        assert np.array_equal(cell.localizer.ee_T_cam, used)
        assert not np.allclose(cell.world.config.camera.mount.T, used)
    finally:
        cell.close()


def test_ray_backend_runs_the_seeds_as_local_processes_do(key_bench: Path, tmp_path: Path) -> None:
    ray = pytest.importorskip("ray")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        address = ray.get_runtime_context().gcs_address
        out = tmp_path / "ray"
        cmd = [sys.executable, "-m", "rgc.cli", "bench", str(KEY_TREE), "--runs", "2",
               "--seed-base", "3", "--ray", address, "--out", str(out)]  # fmt: skip
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        assert done.returncode in (0, 1), done.stderr
    finally:
        ray.shutdown()
    local = json.loads((key_bench / "results.json").read_text())["runs"]
    remote = json.loads((out / "results.json").read_text())
    assert [_without_wall(r) for r in remote["runs"]] == [_without_wall(r) for r in local]
    assert remote["summary"]["timing"]["backend"] == f"Ray workers at {address}"


def test_bench_refuses_bad_settings(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="--runs must be at least 1"):
        run_bench(BenchSettings(tree=BUTTONS_TREE, runs=0, out=tmp_path / "o"))
    with pytest.raises(InputError, match="does not exist"):
        run_bench(BenchSettings(tree=BUTTONS_TREE, runs=1, out=tmp_path / "no" / "o"))
    assert rgc.trials.pool.default_workers() >= 1


def test_the_error_budget_measures_each_source_alone(tmp_path: Path) -> None:
    out = tmp_path / "budget"
    code = main(["bench", str(BUTTONS_TREE), "--runs", "1", "--workers", "1", "--faults",
                 "calibration", "--error-budget", "1", "--out", str(out)])  # fmt: skip
    assert code in (0, 1)
    rows = {
        r["source"]: r
        for r in json.loads((out / "results.json").read_text())["summary"]["error_budget"]
    }
    ideal, shipped = (
        rows["(the ideal cell)"],
        rows["(as shipped: camera unit, print, calibrations)"],
    )
    hand_eye = rows["hand_eye"]
    assert ideal["localised"] == shipped["localised"] == hand_eye["localised"] == 1
    # a 1-3 mm hand-eye error moves the board estimate by millimetres, the cells by less
    assert ideal["trans_mm"]["mean"] < 1.0 < hand_eye["trans_mm"]["mean"]
    assert shipped["trans_mm"]["mean"] < 1.5 < hand_eye["trans_mm"]["mean"]
    assert "translation_mm [1.0, 3.0]" in hand_eye["ranges"]
    assert "## Error budget" in (out / "summary.md").read_text()
