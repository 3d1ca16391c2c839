"""Closed-form inverse kinematics for a Franka arm (frankik: He and Liu's solution).

For a given angle of its redundant joint 7, a Franka arm's IK has a closed form with up to four
solutions (shoulder and wrist branches). ``FrankaIk`` sweeps q7 (the reference configuration's
q7 first, then ``q7_samples`` values across joint 7's range) and returns the solutions inside
the model's joint limits, nearest the reference first; each one is checked against the model's
own forward kinematics before it is offered (near the shoulder singularity the closed form
falls back to a solution that can be millimetres off).

It applies only where the model's kinematics are a Franka's: ``franka_ik(model)`` compares
frankik's forward kinematics with the model's on seeded random configurations once, and gives
None for any other arm. The closed form has no solutions with q4 above ``Q4_MAX`` (it takes one
branch of an arccosine): goals that need the elbow that straight are left to control.ik's
damped least squares, which also serves every arm that is not a Franka. Nor does it return
solutions at the shoulder's singularity (q2 = 0, where q1 and q3 turn about one axis: its
fallback there is off by millimetres, and the FK check drops it).

The sweep costs about 0.5 ms per goal (61 q7 values, 4 branches each, 3 us a call).
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable, Iterator

import frankik
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from control.model import N_ARM, RobotModel

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

#: frankik.fk's TCP in its flange frame: the Franka Hand, 0.1034 m out, -45 deg about z
_FRANKIK_HAND = np.array(
    [
        [math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0],
        [-math.sqrt(0.5), math.sqrt(0.5), 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.1034],
        [0.0, 0.0, 0.0, 1.0],
    ]
)
#: the straightest elbow the closed form returns, rad (measured: -0.478 the largest q4 over
#: 200 goals x 61 q7 values; none of 1000 random configurations with q4 in (-0.462, -0.07]
#: was recovered)
Q4_MAX = -0.467
_CHECKS = 16  # random configurations on which the model must be a Franka's
_CHECK_TOL = 1e-9  # m and rad
_PANDA_BOX = (np.asarray(frankik.q_min_panda), np.asarray(frankik.q_max_panda))

_CACHE: weakref.WeakKeyDictionary[RobotModel, FrankaIk | None] = weakref.WeakKeyDictionary()


def franka_ik(model: RobotModel) -> FrankaIk | None:
    """The closed form for ``model``, or None where its kinematics are not a Franka's
    (built once per model)."""
    if model not in _CACHE:
        _CACHE[model] = FrankaIk(model) if _is_franka(model) else None
    return _CACHE[model]


def _is_franka(model: RobotModel) -> bool:
    rng = np.random.default_rng(0)
    lo, hi = np.maximum(model.q_lower, -np.pi), np.minimum(model.q_upper, np.pi)
    for _ in range(_CHECKS):
        q = rng.uniform(lo, hi)
        ours = model.frame_pose(q, model.flange_frame)
        theirs = frankik.fk(q) @ np.linalg.inv(_FRANKIK_HAND)
        if not np.allclose(ours, theirs, rtol=0.0, atol=_CHECK_TOL):
            return False
    return True


class FrankaIk:
    """Closed-form IK candidates for a model whose kinematics are a Franka's (see the module).

    Args:
        model: the robot model (checked by ``franka_ik``).
    """

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        # the model's TCP in its flange frame (rigid): frankik solves for the flange
        flange = model.frame_pose(model.home_q, model.flange_frame)
        ee = model.fk(model.home_q)
        self._ee_T_flange = np.linalg.inv(np.linalg.inv(flange) @ ee)
        # frankik drops solutions outside its own limit boxes (the Panda's or the FR3's); where
        # the model's limits reach outside the Panda's, ask for the FR3's box too
        lo, hi = _PANDA_BOX
        inside = bool(np.all(model.q_lower >= lo - 1e-6) and np.all(model.q_upper <= hi + 1e-6))
        self._boxes = (False,) if inside else (False, True)

    def candidates(
        self,
        base_T_ee: Mat,
        q_ref: Vec,
        q7_samples: int,
        margin: float,
        tolerances: tuple[float, float],
    ) -> Iterator[tuple[Vec, float, float]]:
        """Solutions for the ``ee`` goal within the joint limits shrunk by ``margin`` rad, as
        (q, position error m, rotation error rad) by the model's FK within ``tolerances``,
        nearest ``q_ref`` first (lazily: the FK check runs on the ones asked for)."""
        m = self.model
        lo, hi = m.q_lower + margin, m.q_upper - margin
        base_T_flange = base_T_ee @ self._ee_T_flange
        q7s = [float(q_ref[6]), *np.linspace(lo[6], hi[6], q7_samples).tolist()]
        rows = [
            frankik.ik_full(base_T_flange, q_ref, q7, is_fr3=fr3)
            for q7 in q7s
            for fr3 in self._boxes
        ]
        sols = np.vstack(rows)
        sols = sols[
            np.isfinite(sols).all(axis=1) & (sols >= lo).all(axis=1) & (sols <= hi).all(axis=1)
        ]
        if not len(sols):
            return
        # squared distances by sums, not np.linalg.norm (BLAS lets go of the GIL: control.ik)
        order = np.argsort(((sols - q_ref) ** 2).sum(axis=1), kind="stable")
        goal = pin.SE3(base_T_ee[:3, :3], base_T_ee[:3, 3])
        for q in sols[order]:
            T = m.fk(q)
            e_pos = math.dist(T[:3, 3].tolist(), base_T_ee[:3, 3].tolist())
            rx, ry, rz = pin.log3(T[:3, :3].T @ goal.rotation).tolist()
            e_rot = math.hypot(rx, ry, rz)
            if e_pos < tolerances[0] and e_rot < tolerances[1]:
                yield q[:N_ARM].copy(), e_pos, e_rot

    def solve(
        self,
        base_T_ee: Mat,
        q_ref: Vec,
        q7_samples: int,
        margin: float,
        tolerances: tuple[float, float],
        accept: Callable[[Vec], bool] | None = None,
    ) -> tuple[Vec, float, float] | None:
        """The nearest candidate that ``accept`` takes, or None."""
        for q, e_pos, e_rot in self.candidates(base_T_ee, q_ref, q7_samples, margin, tolerances):
            if accept is None or accept(q):
                return q, e_pos, e_rot
        return None
