"""Physics options and contact groups shared by every part of the scene.

Contact filtering (MuJoCo: geoms A and B may touch iff ``A.contype & B.conaffinity`` or
``B.contype & A.conaffinity``; bodies in a parent-child relation never touch):

| group      | contype | conaffinity              | touches                         |
|------------|---------|--------------------------|---------------------------------|
| static     | 1       | robot, object            | table, board housing            |
| robot      | 2       | static, object, mechanism| the Panda, its hand, a probe    |
| object     | 4       | everything               | key, plug, AA cells             |
| mechanism  | 8       | robot, object            | button caps, lock cylinder, lid |

So the robot has no self-contact (the planner checks self-collision), static parts and
mechanisms never touch each other (mechanisms are jointed to the board), and objects touch all.
"""

from __future__ import annotations

from typing import Final

import mujoco

TIMESTEP: Final = 0.001  # s; the controller runs once per physics step (1 kHz)

STATIC: Final = 1
ROBOT: Final = 2
OBJECT: Final = 4
MECHANISM: Final = 8

CONTYPE: Final = {"static": STATIC, "robot": ROBOT, "object": OBJECT, "mechanism": MECHANISM}
CONAFFINITY: Final = {
    "static": ROBOT | OBJECT,
    "robot": STATIC | OBJECT | MECHANISM,
    "object": STATIC | ROBOT | OBJECT | MECHANISM,
    "mechanism": ROBOT | OBJECT,
}
# Geom groups as MuJoCo's viewer toggles them: visual-only geoms apart from collision geoms.
VISUAL_GROUP: Final = 2
COLLISION_GROUP: Final = 3


def set_contact_group(geom: mujoco.MjsGeom, group: str) -> None:
    """Give a geom the contact bits of ``group`` (static, robot, object or mechanism)."""
    geom.contype = CONTYPE[group]
    geom.conaffinity = CONAFFINITY[group]


def make_visual_only(geom: mujoco.MjsGeom) -> None:
    """A geom that is drawn but never touches anything (and has no mass)."""
    geom.contype = 0
    geom.conaffinity = 0
    geom.group = VISUAL_GROUP
    geom.density = 0.0


def apply_physics_options(spec: mujoco.MjSpec) -> None:
    """The solver settings measured to insert sub-millimetre pegs without tunnelling.

    1 ms step, implicit-fast integrator, elliptic friction cones with impratio 10 (no slip in
    friction grasps), island sleeping, and a fixed model extent so camera clipping planes are
    in metres.
    """
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    spec.option.noslip_iterations = 0
    # Island sleeping: bodies at rest (the board's parts in their holders) cost nothing until
    # something touches them; a contact or an applied force wakes them. A kinematic (mocap)
    # support moved away does not: test fixtures that do that turn sleeping off.
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    spec.compiler.autolimits = True
    spec.stat.extent = 1.0
    spec.visual.map.znear = 0.01  # x extent: 1 cm near plane for the wrist camera
    spec.visual.map.zfar = 20.0
    spec.visual.quality.offsamples = 0  # no MSAA: the depth image must not blend edges
