"""`rgc run`: one seeded run of a tree on the simulated board, with its report."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path

from configs.errors import InputError
from rgc.backend import Cell
from rgc.listener import RunListener
from rgc.live import LiveTree
from rgc.runner import RunOptions, run_tree
from trees.paths import resolve_tree


def _hardware_cell(args: argparse.Namespace, tree: Path) -> Callable[[], Cell]:
    """The real cell's maker, once the user has agreed that the arm will move."""
    if not args.camera and not args.camera_file:
        raise InputError("--robot needs a camera: --camera SERIAL or --camera-file FILE.db3")
    if args.camera_file and not Path(args.camera_file).is_file():
        raise InputError(f"{args.camera_file}: no such recording")
    if not args.yes:
        if not sys.stdin.isatty():
            raise InputError(f"the arm at {args.robot} would move: confirm with --yes")
        answer = input(f"Run {tree.name} on the robot at {args.robot}? The arm will move. [y/N] ")
        if answer.strip().lower() not in ("y", "yes"):
            raise InputError("not confirmed: nothing ran")
    from rgc.commands.robot import franka_config
    from rgc.hardware_cell import HardwareCell

    config = franka_config(args)
    return lambda: HardwareCell(args.robot, config, args.camera, args.camera_file)


def run(args: argparse.Namespace) -> int:
    tree = resolve_tree(args.tree)
    report_path = Path(args.report) if args.report else None
    if report_path is not None and not report_path.parent.exists():
        raise InputError(f"{report_path}: folder {report_path.parent} does not exist")
    live = LiveTree() if not args.quiet and sys.stdout.isatty() else None
    listeners: list[RunListener] = [] if live is None else [live]
    if args.rrd or args.spawn:
        from rgc.recording import Recorder

        listeners.append(Recorder(rrd=args.rrd, spawn=args.spawn, tree=str(tree), seed=args.seed))
    # on a terminal the live tree replaces the scrolling event lines
    quiet = args.quiet or live is not None
    if args.robot:
        if args.placement != "random":
            raise InputError("--placement places the simulated board: not with --robot")
        options = RunOptions(
            seed=args.seed,
            quiet=quiet,
            listeners=listeners,
            profile="hardware",
            cell=_hardware_cell(args, tree),
        )
    else:
        from sim.faults import draw_faults, load_fault_profile

        faults = draw_faults(load_fault_profile(args.faults), args.seed)
        options = RunOptions(
            seed=args.seed,
            quiet=quiet,
            listeners=listeners,
            faults=faults,
            profile=args.faults,
            placement=args.placement,
        )
    report = run_tree(tree, options)
    if report_path is not None:
        report_path.write_text(json.dumps(report.to_json(), indent=2) + "\n")
    print(report.summary())
    return 0 if report.succeeded else 1
