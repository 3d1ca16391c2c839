"""Run a tree in a cell: 100 Hz ticks of the robot's time, the report of DESIGN.md.

Each tick advances the cell by 10 ms (10 control cycles at 1 kHz), then ticks the tree once.
The run ends when the root succeeds or fails, and at the judge's 600 s limit at the latest.
A crash inside a skill is caught and reported as the run's failure with its reason.
"""

from __future__ import annotations

import dataclasses
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

import numpy as np
import py_trees
from py_trees.common import Status

from configs.errors import RgcError
from perception.localizer import CalibratedBoardDetector
from rgc.backend import Cell, SimCell
from rgc.listener import BoardBelief, ComputeLog, EventLog, RunListener
from rgc.method_comparison import MethodComparison
from rgc.provenance import source_commit
from rgc.report import BoardReport, Failure, RunReport
from skills.context import SkillContext
from skills.hooks import RunHooks
from trees.build import build_node
from trees.spec import TreeFile, parse_tree_file

if TYPE_CHECKING:
    from sim.faults import Faults

TICK_S = 0.01
TIME_LIMIT_S = 600.0


@dataclass
class RunOptions:
    """How to run a tree.

    Attributes:
        seed: the simulated world's seed.
        quiet: no event lines and no final tree on ``out``.
        time_limit: the run fails after this long on the robot's clock, s.
        out: where event lines and the final tree go.
        listeners: observers of the run (live tree, recorder, test probes), in order.
        faults: perturbations of this run's world and detector mount, as drawn for its seed
            from the fault profile ``profile``; None: the cell exactly as configs/ ship it
            (its camera unit and calibration, nothing drawn: ``rgc run`` draws ``real``).
        profile: the name of that fault profile, for the report.
        cell: makes the cell to run in (a real robot's: ``rgc.hardware_cell``); None: the
            simulated cell of ``seed``, ``faults`` and ``placement``.
        placement: where the simulated cell's board is put (``sim.placement``): ``random``
            (drawn from the placement region), ``taught`` or ``replaced`` (the app baseline's
            taught pose, configs/app_baseline.yaml, exactly or with a person's error).
    """

    seed: int = 0
    quiet: bool = False
    time_limit: float = TIME_LIMIT_S
    out: TextIO = field(default_factory=lambda: sys.stdout)
    listeners: list[RunListener] = field(default_factory=list)
    faults: Faults | None = None
    profile: str = "shipped"
    cell: Callable[[], Cell] | None = None
    placement: str = "random"


def run_tree(tree_path: str | Path, options: RunOptions) -> RunReport:
    """Run the tree in a new cell: ``options.cell()`` (a real robot's) or else the simulated
    cell of ``options.seed``; returns the run report."""
    wall0 = time.perf_counter()
    tree_path = Path(tree_path)
    spec = parse_tree_file(tree_path)  # YAML or BehaviorTree.CPP XML: one front end
    py_trees.blackboard.Blackboard.clear()  # py_trees' blackboard is global: a fresh run
    if options.cell is not None:
        cell = options.cell()
    else:
        cell = SimCell(options.seed, options.faults, options.placement)
    try:
        return _run(cell, tree_path, spec, options, wall0)
    finally:
        cell.close()


def _run(
    cell: Cell, tree_path: Path, spec: TreeFile, options: RunOptions, wall0: float
) -> RunReport:
    belief, compute = BoardBelief(clock=lambda: cell.time), ComputeLog()
    hooks = RunHooks([] if options.quiet else [EventLog(options.out)])
    hooks.add(belief)
    hooks.add(compute)
    for listener in options.listeners:
        hooks.add(listener)
    # every detector method on the run's first frame, for the report (simulation: truth)
    comparison = None
    if isinstance(cell.localizer, CalibratedBoardDetector) and cell.true_board_pose() is not None:
        comparison = MethodComparison(cell.localizer)
        hooks.add(comparison)
    model = getattr(cell.robot, "model", None)  # a real robot's, from its URDF
    ctx = SkillContext(
        robot=cell.robot,
        gripper=cell.gripper,
        camera=cell.camera,
        localizer=cell.localizer,
        overhead=cell.overhead,
        hooks=hooks,
        **({} if model is None else {"model": model}),
    )
    root = build_node(spec.root, ctx)
    for listener in options.listeners:
        listener.on_start(cell, ctx)
    failure: Failure | None = None
    status = Status.RUNNING
    while True:
        try:
            cell.robot.step(TICK_S)
        except RgcError as exc:  # the robot stopped: a reflex, a guard's limit, a lost link
            where = _running_leaf(root)
            root.stop(Status.INVALID)
            failure = Failure(where, f"robot: {exc}")
            hooks.event(cell.time, where, f"robot stopped: {exc}")
            status = Status.FAILURE
            break
        try:
            root.tick_once()
        except Exception as exc:  # a bug in a skill: record it, stop the run
            where = _running_leaf(root)
            failure = Failure(where, f"crash: {type(exc).__name__}: {exc}")
            hooks.event(cell.time, where, "".join(traceback.format_exception_only(exc)).strip())
            status = Status.FAILURE
            break
        for listener in options.listeners:
            listener.on_tick(cell, root)
        status = root.status
        if status in (Status.SUCCESS, Status.FAILURE):
            break
        if cell.time >= options.time_limit:
            root.stop(Status.INVALID)
            failure = Failure(_running_leaf(root), f"time limit {options.time_limit} s")
            status = Status.FAILURE
            break
    if status == Status.FAILURE and failure is None:
        failure = _first_failure(ctx)
    if not options.quiet:
        print(py_trees.display.unicode_tree(root, show_status=True), file=options.out)
    estimate = belief.base_T_board
    spent = compute.report()
    report = RunReport(
        seed=options.seed,
        tree=str(tree_path.resolve()),
        status="SUCCESS" if status == Status.SUCCESS else "FAILURE",
        sim_time_s=cell.time,
        wall_time_s=time.perf_counter() - wall0,
        board=BoardReport(
            true_pose=cell.true_board_pose(),
            estimated_pose=None if estimate is None else np.asarray(estimate, dtype=float),
            vision_pose=belief.vision,
            updates=tuple(belief.updates),
            methods={} if comparison is None else comparison.estimates(),
        ),
        judge=cell.judge().with_compute(spent),
        skills=[dataclasses.replace(r) for r in ctx.records.values()],
        failure=None if status == Status.SUCCESS else failure,
        compute=spent,
        profile={
            "name": options.profile,
            "values": {} if options.faults is None else options.faults.as_dict(),
        },
        placement=cell.board_placement(),
        commit=source_commit(),
    )
    for listener in options.listeners:
        listener.on_end(report)
    return report


def _running_leaf(root: py_trees.behaviour.Behaviour) -> str:
    tip = root.tip()
    return tip.name if tip is not None else root.name


def _first_failure(ctx: SkillContext) -> Failure:
    failed = [r for r in ctx.records.values() if r.status == "FAILURE" and r.t_end is not None]
    if not failed:
        return Failure("", "the tree failed")
    last = max(failed, key=lambda r: r.t_end or 0.0)
    return Failure(last.name, last.message)
