"""What watches a run from the application's side: the skills' hooks (``RunObserver``) plus
the run's own start, ticks and end. The terminal log, the live tree and the recorder are
listeners."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING, Any, TextIO

import numpy as np
import py_trees

from rgc.report import BoardUpdate, ComputeCall, ComputeReport
from skills.context import SkillContext
from skills.hooks import RunObserver

if TYPE_CHECKING:
    from rgc.backend import Cell
    from rgc.report import RunReport


class RunListener(RunObserver):
    """A run's observer that also hears the run start, each tick and the end (no-ops)."""

    def on_start(self, cell: Cell, ctx: SkillContext) -> None:
        """The cell and the skills' context exist; nothing has ticked yet."""

    def on_tick(self, cell: Cell, root: py_trees.behaviour.Behaviour) -> None:
        """After each tick of the tree (10 ms of the robot's time)."""

    def on_end(self, report: RunReport) -> None:
        """The run is over; its report is final."""


class EventLog(RunListener):
    """The events as lines, ``[  12.34 s] who: text``, on ``out``."""

    def __init__(self, out: TextIO = sys.stdout) -> None:
        self.out = out

    def on_event(self, t: float, who: str, text: str) -> None:
        print(f"[{t:7.2f} s] {who}: {text}", file=self.out, flush=True)


class ComputeLog(RunObserver):
    """Every computation the skills reported, in order."""

    def __init__(self) -> None:
        self.calls: list[ComputeCall] = []

    def on_compute(self, who: str, t: float, what: str, seconds: float) -> None:
        self.calls.append(ComputeCall(who, t, what, seconds))

    def report(self) -> ComputeReport:
        return ComputeReport(tuple(self.calls))


class BoardBelief(RunObserver):
    """The run's estimates of the board: every ``board_pose`` a skill wrote to its declared
    output port of that name (LocateBoard's, then each refinement), with who and when."""

    PORT = "board_pose"

    def __init__(self, clock: Any = None) -> None:
        self.updates: list[BoardUpdate] = []
        self._clock = clock
        self._vision: Any = None

    @property
    def base_T_board(self) -> Any:
        """The last estimate (None: none yet)."""
        return self.updates[-1].pose if self.updates else None

    @property
    def vision(self) -> Any:
        """The camera's first estimate alone (None: the run detected nothing, as the app
        baseline's, whose first estimate is the taught pose)."""
        return self._vision

    def on_detection(self, who: str, frame: Any, estimate: Any) -> None:
        if self._vision is None:
            self._vision = np.asarray(estimate.base_T_board, dtype=float).copy()

    def on_output(self, who: str, port: str, value: Any) -> None:
        if port == self.PORT:
            t = self._clock() if self._clock is not None else float("nan")
            self.updates.append(BoardUpdate(who, t, np.asarray(value, dtype=float).copy()))
