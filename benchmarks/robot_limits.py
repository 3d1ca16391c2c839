"""Whether a whole-board run stays within Franka's published limits (issue 15's check).

Runs ``rgc run`` in this process and records, at every 1 kHz cycle a controller runs, what the
controller saw and commanded: the joint velocities (the encoders' dq), their change per cycle
(the joint accelerations), the commanded torques, and the change per cycle of their
gravity-free part (what libfranka rate-limits: a Franka adds gravity itself; the gravity is the
controllers' model's at the measured q). Prints, per joint, the largest of each against the
limits (velocity and torque: the model's URDF; acceleration, jerk-free torque rate:
configs/robot.yaml), the 99.9th percentile, and the cycles past a limit. The accelerations
include the impacts of contacts (a button's stop, a part seating), which no command asked for:
the percentile tells them from a motion's.

``--seeds N`` runs the seeds from ``--seed`` on (``--workers`` processes at a time, each run
on one core) and adds how many of them passed each limit and by how much at most (one seed is
not the board: a run's peaks depend on where its board stands).

    python benchmarks/robot_limits.py [--seed 424242] [--seeds 1] [--workers 1]
                                      [--tree rgc:taskboard.yaml] [--faults real] [--json]
"""

from __future__ import annotations

import json
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from functools import partial
from typing import Any

import sim

# isort: split
import numpy as np
import whole_run

import sim.world
from control.model import RobotModel
from sim.physics import TIMESTEP


class _Recorder:
    """Wraps a controller: keeps (dq, tau, tau - g) of each cycle it computes."""

    def __init__(
        self,
        controller: Any,
        model: RobotModel,
        rows: list[list[np.ndarray]],
        controllers: list[Any],
    ) -> None:
        self.controller = controller
        controllers.append(controller)
        self.model = model
        self.run: list[np.ndarray] = []
        rows.append(self.run)

    def compute(self, state: Any) -> np.ndarray:
        tau = np.asarray(self.controller.compute(state), dtype=float)
        g = self.model.gravity(state.q, state.gripper_width)
        self.run.append(np.concatenate(((state.t,), state.dq, tau, tau - g)))
        return tau

    def __getattr__(self, name: str) -> Any:
        return getattr(self.controller, name)


def measure(seed: int, tree: str, faults: str) -> dict[str, Any]:
    model = RobotModel()
    runs: list[list[np.ndarray]] = []
    controllers: list[Any] = []
    robot_cls = sim.world.SimRobot
    set_controller = robot_cls.set_controller

    def recording_set(self: Any, controller: Any) -> None:
        wrapped = None if controller is None else _Recorder(controller, model, runs, controllers)
        set_controller(self, wrapped)

    robot_cls.set_controller = recording_set
    report = whole_run.run(seed, tree, faults)
    robot_cls.set_controller = set_controller
    # one stream of cycles, differences only between consecutive ones: a controller hands
    # over to the next in the same cycle, the brakes leave a gap
    rows = np.array([r for run in runs for r in run])
    t, dq, tau, tau_free = rows[:, 0], rows[:, 1:8], rows[:, 8:15], rows[:, 15:]
    next_cycle = np.abs(np.diff(t) - TIMESTEP) < TIMESTEP / 2
    ddq = (np.diff(dq, axis=0) / TIMESTEP)[next_cycle]
    rate = (np.diff(tau_free, axis=0) / TIMESTEP)[next_cycle]
    arm = model.arm
    limits = {
        "joint velocity [rad/s]": (dq, model.v_max),
        "joint acceleration [rad/s^2]": (ddq, np.asarray(arm.acceleration_limit)),
        "commanded torque [Nm]": (tau, model.tau_max),
        "gravity-free torque rate [Nm/s]": (rate, np.full(7, arm.torque_rate_limit)),
    }
    out: dict[str, Any] = {
        "seed": seed,
        "tree": tree,
        "faults": faults,
        "status": report.status,
        "cycles": len(rows),
        # what kept the joints under their limits: lines slowed by their joint velocity
        # governor (control.cartesian) and PCAC pushes faded by its speed limit (control.pcac)
        "lines": sum(hasattr(c, "lag") for c in controllers),
        "lines_slowed": sum(getattr(c, "lag", 0.0) > 0.0 for c in controllers),
        "slowed_s": sum(getattr(c, "lag", 0.0) for c in controllers),
        "pcac_speed_limited_cycles": sum(
            getattr(c, "speed_limited_cycles", 0) for c in controllers
        ),
    }
    for name, (values, limit) in limits.items():
        peak = np.abs(values).max(axis=0)
        out[name] = {
            "limit": limit.tolist(),
            "max": peak.tolist(),
            "p99.9": np.percentile(np.abs(values), 99.9, axis=0).tolist(),
            "max_over_limit": float((peak / limit).max()),
            "cycles_past": int((np.abs(values) > limit * (1 + 1e-9)).any(axis=1).sum()),
        }
    return out


def show(r: dict[str, Any]) -> None:
    print(
        f"{r['tree']}, seed {r['seed']}, faults {r['faults']}: {r['status']}, "
        f"{r['cycles']} controlled cycles"
    )
    print(
        f"  lines slowed by their joint velocity governor: {r['lines_slowed']} of {r['lines']}, "
        f"{r['slowed_s']:.2f} s in all; PCAC pushes faded by the speed limit: "
        f"{r['pcac_speed_limited_cycles']} cycles"
    )
    for name in (k for k, v in r.items() if isinstance(v, dict)):
        v = r[name]
        print(
            f"  {name:33s} largest/limit {v['max_over_limit']:5.2f}, "
            f"{v['cycles_past']} cycles past a limit"
        )
        for label in ("limit", "max", "p99.9"):
            print(f"    {label:6s} " + " ".join(f"{x:8.2f}" for x in v[label]))


def over_seeds(results: list[dict[str, Any]]) -> dict[str, Any]:
    """Per limit: the runs that passed it, and the largest peak over its limit of any run."""
    out: dict[str, Any] = {"seeds": [r["seed"] for r in results]}
    for name in (k for k, v in results[0].items() if isinstance(v, dict)):
        past = [r["seed"] for r in results if r[name]["cycles_past"]]
        out[name] = {
            "runs_past": past,
            "max_over_limit": max(r[name]["max_over_limit"] for r in results),
        }
    return out


def main() -> None:
    parser = whole_run.parser(__doc__)
    parser.add_argument("--seeds", type=int, default=1, help="runs: --seed, --seed + 1, ...")
    parser.add_argument("--workers", type=int, default=1, help="runs at a time, one core each")
    args = parser.parse_args()
    if args.seeds < 1 or args.workers < 1:
        parser.error("--seeds and --workers must be at least 1")
    seeds = range(args.seed, args.seed + args.seeds)
    one = partial(measure, tree=args.tree, faults=args.faults)
    if args.workers == 1:
        results = [one(s) for s in seeds]
    else:  # each worker a fresh process: the recorder patches its own class
        spawn = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(args.workers, mp_context=spawn) as pool:
            results = list(pool.map(one, seeds))
    summary = over_seeds(results) if args.seeds > 1 else None
    if args.json:
        print(json.dumps(results[0] if summary is None else {"runs": results, **summary}))
        return
    for r in results:
        show(r)
    if summary is not None:
        n = len(results)
        print(f"over {n} seeds from {args.seed}:")
        for name in (k for k, v in summary.items() if isinstance(v, dict)):
            v = summary[name]
            seeds = ", ".join(map(str, v["runs_past"])) or "none"
            print(
                f"  {name:33s} largest/limit {v['max_over_limit']:5.2f}, runs past a limit "
                f"{len(v['runs_past'])}/{n} ({seeds})"
            )


if __name__ == "__main__":
    main()
