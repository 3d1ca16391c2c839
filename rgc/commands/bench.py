"""`rgc bench`: N seeded runs of a tree in parallel, the paper's Tables I and II, faults.

Writes results.json (every report and the summary), summary.md and its PNG figures into
``--out``. Exit 0 when every run succeeded, 1 when any failed (the files are written either
way), 2 on bad input.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from rgc.trials import BenchSettings, run_bench
from rgc.trials.summary import TASKS
from trees.paths import resolve_tree


def _pct(v: float | None) -> str:
    return "-" if v is None else f"{v:.0f} %"


def run(args: argparse.Namespace) -> int:
    settings = BenchSettings(
        tree=resolve_tree(args.tree),
        runs=args.runs,
        out=Path(args.out),
        seed_base=args.seed_base,
        workers=args.workers,
        profile=args.faults,
        rrd_failures=args.rrd_failures,
        ray_address=args.ray,
        error_budget=args.error_budget,
        placement=args.placement,
    )
    s = run_bench(settings)
    t2, t1 = s["table_ii"], s["table_i"]
    rates = ", ".join(f"{task} {_pct(t2[task]['rate_pct'])}" for task in TASKS)
    tt, trans, rot = t2["trial_time_s"], t1["trans_mm"], t1["rot_deg"]
    where = "" if settings.placement == "random" else f", placement {settings.placement}"
    print(
        f"{s['succeeded_runs']}/{s['runs']} runs succeeded ({s['profile']}{where}): {rates}; trial "
        + ("time -" if tt["mean"] is None else f"time {tt['mean']:.1f} s mean")
        + "; board error "
        + ("-" if trans["mean"] is None else f"{trans['mean']:.2f} mm, {rot['mean']:.3f} deg")
        + f"; wall {s['timing']['wall_time_s']:.0f} s"
    )
    print(f"wrote {settings.out / 'summary.md'} and {settings.out / 'results.json'}")
    return 0 if s["succeeded_runs"] == s["runs"] else 1
