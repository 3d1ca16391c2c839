"""Position-level inverse kinematics for a hand goal pose, within the joint limits.

Damped least squares on the SE(3) error (Pinocchio's log6 in the hand frame, with its Jacobian
Jlog6), from several seeds: the current configuration, the home posture, then random ones drawn
with a seeded generator. Every converged solution is kept and the one nearest the current
configuration wins (``accept`` is asked about them nearest first, until one
passes); a seed that stops moving short of the goal is given up at once instead of
after ``max_iterations`` (``_STUCK_STEP``: the same solutions, in half the time). Where none of
the seeds converged (or ``accept`` refused all it found), a Franka arm gets the closed form's
solutions next (control.analytic_ik: a sweep of q7, nearest the current configuration first,
the first that ``accept`` takes), in a millisecond; then, or on another arm, more random seeds,
up to ``extra_seeds``. A goal that no seed reaches fails with a reason that says how far off
the best attempt stayed.

Why the closed form is not first: with it first (and the least squares from the current
configuration competing on distance), 16 and 14 of 24 boards were solved against 18 of 24
(``rgc bench --runs 24 --seed-base 9300``): the nearest of all solutions often lies at a
joint limit (joint 6 at 3.74 rad for the touches of seed 9313), where the next motion has no
room, and the trees were tuned on the least squares' choices.

The iteration measures its errors in plain Python (``math.hypot``), not with
``np.linalg.norm``: numpy computes a norm with BLAS and lets go of the GIL for it, and a thread
that lets go of the GIL and takes it back every few microseconds starves a thread that waits
for it (CPython gives the lock to a waiter only when no switch happened during its wait). A
1 kHz control thread beside an IK solve got the GIL 10-60 times per second that way
(benchmarks/franka_loop.py, tests/control/test_gil_share.py). For the same reason the step's
linear algebra is compiled (control.kernels.ik_step, which keeps the GIL), not NumPy products:
``ndarray.dot`` lets go of the GIL around its BLAS call (with it the 1 kHz thread beside a
solve ran at 125-145 Hz on numpy 2.4.6, with ``@`` at 1160-1170 Hz; a bare loop: 1180). With
the compiled step an iteration costs 13-14 us where it cost 35 (seed 424242's run); it sums in
another order: the same solutions to rounding.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from configs.errors import InputError
from control.analytic_ik import franka_ik
from control.kernels import ik_step
from control.model import N_ARM, RobotModel
from control.motion_config import IkParams

Vec = NDArray[np.float64]
PANDA_REACH = 0.855  # m from joint 2 to the flange, for the error message
#: a seed whose iteration moves no joint by _STUCK_STEP rad for _STUCK_ITERATIONS iterations in
#: a row has stopped short of the goal (a local minimum, often against a limit) and is given
#: up. Measured on seed 424242's 232 seeds: 113 never converge and take 95 % of the iterations;
#: their last 50 steps are 4e-15 rad (median), the slowest converging seeds' 1e-5 rad, and
#: none that stopped so moved again by iteration 300
_STUCK_STEP = 1e-12
_STUCK_ITERATIONS = 20


class IkError(InputError):
    """No joint configuration reaches the goal pose."""


@dataclass(frozen=True)
class IkSolution:
    """A solution: joint positions (rad), residual errors (m, rad), iterations used (0: the
    closed form's)."""

    q: Vec
    position_error: float
    rotation_error: float
    iterations: int


def _solve_from(
    model: RobotModel, goal: pin.SE3, q_seed: Vec, p: IkParams, lo: Vec, hi: Vec
) -> IkSolution:
    m, d, fid = model.model, model.data, model.ee_frame
    q = pin.neutral(m)
    q[:N_ARM] = q_seed
    q[N_ARM:] = 0.04
    lam = p.damping
    e_pos = e_rot = math.inf
    still = 0  # iterations in a row that moved no joint by _STUCK_STEP
    for it in range(1, p.max_iterations + 1):
        pin.computeJointJacobians(m, d, q)  # the kinematics and every joint's Jacobian
        iMd = pin.updateFramePlacement(m, d, fid).actInv(goal)
        err = pin.log6(iMd).vector
        x, y, z, rx, ry, rz = err.tolist()
        e_pos, e_rot = math.hypot(x, y, z), math.hypot(rx, ry, rz)
        if e_pos < p.position_tolerance and e_rot < p.rotation_tolerance:
            return IkSolution(q[:N_ARM].copy(), e_pos, e_rot, it)
        J = pin.getFrameJacobian(m, d, fid, pin.LOCAL)[:, :N_ARM]
        # Levenberg-Marquardt-like damping grows with the error (robust far from the goal);
        # at most 0.5 rad a step (control.kernels.ik_step)
        q_next, moved = ik_step(err, pin.Jlog6(iMd.inverse()), J, lam, q[:N_ARM], lo, hi)
        q[:N_ARM] = q_next
        still = still + 1 if moved < _STUCK_STEP else 0
        if still >= _STUCK_ITERATIONS:
            break  # stuck short of the goal: the remaining iterations would not move it
    return IkSolution(q[:N_ARM].copy(), e_pos, e_rot, it)


def solve_ik(
    model: RobotModel,
    base_T_goal: NDArray[np.float64],
    q_current: Vec,
    params: IkParams,
    rng: np.random.Generator | None = None,
    accept: Callable[[Vec], bool] | None = None,
) -> IkSolution:
    """Joint positions that put the ``ee`` frame at ``base_T_goal``, nearest ``q_current``.

    ``accept`` can refuse solutions (one in collision, say): more seeds are then tried.

    Raises:
        IkError: the goal is not finite, or no seed converged (with the best residual).
    """
    base_T_goal = np.asarray(base_T_goal, dtype=float)
    if base_T_goal.shape != (4, 4) or not np.all(np.isfinite(base_T_goal)):
        raise IkError("the IK goal must be a finite 4x4 pose")
    found: list[IkSolution] = []
    goal = pin.SE3(base_T_goal[:3, :3], base_T_goal[:3, 3])
    rng = rng if rng is not None else np.random.default_rng(0)
    lo = model.q_lower + params.joint_limit_margin
    hi = model.q_upper - params.joint_limit_margin
    seeds = [np.clip(q_current, lo, hi), np.clip(model.home_q, lo, hi)]
    best: IkSolution | None = None
    tried = refused = 0
    reached: list[IkSolution] = []  # the first seeds' solutions, not yet offered to accept

    def distance(sol: IkSolution) -> float:
        return float(np.linalg.norm(sol.q - q_current))

    def attempt(seed: Vec, check: bool = True) -> None:
        nonlocal best, tried, refused
        tried += 1
        sol = _solve_from(model, goal, seed, params, lo, hi)
        if sol.position_error < params.position_tolerance and (
            sol.rotation_error < params.rotation_tolerance
        ):
            if not check:
                reached.append(sol)
            elif accept is None or accept(sol.q):
                found.append(sol)
            else:
                refused += 1
        elif best is None or sol.position_error < best.position_error:
            best = sol

    for i in range(params.seeds):
        attempt(seeds[i] if i < len(seeds) else rng.uniform(lo, hi), check=False)
    # the nearest solution that accept takes: offered nearest first, until one passes (the
    # same answer as checking them all, in a quarter of the checks on seed 424242's run)
    for sol in sorted(reached, key=distance):
        if accept is None or accept(sol.q):
            found.append(sol)
            break
        refused += 1
    closed_form = franka_ik(model) if params.q7_samples and not found else None
    if closed_form is not None:  # none reached it, or all were refused: the closed form next
        hit = closed_form.solve(
            base_T_goal,
            q_current,
            params.q7_samples,
            params.joint_limit_margin,
            (params.position_tolerance, params.rotation_tolerance),
            accept,
        )
        if hit is not None:
            return IkSolution(hit[0], hit[1], hit[2], iterations=0)
    while not found and tried < params.seeds + params.extra_seeds:
        attempt(rng.uniform(lo, hi) if tried >= len(seeds) else seeds[tried])
    if found:
        return min(found, key=distance)
    if refused or best is None:
        raise IkError(
            f"the {refused} configurations found that reach the goal were all refused "
            "(in collision, say)"
        )
    reach = float(np.linalg.norm(base_T_goal[:3, 3] - np.array([0.0, 0.0, 0.333])))
    hint = f"; the goal is {reach:.3f} m from the shoulder (reach about {PANDA_REACH} m)"
    raise IkError(
        f"no joint configuration reaches the goal at {np.round(base_T_goal[:3, 3], 4).tolist()} m: "
        f"best of {tried} seeds stays {best.position_error * 1e3:.1f} mm and "
        f"{np.degrees(best.rotation_error):.2f} deg off{hint}"
    )
