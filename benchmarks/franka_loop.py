"""The hardware backend's 1 kHz loop: rate and jitter on a Franka (or franka-sim), idle and
with the tree's work beside it.

Holds the current pose under a joint impedance for ``--seconds`` in each case: the main thread
only stepping (a tree waiting on its controller), then solving IK goals back to back (the
heaviest thing a skill does between two ticks, 10-40 ms each), at Python's default thread
switch interval (5 ms) and at configs/franka.yaml's. Prints a table, or one JSON object with
``--json``. Start franka-sim first (``tools/franka-sim/serve.sh``) or point at a robot.

    python benchmarks/franka_loop.py [HOST] [--seconds 3] [--realtime ignore] [--json]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import json
import sys
import time

import numpy as np

from control.ik import IkError, solve_ik
from control.joint_impedance import JointImpedance
from control.motion_config import load_motion_config
from hardware.franka_config import load_franka_config
from hardware.franka_robot import FrankaRobot


def _hold(robot: FrankaRobot, seconds: float, load: bool) -> dict[str, float]:
    model, state = robot.model, robot.state()
    check = robot.config.check
    robot.set_controller(
        JointImpedance(model, state.q, np.array(check.stiffness), np.array(check.damping))
    )
    robot.step(0.05)
    robot.stats.clear()
    ik, rng = load_motion_config().ik, np.random.default_rng(0)
    goal = model.fk(state.q, state.gripper_width)
    solves, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        if load:
            target = goal.copy()
            target[:3, 3] += rng.uniform(-0.05, 0.05, 3)
            with contextlib.suppress(IkError):  # an unreachable goal costs as much
                solve_ik(model, target, state.q, ik, rng=rng)
            solves += 1
        robot.step(0.01)
    report = robot.loop_report()
    robot.set_controller(None)
    robot.step(0.05)
    if report is None:
        raise SystemExit("no control cycles ran")
    return {**dataclasses.asdict(report), "ik_solves": solves}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("host", nargs="?", default="127.0.0.1")
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--realtime", choices=["enforce", "ignore"], default="ignore")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    config = dataclasses.replace(load_franka_config(), realtime=args.realtime)
    rows: dict[str, dict[str, float]] = {}
    for interval in (0.005, config.switch_interval):
        robot = FrankaRobot(args.host, dataclasses.replace(config, switch_interval=interval))
        try:
            for load in (False, True):
                name = f"switch {interval * 1e3:g} ms, {'IK beside' if load else 'idle tree'}"
                rows[name] = _hold(robot, args.seconds, load)
        finally:
            robot.close()
    if args.json:
        print(json.dumps({"host": args.host, "cases": rows}, indent=2))
        return
    print(f"{'case':34} {'Hz':>6} {'period ms':>16} {'p99':>6} {'max':>6} {'lost':>5} {'IK':>4}")
    for name, r in rows.items():
        print(
            f"{name:34} {r['rate_hz']:6.0f} {r['period_mean_ms']:8.3f} ± {r['period_std_ms']:5.3f} "
            f"{r['period_p99_ms']:6.2f} {r['period_max_ms']:6.2f} {r['lost_cycles']:5d} "
            f"{r['ik_solves']:4.0f}"
        )


if __name__ == "__main__":
    sys.exit(main())
