"""The per-skill breakdown of the trial time: clipped to the judge's trial, repeated nodes
merged, compute attributed to the skill that waited for it, medians over the runs."""

from __future__ import annotations

import pytest

from rgc.report import BoardReport, ComputeCall, ComputeReport, JudgeReport, RunReport
from rgc.skill_time import markdown, trial_time
from skills.context import SkillRecord


def _report(seed: int, start: float | None, trial: float | None, skills, calls=()) -> RunReport:
    events = {"start_button": start}
    compute = ComputeReport(tuple(ComputeCall(*c) for c in calls))
    judge = JudgeReport(
        started=start is not None, stopped=start is not None, trial_time_s=trial, events=events
    ).with_compute(compute)  # the compute inside the trial added
    return RunReport(
        seed=seed,
        tree="t.yaml",
        status="SUCCESS",
        sim_time_s=100.0,
        wall_time_s=1.0,
        board=BoardReport(),
        judge=judge,
        skills=[SkillRecord(n, "SUCCESS", 1, a, b) for n, a, b in skills],
        failure=None,
        compute=compute,
    )


def test_skill_time_counts_the_trial_only_and_merges_repeated_nodes() -> None:
    runs = [
        _report(
            1,
            start=10.0,
            trial=30.0,
            skills=[
                ("localize/refine", 0.0, 12.0),  # 2 s of it inside the trial
                ("start/press", 12.0, 14.0),
                ("key/pick", 14.0, 24.0),
                ("key/pick #2", 24.0, 30.0),  # the same skill again: 16 s in all
                ("key/retry (Algorithm 1)", 14.0, 31.0),  # around both: 1 s of its own
                ("stop/press", 31.0, 40.0),
                ("after/the stop", 40.0, 50.0),  # outside the trial
            ],
            calls=[("key/pick #2", 25.0, "ik", 0.5), ("localize/refine", 5.0, "ik", 9.0)],
        ),
        _report(
            2,
            start=5.0,
            trial=20.0,
            skills=[("start/press", 5.0, 7.0), ("key/pick", 7.0, 11.0), ("stop/press", 11.0, 25.0)],
        ),
        _report(3, start=None, trial=None, skills=[("localize/refine", 0.0, 50.0)]),
    ]
    t = trial_time(runs)
    assert t.runs == 2  # the third never started its trial
    assert t.median_trial_s == pytest.approx((30.5 + 20.0) / 2)
    rows = {r.name: r for r in t.skills}
    assert "after/the stop" not in rows and "key/pick #2" not in rows
    assert rows["key/retry (Algorithm 1)"].median_s == pytest.approx(1.0)
    assert rows["localize/refine"].runs == 1 and rows["localize/refine"].median_s == 2.0
    assert rows["localize/refine"].median_compute_s == 0.0  # its compute was before the trial
    assert rows["key/pick"].median_s == pytest.approx((16.0 + 4.0) / 2)
    assert rows["key/pick"].median_compute_s == pytest.approx((0.5 + 0.0) / 2)
    assert rows["key/pick"].share == pytest.approx((16.5 + 4.0) / 50.5)
    assert [r.name for r in t.skills[:2]] == ["stop/press", "key/pick"]  # largest share first
    assert sum(r.share for r in t.skills) == pytest.approx(1.0)  # nothing ran between skills
    phases = {p.name: p for p in t.phases}
    assert phases["key"].median_s == pytest.approx((17.0 + 4.0) / 2)
    assert set(phases) == {"localize", "start", "key", "stop"}
    md = "\n".join(markdown(t.to_json()))
    assert "| **key** | 2 | 10.50 | 0.25 | 43 % |" in md
    assert "| key/pick | 2 | 10.00 | 0.25 | 41 % |" in md


def test_no_trial_says_so() -> None:
    t = trial_time([_report(1, None, None, [("localize/refine", 0.0, 5.0)])])
    assert t.runs == 0 and t.median_trial_s is None
    assert "never latched" in markdown(t.to_json())[0]
