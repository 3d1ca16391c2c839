"""The 1 kHz loop's rate and jitter, as measured on the client."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LoopReport:
    """What the loop did over a window.

    Attributes:
        cycles: control cycles run (a state read and a command sent).
        rate_hz: cycles per wall-clock second.
        period_mean_ms, period_std_ms, period_p99_ms, period_max_ms: the wall time between two
            states handed to the controller, ms.
        lost_cycles: robot cycles that passed without a command from us (the robot's clock
            moved more than 1 ms between two states).
        compute_mean_us, compute_max_us: the controller's and guard's time per cycle, us.
        success_rate: the robot's own ``control_command_success_rate`` at the end (0..1).
    """

    cycles: int
    rate_hz: float
    period_mean_ms: float
    period_std_ms: float
    period_p99_ms: float
    period_max_ms: float
    lost_cycles: int
    compute_mean_us: float
    compute_max_us: float
    success_rate: float

    def line(self) -> str:
        return (
            f"{self.cycles} cycles at {self.rate_hz:.0f} Hz; period {self.period_mean_ms:.3f} "
            f"± {self.period_std_ms:.3f} ms (p99 {self.period_p99_ms:.2f}, max "
            f"{self.period_max_ms:.2f}); {self.lost_cycles} lost cycles; compute "
            f"{self.compute_mean_us:.0f} us mean, {self.compute_max_us:.0f} us max; robot's "
            f"command success rate {self.success_rate:.3f}"
        )


class LoopStats:
    """A ring of the last ``size`` cycles' timings; written by the loop thread only."""

    def __init__(self, size: int = 120_000) -> None:
        self._wall: deque[float] = deque(maxlen=size)
        self._robot_dt: deque[float] = deque(maxlen=size)
        self._compute: deque[float] = deque(maxlen=size)
        self.success_rate = 0.0

    def record(self, wall: float, robot_dt: float, compute: float, success_rate: float) -> None:
        self._wall.append(wall)
        self._robot_dt.append(robot_dt)
        self._compute.append(compute)
        self.success_rate = success_rate

    def clear(self) -> None:
        self._wall.clear()
        self._robot_dt.clear()
        self._compute.clear()

    def report(self) -> LoopReport | None:
        """The figures over the ring, or None before two cycles ran."""
        wall = np.array(self._wall)
        if wall.size < 2:
            return None
        periods = np.diff(wall) * 1e3
        compute = np.array(self._compute) * 1e6
        lost = np.maximum(np.round(np.array(self._robot_dt)[1:] * 1e3) - 1.0, 0.0)
        return LoopReport(
            cycles=int(wall.size),
            rate_hz=float((wall.size - 1) / (wall[-1] - wall[0])),
            period_mean_ms=float(periods.mean()),
            period_std_ms=float(periods.std()),
            period_p99_ms=float(np.percentile(periods, 99)),
            period_max_ms=float(periods.max()),
            lost_cycles=int(lost.sum()),
            compute_mean_us=float(compute.mean()),
            compute_max_us=float(compute.max()),
            success_rate=float(self.success_rate),
        )
