"""How fast a whole-board run is, and where its wall time goes (issue 14's figures).

Runs ``rgc run`` in this process (one core) with timers around each component, then prints
the share of the wall time per component and the ratios that the compute targets are
stated in:

- simulated s per wall s of the run;
- each controller's compute per 1 kHz call / a bare full-scene ``mj_step`` (measured on a
  fresh world of the same seed, as ``benchmarks/control_loop.py`` does);
- the tree's own tick (py_trees and skills, without the IK, planning, detection and rendering
  that a tick may start) per 10 ms of simulated time / 10 bare steps;
- IK per goal and detection per capture, medians.

The timers wrap functions (``time.perf_counter`` around each call, well under a microsecond
each), so the run itself is unchanged: same seed, same report. Prints a table, or one JSON
object with ``--json``.

    python benchmarks/run_speed.py [--seed 424242] [--tree rgc:taskboard.yaml]
                                   [--faults real] [--json]
"""

from __future__ import annotations

import functools
import math
import statistics
import time
from collections import defaultdict
from collections.abc import Callable
from typing import Any

import sim

# isort: split
import mujoco
import py_trees
import whole_run

import control.ik
import control.planner
import perception.board_detector
import sim.camera
import sim.world

#: seconds and calls per component; a component's time excludes the timed components
#: that run inside it (the tree's tick excludes IK, planning, detection and rendering)
_SECONDS: dict[str, float] = defaultdict(float)
_CALLS: dict[str, int] = defaultdict(int)
_DURATIONS: dict[str, list[float]] = defaultdict(list)
_STACK: list[list[float]] = []  # per open timed call: [start, time of timed calls inside]


def _timed(name: str, fn: Callable[..., Any], keep: bool = False) -> Callable[..., Any]:
    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        frame = [time.perf_counter(), 0.0]
        _STACK.append(frame)
        try:
            return fn(*args, **kwargs)
        finally:
            _STACK.pop()
            total = time.perf_counter() - frame[0]
            _SECONDS[name] += total - frame[1]
            _CALLS[name] += 1
            if keep:
                _DURATIONS[name].append(total)
            if _STACK:
                _STACK[-1][1] += total

    return wrapper


def _timed_outermost(name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
    """``_timed`` for the outermost of nested calls only (a tree's tick runs its children's
    ``tick_once`` inside: a timer around each would count its own overhead many times)."""
    timed = _timed(name, fn)
    depth = [0]

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        depth[0] += 1
        try:
            return (timed if depth[0] == 1 else fn)(*args, **kwargs)
        finally:
            depth[0] -= 1

    return wrapper


class _TimedController:
    """Times ``compute`` of the controller it wraps, by the controller's class name."""

    def __init__(self, controller: Any) -> None:
        self.controller = controller
        self.compute = _timed(f"controller {type(controller).__name__}", controller.compute)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.controller, name)


def _instrument() -> None:
    robot_cls = sim.world.SimRobot
    set_controller = robot_cls.set_controller

    def timed_set(self: Any, controller: Any) -> None:
        set_controller(self, None if controller is None else _TimedController(controller))

    robot_cls.set_controller = timed_set
    robot_cls._cycle = _timed("world cycle (own)", robot_cls._cycle)
    robot_cls.state = _timed("robot state()", robot_cls.state)
    mujoco.mj_step = _timed("physics (mj_step)", mujoco.mj_step)
    control.ik.solve_ik = _timed("IK", control.ik.solve_ik, keep=True)
    for module in ("skills.motion", "skills.locate", "skills.touch", "control.executor"):
        mod = __import__(module, fromlist=["solve_ik"])
        if hasattr(mod, "solve_ik"):
            mod.solve_ik = control.ik.solve_ik
    control.planner.Planner.plan = _timed("planning", control.planner.Planner.plan)
    detector = perception.board_detector.BoardDetector
    detector.detect = _timed("detection", detector.detect, keep=True)
    sim.camera.SimCamera.capture = _timed("rendering", sim.camera.SimCamera.capture)
    behaviour = py_trees.behaviour.Behaviour
    behaviour.tick_once = _timed_outermost("tree tick (own)", behaviour.tick_once)


def _bare_step_us(seed: int, steps: int = 2000, repeats: int = 5) -> float:
    """A bare full-scene step, us: the best of ``repeats`` runs of ``steps`` (the least
    disturbed by whatever else the machine runs)."""
    world = sim.world.World(seed=seed)
    world.reset()
    m, d = world.model, world.data
    step = mujoco.mj_step
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(steps):
            step(m, d)
        best = min(best, (time.perf_counter() - start) / steps * 1e6)
    return best


def measure(seed: int, tree: str, faults: str) -> dict[str, Any]:
    bare = _bare_step_us(seed)
    _instrument()
    wall0 = time.perf_counter()
    report = whole_run.run(seed, tree, faults)
    wall = time.perf_counter() - wall0
    sim_s = report.sim_time_s
    ticks = _CALLS["tree tick (own)"]
    shares = {name: s / wall for name, s in sorted(_SECONDS.items(), key=lambda kv: -kv[1])}
    shares["the rest (setup, the judge, the runner)"] = 1.0 - sum(shares.values())
    per_call = {
        name.removeprefix("controller "): _SECONDS[name] / _CALLS[name] * 1e6
        for name in _SECONDS
        if name.startswith("controller ")
    }
    return {
        "seed": seed,
        "tree": tree,
        "faults": faults,
        "status": report.status.name if hasattr(report.status, "name") else str(report.status),
        "sim_s": sim_s,
        "wall_s": wall,
        "sim_per_wall": sim_s / wall,
        "bare_step_us": bare,
        "shares": shares,
        "controller_us_per_call": per_call,
        "controller_ratio": {k: v / bare for k, v in per_call.items()},
        "controller_calls": {
            k.removeprefix("controller "): v
            for k, v in _CALLS.items()
            if k.startswith("controller ")
        },
        "tree_tick_us": _SECONDS["tree tick (own)"] / max(ticks, 1) * 1e6,
        "tree_tick_ratio": _SECONDS["tree tick (own)"] / max(ticks, 1) * 1e6 / (10 * bare),
        "ik_median_ms": statistics.median(_DURATIONS["IK"]) * 1e3 if _DURATIONS["IK"] else None,
        "ik_goals": len(_DURATIONS["IK"]),
        "detection_median_ms": (
            statistics.median(_DURATIONS["detection"]) * 1e3 if _DURATIONS["detection"] else None
        ),
        "detections": len(_DURATIONS["detection"]),
    }


def show(r: dict[str, Any]) -> None:
    print(
        f"{r['tree']} seed {r['seed']} ({r['faults']}): {r['status']}, {r['sim_s']:.1f} s "
        f"simulated in {r['wall_s']:.1f} s of wall time = {r['sim_per_wall']:.1f}x real time"
    )
    print("share of the wall time:")
    for name, share in r["shares"].items():
        print(f"  {name:42s} {share:6.1%}")
    print(f"bare full-scene step: {r['bare_step_us']:.1f} us")
    for name, us in r["controller_us_per_call"].items():
        print(
            f"  {name:34s} {us:7.1f} us per call = {r['controller_ratio'][name]:5.2f}x step "
            f"({r['controller_calls'][name]} calls)"
        )
    print(
        f"  tree tick (own)                    {r['tree_tick_us']:7.1f} us per 10 ms = "
        f"{r['tree_tick_ratio']:5.2f}x 10 steps"
    )
    if r["ik_median_ms"] is not None:
        print(f"IK: median {r['ik_median_ms']:.1f} ms per goal ({r['ik_goals']} goals)")
    if r["detection_median_ms"] is not None:
        print(f"detection: median {r['detection_median_ms']:.1f} ms ({r['detections']} captures)")


if __name__ == "__main__":
    whole_run.main(__doc__, measure, show)
