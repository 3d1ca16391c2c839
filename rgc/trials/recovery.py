"""What the bench counts of the skills that find by touch what the camera got wrong: the
insertions' spiral searches (how far from where the belief put the hole each part went in)
and the task-level recoveries (a failed pick or insertion tried once more) that saved a task.

Read from the skill records of the reports: an Insert's message names the radius where the
part went in ("found at r 2.4 mm"); the recovery subtrees' first nodes are named as in
trees/tasks/localize.yaml (``relocalize/let go``, ``back_off/back off``).
"""

from __future__ import annotations

import re
import statistics
from collections.abc import Sequence
from typing import Any

from rgc.report import RunReport

#: a recovery's first node, by the subtree that recovers: what the recovery is
RECOVERY_NODES = {"relocalize/let go": "relocalize and pick again",
                  "back_off/back off": "back off and insert again"}  # fmt: skip
_FOUND = re.compile(r"found at r ([0-9.]+) mm")
_EVENTS = {
    "start/": "start_button",
    "key/": "key",
    "plug/": "plug",
    "batteries/cell 1/": "battery_1",
    "batteries/cell 2/": "battery_2",
    "stop/": "stop_button",
}


def _event(node: str) -> str | None:
    return next((e for prefix, e in _EVENTS.items() if node.startswith(prefix)), None)


def _base(node: str) -> str:
    """A node's name without the ``#2`` of a second use of its subtree."""
    return re.sub(r" #\d+$", "", node)


def searches(reports: Sequence[RunReport]) -> list[dict[str, Any]]:
    """Per Insert node (first and second rounds together): the insertions that a spiral
    found, and the radius (mm) at which the part went in."""
    rows: dict[str, dict[str, Any]] = {}
    for r in reports:
        for s in r.skills:
            m = _FOUND.search(s.message) if s.status == "SUCCESS" else None
            if m is None:
                continue
            row = rows.setdefault(_base(s.name), {"node": _base(s.name), "radii_mm": []})
            row["radii_mm"].append(float(m.group(1)))
    out = []
    for row in rows.values():
        radii = row.pop("radii_mm")
        out.append(row | {"found": len(radii), "median_mm": statistics.median(radii),
                          "max_mm": max(radii)})  # fmt: skip
    return out


def recoveries(reports: Sequence[RunReport]) -> dict[str, Any]:
    """Each recovery that ran: of which task, and whether the judge then latched the task
    (saved); and the complete trials that needed one."""
    rows: dict[tuple[str, str], dict[str, Any]] = {}
    saved_runs = 0
    for r in reports:
        ran = False
        for s in r.skills:
            kind = next((k for n, k in RECOVERY_NODES.items() if s.name.endswith(n)), None)
            if kind is None or s.t_start is None:
                continue
            ran = True
            task = s.name.removesuffix(next(n for n in RECOVERY_NODES if s.name.endswith(n)))
            row = rows.setdefault((task, kind), {"task": task.rstrip("/"), "recovery": kind,
                                                 "ran": 0, "saved": 0})  # fmt: skip
            row["ran"] += 1
            event = _event(s.name)
            row["saved"] += event is not None and r.judge.events.get(event) is not None
        saved_runs += ran and bool(r.judge.stopped)
    return {"rows": list(rows.values()), "complete_trials_with_a_recovery": saved_runs}
