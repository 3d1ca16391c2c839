"""The board's switches, read from physics state only (joint positions and object poses).

``TaskBoardSensors.read`` runs inside the 1 kHz control loop whenever the judge samples the
switches (every ``sim.world.JUDGE_EVERY`` cycles: 200 Hz, the firmware's rate), so it stays cheap
and works on qpos directly (no mj_kinematics, no xpos lag of one step): free-joint coordinates
give each object's pose. A rigidly mounted board is static, so its pose and every hole are
resolved once in ``__init__``; on the compliant mount (``mount.compliant``) the board's pose is
composed from its joints' qpos at every read (``sim.taskboard.mount.BoardFrame``), so every
switch is read in the board frame as it is now.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from sim.taskboard.config import TaskBoardConfig
from sim.taskboard.layout import cell_rest_centre, key_rest_tip, port_floor
from sim.taskboard.mount import BoardFrame

FREE_BODIES = ("key", "plug", "battery_1", "battery_2")


@dataclass(frozen=True)
class BoardSwitches:
    """One reading of the board's switches and the raw values behind them.

    Attributes:
        button_blue, button_red: switch closed (cap travel past the threshold).
        key_switch: lock cylinder turned to at least ``switch_angle_deg``.
        key_in_holder: key in its start state (resting in the holder).
        key_inserted: key tip at least ``inserted_depth`` deep in the keyhole, on its axis.
        plug_in_start, plug_in_target: plug seated in that port.
        battery_in_cradle: cell 1, cell 2 in either cradle hole.
        battery_in_storage: cell 1, cell 2 in either storage hole.
        lid_open: lid angle at least ``open_angle_deg``.
        button_blue_travel_m, button_red_travel_m: cap travel below rest (m).
        key_angle_rad: lock cylinder angle (rad).
        lid_angle_rad: lid angle (rad).
        key_depth_m: depth of the key's tip below the top face at the keyhole (m; negative
            above it).
    """

    button_blue: bool
    button_red: bool
    key_switch: bool
    key_in_holder: bool
    key_inserted: bool
    plug_in_start: bool
    plug_in_target: bool
    battery_in_cradle: tuple[bool, bool]
    battery_in_storage: tuple[bool, bool]
    lid_open: bool
    button_blue_travel_m: float
    button_red_travel_m: float
    key_angle_rad: float
    lid_angle_rad: float
    key_depth_m: float


class TaskBoardSensors:
    """Reads ``BoardSwitches`` from an MjData of a model built with ``add_taskboard``.

    Args:
        model: the compiled scene.
        cfg: the board configuration it was built from.
    """

    def __init__(self, model: mujoco.MjModel, cfg: TaskBoardConfig) -> None:
        def qadr(joint: str) -> int:
            return int(model.jnt_qposadr[model.joint(joint).id])

        self._blue, self._red = qadr("button_blue"), qadr("button_red")
        self._cyl, self._lid = qadr("key_cylinder"), qadr("battery_lid")
        self._free = tuple(qadr(f"{b}_free") for b in FREE_BODIES)
        self._key_quat = self._free[0] + 3
        frame = BoardFrame(model)
        self._frame = frame if frame.compliant else None
        # world_R_board (row-major) and the origin: the placed pose, for a rigid mount
        self._rot, self._origin = frame.compose(model.qpos0.tolist())
        self._button_thr = cfg.buttons.switch_travel
        self._key_thr = math.radians(cfg.keyhole.switch_angle_deg)
        self._lid_thr = math.radians(cfg.battery.lid.open_angle_deg)
        self._holder = key_rest_tip(cfg)
        self._cos_holder = math.cos(math.radians(cfg.key.in_holder_tol_deg))
        self._ports = (
            port_floor(cfg, cfg.ethernet.start_xy),
            port_floor(cfg, cfg.ethernet.target_xy),
        )
        bat = cfg.battery
        self._cradle = tuple(cell_rest_centre(cfg, xy)[:2] for xy in bat.cradle_xy)
        self._storage = tuple(cell_rest_centre(cfg, xy)[:2] for xy in bat.storage_xy)
        self._cell_bottom_max = -bat.in_hole_depth + bat.cell_length / 2  # centre z threshold
        self._hole_tol = bat.in_hole_lateral_tol
        self._keyhole = cfg.keyhole.xy
        self._inserted_depth = cfg.keyhole.inserted_depth
        self._keyhole_tol = cfg.keyhole.lateral_tol
        self._holder_tol = cfg.key.in_holder_tol
        self._seat_lateral = cfg.ethernet.seated_lateral_tol
        self._seat_depth = cfg.ethernet.seated_depth_tol

    def positions(self, data: mujoco.MjData) -> np.ndarray:
        """Positions (m, board frame) of key tip, plug bottom, cell 1 and cell 2 centres, 4x3."""
        return np.array(self._positions(data.qpos.tolist()))

    def _positions(self, q: list[float]) -> list[tuple[float, float, float]]:
        if self._frame is not None:
            self._rot, self._origin = self._frame.compose(q)
        R, (ox, oy, oz) = self._rot, self._origin
        out = []
        for a in self._free:  # board_R_world (p - origin): the transpose's rows
            x, y, z = q[a] - ox, q[a + 1] - oy, q[a + 2] - oz
            out.append(
                (
                    R[0] * x + R[3] * y + R[6] * z,
                    R[1] * x + R[4] * y + R[7] * z,
                    R[2] * x + R[5] * y + R[8] * z,
                )
            )
        return out

    def read(self, data: mujoco.MjData) -> BoardSwitches:
        """The switches now (from ``data.qpos``)."""
        q = data.qpos.tolist()
        blue, red = -q[self._blue], -q[self._red]
        cyl, lid = q[self._cyl], q[self._lid]
        key, plug, c1, c2 = self._positions(q)
        kd = -key[2]
        kx, ky = self._keyhole
        inserted = kd >= self._inserted_depth and (
            math.hypot(key[0] - kx, key[1] - ky) <= self._keyhole_tol
        )
        return BoardSwitches(
            button_blue=blue >= self._button_thr,
            button_red=red >= self._button_thr,
            key_switch=cyl >= self._key_thr,
            key_in_holder=self._key_in_holder(q, key),
            key_inserted=inserted,
            plug_in_start=self._seated(plug, self._ports[0]),
            plug_in_target=self._seated(plug, self._ports[1]),
            battery_in_cradle=(self._in_hole(c1, self._cradle), self._in_hole(c2, self._cradle)),
            battery_in_storage=(self._in_hole(c1, self._storage), self._in_hole(c2, self._storage)),
            lid_open=lid >= self._lid_thr,
            button_blue_travel_m=blue,
            button_red_travel_m=red,
            key_angle_rad=cyl,
            lid_angle_rad=lid,
            key_depth_m=kd,
        )

    def _key_in_holder(self, q: list[float], tip: tuple[float, float, float]) -> bool:
        if math.dist(tip, self._holder) > self._holder_tol:
            return False
        w, x, y, z = q[self._key_quat : self._key_quat + 4]
        key_x = (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))
        key_z = (2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y))
        R = self._rot  # the board's x and z axes in the world: its columns 0 and 2
        up = key_z[0] * R[2] + key_z[1] * R[5] + key_z[2] * R[8]
        along = abs(key_x[0] * R[0] + key_x[1] * R[3] + key_x[2] * R[6])
        return up >= self._cos_holder and along >= self._cos_holder

    def _seated(self, p: tuple[float, float, float], floor: tuple[float, float, float]) -> bool:
        return (
            abs(p[2] - floor[2]) <= self._seat_depth
            and math.hypot(p[0] - floor[0], p[1] - floor[1]) <= self._seat_lateral
        )

    def _in_hole(
        self, c: tuple[float, float, float], holes: tuple[tuple[float, float], ...]
    ) -> bool:
        if c[2] > self._cell_bottom_max:
            return False
        tol = self._hole_tol
        return any(math.hypot(c[0] - hx, c[1] - hy) <= tol for hx, hy in holes)
