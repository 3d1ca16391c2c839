"""Microseconds per 1 ms physics step of the full scene, and the real-time factor.

Three cases on one core: the bare ``mj_step`` of the whole cell (robot, board, objects at rest
in their holders); the World's full 1 kHz cycle (``robot.step``: gripper firmware, board
switches, judge) at rest; and the same while the fingers squeeze a key-sized part (contacts
with the pads). Prints a table, or one JSON object with ``--json``. Never asserts.

    python benchmarks/sim_step.py [--seconds 3] [--json]
"""

from __future__ import annotations

import argparse
import json
import time

import mujoco
import numpy as np

import sim  # noqa: F401  (MUJOCO_GL before mujoco)
from sim.physics import TIMESTEP, set_contact_group
from sim.world import World

KEY_BOW = (0.010, 0.002, 0.0075)  # half sizes, m: a 20 x 4 x 15 mm key bow


def _key_between_fingers(spec: mujoco.MjSpec) -> None:
    tcp = np.array([0.3069, 0.0, 0.4869])
    lift = spec.worldbody.add_body(name="bench_lift", pos=[*tcp[:2], 0.0])
    top = tcp[2] - KEY_BOW[2]
    # thinner than the key across the fingers, so the pads close on the key alone
    g = lift.add_geom(
        type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.01, 0.0015, top / 2], pos=[0, 0, top / 2]
    )
    set_contact_group(g, "static")
    key = spec.worldbody.add_body(name="bench_key", pos=tcp.tolist())  # thin along y
    key.add_freejoint()
    g = key.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=list(KEY_BOW), mass=0.01, condim=4)
    set_contact_group(g, "object")


def _time_per_step(fn, seconds: float) -> float:
    steps = round(seconds / TIMESTEP)
    start = time.perf_counter()
    fn(steps)
    return (time.perf_counter() - start) / steps * 1e6


def measure(seconds: float, seed: int) -> dict[str, float]:
    world = World(seed=seed)
    m, d = world.model, world.data

    def bare(n: int) -> None:
        for _ in range(n):
            mujoco.mj_step(m, d)

    bare_us = _time_per_step(bare, seconds)
    world.reset()
    cycle_us = _time_per_step(lambda n: world.robot.step(n * TIMESTEP), seconds)

    holding = World(seed=seed, extras=_key_between_fingers)
    holding.gripper.grasp(2 * KEY_BOW[1], force=20.0, eps=0.002)
    holding.robot.step(2.0)  # 1.5 s to close from 80 mm at 5 cm/s
    held = holding.gripper.state().is_grasped
    hold_us = _time_per_step(lambda n: holding.robot.step(n * TIMESTEP), seconds)
    return {
        "bare_step_us": bare_us,
        "world_cycle_at_rest_us": cycle_us,
        "world_cycle_holding_key_us": hold_us,
        "contacts_holding_key": float(holding.data.ncon),
        "key_held": float(held),
        "realtime_factor_at_rest": 1e3 / cycle_us,
        "realtime_factor_holding_key": 1e3 / hold_us,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=3.0, help="simulated s per case")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    r = measure(args.seconds, args.seed)
    if args.json:
        print(json.dumps(r))
        return
    print(f"sim step benchmark (seed {args.seed}, {args.seconds:g} s simulated per case, 1 core)")
    print(f"{'case':34s} {'us/step':>9s} {'x real time':>12s}")
    print(
        f"{'bare mj_step, full scene':34s} {r['bare_step_us']:9.1f} {1e3 / r['bare_step_us']:12.1f}"
    )
    print(
        f"{'World 1 kHz cycle, at rest':34s} {r['world_cycle_at_rest_us']:9.1f} "
        f"{r['realtime_factor_at_rest']:12.1f}"
    )
    print(
        f"{'World 1 kHz cycle, holding a key':34s} {r['world_cycle_holding_key_us']:9.1f} "
        f"{r['realtime_factor_holding_key']:12.1f}"
    )
    print(f"(key held: {bool(r['key_held'])}, {int(r['contacts_holding_key'])} contacts)")
    print("target: full scene >= 20x real time")


if __name__ == "__main__":
    main()
