"""The paper's Table I for the Board Detector: board pose error over seeded placements.

For each seed the board is placed by configs/world.yaml's placement region in the simulated
cell of a fault profile (``--faults``: ``real``, the default, ``ideal``, or both as
``real,ideal``: one table each), the hand moves to the overhead pose of configs/detector.yaml
and captures one 640 x 480 RGB-D frame; every method runs on that same frame with the
CALIBRATED camera and mount (configs/camera_calibration.yaml, configs/hand_eye.yaml, as the
cell's localizer has them; ``--uncalibrated``: the intrinsics the frames report), and its
``base_T_board`` is compared with the true pose. Methods: ``paper`` (three points and their
depths), ``refined`` (robust plane through the print's depth pixels, all inliers' rays cut
with it), ``learned`` (the keypoint network's keypoints, PnP, then the depth plane as the
refined method's) and, for comparison, ``refined`` with the plane fitted to the inliers'
depths only and ``learned`` with PnP on the colour image alone. ``--touch`` adds the row of
the board refined by touch: the localisation tree (trees/tasks/localize.yaml: the camera,
then the top face and the housing's sides touched) run on the same seed. The detector's own
error (with the true mount) is shown beside. Prints a table, or one JSON object with
``--json``. Never asserts.

    python benchmarks/detector.py [--seeds 50] [--faults real|ideal|real,ideal] [--touch]
        [--uncalibrated] [--json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

import sim  # noqa: F401  (MUJOCO_GL before mujoco)
from control.executor import move_to_pose
from control.model import RobotModel
from control.motion_config import load_motion_config
from perception.board_detector import BoardDetector, DetectionError, Reason
from perception.detector_config import load_detector_config
from perception.geometry import pose_error
from rgc.backend import SimCell
from sim.faults import draw_faults, load_fault_profile

# Table I of the paper: eight trials on the real board.
PUBLISHED = {
    "rgbd": {"trans_mean_mm": 9.8, "trans_std_mm": 3.5, "rot_mean_deg": 0.72, "rot_std_deg": 0.32},
    "learning": {
        "trans_mean_mm": 9.2,
        "trans_std_mm": 3.8,
        "rot_mean_deg": 7.32,
        "rot_std_deg": 4.46,
    },
}
ROWS = {
    "paper": "paper: 3 points + depth",
    "refined": "refined: print plane + rays",
    "refined_inliers": "refined, plane of inliers only",
    "learned": "learned: keypoints + depth plane",
    "learned_pnp": "learned: keypoints + PnP only",
    "touch": "refined by touch (localize.yaml)",
}


def _detectors() -> dict[str, tuple[BoardDetector, str]]:
    cfg = load_detector_config()
    inliers = dataclasses.replace(
        cfg, refined=dataclasses.replace(cfg.refined, plane_points="inliers", min_plane_points=20)
    )
    colour_only = dataclasses.replace(cfg, learned=dataclasses.replace(cfg.learned, depth=False))
    return {
        "paper": (BoardDetector(cfg), "paper"),
        "refined": (BoardDetector(cfg), "refined"),
        "refined_inliers": (BoardDetector(inliers), "refined"),
        "learned": (BoardDetector(cfg), "learned"),
        "learned_pnp": (BoardDetector(colour_only), "learned"),
    }


def _touch(seed: int, faults: object, profile: str) -> tuple[object, object]:
    """The localisation tree's final estimate on ``seed`` and the true pose then."""
    from rgc.runner import RunOptions, run_tree
    from trees.paths import resolve_tree

    report = run_tree(
        resolve_tree("rgc:tasks/localize.yaml"),
        RunOptions(seed=seed, quiet=True, faults=faults, profile=profile),
    )
    if report.status != "SUCCESS":
        reason = report.failure.reason if report.failure else "?"
        raise DetectionError(Reason.NO_BOARD, f"the localisation tree failed: {reason}")
    return report.board.estimated_pose, report.board.true_pose


def measure(
    seeds: int,
    seed_base: int = 0,
    profile: str = "real",
    uncalibrated: bool = False,
    touch: bool = False,
) -> dict[str, object]:
    detectors = _detectors()
    faults_profile = load_fault_profile(profile)
    model, motion = RobotModel(), load_motion_config()
    keys = [*detectors, *(["touch"] if touch else [])]
    rows: dict[str, dict[str, list[float]]] = {
        k: {"t": [], "r": [], "t_det": [], "r_det": [], "time": []} for k in keys
    }
    failures: dict[str, list[str]] = {k: [] for k in keys}
    start = time.perf_counter()
    frame = None
    for seed in range(seed_base, seed_base + seeds):
        faults = draw_faults(faults_profile, seed)
        if touch:
            try:
                est, true_then = _touch(seed, faults, profile)
            except DetectionError as exc:
                failures["touch"].append(f"seed {seed}: {exc}")
            else:
                t, r = pose_error(est, true_then)
                rows["touch"]["t"].append(t * 1e3)
                rows["touch"]["r"].append(np.degrees(r))
        cell = SimCell(seed, faults)
        move_to_pose(cell.robot, model, cell.overhead, motion)
        frame = cell.camera.capture()
        true_board = cell.true_board_pose()
        true_mount = cell.world.truth.ee_T_cam
        mount, camera = cell.localizer.ee_T_cam, cell.localizer.camera
        cell.close()
        if uncalibrated:
            camera = None
        for key, (det, method) in detectors.items():
            try:
                d = det.detect(frame, mount, method, camera=camera)
            except DetectionError as exc:
                failures[key].append(f"seed {seed}: {exc}")
                continue
            t, r = pose_error(d.base_T_board, true_board)
            td, rd = pose_error(frame.base_T_ee @ true_mount @ d.cam_T_board, true_board)
            row = rows[key]
            row["t"].append(t * 1e3)
            row["r"].append(np.degrees(r))
            row["t_det"].append(td * 1e3)
            row["r_det"].append(np.degrees(rd))
            row["time"].append(d.time_s * 1e3)
    out: dict[str, object] = {
        "seeds": seeds,
        "seed_base": seed_base,
        "profile": profile,
        "calibrated_camera": not uncalibrated,
        "image_px": f"{frame.intrinsics.width}x{frame.intrinsics.height}" if frame else None,
        "wall_time_s": round(time.perf_counter() - start, 2),
    }
    for key, row in rows.items():
        ok = len(row["t"])
        out[f"{key}_detections"] = ok
        out[f"{key}_failures"] = len(failures[key])
        if not ok:
            continue
        for name, values, unit in (
            ("trans", row["t"], "mm"),
            ("rot", row["r"], "deg"),
            ("detector_trans", row["t_det"], "mm"),
            ("detector_rot", row["r_det"], "deg"),
        ):
            if not values:
                continue
            v = np.asarray(values)
            out[f"{key}_{name}_mean_{unit}"] = round(float(v.mean()), 4)
            out[f"{key}_{name}_std_{unit}"] = round(float(v.std()), 4)
            out[f"{key}_{name}_max_{unit}"] = round(float(v.max()), 4)
        if row["time"]:
            out[f"{key}_time_median_ms"] = round(float(np.median(row["time"])), 2)
    for name, figures in PUBLISHED.items():
        for k, v in figures.items():
            out[f"published_{name}_{k}"] = v
    out["failure_messages"] = [m for k in failures for m in failures[k]]
    return out


def _print(r: dict[str, object], profile: str, uncalibrated: bool) -> None:
    def value(key: str, name: str, unit: str) -> str:
        if f"{key}_{name}_mean_{unit}" not in r:
            return "-"
        return f"{r[f'{key}_{name}_mean_{unit}']:.2f} ± {r[f'{key}_{name}_std_{unit}']:.2f}"

    print(
        f"Table I: task board pose error, {r['seeds']} seeds from {r['seed_base']}, "
        f"{r['image_px']} RGB-D, fault profile {profile}, "
        + ("uncalibrated camera" if uncalibrated else "the cell's camera model and mount")
    )
    head = ("method", "translation mm", "rotation deg", "(detector alone)", "median ms", "failed")
    print(f"{head[0]:34s} {head[1]:>15s} {head[2]:>14s} {head[3]:>30s} {head[4]:>9s} {head[5]:>6s}")
    for key, label in ROWS.items():
        if f"{key}_failures" not in r:
            continue
        alone = f"{value(key, 'detector_trans', 'mm')} mm, {value(key, 'detector_rot', 'deg')}°"
        ms = r.get(f"{key}_time_median_ms")
        print(
            f"{label:34s} {value(key, 'trans', 'mm'):>15s} {value(key, 'rot', 'deg'):>14s} "
            f"{alone:>30s} {'-' if ms is None else f'{ms:.0f}':>9s} "
            f"{r[f'{key}_failures']:>6d}"
        )
    for name, label in (
        ("rgbd", "paper, RGB-D (real board)"),
        ("learning", "paper, learning-based"),
    ):
        p = PUBLISHED[name]
        t = f"{p['trans_mean_mm']:.1f} ± {p['trans_std_mm']:.1f}"
        rot = f"{p['rot_mean_deg']:.2f} ± {p['rot_std_deg']:.2f}"
        print(f"{label:34s} {t:>15s} {rot:>14s}")
    print("targets: refined <= 1.5 mm / 0.2 deg, paper <= 5 mm / 0.5 deg; detection <= 100 ms")
    for m in r["failure_messages"]:
        print(f"  {m}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=50, help="number of seeded placements")
    parser.add_argument("--seed-base", type=int, default=0, help="first seed")
    parser.add_argument(
        "--faults", default="real", help="fault profile, or several: real,ideal (default: real)"
    )
    parser.add_argument(
        "--uncalibrated", action="store_true", help="the intrinsics frames report, no lens model"
    )
    parser.add_argument(
        "--touch", action="store_true", help="add the row refined by touch (localize.yaml)"
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    profiles = [p.strip() for p in args.faults.split(",") if p.strip()]
    results = {
        p: measure(args.seeds, args.seed_base, p, args.uncalibrated, args.touch) for p in profiles
    }
    if args.json:
        print(json.dumps(results[profiles[0]] if len(profiles) == 1 else results))
        return
    for i, profile in enumerate(profiles):
        if i:
            print()
        _print(results[profile], profile, args.uncalibrated)


if __name__ == "__main__":
    main()
