"""The wrist RealSense (a D435i) as the ``Camera`` of perception.interfaces, on pyrealsense2.

``RealSenseCamera`` streams colour (RGB8) and depth (Z16) from a live device, chosen by its
serial number, or plays back a recording (``.db3``, what pyrealsense2 2.59's recorder writes;
``hardware.realsense_recorder`` writes one from our own frames). Each ``capture()`` is one
frameset: depth aligned to colour, in metres (the depth sensor's depth scale, which a recording
keeps as its depth sensor's ``depth_units`` option), the colour stream's intrinsics, and the
hand pose from the callable the constructor is given (the camera does not know where the robot
is: capture with the hand still).

Conventions, as librealsense has them: ``rs2_project_point_to_pixel`` maps a point to
``(fx x/z + ppx, fy y/z + ppy)`` and ``rs.align`` takes the corners of depth pixel ``(u, v)`` at
``u +- 0.5, v +- 0.5``, so pixel centres are at integer coordinates, as in OpenCV: ``cx = ppx``,
``cy = ppy``, no half-pixel shift. The colour stream's distortion coefficients (a D435's colour
stream reports zeros) are not carried: the Board Detector takes the lens from our own
calibration (configs/camera_calibration.yaml).

Alignment: ``rs.align(rs.stream.color)`` reprojects every depth pixel as a one-pixel square
onto the colour image, rounding both corners, so it is not the identity even where the depth
stream already is the colour stream's geometry (a recording of our aligned 640x480 frames:
6 % of the valid pixels became holes and 4 % took a neighbour's value, up to 19 mm off). A depth
stream with the colour stream's intrinsics and an identity extrinsic is therefore taken as
registered and not aligned again, unless ``align=True``; a live D435 (depth and colour lenses
15 mm apart) is always aligned.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path
from types import TracebackType

import numpy as np
import pyrealsense2 as rs
from numpy.typing import NDArray

from configs.errors import InputError, RgcError
from perception.interfaces import CameraIntrinsics, RgbdFrame

#: how long a playback waits between checks whether the recording has ended, ms
_POLL_MS = 100


class CameraError(RgcError):
    """The camera stopped delivering: a timeout, or the end of a recording."""


class RealSenseCamera:
    """An RGB-D camera on pyrealsense2: a live device (``serial``) or a recording (``file``).

    Args:
        base_T_ee: gives the robot's current end-effector pose (4x4, m), read at each capture.
        serial: the live device's serial number (``rs.config.enable_device``).
        file: a recording to play back (``enable_device_from_file``, once, not in real time:
            every recorded frameset is delivered, one per ``capture()``).
        width, height, fps: the streams of a live device (a recording has its own).
        timeout_s: the longest a capture waits for a frameset, s.
        align: align depth to colour with ``rs.align``; ``None``: unless the depth stream is
            already registered to colour (module docstring).

    Raises:
        InputError: not exactly one of ``serial`` and ``file``; no connected device with that
            serial; the file is missing or not a readable recording; a recording without a
            colour or depth stream, or colour in a format other than RGB8 or BGR8.
    """

    def __init__(
        self,
        base_T_ee: Callable[[], NDArray[np.float64]],
        *,
        serial: str | None = None,
        file: str | Path | None = None,
        width: int = 640,
        height: int = 480,
        fps: int = 30,
        timeout_s: float = 5.0,
        align: bool | None = None,
    ) -> None:
        if (serial is None) == (file is None):
            raise InputError("RealSenseCamera: give exactly one of a serial and a file")
        self._base_T_ee = base_T_ee
        self._timeout_s = timeout_s
        self.source = f"RealSense {serial}" if file is None else f"recording {file}"
        config = rs.config()
        if file is not None:
            path = Path(file)
            if not path.is_file():
                raise InputError(f"{path}: no such recording file")
            config.enable_device_from_file(str(path), repeat_playback=False)
            config.enable_stream(rs.stream.color)
            config.enable_stream(rs.stream.depth)
        else:
            _check_connected(str(serial))
            config.enable_device(str(serial))
            config.enable_stream(rs.stream.color, width, height, rs.format.rgb8, fps)
            config.enable_stream(rs.stream.depth, width, height, rs.format.z16, fps)
        self._pipeline = rs.pipeline()
        try:
            # A playback is resolved first (pipeline.start reuses the resolved device), set to
            # non-real-time and paused until every sensor has started. Set after start, the
            # frames of a short recording played out before it took effect; unpaused, the frames
            # read between starting the colour and the depth sensor lost their depth, and the
            # pipeline began a few framesets in (measured on small recordings: frames lost in
            # 4 of 80 starts; none of 80 when paused).
            profile = config.resolve(rs.pipeline_wrapper(self._pipeline))
            device = profile.get_device()
            self._playback = device.as_playback() if device.is_playback() else None
            if self._playback is not None:
                self._playback.set_real_time(False)
                self._playback.pause()
            profile = self._pipeline.start(config)
            if self._playback is not None:
                self._playback.resume()
        except RuntimeError as exc:
            raise InputError(f"{self.source}: cannot start streaming: {_one_line(exc)}") from None
        self._running = True
        #: frame numbers (colour, depth) of the last frameset captured
        self._delivered = (-1, -1)
        try:
            self.depth_scale = float(profile.get_device().first_depth_sensor().get_depth_scale())
            colour = profile.get_stream(rs.stream.color).as_video_stream_profile()
            depth = profile.get_stream(rs.stream.depth).as_video_stream_profile()
        except RuntimeError as exc:
            self.close()
            raise InputError(
                f"{self.source}: no colour and depth streams: {_one_line(exc)}"
            ) from None
        if colour.format() not in (rs.format.rgb8, rs.format.bgr8):
            self.close()
            raise InputError(f"{self.source}: colour is {colour.format()}, expected rgb8 or bgr8")
        self._bgr = colour.format() == rs.format.bgr8
        self.intrinsics = _intrinsics(colour.get_intrinsics())
        if align is None:
            align = not _registered(depth, colour)
        self._align = rs.align(rs.stream.color) if align else None

    def capture(self) -> RgbdFrame:
        """The next frameset: colour, depth aligned to it (m, 0 invalid), the current hand pose.

        ``t`` is the frameset's colour timestamp, s (a live D435's global time, or what the
        recording holds).

        Raises:
            CameraError: no frameset within ``timeout_s``, or the recording has ended.
        """
        frames = self._wait()
        if self._align is not None:
            frames = self._align.process(frames)
        colour, depth = frames.get_color_frame(), frames.get_depth_frame()
        rgb = np.array(colour.get_data(), dtype=np.uint8)
        if self._bgr:
            rgb = np.ascontiguousarray(rgb[..., ::-1])
        z = np.asarray(depth.get_data()).astype(np.float32) * np.float32(self.depth_scale)
        return RgbdFrame(
            rgb=rgb,
            depth=z,
            intrinsics=self.intrinsics,
            base_T_ee=np.array(self._base_T_ee(), dtype=float),
            t=colour.get_timestamp() * 1e-3,
        )

    def _wait(self) -> rs.composite_frame:
        """The next frameset that holds both colour and depth."""
        if not self._running:
            raise CameraError(f"{self.source}: the camera is closed")
        deadline = time.monotonic() + self._timeout_s
        while time.monotonic() < deadline:
            ok, frames = self._pipeline.try_wait_for_frames(_POLL_MS)
            if not ok:
                if self._ended():
                    raise CameraError(f"{self.source}: the recording has ended")
                continue
            colour, depth = frames.get_color_frame(), frames.get_depth_frame()
            if not (colour and depth):
                continue
            numbers = (colour.get_frame_number(), depth.get_frame_number())
            # The pipeline completes a frameset that its syncer released with one stream only
            # with that stream's previous frame (seen in playback: colour k with depth k - 1,
            # then k with k): take a frameset only when both its frames are new.
            if numbers[0] > self._delivered[0] and numbers[1] > self._delivered[1]:
                self._delivered = numbers
                return frames
        raise CameraError(f"{self.source}: no frames within {self._timeout_s:g} s")

    def _ended(self) -> bool:
        return (
            self._playback is not None
            and self._playback.current_status() == rs.playback_status.stopped
        )

    def close(self) -> None:
        """Stop streaming (idempotent)."""
        if self._running:
            self._running = False
            self._pipeline.stop()

    def __enter__(self) -> RealSenseCamera:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _one_line(exc: BaseException) -> str:
    """librealsense's message on one line."""
    return " ".join(str(exc).split())


def _check_connected(serial: str) -> None:
    """Raise InputError naming the connected serials unless ``serial`` is one of them."""
    serials = [d.get_info(rs.camera_info.serial_number) for d in rs.context().query_devices()]
    if serial not in serials:
        found = ", ".join(serials) if serials else "none"
        raise InputError(f"RealSense {serial}: no such device connected (connected: {found})")


def _intrinsics(i: rs.intrinsics) -> CameraIntrinsics:
    """librealsense's intrinsics in ours (both put pixel centres at integer coordinates)."""
    return CameraIntrinsics(width=i.width, height=i.height, fx=i.fx, fy=i.fy, cx=i.ppx, cy=i.ppy)


def _registered(depth: rs.video_stream_profile, colour: rs.video_stream_profile) -> bool:
    """Depth already has colour's geometry: the same intrinsics, an identity extrinsic."""
    if _intrinsics(depth.get_intrinsics()) != _intrinsics(colour.get_intrinsics()):
        return False
    try:
        ext = depth.get_extrinsics_to(colour)
    except RuntimeError:  # no extrinsics registered: nothing says they share a frame
        return False
    return bool(
        np.allclose(ext.rotation, np.eye(3).ravel(), atol=1e-9)
        and np.allclose(ext.translation, 0.0, atol=1e-9)
    )
