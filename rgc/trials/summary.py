"""The bench's summary: the paper's Tables I and II from the run reports, and what else a
robustness claim needs (Algorithm 1's retries, skills against the judge, the failures).

Success is the judge's (the board's firmware, DESIGN.md), counted as the paper does (Section
IV-B): successful task executions over task attempts, two attempts a run for the buttons
(start and stop) and for the batteries (two cells), one for the key and the LAN plug. Every run
counts as an attempt of every task, also when the tree stopped before reaching it.
"""

from __future__ import annotations

import statistics
from collections import Counter
from collections.abc import Sequence
from typing import Any

from rgc.report import RunReport
from rgc.skill_time import trial_time
from rgc.trials.recovery import recoveries, searches

Report = RunReport

#: Table II's tasks and the judge's events that count for each (one attempt per event)
TASKS: dict[str, tuple[str, ...]] = {
    "Button": ("start_button", "stop_button"),
    "Key": ("key",),
    "LAN": ("plug",),
    "Battery": ("battery_1", "battery_2"),
}
#: the paper's Table II: success rate per task (%) and time (s)
PAPER_TABLE_II: dict[str, tuple[float, float, float, float, float]] = {
    "Human": (100, 100, 100, 100, 16),
    "Framework": (100, 90, 100, 85, 153),
    "App": (100, 100, 100, 75, 193),
}
#: the shipped trees whose bench is a measured row of the paper's Table II: the app baseline
#: (an app taught at one board pose) and the framework (the trees that localise the board)
PAPER_ROW_OF_TREE: dict[str, str] = {
    "app.yaml": "App",
    "taskboard.yaml": "Framework",
    "taskboard_fast.yaml": "Framework",
}


def paper_row(tree_name: str) -> str | None:
    """The row of the paper's Table II that a bench of ``tree_name`` measures, or None."""
    return PAPER_ROW_OF_TREE.get(tree_name)


#: the paper's Table I: translation mean, std (mm), rotation mean, std (deg), over 8 trials
PAPER_TABLE_I: dict[str, tuple[float, float, float, float]] = {
    "RGB-D": (9.8, 3.5, 0.72, 0.32),
    "Learning-based": (9.2, 3.8, 7.32, 4.46),
}
#: each judge event and the prefix of the skill records (node names) of the subtree of
#: trees/taskboard.yaml that does it: what the skills believed about that task
EVENT_SUBTREES: dict[str, str] = {
    "start_button": "start/",
    "key": "key/",
    "plug": "plug/",
    "battery_1": "batteries/cell 1/",
    "battery_2": "batteries/cell 2/",
    "stop_button": "stop/",
}
#: the Board Detector's methods in Table I's order (rgc.method_comparison)
METHOD_ORDER = ("paper", "refined", "learned")
#: RetryAdaptPose nodes (Algorithm 1) are named so in the trees
RETRY_MARK = "(Algorithm 1)"


def _stats(values: Sequence[float]) -> dict[str, float | None]:
    """Mean, sample standard deviation (0 for one value), median and max; None if empty."""
    if not values:
        return {"mean": None, "std": None, "median": None, "max": None}
    return {
        "mean": statistics.fmean(values),
        "std": statistics.stdev(values) if len(values) > 1 else 0.0,
        "median": statistics.median(values),
        "max": max(values),
    }


def _event_of(node: str) -> str | None:
    for event, prefix in EVENT_SUBTREES.items():
        if node.startswith(prefix):
            return event
    return None


def _believed(report: Report, prefix: str) -> bool | None:
    """Did the subtree's skills believe it succeeded? None: the tree has no such subtree.

    Believed: its skills ran, none is left running, and the last one to end succeeded (a
    sequence ends with its last child; a fallback that recovered ends with a success).
    """
    records = [s for s in report.skills if s.name.startswith(prefix)]
    if not records:
        return None
    started = [s for s in records if s.t_start is not None]
    if not started or any(s.t_end is None for s in started):
        return False
    return max(started, key=lambda s: s.t_end).status == "SUCCESS"


def table_ii(reports: Sequence[Report]) -> dict[str, Any]:
    """Success per task (judge) and the trial time of the complete trials."""
    out: dict[str, Any] = {}
    for task, events in TASKS.items():
        latched = [[r.judge.events[e] is not None for e in events] for r in reports]
        successes = sum(map(sum, latched))
        attempts = len(events) * len(reports)
        out[task] = {
            "events": list(events),
            "successes": successes,
            "attempts": attempts,
            "rate_pct": 100.0 * successes / attempts if attempts else None,
            "runs_all": sum(all(x) for x in latched),
        }
    trials = [
        {
            "seed": r.seed,
            "trial_time_s": r.judge.trial_time_s,
            "effective_trial_time_s": r.judge.effective_trial_time_s,
        }
        for r in reports
        if r.judge.stopped
    ]
    times = [t["trial_time_s"] for t in trials]
    out["trial_time_s"] = {"n": len(times), **_stats(times), "trials": trials}
    effective = [t["effective_trial_time_s"] for t in trials if t["effective_trial_time_s"]]
    out["effective_trial_time_s"] = {"n": len(effective), **_stats(effective)}
    return out


def _methods(reports: Sequence[Report]) -> dict[str, dict[str, Any]]:
    """Every detector method on each run's first frame (rgc.method_comparison): its errors
    over the runs where it found the board, and on how many runs it did not."""
    names = sorted({m for r in reports for m in r.board.methods}, key=METHOD_ORDER.index)
    out: dict[str, dict[str, Any]] = {}
    for name in names:
        tried = [r for r in reports if name in r.board.methods]
        errors = [r.board.method_error(name) for r in tried]
        found = [(t, d) for t, d in errors if t is not None and d is not None]
        out[name] = {
            "frames": len(tried),
            "n": len(found),
            "failures": sorted({f for r in tried if (f := r.board.methods[name].failure)}),
            "trans_mm": _stats([t for t, _ in found]),
            "rot_deg": _stats([d for _, d in found]),
        }
    return out


def table_i(reports: Sequence[Report]) -> dict[str, Any]:
    """Board pose error (mean, sample std, median, max) over the runs that localised it: the
    run's last estimate (refined by touch and by the tasks' successes) and, as ``vision``,
    the camera's alone."""
    located = [r for r in reports if r.board.trans_error_mm is not None]
    seen = [r for r in located if r.board.vision_trans_error_mm is not None]
    return {
        "n": len(located),
        "trans_mm": _stats([r.board.trans_error_mm for r in located]),
        "rot_deg": _stats([r.board.rot_error_deg for r in located]),
        "vision": {
            "n": len(seen),
            "trans_mm": _stats([r.board.vision_trans_error_mm for r in seen]),
            "rot_deg": _stats([r.board.vision_rot_error_deg for r in seen]),
        },
        "refined_runs": sum(len(r.board.updates) > 1 for r in located),
        "methods": _methods(reports),
        "points": [
            {
                "seed": r.seed,
                "trans_mm": r.board.trans_error_mm,
                "rot_deg": r.board.rot_error_deg,
            }
            for r in located
        ],
    }


def retry_adapt(reports: Sequence[Report]) -> list[dict[str, Any]]:
    """Per RetryAdaptPose node: how often it ran, retried, and saved or lost its task.

    A retry saved the task when the node succeeded after at least one retry and the judge
    latched the node's task (for nodes outside the subtrees of EVENT_SUBTREES: the node
    succeeded after a retry).
    """
    nodes: dict[str, dict[str, Any]] = {}
    for r in reports:
        events = r.judge.events
        for s in r.skills:
            if RETRY_MARK not in s.name or s.t_start is None:
                continue
            row = nodes.setdefault(
                s.name,
                {
                    "node": s.name,
                    "event": _event_of(s.name),
                    "runs": 0,
                    "retried_runs": 0,
                    "retries": 0,
                    "max_attempts": 0,
                    "saved": 0,
                    "exhausted": 0,
                },
            )
            retries = max(s.attempts - 1, 0)
            row["runs"] += 1
            row["retries"] += retries
            row["retried_runs"] += retries > 0
            row["max_attempts"] = max(row["max_attempts"], s.attempts)
            latched = row["event"] is None or events[row["event"]] is not None
            row["saved"] += retries > 0 and s.status == "SUCCESS" and latched
            row["exhausted"] += s.status == "FAILURE"
    return list(nodes.values())


def agreement(reports: Sequence[Report]) -> dict[str, Any]:
    """What the skills believed against what the judge latched, per task and per run.

    Per judge event: its subtree's records all SUCCESS (believed) or not, against the event
    latched or not; events whose subtree is not in the tree are left out. Per run (only for
    whole-board trees, those with the stop subtree): the tree's status against a complete
    trial (the judge stopped); None otherwise.
    """
    events: dict[str, Any] = {}
    for event, prefix in EVENT_SUBTREES.items():
        counts = Counter()
        for r in reports:
            believed = _believed(r, prefix)
            if believed is None:
                continue
            latched = r.judge.events[event] is not None
            counts[(believed, latched)] += 1
        if counts:
            events[event] = _cells(counts) | {"subtree": prefix}
    runs = Counter((r.status == "SUCCESS", bool(r.judge.stopped)) for r in reports)
    return {"events": events, "run": _cells(runs) if "stop_button" in events else None}


def _cells(counts: Counter) -> dict[str, Any]:
    total = sum(counts.values())
    agree = counts[(True, True)] + counts[(False, False)]
    return {
        "both": counts[(True, True)],
        "skills_only": counts[(True, False)],
        "judge_only": counts[(False, True)],
        "neither": counts[(False, False)],
        "agree_pct": 100.0 * agree / total if total else None,
    }


def failures(reports: Sequence[Report]) -> dict[str, Any]:
    failed = [r for r in reports if r.status != "SUCCESS"]
    runs = [
        {
            "seed": r.seed,
            "skill": r.failure.skill if r.failure else "",
            "reason": r.failure.reason if r.failure else "",
            "points": r.judge.points,
            "person_error": (r.placement or {}).get("person_error"),
        }
        for r in failed
    ]
    return {
        "by_skill": dict(Counter(f["skill"] or "(outside the tree)" for f in runs).most_common()),
        "runs": runs,
    }


def summarize(reports: Sequence[Report], **about: Any) -> dict[str, Any]:
    """Everything summary.md shows, as data; ``about`` (tree, profile, timing, ...) is kept."""
    walls = [r.wall_time_s for r in reports if r.wall_time_s is not None]
    sims = [r.sim_time_s for r in reports if r.sim_time_s is not None]
    return {
        **about,
        "runs": len(reports),
        "seeds": [r.seed for r in reports],
        "succeeded_runs": sum(r.status == "SUCCESS" for r in reports),
        "complete_trials": sum(bool(r.judge.stopped) for r in reports),
        "failed_seeds": [r.seed for r in reports if r.status != "SUCCESS"],
        "table_ii": table_ii(reports),
        "trial_time": trial_time(reports).to_json(),
        "table_i": table_i(reports),
        "retry_adapt": retry_adapt(reports),
        "searches": searches(reports),
        "recoveries": recoveries(reports),
        "agreement": agreement(reports),
        "failures": failures(reports),
        "run_wall_time_s": _stats(walls),
        "run_sim_time_s": _stats(sims),
        "run_compute_time_s": _stats([r.compute.total_s for r in reports if r.sim_time_s]),
        "commits": sorted({r.commit for r in reports if r.commit}),
    }
