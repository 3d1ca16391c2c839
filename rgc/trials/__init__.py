"""``rgc bench``: many seeded runs of a tree, the paper's Tables I and II, under fault profiles.

``run_bench`` runs the seeds (``pool``), summarises the reports (``summary``), draws the figures
(``plots``) and writes ``results.json`` and ``summary.md`` (``markdown``) into the out folder.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from configs.app_baseline import load_app_baseline
from configs.errors import InputError
from rgc.trials import markdown, plots
from rgc.trials.pool import BenchJob, Progress, Report, default_workers, run_jobs
from rgc.trials.summary import PAPER_TABLE_II, TASKS, paper_row, summarize
from sim.faults import load_fault_profile
from sim.placement import check_placement, describe
from trees.paths import TREES_DIR

__all__ = ["BenchSettings", "run_bench"]


@dataclass(frozen=True)
class BenchSettings:
    """What ``rgc bench`` was asked for.

    Attributes:
        tree: the tree file (resolved).
        runs: number of runs, seeds ``seed_base .. seed_base + runs - 1``.
        out: the folder the results go to (created if its parent exists).
        workers: local processes (None: the cores; 1: in this process).
        profile: a fault profile of ``faults_path`` (default configs/faults.yaml).
        rrd_failures: run each failed seed again with a rerun recording, into out/failures/.
        ray_address: run on this Ray cluster instead of local processes.
        progress: show the progress line on stderr.
        error_budget: localise the board of this many of the seeds with each error source of
            the profile alone (``rgc.trials.budget``); 0: no error budget.
        placement: where each run's board is put (``sim.placement``): ``random`` (drawn from
            the placement region), ``taught`` or ``replaced`` (the app baseline's taught pose,
            exactly or with a person's error drawn per seed).
    """

    tree: Path
    runs: int
    out: Path
    seed_base: int = 0
    workers: int | None = None
    profile: str = "real"
    faults_path: Path | None = None
    rrd_failures: bool = False
    ray_address: str | None = None
    progress: bool = True
    error_budget: int = 0
    placement: str = "random"


def _check(settings: BenchSettings) -> None:
    if settings.runs < 1:
        raise InputError(f"--runs must be at least 1, got {settings.runs}")
    if settings.seed_base < 0:
        raise InputError(f"--seed-base must be >= 0, got {settings.seed_base}")
    if settings.error_budget < 0:
        raise InputError(f"--error-budget must be >= 0, got {settings.error_budget}")
    if settings.workers is not None and settings.workers < 1:
        raise InputError(f"--workers must be at least 1, got {settings.workers}")
    if not settings.out.parent.exists():
        raise InputError(f"{settings.out}: folder {settings.out.parent} does not exist")
    if settings.out.exists() and not settings.out.is_dir():
        raise InputError(f"{settings.out}: exists and is not a folder")
    if settings.rrd_failures and importlib.util.find_spec("rgc.recording") is None:
        raise InputError("--rrd-failures needs rgc.recording, which this install lacks")
    check_placement(settings.placement)
    if settings.placement != "random":
        load_app_baseline()  # a bad configs/app_baseline.yaml: refused before any run


def _tree_name(tree: Path) -> str:
    try:
        return str(tree.resolve().relative_to(TREES_DIR))
    except ValueError:
        return tree.name


def run_bench(settings: BenchSettings) -> dict[str, Any]:
    """Run the bench, write its files into ``settings.out``; returns the summary.

    Raises:
        InputError: bad settings, an unknown fault profile, a bad faults file.
    """
    _check(settings)
    profile = load_fault_profile(settings.profile, settings.faults_path)
    out = settings.out
    out.mkdir(exist_ok=True)
    seeds = range(settings.seed_base, settings.seed_base + settings.runs)
    jobs = [
        BenchJob(str(settings.tree), seed, settings.profile, profile, placement=settings.placement)
        for seed in seeds
    ]
    workers = min(settings.workers or default_workers(), settings.runs)
    if settings.ray_address is not None:
        backend = f"Ray workers at {settings.ray_address}"
    else:
        backend = "local processes" if workers > 1 else "process (this one)"
    progress = Progress(settings.runs, enabled=settings.progress)
    wall0 = time.perf_counter()
    reports = run_jobs(jobs, workers, progress.update, settings.ray_address)
    wall = time.perf_counter() - wall0
    summary = summarize(
        reports,
        tree=str(settings.tree),
        tree_name=_tree_name(settings.tree),
        profile=settings.profile,
        profile_description=profile.description,
        placement=describe(settings.placement),
        timing={"wall_time_s": wall, "workers": workers, "backend": backend},
    )
    if settings.error_budget:
        from rgc.trials.budget import error_budget

        ideal = load_fault_profile("ideal", settings.faults_path)
        rows = error_budget(profile, list(seeds)[: settings.error_budget], ideal)
        summary["error_budget"] = [row.to_json() for row in rows]
    if settings.rrd_failures:
        failed = [j for j, r in zip(jobs, reports, strict=True) if not r.succeeded]
        summary["recordings"] = _record(failed, reports, out, workers, settings.progress)
    figures = write_figures(out, summary)
    (out / "results.json").write_text(
        json.dumps({"summary": summary, "runs": [r.to_json() for r in reports]}, indent=1) + "\n"
    )
    (out / "summary.md").write_text(markdown.render(summary, figures))
    return summary


def _record(
    failed: list[BenchJob], reports: list[Report], out: Path, workers: int, progress: bool
) -> list[dict[str, Any]]:
    """Run the failed seeds again with a recording each (locally: the files land here)."""
    if not failed:
        return []
    folder = out / "failures"
    folder.mkdir(exist_ok=True)
    jobs = [dataclasses.replace(j, rrd=str(folder / f"seed_{j.seed}.rrd")) for j in failed]
    again = run_jobs(jobs, min(workers, len(jobs)), Progress(len(jobs), enabled=progress).update)
    first = {r.seed: r for r in reports}

    def same(a: Report, b: Report) -> bool:
        return a.status == b.status and a.failure == b.failure

    return [
        {
            "seed": j.seed,
            "rrd": str(Path(j.rrd).relative_to(out)),
            "reproduced": same(r, first[j.seed]),
        }
        for j, r in zip(jobs, again, strict=True)
    ]


def write_figures(out: Path, summary: dict[str, Any]) -> dict[str, str]:
    """success.png, trial_time.png, pose_error.png in ``out``; returns role -> file name."""
    t2, t1 = summary["table_ii"], summary["table_i"]
    name = f"{summary['profile']}, {summary['runs']} runs"
    placement = (summary.get("placement") or {}).get("name", "random")
    if placement != "random":
        name = f"{summary['profile']}, placement {placement}, {summary['runs']} runs"
    rates = [t2[task]["rate_pct"] or 0.0 for task in TASKS]
    row = paper_row(summary.get("tree_name", "")) or "Framework"
    paper = list(PAPER_TABLE_II[row][: len(TASKS)])
    plots.success_bars(
        out / "success.png",
        list(TASKS),
        rates,
        paper,
        f"Success rate per task ({name})",
        paper_label=row.lower(),
    )
    times = [t["trial_time_s"] for t in t2["trial_time_s"]["trials"]]
    plots.histogram(out / "trial_time.png", times, f"Trial time ({name})", "trial time [s]")
    pts = t1["points"]
    plots.scatter(
        out / "pose_error.png",
        [p["trans_mm"] for p in pts],
        [p["rot_deg"] for p in pts],
        f"Board pose error ({name})",
        "translation [mm]",
        "rotation [deg]",
    )
    return {
        "success": "success.png",
        "trial_time": "trial_time.png",
        "pose_error": "pose_error.png",
    }
