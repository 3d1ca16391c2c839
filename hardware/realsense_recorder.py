"""Write our ``RgbdFrame``s to a RealSense recording (``.db3``) that ``RealSenseCamera`` plays.

A pyrealsense2 ``software_device`` stands in for the camera: an "RGB Camera" sensor with one
colour stream (RGB8) and a "Stereo Module" sensor with one depth stream (Z16) and the
read-only ``depth_units`` option, both with the frame's intrinsics (no distortion) and an
identity depth-to-colour extrinsic, since our depth is already aligned to colour.
``rs.recorder`` wraps the device and writes what its sensors deliver; pyrealsense2 2.59 writes
``.db3`` (ROS 2 bag, SQLite) only and refuses any other extension. Frame ``k`` goes to both
streams with frame number ``k`` and timestamp ``t`` (ms), so that playback pairs them.

Depth unit: 0.1 mm (``DEPTH_UNIT_M``, the D400's finest setting). Z16 at 0.1 mm spans 0 to
6.55 m, beyond the D435i's 3 m working range, and holds the simulator's 1 mm depth steps
exactly, where the 1 mm default would add its own rounding to any finer depth. Depth beyond
the range is written as 0 (invalid), not clipped.

The hand pose of a frame cannot go into the recording: the caller keeps it, and hands it to
``RealSenseCamera`` as its ``base_T_ee``.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from types import TracebackType

import numpy as np
import pyrealsense2 as rs
from numpy.typing import NDArray

from configs.errors import InputError
from perception.interfaces import CameraIntrinsics, RgbdFrame

#: m per Z16 depth unit of a recording
DEPTH_UNIT_M = 1e-4
_Z16_MAX = np.iinfo(np.uint16).max


class RealSenseRecorder:
    """A ``.db3`` recording being written, one ``RgbdFrame`` at a time.

    Use as a context manager, or call ``close()``: the file is complete only then.

    Args:
        path: the recording to write (``.db3``; replaced if it exists).
        intrinsics: of every frame (colour, and depth registered to it).
        depth_unit: m per Z16 unit.
        fps: the streams' nominal frame rate (metadata only: timestamps come from ``t``).

    Raises:
        InputError: the path does not end in ``.db3`` or its folder does not exist.
    """

    def __init__(
        self,
        path: str | Path,
        intrinsics: CameraIntrinsics,
        *,
        depth_unit: float = DEPTH_UNIT_M,
        fps: int = 30,
    ) -> None:
        path = Path(path)
        if path.suffix != ".db3":
            raise InputError(f"{path}: a RealSense recording must end in .db3")
        if not path.parent.is_dir():
            raise InputError(f"{path}: folder {path.parent} does not exist")
        path.unlink(missing_ok=True)
        self.path = path
        self.intrinsics = intrinsics
        self.depth_unit = depth_unit
        self.frames = 0
        self._last_t = -np.inf
        self._device = rs.software_device()
        self._device.register_info(rs.camera_info.name, "rgc software RealSense")
        self._colour_sensor = self._device.add_sensor("RGB Camera")
        self._depth_sensor = self._device.add_sensor("Stereo Module")
        self._colour = self._colour_sensor.add_video_stream(
            _stream(rs.stream.color, rs.format.rgb8, 3, 0, intrinsics, fps)
        ).as_video_stream_profile()
        self._depth = self._depth_sensor.add_video_stream(
            _stream(rs.stream.depth, rs.format.z16, 2, 1, intrinsics, fps)
        ).as_video_stream_profile()
        self._depth_sensor.add_read_only_option(rs.option.depth_units, depth_unit)
        identity = rs.extrinsics()
        identity.rotation = np.eye(3).ravel().tolist()
        identity.translation = [0.0, 0.0, 0.0]
        self._depth.register_extrinsics_to(self._colour, identity)
        self._recorder: rs.recorder | None = rs.recorder(str(path), self._device)
        for sensor, profile in (
            (self._colour_sensor, self._colour),
            (self._depth_sensor, self._depth),
        ):
            sensor.open(profile)
            sensor.start(lambda frame: None)

    def write(self, frame: RgbdFrame) -> None:
        """Append one frame (its ``base_T_ee`` is not recorded).

        Raises:
            InputError: the recorder is closed; the frame's intrinsics differ from the
                recording's, its images have the wrong shape or type, or its time ``t`` does
                not increase.
        """
        if self._recorder is None:
            raise InputError(f"{self.path}: the recording is closed")
        if frame.intrinsics != self.intrinsics:
            raise InputError(
                f"{self.path}: frame {self.frames} has intrinsics {frame.intrinsics}, "
                f"the recording {self.intrinsics}"
            )
        h, w = self.intrinsics.height, self.intrinsics.width
        if frame.rgb.shape != (h, w, 3) or frame.rgb.dtype != np.uint8:
            raise InputError(f"{self.path}: frame {self.frames}: rgb must be uint8 ({h}, {w}, 3)")
        if frame.depth.shape != (h, w):
            raise InputError(f"{self.path}: frame {self.frames}: depth must be ({h}, {w})")
        if not frame.t > self._last_t:
            raise InputError(
                f"{self.path}: frame {self.frames} at t = {frame.t} s does not follow "
                f"t = {self._last_t} s"
            )
        stamp_ms = frame.t * 1e3
        self._inject(self._colour_sensor, self._colour, np.ascontiguousarray(frame.rgb), stamp_ms)
        self._inject(self._depth_sensor, self._depth, self.depth_units(frame.depth), stamp_ms)
        self._last_t = frame.t
        self.frames += 1

    def depth_units(self, depth: NDArray[np.floating]) -> NDArray[np.uint16]:
        """Depth in m as this recording's Z16: rounded to the unit; 0 where invalid (0, not
        finite, negative) or beyond the range."""
        z = np.where(np.isfinite(depth) & (depth > 0.0), depth, 0.0) / self.depth_unit
        units = np.rint(z)
        units[units > _Z16_MAX] = 0
        return units.astype(np.uint16)

    def _inject(
        self, sensor: rs.software_sensor, profile: rs.video_stream_profile, pixels, stamp_ms: float
    ) -> None:
        f = rs.software_video_frame()
        f.pixels = pixels  # copied by pyrealsense2
        f.bpp = pixels.itemsize * (pixels.shape[2] if pixels.ndim == 3 else 1)
        f.stride = profile.width() * f.bpp
        f.timestamp = stamp_ms
        f.domain = rs.timestamp_domain.hardware_clock
        f.frame_number = self.frames
        f.profile = profile
        if profile.stream_type() == rs.stream.depth:
            f.depth_units = self.depth_unit
        sensor.on_video_frame(f)

    def close(self) -> None:
        """Stop the sensors and finish the file (idempotent)."""
        if self._recorder is None:
            return
        for sensor in (self._colour_sensor, self._depth_sensor):
            sensor.stop()
            sensor.close()
        # the file is finished when librealsense destroys the recorder
        self._recorder = None

    def __enter__(self) -> RealSenseRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def write_recording(
    path: str | Path, frames: Iterable[RgbdFrame], *, depth_unit: float = DEPTH_UNIT_M
) -> int:
    """Write ``frames`` (all with the first one's intrinsics) to the recording ``path``.

    Returns:
        the number of frames written.

    Raises:
        InputError: as ``RealSenseRecorder``; no frames.
    """
    it = iter(frames)
    first = next(it, None)
    if first is None:
        raise InputError(f"{path}: no frames to record")
    with RealSenseRecorder(path, first.intrinsics, depth_unit=depth_unit) as recorder:
        recorder.write(first)
        for frame in it:
            recorder.write(frame)
        return recorder.frames


def _stream(
    kind: rs.stream,
    fmt: rs.format,
    bpp: int,
    uid: int,
    intrinsics: CameraIntrinsics,
    fps: int,
) -> rs.video_stream:
    i = rs.intrinsics()
    i.width, i.height = intrinsics.width, intrinsics.height
    i.fx, i.fy, i.ppx, i.ppy = intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy
    i.model = rs.distortion.none
    i.coeffs = [0.0] * 5
    s = rs.video_stream()
    s.type, s.index, s.uid = kind, 0, uid
    s.width, s.height, s.fps, s.bpp, s.fmt = intrinsics.width, intrinsics.height, fps, bpp, fmt
    s.intrinsics = i
    return s
