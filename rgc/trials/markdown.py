"""summary.md: the bench's summary as Markdown tables beside the paper's, with its figures."""

from __future__ import annotations

from typing import Any

from rgc import skill_time
from rgc.trials.summary import PAPER_TABLE_I, PAPER_TABLE_II, TASKS, paper_row

DASH = "–"


def _num(v: float | None, digits: int = 1) -> str:
    return DASH if v is None else f"{v:.{digits}f}"


def _pm(s: dict[str, float | None], digits: int) -> str:
    if s["mean"] is None:
        return DASH
    return f"{s['mean']:.{digits}f} ± {s['std']:.{digits}f} (max {s['max']:.{digits}f})"


def _seeds(seeds: list[int]) -> str:
    """``0–19`` for a contiguous range, else the list."""
    if not seeds:
        return "none"
    if seeds == list(range(seeds[0], seeds[0] + len(seeds))) and len(seeds) > 2:
        return f"{seeds[0]}–{seeds[-1]}"
    return ", ".join(map(str, seeds))


def _clock(seconds: float) -> str:
    m, s = divmod(round(seconds), 60)
    return f"{m} min {s:02d} s" if m else f"{s} s"


def render(s: dict[str, Any], figures: dict[str, str]) -> str:
    """The Markdown of summary ``s``; ``figures`` maps a figure's role to its file name."""
    n, t2, t1 = s["runs"], s["table_ii"], s["table_i"]
    timing = s["timing"]
    placement = s.get("placement") or {"name": "random", "description": ""}
    lines = [
        f"# rgc bench: `{s['tree_name']}`, fault profile `{s['profile']}`, {n} runs",
        "",
        f"- Tree: `{s['tree']}`",
        f"- Fault profile `{s['profile']}`: {s['profile_description'] or DASH}",
        f"- Board placement `{placement['name']}`: {_placement(placement)}",
        f"- Seeds: {_seeds(s['seeds'])}",
        f"- Runs: {s['succeeded_runs']}/{n} succeeded (tree status), "
        f"{s['complete_trials']}/{n} complete trials (judge stopped on the red button)",
        f"- Wall time: {_clock(timing['wall_time_s'])} on {timing['workers']} "
        f"{timing['backend']}; per run {_num(s['run_wall_time_s']['mean'])} s wall, "
        f"{_num(s['run_sim_time_s']['mean'])} s simulated, "
        f"{_num(s['run_compute_time_s']['mean'], 2)} s computing (detection, IK, planning; "
        "means)",
        f"- Commit: {', '.join(f'`{c}`' for c in s['commits']) or DASH}",
        "",
        "## Table II: success rate per task [%] (judge) and trial time [s]",
        "",
        "| | Button | Key | LAN | Battery | Time [s] |",
        "|---|---|---|---|---|---|",
    ]
    rates = [_num(t2[task]["rate_pct"]) for task in TASKS]
    tt = t2["trial_time_s"]
    time_cell = (
        DASH
        if tt["mean"] is None
        else f"{tt['mean']:.1f} mean, {tt['median']:.1f} median ({tt['n']} trials)"
    )
    row = paper_row(s["tree_name"])
    lines.append(
        f"| **this bench{': ' + row if row else ''}** (`{s['tree_name']}`, placement "
        f"{placement['name']}, {s['profile']}, {n} runs) | "
        + " | ".join(rates)
        + f" | {time_cell} |"
    )
    for who, paper in PAPER_TABLE_II.items():
        lines.append(f"| paper: {who} (10 runs) | " + " | ".join(f"{v:g}" for v in paper) + " |")
    lines += [
        "",
        "The measured row is the tree above (the paper's row it measures, where it is one: "
        "`app.yaml` the App, an app taught at one board pose; `taskboard*.yaml` the "
        "Framework) with the board placed as the bench's placement says: `random` anywhere in "
        "the placement region (the paper's framework runs moved the board at random), "
        "`taught` exactly where the app was taught, `replaced` there as a person puts it back "
        "(the paper's app runs kept the board at its pose).",
        "",
        "Counted as the paper does: successful task executions over attempts, every run an "
        "attempt of every task (also when the tree stopped before it). The judge is the board's "
        "firmware: it latches the stop button only once every task is done, and the trial time "
        "is that of the complete trials.",
        "",
        "Effective trial time (a real cell waits for detection, IK and planning, which happen "
        "at frozen simulated time here): "
        + (
            DASH
            if s["table_ii"]["effective_trial_time_s"]["mean"] is None
            else f"{s['table_ii']['effective_trial_time_s']['mean']:.1f} s mean, "
            f"{s['table_ii']['effective_trial_time_s']['median']:.1f} s median"
        )
        + ".",
        "",
        "| task | judge events | successes / attempts | runs with all of them |",
        "|---|---|---|---|",
    ]
    for task in TASKS:
        row = t2[task]
        lines.append(
            f"| {task} | {', '.join(row['events'])} | {row['successes']}/{row['attempts']} "
            f"| {row['runs_all']}/{n} |"
        )
    lines += ["", _figure(figures, "success", "success per task"),
              _figure(figures, "trial_time", "trial time")]  # fmt: skip
    if s.get("trial_time"):
        lines += ["", "## Where the trial time goes", "", *skill_time.markdown(s["trial_time"])]
    lines += [
        "",
        "## Table I: board pose error (Board Detector, eq. (1))",
        "",
        "| | translational error [mm] | rotational error [deg] | runs |",
        "|---|---|---|---|",
        f"| **this bench: vision only** | {_pm(t1['vision']['trans_mm'], 2)} "
        f"| {_pm(t1['vision']['rot_deg'], 3)} | {t1['vision']['n']}/{n} localised |",
        *_method_rows(t1.get("methods", {})),
        f"| **this bench: refined by touch** (the run's last estimate) "
        f"| {_pm(t1['trans_mm'], 2)} | {_pm(t1['rot_deg'], 3)} "
        f"| {t1['refined_runs']}/{n} refined |",
    ]
    for who, (tm, ts, rm, rs) in PAPER_TABLE_I.items():
        lines.append(f"| paper: {who} | {tm:g} ± {ts:g} | {rm:g} ± {rs:g} | 8 |")
    lines += ["", "Mean ± sample standard deviation against the simulator's true board pose. "
              "The method rows are each detector method on the frame of the run's first "
              "detection (the run itself used only the one configs/detector.yaml names).",
              "", _figure(figures, "pose_error", "board pose error")]  # fmt: skip
    lines += _budget(s.get("error_budget"))
    lines += _retries(s["retry_adapt"])
    lines += _searches(s.get("searches"), s.get("recoveries"))
    lines += _agreement(s["agreement"])
    lines += _failures(s["failures"])
    if s.get("recordings"):
        lines += ["", "## Recordings of the failed runs", ""]
        for rec in s["recordings"]:
            lines.append(
                f"- seed {rec['seed']}: `{rec['rrd']}`"
                + ("" if rec["reproduced"] else " (the recorded run ended differently)")
            )
    lines += ["", "## Seeds", "", f"All: {_seeds(s['seeds'])}.",
              f"Failed: {_seeds(s['failed_seeds'])}.", ""]  # fmt: skip
    return "\n".join(lines)


def _placement(p: dict[str, Any]) -> str:
    text = p.get("description") or DASH
    if "taught" in p:
        t = p["taught"]
        text += f" (taught at {t['xyz']} m, yaw {t['yaw_deg']:g} deg: configs/app_baseline.yaml)"
    return text


#: Table I's labels of the detector methods
METHOD_LABELS = {
    "paper": "RGB-D, the paper's three points",
    "refined": "RGB-D, refined (print plane + rays)",
    "learned": "learned keypoints (DOPE-style)",
}


def _method_rows(methods: dict[str, Any]) -> list[str]:
    rows = []
    for name, m in methods.items():
        failed = m["frames"] - m["n"]
        rows.append(
            f"| this bench, first frame: {METHOD_LABELS.get(name, name)} "
            f"| {_pm(m['trans_mm'], 2)} | {_pm(m['rot_deg'], 3)} "
            f"| {m['n']}/{m['frames']} found" + (f", {failed} failed" if failed else "") + " |"
        )
    return rows


def _budget(rows: list[dict[str, Any]] | None) -> list[str]:
    if not rows:
        return []
    out = [
        "",
        "## Error budget: each error source alone, its effect on the board pose",
        "",
        "The Board Detector from the overhead view of the first seeds, with one source of the "
        "profile at a time (drawn per seed as in the bench), against the true board pose.",
        "",
        "| source | drawn from | translation [mm] mean (max) | rotation [deg] mean (max) "
        "| localised |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        t, a = r["trans_mm"], r["rot_deg"]
        n = r["localised"] + len(r["failed_seeds"])
        out.append(
            f"| {r['source']} | {r['ranges'] or DASH} | {_num(t['mean'], 2)} ({_num(t['max'], 2)})"
            f" | {_num(a['mean'], 3)} ({_num(a['max'], 3)}) | {r['localised']}/{n} |"
        )
    return out


def _figure(figures: dict[str, str], role: str, alt: str) -> str:
    return f"![{alt}]({figures[role]})" if role in figures else ""


def _retries(rows: list[dict[str, Any]]) -> list[str]:
    out = ["", "## RetryAdaptPose (Algorithm 1): retries", ""]
    if not rows:
        return [*out, "No RetryAdaptPose node ran."]
    out += [
        "| node | runs | runs with retries | retries (most attempts) | saved the task "
        "| exhausted |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(
            f"| {r['node']} | {r['runs']} | {r['retried_runs']} | {r['retries']} "
            f"({r['max_attempts']}) | {r['saved']} | {r['exhausted']} |"
        )
    out += [
        "",
        "Saved: succeeded after at least one retry and the judge latched the task. The paper's "
        "error handler adapted the key insertion pose in 7 of its 10 runs.",
    ]
    return out


def _searches(searches: list[dict[str, Any]] | None, rec: dict[str, Any] | None) -> list[str]:
    out = ["", "## Spiral searches and task recoveries", ""]
    if searches:
        out += ["| Insert node | found by the spiral | radius median [mm] | max [mm] |",
                "|---|---|---|---|"]  # fmt: skip
        for r in searches:
            out.append(f"| {r['node']} | {r['found']} | {r['median_mm']:.1f} | {r['max_mm']:.1f} |")
    else:
        out.append("No spiral search found a hole.")
    if rec and rec["rows"]:
        out += ["", "| task | recovery | ran | saved the task |", "|---|---|---|---|"]
        for r in rec["rows"]:
            out.append(f"| {r['task']} | {r['recovery']} | {r['ran']} | {r['saved']} |")
        out += ["", f"Complete trials that needed a recovery: "
                f"{rec['complete_trials_with_a_recovery']}."]  # fmt: skip
    else:
        out += ["", "No task needed a recovery."]
    return out


def _agreement(a: dict[str, Any]) -> list[str]:
    out = [
        "",
        "## What the skills believed against what the judge saw",
        "",
        "| task (judge event) | skills' subtree | both done | skills only | judge only "
        "| neither | agree [%] |",
        "|---|---|---|---|---|---|---|",
    ]
    for event, c in a["events"].items():
        out.append(
            f"| {event} | `{c['subtree']}` | {c['both']} | {c['skills_only']} | "
            f"{c['judge_only']} | {c['neither']} | {_num(c['agree_pct'])} |"
        )
    if (c := a["run"]) is not None:
        out.append(
            f"| whole run: tree SUCCESS vs complete trial | (root) | {c['both']} | "
            f"{c['skills_only']} | {c['judge_only']} | {c['neither']} | {_num(c['agree_pct'])} |"
        )
    out += [
        "",
        "Skills only: every skill of the subtree reported SUCCESS but the judge did not latch "
        "the task (a false belief). Judge only: the task was done although a skill of its "
        "subtree failed or never ran. Tasks whose subtree the tree lacks are left out.",
    ]
    return out


def _failures(f: dict[str, Any]) -> list[str]:
    out = ["", "## Failures", ""]
    if not f["runs"]:
        return [*out, "None."]
    out += ["| skill | runs |", "|---|---|"]
    out += [f"| {skill} | {count} |" for skill, count in f["by_skill"].items()]
    # a board put back by a person (placement replaced): where the person put it
    placed = any(r.get("person_error") for r in f["runs"])
    head = "| seed | skill | reason | judge points |" + (" board put back |" if placed else "")
    out += ["", head, "|---|---|---|---|" + ("---|" if placed else "")]
    for r in f["runs"]:
        reason = r["reason"].replace("|", "\\|").replace("\n", " ")
        if len(reason) > 160:
            reason = reason[:157] + "..."
        row = f"| {r['seed']} | {r['skill'] or DASH} | {reason} | {r['points']} |"
        if placed:
            row += f" {_person_error(r.get('person_error'))} |"
        out.append(row)
    return out


def _person_error(e: dict[str, float] | None) -> str:
    if not e:
        return DASH
    return f"x {e['dx_mm']:+.1f} mm, y {e['dy_mm']:+.1f} mm, yaw {e['dyaw_deg']:+.2f} deg"
