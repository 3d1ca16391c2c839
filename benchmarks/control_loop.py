"""Cost of behavioral control: the 1 kHz cycle with PCAC and with the joint trajectory
controller against the bare physics step, IK time, and planning time over random queries.

Same scene for all: the whole cell with the task board (seed 0). The figure of merit is each
controller's time per 1 kHz call divided by the bare physics step (target <= 1x), and the
median planning time (target <= 100 ms). IK is timed as configured (the closed form on the
Panda, control.analytic_ik) and with the damped least squares alone, on the same goals.
Prints a table, or one JSON object with ``--json``.

    python benchmarks/control_loop.py [--seconds 2] [--queries 50] [--json]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import sim  # noqa: F401  (selects MUJOCO_GL before mujoco is imported)

# isort: split
import mujoco
import numpy as np

from control.environment import load_environment
from control.ik import solve_ik
from control.joint_controller import JointTrajectoryController
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.pcac import Pcac
from control.pcac_config import load_pcac_config
from control.planner import CollisionChecker, Planner, PlanningError
from control.trajectory import plan_trajectory
from sim.world import World


class _Timed:
    """A controller proxy that adds up the time spent in ``compute``."""

    def __init__(self, controller) -> None:
        self.controller = controller
        self.seconds = 0.0
        self.calls = 0

    def compute(self, state):
        t = time.perf_counter()
        tau = self.controller.compute(state)
        self.seconds += time.perf_counter() - t
        self.calls += 1
        return tau


def _us_per_step(world: World, seconds: float, controller) -> tuple[float, float]:
    """(us per whole 1 kHz cycle, us per controller call) over ``seconds`` simulated."""
    world.reset()
    timed = _Timed(controller) if controller is not None else None
    world.robot.set_controller(timed)
    steps = round(seconds / 0.001)
    start = time.perf_counter()
    world.robot.step(steps * 0.001)
    elapsed = time.perf_counter() - start
    world.robot.set_controller(None)
    per_call = timed.seconds / timed.calls * 1e6 if timed is not None else 0.0
    return elapsed / steps * 1e6, per_call


def measure(seconds: float, queries: int, seed: int) -> dict[str, float]:
    world = World(seed=seed)
    model = RobotModel()
    cfg = load_motion_config()
    m, d = world.model, world.data

    world.reset()
    steps = round(seconds / 0.001)
    start = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(m, d)
    bare = (time.perf_counter() - start) / steps * 1e6
    brakes, _ = _us_per_step(world, seconds, None)
    pcac, per_pcac = _us_per_step(world, seconds, Pcac(model, load_pcac_config()["insert_key"]))
    q0 = world.robot.state().q
    traj = plan_trajectory(model, [q0, q0 + 0.3], cfg.trajectory)
    jtc, per_jtc = _us_per_step(
        world, seconds, JointTrajectoryController(model, traj, cfg.joint_controller)
    )

    rng = np.random.default_rng(seed)
    checker = CollisionChecker(
        model, load_environment(), world.truth.base_T_board, cfg.planner.obstacle_padding
    )
    planner = Planner(checker, cfg.planner)
    lo, hi = planner.lo, planner.hi

    def free_q() -> np.ndarray:
        while True:
            q = rng.uniform(lo, hi)
            if not checker.in_collision(q) and model.fk(q)[2, 3] > 0.1:
                return q

    ik_ms, dls_ms, plan_ms, failures = [], [], [], 0
    least_squares = dataclasses.replace(cfg.ik, q7_samples=0)  # no closed form
    for _ in range(queries):
        goal = model.fk(free_q())
        t = time.perf_counter()
        solve_ik(model, goal, model.home_q, cfg.ik, rng=np.random.default_rng(0))
        ik_ms.append((time.perf_counter() - t) * 1e3)
        t = time.perf_counter()
        solve_ik(model, goal, model.home_q, least_squares, rng=np.random.default_rng(0))
        dls_ms.append((time.perf_counter() - t) * 1e3)
    for i in range(queries):
        try:
            path = planner.plan(free_q(), free_q(), seed=i)
            plan_ms.append(path.planning_time * 1e3)
        except PlanningError:
            failures += 1
    return {
        "bare_step_us": bare,
        "world_cycle_brakes_us": brakes,
        "world_cycle_pcac_us": pcac,
        "world_cycle_jtc_us": jtc,
        "pcac_compute_us": per_pcac,
        "jtc_compute_us": per_jtc,
        "pcac_compute_ratio": per_pcac / bare,
        "jtc_compute_ratio": per_jtc / bare,
        "ik_median_ms": float(np.median(ik_ms)),
        "ik_p95_ms": float(np.percentile(ik_ms, 95)),
        "ik_least_squares_median_ms": float(np.median(dls_ms)),
        "ik_least_squares_p95_ms": float(np.percentile(dls_ms, 95)),
        "planning_median_ms": float(np.median(plan_ms)) if plan_ms else float("nan"),
        "planning_p95_ms": float(np.percentile(plan_ms, 95)) if plan_ms else float("nan"),
        "planning_failures": float(failures),
        "planning_queries": float(queries),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated s per case")
    parser.add_argument("--queries", type=int, default=50, help="random IK and planning queries")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    r = measure(args.seconds, args.queries, args.seed)
    if args.json:
        print(json.dumps(r))
        return
    print(f"control loop benchmark (seed {args.seed}, one core)")
    print(f"  bare physics step (full scene)      {r['bare_step_us']:8.1f} us")
    print(f"  World cycle, brakes (no controller) {r['world_cycle_brakes_us']:8.1f} us")
    print(
        f"  World cycle with PCAC               {r['world_cycle_pcac_us']:8.1f} us"
        f"   compute {r['pcac_compute_us']:.1f} us = {r['pcac_compute_ratio']:.2f}x step"
    )
    print(
        f"  World cycle with joint trajectory   {r['world_cycle_jtc_us']:8.1f} us"
        f"   compute {r['jtc_compute_us']:.1f} us = {r['jtc_compute_ratio']:.2f}x step"
    )
    print(
        f"  IK ({args.queries} random poses)          median {r['ik_median_ms']:.1f} ms,"
        f" p95 {r['ik_p95_ms']:.1f} ms (least squares alone: median"
        f" {r['ik_least_squares_median_ms']:.1f} ms, p95 {r['ik_least_squares_p95_ms']:.1f} ms)"
    )
    print(
        f"  planning ({args.queries} random queries)  median {r['planning_median_ms']:.1f} ms,"
        f" p95 {r['planning_p95_ms']:.1f} ms, failures {int(r['planning_failures'])}"
    )
    print("targets: controller compute <= 1x the bare step; planning median <= 100 ms")


if __name__ == "__main__":
    main()
