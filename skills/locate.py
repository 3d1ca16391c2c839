"""Localization: the paper's Board Detector run from overhead views (Section III-C)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from py_trees.common import Status
from py_trees.ports import PortInformation

from configs.errors import RgcError
from control.ik import solve_ik
from control.transforms import make_T, rpy_to_R
from skills.base import SkillFailure, SkillParams
from skills.motion import _JointMotion
from skills.registry import register

#: a detector: RgbdFrame -> base_T_board (4x4); raises an RgcError with the reason it failed
Detect = Callable[[object], np.ndarray]

# after the detector's own overhead pose (configs/detector.yaml), closer views of the halves
# of the placement region (configs/world.yaml)
_FALLBACK_VIEWS = ((0.50, 0.10, 0.55, -90.0), (0.50, -0.10, 0.55, -90.0))


@dataclass(frozen=True)
class LocateBoardParams(SkillParams):
    #: camera views to try after the overhead pose: hand x, y, z (m, base frame) looking
    #: down, and its yaw (deg)
    views: tuple[tuple[float, float, float, float], ...] = field(default=_FALLBACK_VIEWS)
    timeout_s: float = 40.0


@register
class LocateBoard(_JointMotion):
    """Move over the expected board area (the detector's overhead pose), capture RGB-D, run
    the Board Detector and write ``board_pose`` (base_T_board, eq. (1)); on a failed
    detection try the next view."""

    Params = LocateBoardParams
    summary = "overhead views, RGB-D capture, Board Detector -> board_pose"
    INPUT_PORTS = {}
    OUTPUT_PORTS = {"board_pose": PortInformation(data_type=np.ndarray)}

    def precondition(self) -> str | None:
        if "detect" not in self.ctx.extras:
            return "no Board Detector in the skill context"
        return None

    def start(self) -> None:
        self._view = -1
        self._reasons: list[str] = []
        self._next_view()

    def _views(self) -> list[np.ndarray]:
        views = [
            make_T(rpy_to_R(np.pi, 0.0, np.radians(yaw)), [x, y, z])
            for x, y, z, yaw in self.params.views
        ]
        overhead = self.ctx.extras.get("overhead")
        return ([np.asarray(overhead)] if overhead is not None else []) + views

    def _next_view(self) -> None:
        self._view += 1
        views = self._views()
        if self._view >= len(views):
            raise SkillFailure("board not found: " + "; ".join(self._reasons))
        self.goal_pose = views[self._view]
        state = self.ctx.robot.state()
        q = solve_ik(self.ctx.model, self.goal_pose, state.q, self.ctx.motion.ik).q
        self._go(q, None, planned=False)

    def step(self) -> Status:
        if super().step() != Status.SUCCESS:
            return Status.RUNNING
        detect: Detect = self.ctx.extras["detect"]
        frame = self.ctx.camera.capture()
        try:
            base_T_board = np.asarray(detect(frame), dtype=float)
        except RgcError as exc:
            self._reasons.append(f"view {self._view + 1}: {exc}")
            self.ctx.events(self.ctx.now(), self.name, f"view {self._view + 1}: {exc}")
            self._next_view()
            return Status.RUNNING
        self.output("board_pose", base_T_board)
        self.feedback_message = f"board at {np.round(base_T_board[:3, 3], 4).tolist()} m"
        return Status.SUCCESS

    def postcondition(self) -> str | None:
        return None
