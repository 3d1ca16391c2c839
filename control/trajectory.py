"""Jerk-limited, time-synchronised joint trajectories with Ruckig, sampled at 1 kHz.

The PyPI build of Ruckig has no offline waypoints (that is its cloud API, never called here), so
a path through several waypoints is chained segment by segment: each segment is a rest-to-rest
Ruckig trajectory with phase synchronisation, which keeps every joint on the same profile and
so the motion on the straight joint-space segment between waypoints, the segment the planner
checked for collisions. The price is a stop at each waypoint; the planner's path simplification
keeps them few.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from configs.errors import InputError
from control.model import RobotModel
from control.motion_config import TrajectoryParams

Vec = NDArray[np.float64]


class TrajectoryError(InputError):
    """No trajectory: a waypoint outside the limits, or Ruckig failed."""


@dataclass(frozen=True)
class JointTrajectory:
    """Samples every ``dt`` s: positions, velocities, accelerations, each (N, 7)."""

    q: NDArray[np.float64]
    dq: NDArray[np.float64]
    ddq: NDArray[np.float64]
    dt: float
    waypoints: NDArray[np.float64]

    @property
    def duration(self) -> float:
        return (len(self.q) - 1) * self.dt

    def sample(self, t: float) -> tuple[Vec, Vec, Vec]:
        """Desired (q, dq, ddq) at ``t`` s from the start; holds the end afterwards."""
        i = min(max(round(t / self.dt), 0), len(self.q) - 1)
        if i == len(self.q) - 1:
            return self.q[i], np.zeros(7), np.zeros(7)
        return self.q[i], self.dq[i], self.ddq[i]


def _limits(model: RobotModel, params: TrajectoryParams) -> tuple[Vec, Vec, Vec]:
    return (
        model.v_max * params.velocity_scale,
        model.a_max * params.acceleration_scale,
        model.j_max * params.jerk_scale,
    )


def plan_trajectory(
    model: RobotModel, waypoints: list[Vec] | Vec, params: TrajectoryParams, dt: float = 0.001
) -> JointTrajectory:
    """A trajectory through ``waypoints`` (rad, at least two), at rest at each of them.

    Raises:
        TrajectoryError: a waypoint outside the joint limits, or a segment Ruckig cannot solve.
    """
    wps = np.atleast_2d(np.asarray(waypoints, dtype=float))
    if wps.shape[0] < 2 or wps.shape[1] != 7:
        raise TrajectoryError(f"need at least 2 waypoints of 7 joints, got shape {wps.shape}")
    if not np.all(np.isfinite(wps)):
        raise TrajectoryError("a waypoint is not finite")
    # the first waypoint is where the robot is: a hair past a soft limit is clipped onto it
    if np.all(wps[0] >= model.q_lower - 0.02) and np.all(wps[0] <= model.q_upper + 0.02):
        wps[0] = np.clip(wps[0], model.q_lower, model.q_upper)
    for i, q in enumerate(wps):
        if not model.within_limits(q):
            raise TrajectoryError(f"waypoint {i} is outside the joint limits: {np.round(q, 4)}")
    v_max, a_max, j_max = _limits(model, params)
    otg = Ruckig(7)
    chunks_q, chunks_dq, chunks_ddq = [], [], []
    t_carry = 0.0  # time into the next segment where sampling resumes
    for i in range(len(wps) - 1):
        inp = InputParameter(7)
        inp.current_position = wps[i]
        inp.target_position = wps[i + 1]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = v_max, a_max, j_max
        inp.synchronization = Synchronization.Phase
        traj = Trajectory(7)
        result = otg.calculate(inp, traj)
        if result not in (Result.Working, Result.Finished):
            raise TrajectoryError(f"Ruckig failed on segment {i} ({result})")
        last = i == len(wps) - 2
        times = np.arange(t_carry, traj.duration + (dt / 2 if last else 0.0), dt)
        if len(times) and times[-1] > traj.duration:
            times[-1] = traj.duration
        for t in times:
            p, v, a = traj.at_time(t)
            chunks_q.append(p)
            chunks_dq.append(v)
            chunks_ddq.append(a)
        t_carry = (times[-1] + dt - traj.duration) if len(times) else t_carry - traj.duration
    q = np.asarray(chunks_q)
    q[-1] = wps[-1]
    dq = np.asarray(chunks_dq)
    dq[-1] = 0.0
    ddq = np.asarray(chunks_ddq)
    ddq[-1] = 0.0
    return JointTrajectory(q=q, dq=dq, ddq=ddq, dt=dt, waypoints=wps)
