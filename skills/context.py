"""What every skill may use: the robot's interfaces, the models and the user's configs.

Never the simulator: a hardware backend builds the same context from a real robot.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from configs.app_baseline import AppBaseline, load_app_baseline
from configs.errors import InputError
from control.environment import EnvironmentConfig, load_environment
from control.interfaces import Controller, Gripper, Robot
from control.model import RobotModel
from control.motion_config import MotionConfig, load_motion_config
from control.pcac_config import PcacParams, load_pcac_config
from control.planner import CollisionChecker, Planner
from perception.interfaces import BoardLocalizer, Camera
from skills.hooks import RunHooks
from skills.task_poses import TaskPoses, load_task_poses
from skills.touch_config import TouchConfigs, load_touch_config


@dataclass
class SkillRecord:
    """One skill node's history in a run (the report's ``skills`` list)."""

    name: str
    status: str = "INVALID"
    attempts: int = 0
    t_start: float | None = None
    t_end: float | None = None
    message: str = ""


@dataclass(frozen=True)
class SkillConfigs:
    """The user's configs that a tree's parameters name (PCAC tasks, task poses, the
    environment's shapes): what a tree is checked against when it is loaded, before anything
    runs."""

    pcac: dict[str, PcacParams]
    task_poses: TaskPoses
    environment: EnvironmentConfig = field(default_factory=load_environment)
    touch: TouchConfigs = field(default_factory=load_touch_config)

    @classmethod
    def load(cls) -> SkillConfigs:
        """configs/pcac.yaml, task_poses.yaml, environment.yaml and touch.yaml."""
        return cls(
            pcac=load_pcac_config(),
            task_poses=load_task_poses(),
            environment=load_environment(),
            touch=load_touch_config(),
        )


@dataclass
class SkillContext:
    """Shared by all skills of a tree.

    Attributes:
        robot, gripper, camera: the hardware interfaces.
        localizer: finds the board in a capture (the Board Detector with the calibrated
            hand-eye mount); None: this cell cannot localise the board.
        overhead: ``base_T_ee`` of the first view to localise the board from (the detector's
            overhead pose, configs/detector.yaml), or None.
        model: the Pinocchio robot model.
        motion, pcac, task_poses, environment, touch: the user's configs.
        app: the app baseline's taught board pose (configs/app_baseline.yaml).
        hooks: where skills report events, captures, detections, controllers and outputs
            (the run's observers listen there).
        records: each skill node's record, by node name.
        world: the world state: the names of the environment's shapes there now (obstacles
            and attached shapes); at first those of environment.yaml with ``active: true``,
            then as ``update_world`` (the UpdateWorld skill) changes it. Planning keeps out of
            these.
        controller: the controller the last skill set on the robot, which runs until the
            next one is set (None: the brakes); a motion that follows may start from where
            it holds the hand (``skills.motion.held_set_point``).
    """

    robot: Robot
    gripper: Gripper
    camera: Camera
    localizer: BoardLocalizer | None = None
    overhead: NDArray[np.float64] | None = None
    model: RobotModel = field(default_factory=RobotModel)
    motion: MotionConfig = field(default_factory=load_motion_config)
    pcac: dict[str, PcacParams] = field(default_factory=load_pcac_config)
    task_poses: TaskPoses = field(default_factory=load_task_poses)
    environment: EnvironmentConfig = field(default_factory=load_environment)
    touch: TouchConfigs = field(default_factory=load_touch_config)
    app: AppBaseline = field(default_factory=load_app_baseline)
    hooks: RunHooks = field(default_factory=RunHooks)
    records: dict[str, SkillRecord] = field(default_factory=dict)
    world: frozenset[str] = field(init=False)
    controller: Controller | None = field(default=None, init=False)
    _planners: dict[tuple[bytes, frozenset[str]], Planner] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.world = self.environment.default_active

    def now(self) -> float:
        return self.robot.state().t

    def update_world(
        self, add: Iterable[str] = (), remove: Iterable[str] = ()
    ) -> tuple[list[str], list[str]]:
        """Switch the environment's shapes ``add`` on and ``remove`` off.

        Returns:
            The names that this switched on and off (those already so are left out).

        Raises:
            UnknownShapeError: a name is no shape of the environment.
            InputError: a name is both added and removed.
        """
        add, remove = list(dict.fromkeys(add)), list(dict.fromkeys(remove))
        self.environment.require([*add, *remove])
        both = sorted(set(add) & set(remove))
        if both:
            raise InputError(f"shape {both[0]} is both added to the world and removed from it")
        added = [n for n in add if n not in self.world]
        removed = [n for n in remove if n in self.world]
        self.world = (self.world | set(added)) - set(removed)
        return added, removed

    def planner(self, base_T_board: NDArray[np.float64] | None) -> Planner:
        """A planner whose environment holds the board at ``base_T_board`` and the shapes of
        the world state now (cached by both)."""
        pose = b"" if base_T_board is None else np.round(base_T_board, 9).tobytes()
        key = (pose, self.world)
        if key not in self._planners:
            checker = CollisionChecker(
                self.model,
                self.environment,
                base_T_board,
                self.motion.planner.obstacle_padding,
                active=self.world,
            )
            self._planners[key] = Planner(checker, self.motion.planner)
        return self._planners[key]
