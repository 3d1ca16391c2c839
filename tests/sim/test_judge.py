"""The emulated stopwatch firmware, fed with switch samples (no physics here)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import pytest

from sim.judge import DEBOUNCE_S, EVENTS, Judge

DT = 0.001


@dataclass(frozen=True)
class Switches:
    button_blue: bool = False
    button_red: bool = False
    key_switch: bool = False
    key_in_holder: bool = True
    plug_in_start: bool = True
    plug_in_target: bool = False
    battery_in_cradle: tuple[bool, bool] = (True, True)
    battery_in_storage: tuple[bool, bool] = (False, False)


def feed(judge: Judge, t0: float, duration: float, s: Switches) -> float:
    """Sample ``s`` every ms from t0 for ``duration`` s; return the end time."""
    n = round(duration / DT)
    for i in range(n):
        judge.update(t0 + i * DT, s)
    return t0 + n * DT


def test_blue_press_starts_the_trial_with_plug_and_key_in_start() -> None:
    judge = Judge()
    t = feed(judge, 0.0, 0.5, Switches())
    assert not judge.started
    feed(judge, t, 0.05, Switches(button_blue=True))
    assert judge.started
    assert judge.report(t + 0.05)["events"]["start_button"] == pytest.approx(t + DEBOUNCE_S)


@pytest.mark.parametrize("moved", [{"plug_in_start": False}, {"key_in_holder": False}])
def test_blue_press_is_ignored_unless_plug_and_key_are_in_start(moved: dict) -> None:
    judge = Judge()
    feed(judge, 0.0, 0.1, Switches(button_blue=True, **moved))
    assert not judge.started
    assert judge.points == 0


def test_a_bounce_shorter_than_the_debounce_time_is_ignored() -> None:
    judge = Judge()
    feed(judge, 0.0, DEBOUNCE_S / 2, Switches(button_blue=True))
    feed(judge, DEBOUNCE_S / 2, 0.1, Switches())
    assert not judge.started


def run_full_trial(judge: Judge, press_red_early: bool = False) -> float:
    s = Switches()
    t = feed(judge, 0.0, 0.1, replace(s, button_blue=True))
    t = feed(judge, t, 1.0, s)
    if press_red_early:
        t = feed(judge, t, 0.1, replace(s, button_red=True))
    s = replace(s, key_switch=True)
    t = feed(judge, t, 0.1, s)
    s = replace(s, key_switch=False, plug_in_start=False, plug_in_target=True)
    t = feed(judge, t, 0.1, s)
    s = replace(s, battery_in_cradle=(False, True))
    t = feed(judge, t, 0.1, s)
    s = replace(s, battery_in_storage=(True, False), battery_in_cradle=(False, False))
    t = feed(judge, t, 0.1, s)
    s = replace(s, battery_in_storage=(True, True))
    t = feed(judge, t, 0.1, s)
    return feed(judge, t, 0.1, replace(s, button_red=True))


def test_a_full_trial_latches_every_event_and_scores_20_points() -> None:
    judge = Judge()
    t = run_full_trial(judge)
    report = judge.report(t)
    assert report["started"] and report["stopped"] and not report["timed_out"]
    assert report["points"] == 20
    times = [report["events"][e] for e in EVENTS]
    assert all(x is not None for x in times)
    assert times == sorted(times[:1]) + times[1:]  # start first
    assert report["trial_time_s"] == pytest.approx(
        report["events"]["stop_button"] - report["events"]["start_button"]
    )
    # the stopwatch is frozen once stopped
    assert judge.trial_time(t + 100.0) == report["trial_time_s"]


def test_red_before_all_tasks_does_not_stop_the_trial() -> None:
    judge = Judge()
    s = Switches()
    t = feed(judge, 0.0, 0.1, replace(s, button_blue=True))
    t = feed(judge, t, 0.2, replace(s, button_red=True, key_switch=True))
    assert judge.started and not judge.stopped
    assert judge.report(t)["events"]["stop_button"] is None


def test_the_trial_times_out_after_600_s() -> None:
    judge = Judge(time_limit=2.0)
    t = feed(judge, 0.0, 0.1, Switches(button_blue=True))
    feed(judge, t, 2.5, Switches())
    report = judge.report(t + 2.5)
    assert report["timed_out"] and not report["stopped"]
    assert report["trial_time_s"] == pytest.approx(2.0, abs=2 * DT)
    assert Judge().time_limit == 600.0


def test_snapshot_and_restore_round_trip() -> None:
    judge = Judge()
    t = feed(judge, 0.0, 0.1, Switches(button_blue=True))
    snap = judge.snapshot()
    feed(judge, t, 0.1, Switches(key_switch=True))
    assert "key" in judge.mem.latched
    judge.restore(snap)
    assert "key" not in judge.mem.latched and judge.started
