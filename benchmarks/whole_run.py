"""What the whole-board benchmarks share: their command line and one run in this process.

``run_speed.py`` and ``robot_limits.py`` run ``rgc run`` here (one core) with their own
instruments attached, on the seed, tree and fault profile of ``arguments``.
"""

from __future__ import annotations

import argparse
import io
import json
from collections.abc import Callable
from typing import Any

from rgc.report import RunReport
from rgc.runner import RunOptions, run_tree
from sim.faults import draw_faults, load_fault_profile
from trees.paths import resolve_tree


def parser(doc: str) -> argparse.ArgumentParser:
    """``--seed`` (424242), ``--tree`` (the whole board), ``--faults`` (real), ``--json``."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--seed", type=int, default=424242)
    p.add_argument("--tree", default="rgc:taskboard.yaml")
    p.add_argument("--faults", default="real")
    p.add_argument("--json", action="store_true")
    return p


def arguments(doc: str) -> argparse.Namespace:
    """The parsed arguments of ``parser``."""
    return parser(doc).parse_args()


def run(seed: int, tree: str, faults: str) -> RunReport:
    """One quiet run of ``tree`` in the world of ``seed`` with the faults it draws."""
    options = RunOptions(
        seed=seed,
        quiet=True,
        out=io.StringIO(),
        faults=draw_faults(load_fault_profile(faults), seed),
        profile=faults,
    )
    return run_tree(resolve_tree(tree), options)


def main(
    doc: str,
    measure: Callable[[int, str, str], dict[str, Any]],
    show: Callable[[dict[str, Any]], None],
) -> None:
    """A whole-run benchmark's command line: measure the run, print its JSON (``--json``) or
    ``show`` it."""
    args = arguments(doc)
    r = measure(args.seed, args.tree, args.faults)
    if args.json:
        print(json.dumps(r))
    else:
        show(r)
