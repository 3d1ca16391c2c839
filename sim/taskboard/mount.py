"""How the board is held on the table: welded to the world, or on hook-and-loop springs.

Compliant (``mount.compliant``), the board body gets the joints ``MOUNT_JOINTS``: slides along
board x, y, z, then hinges about board x, y, z, all centred on the bottom face's centre (where
the hook-and-loop strips are), each with a spring whose rest position (``springref`` 0) is the
placed pose and a damper. The table's support is the board body's gravity compensation, so the
board rests where it was placed. ``BoardFrame`` gives the board's current pose from ``qpos``
(exactly as ``mj_kinematics`` composes the joints), for the switches and for the truth.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from sim.taskboard.config import TaskBoardConfig

MOUNT_JOINTS = (
    "board_mount_x",
    "board_mount_y",
    "board_mount_z",
    "board_mount_rx",
    "board_mount_ry",
    "board_mount_rz",
)
_AXES = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def add_mount(board: mujoco.MjsBody, cfg: TaskBoardConfig) -> None:
    """Put the board body on the compliant mount's six sprung joints (see the module)."""
    m = cfg.mount
    anchor = [0.0, 0.0, -cfg.housing.size[2]]  # the bottom face's centre, board frame
    board.gravcomp = 1.0  # the table carries the housing's weight
    kinds = [mujoco.mjtJoint.mjJNT_SLIDE] * 3 + [mujoco.mjtJoint.mjJNT_HINGE] * 3
    stiff = [*m.stiffness, *m.rot_stiffness]
    damp = [*m.damping, *m.rot_damping]
    for i, name in enumerate(MOUNT_JOINTS):
        board.add_joint(
            name=name,
            type=kinds[i],
            axis=list(_AXES[i % 3]),
            pos=anchor,
            stiffness=stiff[i],
            damping=damp[i],
            springref=0.0,
        )


class BoardFrame:
    """The board frame's pose in the world from an MjData's ``qpos`` (no kinematics call).

    Rigid, it is the placed pose; compliant, the placed pose moved by the mount's joints. Cheap
    enough for the switches' 200 Hz reads: the composition runs on Python floats (a 3x3 in
    NumPy costs a microsecond per operation, more than the arithmetic).

    Args:
        model: a scene built with ``add_taskboard``.
    """

    def __init__(self, model: mujoco.MjModel) -> None:
        b = model.body("board").id
        self.compliant = int(model.body_jntnum[b]) > 0
        self._R0 = _floats(_quat_to_R(model.body_quat[b]).ravel())
        self._p0 = _floats(model.body_pos[b])
        self._joints: list[tuple[bool, int, float, Vec3, Vec3]] = []
        first = int(model.body_jntadr[b])
        for j in range(first, first + int(model.body_jntnum[b])):
            adr = int(model.jnt_qposadr[j])
            self._joints.append(
                (
                    int(model.jnt_type[j]) == mujoco.mjtJoint.mjJNT_SLIDE,
                    adr,
                    float(model.qpos0[adr]),
                    _floats(model.jnt_axis[j]),
                    _floats(model.jnt_pos[j]),
                )
            )

    def world_T_board(self, data: mujoco.MjData) -> NDArray[np.float64]:
        """4x4 pose of the board frame B_tb in the world, now."""
        rot, pos = self.rotation_position(data)
        out = np.eye(4)
        out[:3, :3], out[:3, 3] = rot, pos
        return out

    def rotation_position(
        self, data: mujoco.MjData
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """``world_R_board`` (3x3) and the board origin in the world (m), now."""
        rot, pos = self.compose(data.qpos.tolist())
        return np.array(rot).reshape(3, 3), np.array(pos)

    def compose(self, qpos: list[float]) -> tuple[Mat3, Vec3]:
        """``world_R_board`` (row-major, 9 floats) and the board origin (m) for ``qpos``."""
        rot, pos = self._R0, self._p0
        for slide, adr, q0, axis, anchor in self._joints:
            value = qpos[adr] - q0
            if slide:
                pos = _add(pos, _mul(rot, axis), value)
            else:  # hinge about the anchor, as mj_kinematics: rotate, then keep the anchor
                world_anchor = _add(pos, _mul(rot, anchor), 1.0)
                rot = _matmul(rot, _axis_angle(axis, value))
                pos = _add(world_anchor, _mul(rot, anchor), -1.0)
        return rot, pos


def board_pose(model: mujoco.MjModel, data: mujoco.MjData) -> NDArray[np.float64]:
    """``world_T_board`` of the board body now (4x4): the placed pose when the mount is rigid.

    For a single read; a caller that reads every cycle keeps a ``BoardFrame``.
    """
    return BoardFrame(model).world_T_board(data)


def _quat_to_R(quat: NDArray[np.float64]) -> NDArray[np.float64]:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(quat, dtype=float))
    return mat.reshape(3, 3)


Vec3 = tuple[float, float, float]
#: a rotation matrix, row-major
Mat3 = tuple[float, float, float, float, float, float, float, float, float]


def _floats(a: NDArray[np.float64]) -> Any:
    return tuple(float(v) for v in a)


def _mul(R: Mat3, v: Vec3) -> Vec3:
    return (
        R[0] * v[0] + R[1] * v[1] + R[2] * v[2],
        R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
        R[6] * v[0] + R[7] * v[1] + R[8] * v[2],
    )


def _add(a: Vec3, b: Vec3, scale: float) -> Vec3:
    return (a[0] + scale * b[0], a[1] + scale * b[1], a[2] + scale * b[2])


def _matmul(A: Mat3, B: Mat3) -> Mat3:
    return (
        A[0] * B[0] + A[1] * B[3] + A[2] * B[6],
        A[0] * B[1] + A[1] * B[4] + A[2] * B[7],
        A[0] * B[2] + A[1] * B[5] + A[2] * B[8],
        A[3] * B[0] + A[4] * B[3] + A[5] * B[6],
        A[3] * B[1] + A[4] * B[4] + A[5] * B[7],
        A[3] * B[2] + A[4] * B[5] + A[5] * B[8],
        A[6] * B[0] + A[7] * B[3] + A[8] * B[6],
        A[6] * B[1] + A[7] * B[4] + A[8] * B[7],
        A[6] * B[2] + A[7] * B[5] + A[8] * B[8],
    )


def _axis_angle(axis: Vec3, angle: float) -> Mat3:
    """The rotation by ``angle`` rad about the unit ``axis`` (Rodrigues)."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return (
        c + t * x * x,
        t * x * y - s * z,
        t * x * z + s * y,
        t * x * y + s * z,
        c + t * y * y,
        t * y * z - s * x,
        t * x * z - s * y,
        t * y * z + s * x,
        c + t * z * z,
    )
