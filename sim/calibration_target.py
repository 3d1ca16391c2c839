"""A printed ChArUco calibration target lying on the table, for ``rgc calibrate``.

The target is a visual-only textured quad (it is drawn, it touches nothing) whose texture is
OpenCV's image of the board (perception.hand_eye.target_image), mapped exactly like the task
board's print: texture u grows with the body's +x, v with its -y, the image centre at the
body origin. OpenCV's target frame (origin at the image's top-left corner, x right, y down
the image, z into the target) is therefore ``body_T_target`` below.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from control.transforms import R_to_quat, make_T
from perception.hand_eye import target_image
from perception.hand_eye_config import CharucoConfig
from sim.physics import make_visual_only
from sim.scene import SceneExtras

TARGET_NAME = "calibration_target"
LIFT = 0.0005  # m above the table top, against z-fighting


def body_T_target(cfg: CharucoConfig) -> NDArray[np.float64]:
    """OpenCV's target frame in the target body's frame (z up)."""
    w, h = cfg.size_m
    return make_T(np.diag([1.0, -1.0, -1.0]), [-w / 2, h / 2, 0.0])


def add_calibration_target(
    spec: mujoco.MjSpec, cfg: CharucoConfig, base_T_body: NDArray[np.float64]
) -> None:
    """Add the target's body (centre of the print at ``base_T_body``, z up) to ``spec``."""
    img = target_image(cfg)
    rgb = np.ascontiguousarray(np.repeat(img[..., None], 3, axis=2))
    h, w = img.shape
    tex = spec.add_texture(
        name=TARGET_NAME, type=mujoco.mjtTexture.mjTEXTURE_2D, width=w, height=h, nchannel=3
    )
    tex.data = rgb.tobytes()
    mat = spec.add_material(name=TARGET_NAME, specular=0.0, shininess=0.0, emission=0.25)
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = TARGET_NAME
    sx, sy = cfg.size_m
    verts = [-sx / 2, -sy / 2, 0.0, sx / 2, -sy / 2, 0.0, sx / 2, sy / 2, 0.0, -sx / 2, sy / 2, 0.0]
    uvs = [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
    mesh = spec.add_mesh(
        name=TARGET_NAME, uservert=verts, userface=[0, 1, 2, 0, 2, 3], usertexcoord=uvs
    )
    mesh.inertia = mujoco.mjtMeshInertia.mjMESH_INERTIA_SHELL
    body = spec.worldbody.add_body(
        name=TARGET_NAME,
        pos=base_T_body[:3, 3].tolist(),
        quat=R_to_quat(base_T_body[:3, :3]).tolist(),
    )
    geom = body.add_geom(
        name=TARGET_NAME,
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=TARGET_NAME,
        material=TARGET_NAME,
        pos=[0.0, 0.0, LIFT],
    )
    make_visual_only(geom)


def target_extras(cfg: CharucoConfig, base_T_body: NDArray[np.float64]) -> SceneExtras:
    """``World(extras=...)`` that places the target at ``base_T_body``."""

    def extras(spec: mujoco.MjSpec) -> None:
        add_calibration_target(spec, cfg, base_T_body)

    return extras
