"""Rigid transforms as 4x4 numpy arrays named ``a_T_b`` (the pose of frame b in frame a).

Quaternions are (w, x, y, z) everywhere in rgc; other orders are converted only at the edges.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

Mat = NDArray[np.float64]


def make_T(R: ArrayLike, p: ArrayLike) -> Mat:
    """Homogeneous transform from a 3x3 rotation and a translation in metres."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def inv(a_T_b: Mat) -> Mat:
    """``b_T_a`` from ``a_T_b``, using the rotation's transpose."""
    R = a_T_b[:3, :3]
    return make_T(R.T, -R.T @ a_T_b[:3, 3])


def rot_x(angle: float) -> Mat:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle: float) -> Mat:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> Mat:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_R(roll: float, pitch: float, yaw: float) -> Mat:
    """URDF convention: fixed-axis roll about x, then pitch about y, then yaw about z (rad)."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def R_to_quat(R: ArrayLike) -> Mat:
    """Unit quaternion (w, x, y, z) with w >= 0 from a rotation matrix."""
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    if t > 0.0:
        s = 2.0 * np.sqrt(t + 1.0)
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k])
        q = [0.0] * 4
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    q = np.asarray(q)
    q /= np.linalg.norm(q)
    return -q if q[0] < 0 else q


def quat_to_R(q: ArrayLike) -> Mat:
    """Rotation matrix from a quaternion (w, x, y, z); normalises it first."""
    w, x, y, z = np.asarray(q, dtype=float) / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def pose_xyz_yaw(x: float, y: float, z: float, yaw: float) -> Mat:
    """A pose translated by (x, y, z) m and turned by ``yaw`` rad about z."""
    return make_T(rot_z(yaw), [x, y, z])


def rotation_angle(R: ArrayLike) -> float:
    """The angle (rad, in [0, pi]) of a rotation matrix, e.g. of ``R_est.T @ R_true``."""
    c = (np.trace(np.asarray(R)) - 1.0) / 2.0
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def yaw_of(a_T_b: Mat) -> float:
    """Heading (rad) of frame b's x axis projected on a's xy plane."""
    return float(np.arctan2(a_T_b[1, 0], a_T_b[0, 0]))
