"""The choice of backend: the cell a tree runs in.

A ``Cell`` is what the runner needs: the robot's interfaces (``Robot``, ``Gripper``,
``Camera``), the board localizer with its first view, the clock, what the board's firmware saw
and, in simulation only, the board's true pose for the report. ``SimCell`` is the simulated
cell of ``sim.world.World`` (with a fault profile's perturbations); a real robot's cell (the
hardware backend) implements the same protocol.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import NDArray

from control.interfaces import Gripper, Robot
from perception.detector_config import load_detector_config
from perception.hand_eye_config import load_hand_eye
from perception.interfaces import BoardLocalizer, Camera
from perception.localizer import CalibratedBoardDetector
from rgc.report import JudgeReport

if TYPE_CHECKING:
    from sim.faults import Faults
    from sim.world import World


class Cell(Protocol):
    """A robot cell for one run."""

    robot: Robot
    gripper: Gripper
    camera: Camera
    #: finds the board in a capture
    localizer: BoardLocalizer
    #: ``base_T_ee`` of the first view to localise the board from
    overhead: NDArray[np.float64]

    @property
    def time(self) -> float:
        """The robot's clock, s (simulated time in simulation)."""
        ...

    def judge(self) -> JudgeReport:
        """What the board's firmware saw until now."""
        ...

    def true_board_pose(self) -> NDArray[np.float64] | None:
        """``base_T_board`` as it really is, for the report only; None where unknown."""
        ...

    def board_placement(self) -> dict[str, Any] | None:
        """How the board was put (``sim.placement.run_placement``), for the report only; None
        where unknown (a real cell)."""
        ...

    def close(self) -> None: ...


class SimCell:
    """The simulated cell of ``seed``, with the perturbations of ``faults`` (None: the ideal cell).

    The board is where ``placement`` puts it (``sim.placement``: ``random``, the World's draw
    from the placement region; ``taught`` or ``replaced``, the app baseline's taught pose,
    exactly or as a person puts it back). The localizer is the Board Detector of
    configs/detector.yaml with the hand-eye mount of configs/hand_eye.yaml (as a fault
    profile's calibration error has it).
    """

    def __init__(self, seed: int, faults: Faults | None = None, placement: str = "random") -> None:
        # the simulator only here: nothing else in rgc needs it
        from sim.placement import placed_config, run_placement
        from sim.scene import load_world_config
        from sim.world import World

        config = (
            None if placement == "random" else placed_config(placement, seed, load_world_config())
        )
        self.world: World = (
            World(seed=seed, config=config) if faults is None else faults.make_world(seed, config)
        )
        self.robot = self.world.robot
        self.gripper = self.world.gripper
        self.camera = self.world.camera
        config = load_detector_config()
        if faults is not None and faults.artwork_print:  # the ideal cell's reference
            from sim.faults import ARTWORK

            config = dataclasses.replace(
                config, reference=dataclasses.replace(config.reference, image=ARTWORK)
            )
        ee_T_cam = load_hand_eye().ee_T_cam.T
        if faults is not None:
            ee_T_cam = faults.detector_mount(ee_T_cam)
        calibrated = faults is None or faults.camera_calibrated
        self.localizer = CalibratedBoardDetector.from_configs(
            config, ee_T_cam, calibrated_camera=calibrated
        )
        self.overhead = config.overhead.T
        self._placement = run_placement(placement, seed)

    @property
    def time(self) -> float:
        return self.world.time

    def judge(self) -> JudgeReport:
        return JudgeReport.from_json(self.world.judge.report(self.world.time))

    def true_board_pose(self) -> NDArray[np.float64]:
        return self.world.truth.base_T_board

    def board_placement(self) -> dict[str, Any]:
        return self._placement

    def close(self) -> None:
        self.world.close()
