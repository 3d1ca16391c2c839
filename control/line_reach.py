"""Whether a straight hand motion under Cartesian impedance stays inside the joint limits.

A Cartesian line controller (``control.cartesian``) moves the hand along a line and holds the
arm's redundancy near the configuration it started from (its null-space posture). Its joints
go where that makes them go, which an IK solution of the line's end does not say: IK from the
start may converge to a configuration on the far side of the arm's self-motion (seen: 0.5-0.7
rad away on every candidate of a run's touches), and a near one says nothing of the way there.
This follows the controller quasi-statically instead: the set point in small steps, each
reached by damped least squares with the rest of the motion pulled to the starting posture
(the controller's equilibrium, the arm slow), the joints checked on the way.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from control.model import RobotModel

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

#: the set point's step along the line: m, and rad of the hand's turn
STEP_M = 0.002
STEP_RAD = 0.02
#: Newton iterations per step, their damping, and the pull to the posture per iteration
_ITERATIONS = 3
_DAMPING = 1e-4
_POSTURE_GAIN = 0.5
#: the hand must end this close to the last goal: m, rad (else the line is out of reach)
END_TOLERANCE_M = 0.001
END_TOLERANCE_RAD = math.radians(0.5)


def _error(p: Vec, R: Mat, p_ref: Vec, R_ref: Mat) -> Vec:
    """The controller's pose error: position, and rotation in the base frame."""
    return np.concatenate((p_ref - p, R @ pin.log3(R.T @ R_ref)))


def line_in_limits(
    model: RobotModel,
    q0: Vec,
    goals: Sequence[Mat],
    margin: float,
    width: float = 0.0,
) -> bool:
    """Whether the hand, starting at configuration ``q0``, can move in straight lines through
    the poses ``goals`` (``base_T_ee``, one line after the other) with every joint ``margin``
    rad inside its limits, the arm's redundancy held at ``q0``'s as a line controller holds it.
    """
    q = np.asarray(q0, dtype=float).copy()
    posture = q.copy()
    zeros = np.zeros_like(q)
    eye = np.eye(len(q))
    damping = _DAMPING * np.eye(6)
    dyn = model.dynamics(q, zeros, width)  # the pose and Jacobian at q, in one pass
    for goal in goals:
        p0, R0 = dyn.p.copy(), dyn.R.copy()
        dp = goal[:3, 3] - p0
        w = pin.log3(R0.T @ goal[:3, :3])
        n = max(1, math.ceil(max(np.linalg.norm(dp) / STEP_M, np.linalg.norm(w) / STEP_RAD)))
        for i in range(1, n + 1):
            s = i / n
            p_ref, R_ref = p0 + s * dp, R0 @ pin.exp3(s * w)
            for _ in range(_ITERATIONS):
                J = dyn.J
                J_pinv = J.T @ np.linalg.inv(J @ J.T + damping)
                e = _error(dyn.p, dyn.R, p_ref, R_ref)
                q = q + J_pinv @ e + _POSTURE_GAIN * (eye - J_pinv @ J) @ (posture - q)
                dyn = model.dynamics(q, zeros, width)
            if not model.within_limits(q, margin):
                return False
    if not goals:
        return model.within_limits(q, margin)
    e = _error(dyn.p, dyn.R, goals[-1][:3, 3], goals[-1][:3, :3])
    return bool(
        np.linalg.norm(e[:3]) <= END_TOLERANCE_M and np.linalg.norm(e[3:]) <= END_TOLERANCE_RAD
    )
