"""Where the trial time goes: per skill, the simulated seconds it ran within the trial and the
wall seconds it computed there (IK, planning, detection: a real cell waits for them).

The trial is the judge's: from the blue button's latch to the stop (to the run's end where it
did not stop). A skill that started before the trial (the localization) counts only its part
inside it; a node around other nodes (Algorithm 1's retry decorator) counts only its own time
between theirs. A node's record keeps its last attempt, so a retry decorator's own time is its
children's earlier attempts: what the retries cost. Skill nodes are grouped by their name
without the ``#n`` of a repeated node (a fallback's second pick), so the median is over the
runs in which the skill ran at all. The shares are of the summed trial times, so the skills
that a few long runs spend their time in weigh as they should. In a tree without Parallel nodes
(taskboard.yaml) skills never overlap, so the shares add up to the trial time less what ran
between skills; under a Parallel (taskboard_fast.yaml's fingers opening while the arm
approaches) each child counts its own time, and the shares add up to more.
"""

from __future__ import annotations

import math
import re
import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from rgc.report import RunReport

_REPEAT = re.compile(r" #\d+$")


@dataclass(frozen=True)
class SkillTime:
    """One skill's time in the trials.

    Attributes:
        name: the skill node's name (a subtree's path, ``key/pick/down to key``).
        runs: the runs in which it ran within the trial.
        median_s: simulated seconds it ran, median over those runs.
        median_compute_s: wall seconds it computed, median over those runs.
        share: its simulated plus compute seconds over all runs' effective trial times.
    """

    name: str
    runs: int
    median_s: float
    median_compute_s: float
    share: float


@dataclass(frozen=True)
class TrialTime:
    """The trials' time, skill by skill and subtree by subtree (the first level of a name).

    Attributes:
        runs: the runs that had a trial (the blue button latched).
        median_trial_s: their effective trial time (simulated plus compute), median.
        skills: the skills, the largest share first.
        phases: the same for each subtree (``start``, ``key``, ...), the largest first.
    """

    runs: int
    median_trial_s: float | None
    skills: tuple[SkillTime, ...]
    phases: tuple[SkillTime, ...]

    def to_json(self) -> dict[str, Any]:
        def rows(items: tuple[SkillTime, ...]) -> list[dict[str, Any]]:
            return [vars(s) for s in items]

        return {
            "runs": self.runs,
            "median_trial_s": self.median_trial_s,
            "skills": rows(self.skills),
            "phases": rows(self.phases),
        }


def _window(report: RunReport) -> tuple[float, float] | None:
    start = report.judge.events.get("start_button")
    if start is None or report.judge.trial_time_s is None:
        return None
    return start, start + report.judge.trial_time_s


def _per_run(report: RunReport, window: tuple[float, float]) -> dict[str, tuple[float, float]]:
    """(simulated s, compute s) per skill name within the trial: each node's own time, less
    the nodes inside it (a retry decorator around its skills)."""
    t0, t1 = window
    spans = []
    for record in report.skills:
        if record.t_start is None:
            continue
        end = record.t_end if record.t_end is not None else (report.sim_time_s or t1)
        a, b = max(record.t_start, t0), min(end, t1)
        if b > a:
            spans.append((_REPEAT.sub("", record.name), a, b))
    sim: dict[str, float] = defaultdict(float)
    for i, (name, a, b) in enumerate(spans):
        inner = [
            (c, d)
            for j, (_, c, d) in enumerate(spans)
            if j != i and a <= c and d <= b and ((c, d) != (a, b) or j < i)
        ]
        sim[name] += (b - a) - _union(inner)
    compute: dict[str, float] = defaultdict(float)
    for call in report.compute.calls:
        if t0 <= call.t <= t1:
            compute[_REPEAT.sub("", call.who)] += call.seconds
    out = {name: (sim.get(name, 0.0), compute.get(name, 0.0)) for name in {*sim, *compute}}
    return {name: v for name, v in out.items() if v[0] > 1e-9 or v[1] > 0.0}


def _union(spans: list[tuple[float, float]]) -> float:
    """The length of the union of intervals."""
    total, end = 0.0, -math.inf
    for a, b in sorted(spans):
        if b > end:
            total += b - max(a, end)
            end = b
    return total


def _rows(runs: list[dict[str, tuple[float, float]]], total: float) -> tuple[SkillTime, ...]:
    names = {name for run in runs for name in run}
    rows = []
    for name in names:
        spent = [run[name] for run in runs if name in run]
        rows.append(
            SkillTime(
                name=name,
                runs=len(spent),
                median_s=statistics.median(s for s, _ in spent),
                median_compute_s=statistics.median(c for _, c in spent),
                share=sum(s + c for s, c in spent) / total if total > 0.0 else 0.0,
            )
        )
    return tuple(sorted(rows, key=lambda r: (-r.share, r.name)))


def trial_time(reports: Sequence[RunReport]) -> TrialTime:
    """The per-skill breakdown of the reports' trials (those without a trial are left out)."""
    runs: list[dict[str, tuple[float, float]]] = []
    phases: list[dict[str, tuple[float, float]]] = []
    trials: list[float] = []
    for report in reports:
        window = _window(report)
        if window is None:
            continue
        run = _per_run(report, window)
        runs.append(run)
        phase: dict[str, tuple[float, float]] = {}
        for name, (s, c) in run.items():
            top = name.split("/", 1)[0]
            ps, pc = phase.get(top, (0.0, 0.0))
            phase[top] = (ps + s, pc + c)
        phases.append(phase)
        effective = report.judge.effective_trial_time_s
        trials.append(effective if effective is not None else window[1] - window[0])
    total = sum(trials)
    return TrialTime(
        runs=len(runs),
        median_trial_s=statistics.median(trials) if trials else None,
        skills=_rows(runs, total),
        phases=_rows(phases, total),
    )


def markdown(t: dict[str, Any], limit: int = 15) -> list[str]:
    """A ``TrialTime.to_json()`` as Markdown: the subtrees, then the ``limit`` skills of the
    largest share."""
    if not t["runs"]:
        return ["No run reached the trial (the blue button never latched)."]
    out = [
        f"Median effective trial time {t['median_trial_s']:.1f} s over {t['runs']} runs with a"
        " trial (simulated time plus the compute a real cell waits for); the shares are of all"
        " their trial time.",
        "",
        "| subtree or skill | runs | simulated s (median) | compute s (median) | share |",
        "|---|---|---|---|---|",
    ]
    for row in t["phases"]:
        out.append(_row(f"**{row['name']}**", row))
    for row in t["skills"][:limit]:
        out.append(_row(row["name"], row))
    if len(t["skills"]) > limit:
        rest = sum(r["share"] for r in t["skills"][limit:])
        out.append(f"| {len(t['skills']) - limit} more skills | | | | {rest * 100:.0f} % |")
    return out


def _row(label: str, r: dict[str, Any]) -> str:
    return (
        f"| {label} | {r['runs']} | {r['median_s']:.2f} | {r['median_compute_s']:.2f} "
        f"| {r['share'] * 100:.0f} % |"
    )
