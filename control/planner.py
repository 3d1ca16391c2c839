"""Collision-free joint-space motion: OMPL's RRT-Connect (as MoveIt uses) with Pinocchio/coal.

States are checked against the robot's own collision geometry (the URDF's meshes as convex
hulls, its finger boxes and the active attached shapes of environment.yaml), self-collision
except the SRDF's disabled pairs, and the environment's active obstacles (padded). The robot's
part is built once per model and set of attached shapes; a checker (one per board pose and
world state) only adds the obstacles. The path is simplified by OMPL and time-parametrised by
Ruckig (control.trajectory). OMPL's console output is silenced unless ``verbose``; its random
generator is seeded for repeatable plans.

A described robot (``RobotModel(description=...)``, the URDF a Franka robot serves) names
meshes that the client does not have. Its geometry is the Panda's of example-robot-data, which
shares the arm's Denavit-Hartenberg frames: each arm link's shapes on the described model's
link of the same name without the ``panda_`` prefix, the hand and its fingers (fully open) fixed
on the flange as the Panda's hand is on its own, and the Panda's self-collision pairs (after the
SRDF's removals) between the same shapes.
"""

from __future__ import annotations

import time
import weakref
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cache

import coal
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from configs.assets import PandaDescription, panda_description
from configs.errors import InputError
from control.description import DescriptionError
from control.environment import EnvironmentConfig, ShapeConfig, attached_shapes, obstacle_poses
from control.model import N_ARM, PANDA_FLANGE, RobotModel
from control.motion_config import PlannerParams, TrajectoryParams
from control.trajectory import JointTrajectory, plan_trajectory

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]


class PlanningError(InputError):
    """No collision-free path: start or goal in collision, or none found in time."""


def _shape(shape: ShapeConfig, padding: float) -> coal.CollisionGeometry:
    s = shape.size
    if shape.type == "box":
        return coal.Box(*(v + 2 * padding for v in s))
    if shape.type == "cylinder":
        return coal.Cylinder(s[0] + padding, s[1] + 2 * padding)
    return coal.Sphere(s[0] + padding)


def _add_attached(gm: pin.GeometryModel, m: pin.Model, shape: ShapeConfig) -> None:
    frame = m.getFrameId(shape.link)
    if frame >= m.nframes:
        raise InputError(f"attached shape {shape.name}: no link '{shape.link}'")
    f = m.frames[frame]
    placement = f.placement * pin.SE3(shape.pose.T[:3, :3], shape.pose.T[:3, 3])
    gm.addGeometryObject(
        pin.GeometryObject(shape.name, f.parentJoint, frame, placement, _shape(shape, 0.0))
    )


def _attached_pairs_fixup(gm: pin.GeometryModel, attached: tuple[ShapeConfig, ...]) -> None:
    """An attached shape never collides with the link it is fixed to, nor the hand's."""
    names = {s.name for s in attached}
    for k in reversed(range(len(gm.collisionPairs))):
        p = gm.collisionPairs[k]
        a, b = gm.geometryObjects[p.first], gm.geometryObjects[p.second]
        if (a.name in names or b.name in names) and (
            a.parentJoint == b.parentJoint or {a.parentJoint, b.parentJoint} <= {7, 8, 9}
        ):
            gm.removeCollisionPair(p)


#: per robot model: the URDF's collision geometry with its meshes as convex hulls, and the
#: robot's part of a checker for each set of attached shapes (geometry and self-collision
#: pairs); read only, a checker works on a copy. Parsing the URDF takes ~15 ms, the copy ~25 us.
_URDF_GEOMETRY: weakref.WeakKeyDictionary[RobotModel, pin.GeometryModel] = (
    weakref.WeakKeyDictionary()
)
_ROBOT_GEOMETRY: weakref.WeakKeyDictionary[
    RobotModel, dict[tuple[ShapeConfig, ...], pin.GeometryModel]
] = weakref.WeakKeyDictionary()


def _panda_collision_model(m: pin.Model, panda: PandaDescription) -> pin.GeometryModel:
    """The Panda URDF's collision geometry on model ``m``, its meshes as convex hulls."""
    share = panda.root.parents[2]  # where package://example-robot-data/... resolves
    gm = pin.buildGeomFromUrdf(m, str(panda.urdf), pin.COLLISION, package_dirs=[str(share)])
    for g in gm.geometryObjects:
        if isinstance(g.geometry, coal.BVHModelBase):
            g.geometry.buildConvexRepresentation(False)
            g.geometry = g.geometry.convex
    return gm


#: the Panda's arm links, whose shapes go on a described model's links of the same name less
#: the prefix; every other shape of the Panda (the hand, the fingers) rides on the flange
PANDA_ARM_LINKS = tuple(f"panda_link{i}" for i in range(8))


@cache
def _panda_reference() -> tuple[pin.Model, pin.GeometryModel]:
    """The Panda's model and collision geometry with its self-collision pairs (all but the
    SRDF's disabled ones), the source of a described robot's geometry; built once."""
    panda = panda_description()
    m = pin.buildModelFromUrdf(str(panda.urdf))
    gm = _panda_collision_model(m, panda)
    gm.addAllCollisionPairs()
    pin.removeCollisionPairs(m, gm, str(panda.srdf))
    return m, gm


def _frame(m: pin.Model, name: str) -> int:
    if not m.existFrame(name):
        links = [f.name for f in m.frames if f.type == pin.BODY]
        raise DescriptionError(
            f"the robot's model has no link '{name}' for the Panda's collision shapes. "
            f"Available links: {links}"
        )
    return m.getFrameId(name)


def _described_geometry(model: RobotModel) -> pin.GeometryModel:
    """The Panda's collision shapes and self-collision pairs on a described robot's frames."""
    description = model.description
    assert description is not None
    panda, panda_gm = _panda_reference()
    panda_data = panda.createData()
    q_open = pin.neutral(panda)
    q_open[N_ARM:] = panda.upperPositionLimit[N_ARM:]  # the fingers fully open
    pin.framesForwardKinematics(panda, panda_data, q_open)
    base_T_panda_flange = panda_data.oMf[panda.getFrameId(PANDA_FLANGE)]
    m = model.model
    flange = _frame(m, description.flange_frame)
    gm = pin.GeometryModel()
    index: dict[int, int] = {}  # Panda geometry -> described geometry
    for k, g in enumerate(panda_gm.geometryObjects):
        link = panda.frames[g.parentFrame]
        if link.name in PANDA_ARM_LINKS:
            frame = _frame(m, link.name.removeprefix("panda_"))
            link_T_g = link.placement.actInv(g.placement)
        elif description.hand_geometry:
            frame = flange
            link_T_g = base_T_panda_flange.actInv(panda_data.oMi[g.parentJoint] * g.placement)
        else:
            continue
        f = m.frames[frame]
        index[k] = gm.addGeometryObject(
            pin.GeometryObject(
                g.name.removeprefix("panda_"),
                f.parentJoint,
                frame,
                f.placement * link_T_g,
                g.geometry,
            )
        )
    for p in panda_gm.collisionPairs:
        if p.first in index and p.second in index:
            gm.addCollisionPair(pin.CollisionPair(index[p.first], index[p.second]))
    return gm


def _urdf_geometry(model: RobotModel) -> pin.GeometryModel:
    """The robot's own collision geometry: the Panda URDF's, or for a described robot the
    Panda's on its frames with their self-collision pairs."""
    gm = _URDF_GEOMETRY.get(model)
    if gm is None:
        if model.description is None:
            gm = _panda_collision_model(model.model, panda_description())
        else:
            gm = _described_geometry(model)
        _URDF_GEOMETRY[model] = gm
    return gm


def robot_geometry(model: RobotModel, attached: tuple[ShapeConfig, ...]) -> pin.GeometryModel:
    """The robot's collision geometry (the URDF's, with ``attached`` fixed to their links) and
    its self-collision pairs (all but the SRDF's disabled ones and an attached shape with its
    own link or the hand), built once per model and attached set.

    For a described robot the geometry and the pairs are the Panda's (``_described_geometry``);
    an attached shape is paired, as on the Panda, with every shape on another joint but the
    hand's.

    The model returned is shared: copy it (``.copy()``) before adding anything.

    Raises:
        InputError: an attached shape names a link the model lacks.
        DescriptionError: a described model lacks a link that the Panda's shapes go on.
    """
    per_model = _ROBOT_GEOMETRY.setdefault(model, {})
    gm = per_model.get(attached)
    if gm is None:
        m = model.model
        gm = _urdf_geometry(model).copy()
        n_robot = gm.ngeoms
        for shape in attached:
            _add_attached(gm, m, shape)
        if model.description is None:
            gm.addAllCollisionPairs()
            pin.removeCollisionPairs(m, gm, str(panda_description().srdf))
        else:
            # the robot's pairs came with its geometry; an attached shape's, as
            # addAllCollisionPairs makes them: with every shape on another joint
            objects = gm.geometryObjects
            for a in range(n_robot, gm.ngeoms):
                for b in range(a):
                    if objects[a].parentJoint != objects[b].parentJoint:
                        gm.addCollisionPair(pin.CollisionPair(b, a))
        _attached_pairs_fixup(gm, attached)
        per_model[attached] = gm
    return gm


class CollisionChecker:
    """Is the robot at q in collision with itself or the environment?

    The robot's part (its geometry and attached shapes, with the self-collision pairs) is
    built once per model and set of attached shapes (``robot_geometry``); each checker adds the
    obstacles at their poses.

    Args:
        model: the robot model.
        env: the environment model.
        base_T_board: the estimated board pose (board obstacles are left out without one).
        padding: m added around every obstacle.
        active: the names of the shapes there now (obstacles and attached shapes); None: the
            environment file's ``active`` flags.

    Raises:
        UnknownShapeError: a name of ``active`` is no shape of ``env``.
        InputError: an attached shape names a link the model lacks.
    """

    def __init__(
        self,
        model: RobotModel,
        env: EnvironmentConfig,
        base_T_board: Mat | None = None,
        padding: float = 0.01,
        active: Iterable[str] | None = None,
    ) -> None:
        self.model = model
        self.active = env.default_active if active is None else frozenset(active)
        gm = robot_geometry(model, attached_shapes(env, self.active)).copy()
        robot = list(range(gm.ngeoms))
        self.obstacle_ids: list[int] = []
        for shape, T in obstacle_poses(env, base_T_board, self.active):
            gid = gm.addGeometryObject(
                pin.GeometryObject(
                    shape.name, 0, 0, pin.SE3(T[:3, :3], T[:3, 3]), _shape(shape, padding)
                )
            )
            self.obstacle_ids.append(gid)
            for r in robot:
                if gm.geometryObjects[r].parentJoint > 1:  # the base links stand on the table
                    gm.addCollisionPair(pin.CollisionPair(r, gid))
        self.geom_model = gm
        self.geom_data = pin.GeometryData(gm)
        self._data = model.model.createData()
        self._q = pin.neutral(model.model)
        self.checks = 0

    def in_collision(self, q: Vec, width: float = 0.08) -> bool:
        self.checks += 1
        self._q[:N_ARM] = q
        if self.model.n_fingers:  # a described robot's hand is fixed, its fingers fully open
            self._q[N_ARM:] = 0.5 * width
        return bool(
            pin.computeCollisions(
                self.model.model, self._data, self.geom_model, self.geom_data, self._q, True
            )
        )

    def colliding_pair(self, q: Vec, width: float = 0.08) -> tuple[str, str] | None:
        """Names of the first colliding pair at q, or None."""
        if not self.in_collision(q, width):
            return None
        gm = self.geom_model
        for k, result in enumerate(self.geom_data.collisionResults):
            if result.isCollision():
                p = gm.collisionPairs[k]
                return gm.geometryObjects[p.first].name, gm.geometryObjects[p.second].name
        return None


@dataclass(frozen=True)
class PlannedPath:
    """A collision-free joint path and how it was found."""

    waypoints: NDArray[np.float64]
    planning_time: float
    checks: int


#: random configurations tried around a start in collision
_ESCAPE_SAMPLES = 200


class Planner:
    """RRT-Connect in the 7-D joint space within the joint limits (less a margin)."""

    def __init__(
        self, checker: CollisionChecker, params: PlannerParams, *, verbose: bool = False
    ) -> None:
        self.checker = checker
        self.params = params
        model = checker.model
        ou.setLogLevel(ou.LogLevel.LOG_INFO if verbose else ou.LogLevel.LOG_NONE)
        self.lo = model.q_lower + params.joint_limit_margin
        self.hi = model.q_upper - params.joint_limit_margin
        self.width = 0.08

    def _valid(self, state) -> bool:
        q = np.fromiter((state[i] for i in range(N_ARM)), dtype=float, count=N_ARM)
        return not self.checker.in_collision(q, self.width)

    def _check_endpoint(self, name: str, q: Vec) -> tuple[Vec, PlanningError | None]:
        """Refuse an end outside the joint limits; an end within the planning margin of a
        limit is moved onto the margin (a few mrad). Returns it, and the error to raise (or
        to escape from, at the start) where it is in collision."""
        model = self.checker.model
        # a measured configuration may sit a hair past a limit (the limits are soft
        # constraints in simulation, and encoders have noise): up to 20 mrad is clipped
        if np.any(q < model.q_lower - 0.02) or np.any(q > model.q_upper + 0.02):
            raise PlanningError(f"the {name} configuration is outside the joint limits")
        pair = self.checker.colliding_pair(q, self.width)
        hit = None
        if pair is not None:
            hit = PlanningError(
                f"the {name} configuration is in collision: {pair[0]} with {pair[1]}"
            )
        return np.clip(q, self.lo, self.hi), hit

    def _escape(self, q_start: Vec, seed: int, why: PlanningError) -> Vec:
        """A collision-free configuration near a start that the checker finds in collision
        (MoveIt's FixStartStateCollision): the arm stands there, so what collides is the
        model's padding or a contact the last skill made; random configurations within
        ``start_escape`` rad of every joint, nearest first, the first free one taken.

        Raises:
            PlanningError: ``why``, where none is free (or the escape is off).
        """
        reach = self.params.start_escape
        if reach <= 0.0:
            raise why
        rng = np.random.default_rng(int(seed))
        q0 = np.clip(q_start, self.lo, self.hi)
        samples = q0 + rng.uniform(-reach, reach, size=(_ESCAPE_SAMPLES, N_ARM))
        samples = np.clip(samples, self.lo, self.hi)
        order = np.argsort(np.abs(samples - q0).max(axis=1))
        for q in samples[order]:
            if not self.checker.in_collision(q, self.width):
                return q
        raise PlanningError(f"{why}; no free configuration within {reach:g} rad of it")

    def plan(self, q_start: Vec, q_goal: Vec, *, seed: int = 0, width: float = 0.08) -> PlannedPath:
        """A simplified collision-free path from ``q_start`` to ``q_goal``.

        Raises:
            PlanningError: an end in collision or outside the limits, or no path in time.
        """
        self.width = width
        q_start = np.asarray(q_start, dtype=float)
        q_goal = np.asarray(q_goal, dtype=float)
        q_start_in, start_hit = self._check_endpoint("start", q_start)
        q_free = q_start_in if start_hit is None else self._escape(q_start_in, seed, start_hit)
        q_goal_in, goal_hit = self._check_endpoint("goal", q_goal)
        if goal_hit is not None:
            raise goal_hit
        checks0 = self.checker.checks
        t0 = time.perf_counter()
        ou.RNG.setSeed(int(seed) + 1)  # 0 is not a valid OMPL seed
        # OMPL objects live only inside this call: nanobind reports any still alive at exit.
        space = ob.RealVectorStateSpace(N_ARM)
        bounds = ob.RealVectorBounds(N_ARM)
        for i in range(N_ARM):
            bounds.setLow(i, float(self.lo[i]))
            bounds.setHigh(i, float(self.hi[i]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        ss.setStateValidityChecker(self._valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(self.params.check_resolution)
        planner = og.RRTConnect(si)
        planner.setRange(self.params.range)
        ss.setPlanner(planner)
        start, goal = space.allocState(), space.allocState()
        for i in range(N_ARM):
            start[i] = float(q_free[i])
            goal[i] = float(q_goal_in[i])
        ss.setStartAndGoalStates(start, goal)
        solved = ss.solve(self.params.timeout)
        if not ss.haveExactSolutionPath():
            raise PlanningError(
                f"no collision-free path found in {self.params.timeout} s ({solved})"
            )
        ss.simplifySolution()
        path = ss.getSolutionPath()
        waypoints = np.array([[s[i] for i in range(N_ARM)] for s in path.getStates()])
        waypoints[0], waypoints[-1] = q_free, q_goal_in
        if start_hit is not None:  # from where the arm stands, straight to the free start
            waypoints = np.vstack([q_start_in, waypoints])
        return PlannedPath(
            waypoints=waypoints,
            planning_time=time.perf_counter() - t0,
            checks=self.checker.checks - checks0,
        )


def plan_motion(
    planner: Planner,
    q_start: Vec,
    q_goal: Vec,
    trajectory: TrajectoryParams,
    *,
    seed: int = 0,
    width: float = 0.08,
) -> tuple[PlannedPath, JointTrajectory]:
    """Plan a path and time-parametrise it with Ruckig."""
    path = planner.plan(q_start, q_goal, seed=seed, width=width)
    return path, plan_trajectory(planner.checker.model, path.waypoints, trajectory)
