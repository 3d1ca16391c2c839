"""A real robot cell: a Franka arm and hand (pylibfranka) and a RealSense camera, as a ``Cell``.

The camera is a live RealSense by serial, or a recording (.db3) played back; either way its
frames are tagged with the arm's current ``base_T_ee``. The board detector is the one of
configs/detector.yaml with the hand-eye mount of configs/hand_eye.yaml and the intrinsics the
camera reports. A real board's firmware is not connected, so the judge reports nothing and
the board's true pose is unknown.
"""

from __future__ import annotations

import gc
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hardware.franka_config import FrankaConfig
from hardware.franka_gripper import FrankaGripper
from hardware.franka_robot import FrankaRobot
from hardware.realsense import RealSenseCamera
from perception.detector_config import load_detector_config
from perception.hand_eye_config import load_hand_eye
from perception.localizer import CalibratedBoardDetector
from rgc.report import JudgeReport


class HardwareCell:
    """The cell at ``host``, with the camera ``serial`` or the recording ``camera_file``."""

    def __init__(
        self,
        host: str,
        config: FrankaConfig,
        serial: str | None = None,
        camera_file: str | Path | None = None,
    ) -> None:
        self.gripper = FrankaGripper(host)
        try:
            self.robot = FrankaRobot(host, config, width=self.gripper.width)
        except Exception:
            self.gripper.close()
            raise
        try:
            self.camera = RealSenseCamera(self._base_T_ee, serial=serial, file=camera_file)
        except Exception:
            self.robot.close()
            self.gripper.close()
            raise
        detector = load_detector_config()
        self.localizer = CalibratedBoardDetector.from_configs(
            detector, load_hand_eye().ee_T_cam.T, calibrated_camera=False
        )
        self.overhead = detector.overhead.T
        # What exists now lives as long as the run: keep it out of the garbage collector's
        # full passes, which hold the GIL (20 ms for a process with a simulated world,
        # measured) and with it the 1 kHz loop.
        gc.collect()
        gc.freeze()

    def _base_T_ee(self) -> NDArray[np.float64]:
        state = self.robot.state()
        return self.robot.model.fk(state.q, state.gripper_width)

    @property
    def time(self) -> float:
        return self.robot.state().t

    def judge(self) -> JudgeReport:
        return JudgeReport()  # the board's firmware is not connected

    def true_board_pose(self) -> None:
        return None

    def board_placement(self) -> None:
        return None

    def close(self) -> None:
        """Brakes, prints the 1 kHz loop's figures over the run's last two minutes, and
        disconnects."""
        self.robot.set_controller(None)
        report = self.robot.loop_report()
        if report is not None:
            print(f"robot loop: {report.line()}")
        for part in (self.camera, self.robot, self.gripper):
            part.close()
