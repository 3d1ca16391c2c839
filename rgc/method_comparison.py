"""Every Board Detector method on the run's own first frame, for the report's Table I.

A run localises the board with the one method configs/detector.yaml names. To compare the
methods on the frames the runs really saw, this observer keeps the frame of the run's first
detection and, when the report is written, runs ``paper``, ``refined`` and ``learned`` on it
with the run's calibrated camera and mount. Their estimates go into the report only (its
``board.methods``): nothing in the run reads them, and they cost no simulated time.
"""

from __future__ import annotations

from configs.errors import RgcError
from perception.detector_config import Method
from perception.interfaces import BoardEstimate, RgbdFrame
from perception.localizer import CalibratedBoardDetector
from rgc.report import MethodEstimate
from skills.hooks import RunObserver

METHODS: tuple[Method, ...] = ("paper", "refined", "learned")


class MethodComparison(RunObserver):
    """Keeps the first detected frame; ``estimates()`` runs every method on it."""

    def __init__(self, localizer: CalibratedBoardDetector) -> None:
        self._localizer = localizer
        self._frame: RgbdFrame | None = None

    def on_detection(self, who: str, frame: RgbdFrame, estimate: BoardEstimate) -> None:
        if self._frame is None:
            self._frame = frame

    def estimates(self) -> dict[str, MethodEstimate]:
        """Each method's estimate; empty if the run detected nothing."""
        if self._frame is None:
            return {}
        loc, out = self._localizer, {}
        for method in METHODS:
            try:
                det = loc.detector.detect(self._frame, loc.ee_T_cam, method, camera=loc.camera)
            except RgcError as exc:  # a failed detection, or no learned model installed
                out[method] = MethodEstimate(None, str(exc))
                continue
            out[method] = MethodEstimate(det.base_T_board)
        return out
