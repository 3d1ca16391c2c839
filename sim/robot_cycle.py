"""SimRobot's per-cycle arithmetic, compiled (numba): what the encoders and the torque sensors
report, and what the joints get of a command.

The NumPy it replaces was a dozen calls of about a microsecond each every 1 ms cycle (copies,
offsets, the clip and the actuator lag); here each side is one call. Compiled at import (from
numba's cache in ``__pycache__`` after the first time), as control.kernels. Additions and the
lag's products are the NumPy code's, element by element, so the results are bit for bit the
same (tests/sim/test_robot_cycle.py).
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba import types

_V = types.float64[:]
_I = types.int64[:]
_F = types.float64
_B = types.boolean
_JIT = {"cache": True, "nogil": False, "error_model": "numpy"}


@numba.njit(types.Tuple((_V, _V, _V))(_V, _V, _V, _I, _I, _V, _V, _V), **_JIT)
def sense(
    qpos: np.ndarray,
    qvel: np.ndarray,
    qfrc: np.ndarray,
    qadr: np.ndarray,
    vadr: np.ndarray,
    q_offset: np.ndarray,
    tau_offset: np.ndarray,
    tau_noise: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q + the encoder offsets, dq, the joints' torque + the sensor offsets + this cycle's
    noise): new arrays, from the physics' qpos, qvel and qfrc_actuator at the arm's addresses."""
    n = qadr.shape[0]
    q, dq, tau = np.empty(n), np.empty(n), np.empty(n)
    for i in range(n):
        q[i] = qpos[qadr[i]] + q_offset[i]
        dq[i] = qvel[vadr[i]]
        tau[i] = qfrc[vadr[i]] + tau_offset[i] + tau_noise[i]
    return q, dq, tau


@numba.njit(types.Tuple((_V, _V, _B))(_V, _V, _V, _F, _B), **_JIT)
def command(
    tau: np.ndarray, limit: np.ndarray, applied: np.ndarray, decay: float, lagged: bool
) -> tuple[np.ndarray, np.ndarray, bool]:
    """(``tau`` clipped to +-``limit``, the torque the joints get through the first-order
    actuator lag: clipped + (applied - clipped) decay, or the clipped torque itself without a
    lag; whether ``tau`` was finite)."""
    n = tau.shape[0]
    total = 0.0
    for i in range(n):
        total += tau[i]
    if not math.isfinite(total):
        finite = True
        for i in range(n):
            finite = finite and math.isfinite(tau[i])
        if not finite:
            return tau.copy(), applied.copy(), False
    clipped = np.empty(n)
    out = np.empty(n)
    for i in range(n):
        c = min(max(tau[i], -limit[i]), limit[i])
        clipped[i] = c
        out[i] = c + (applied[i] - c) * decay if lagged else c
    return clipped, out, True
