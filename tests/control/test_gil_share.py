"""The tree's heaviest work leaves a 1 kHz thread its turn at the GIL.

On a real robot the torque loop is a Python thread beside the tree (hardware.FrankaRobot):
it must get the GIL every millisecond. CPython hands the GIL to a waiting thread only when no
switch happened during its wait, so a thread that lets go of the GIL and takes it back every
few microseconds (numpy's BLAS calls, ``np.linalg.norm`` among them) starves the waiter: an
IK solve written that way let a 1 kHz thread run 10-60 times a second. The figure of merit is
shown by ``benchmarks/franka_loop.py``; this test guards the property with a wide margin (a
starved thread runs below 100 Hz, a served one near 1000 Hz).
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from collections.abc import Callable

import numpy as np
import pytest

from control.ik import IkError, solve_ik
from control.model import RobotModel
from control.motion_config import load_motion_config


def _rate_beside(work: Callable[[], None], seconds: float) -> float:
    """Cycles per second of a thread that sleeps 0.5 ms per cycle while ``work`` repeats."""
    stop = threading.Event()
    cycles = [0]

    def loop() -> None:
        while not stop.is_set():
            time.sleep(0.0005)
            cycles[0] += 1

    previous = sys.getswitchinterval()
    sys.setswitchinterval(0.0002)  # configs/franka.yaml's
    thread = threading.Thread(target=loop, daemon=True)
    try:
        thread.start()
        time.sleep(0.05)
        start, t0 = cycles[0], time.perf_counter()
        while time.perf_counter() - t0 < seconds:
            work()
        rate = (cycles[0] - start) / (time.perf_counter() - t0)
    finally:
        stop.set()
        thread.join()
        sys.setswitchinterval(previous)
    return rate


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def test_a_1khz_thread_keeps_running_beside_ik(model: RobotModel) -> None:
    ik, rng = load_motion_config().ik, np.random.default_rng(0)
    home = model.fk(model.home_q)

    def solve() -> None:
        goal = home.copy()
        goal[:3, 3] += rng.uniform(-0.05, 0.05, 3)
        with contextlib.suppress(IkError):  # an unreachable goal costs as much
            solve_ik(model, goal, model.home_q, ik, rng=rng)

    assert _rate_beside(solve, seconds=1.5) > 300.0
