"""Pictures and a live view of the simulated cell, for people (not for skills)."""

from __future__ import annotations

import os
import time
from pathlib import Path

import cv2
import mujoco
import numpy as np

from configs.errors import InputError
from sim.world import World

SNAPSHOT_SIZE = (1280, 960)  # px, width x height


def overview_camera(world: World) -> mujoco.MjvCamera:
    """A fixed free camera looking at the robot and the board from the front right."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = 0.55 * world.base_T_board[:3, 3] + np.array([0.0, 0.0, 0.12])
    cam.distance = 1.15
    cam.azimuth = 150.0
    cam.elevation = -32.0
    return cam


def render_snapshot(world: World, path: str | Path, size: tuple[int, int] = SNAPSHOT_SIZE) -> Path:
    """Render the scene from the overview camera into a PNG file; returns its path."""
    path = Path(path)
    if path.suffix.lower() != ".png":
        raise InputError(f"{path}: the snapshot must be a .png file")
    if not path.parent.exists():
        raise InputError(f"{path}: folder {path.parent} does not exist")
    width, height = size
    model = world.model
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    with mujoco.Renderer(model, height, width) as renderer:
        renderer.update_scene(world.data, camera=overview_camera(world))
        rgb = renderer.render()
    if not cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
        raise InputError(f"{path}: cannot write the image")
    return path


def view(world: World, duration: float | None = None) -> None:
    """Open MuJoCo's passive viewer and run the world in real time (brakes on) until closed."""
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        raise InputError("no display for the viewer (DISPLAY is not set); use --snapshot FILE.png")
    import mujoco.viewer  # needs a display; imported only here

    with mujoco.viewer.launch_passive(world.model, world.data) as handle:
        start = time.monotonic()
        while handle.is_running() and (duration is None or time.monotonic() - start < duration):
            tick = time.monotonic()
            world.robot.step(0.01)
            handle.sync()
            time.sleep(max(0.0, 0.01 - (time.monotonic() - tick)))
