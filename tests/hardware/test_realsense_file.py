"""The RealSense camera path without a camera: frames rendered by the simulated wrist camera
(the `real` profile, as `rgc detect` runs it) are written to a .db3 recording with
pyrealsense2's software_device and recorder, played back through RealSenseCamera, and the
Board Detector finds the same board pose from the playback as from the simulator directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from configs.errors import InputError
from control.executor import move_to_pose
from control.model import RobotModel
from control.motion_config import load_motion_config
from hardware.realsense import CameraError, RealSenseCamera
from hardware.realsense_recorder import DEPTH_UNIT_M, RealSenseRecorder, write_recording
from perception.geometry import pose_error
from perception.interfaces import Camera, RgbdFrame
from perception.localizer import CalibratedBoardDetector
from rgc.backend import SimCell
from sim.faults import draw_faults, load_fault_profile

pytestmark = pytest.mark.hardware

SEED = 3


@dataclass(frozen=True)
class Recorded:
    frames: list[RgbdFrame]
    path: Path
    localizer: CalibratedBoardDetector


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    """Two overhead views of seed 3's board, 50 ms apart, and their recording."""
    cell = SimCell(SEED, draw_faults(load_fault_profile("real"), SEED))
    try:
        move_to_pose(cell.robot, RobotModel(), cell.overhead, load_motion_config())
        frames = [cell.camera.capture()]
        cell.robot.step(0.05)
        frames.append(cell.camera.capture())
    finally:
        cell.close()
    path = tmp_path_factory.mktemp("realsense") / "overhead.db3"
    assert write_recording(path, frames) == 2
    return Recorded(frames, path, cell.localizer)


def _play(rec: Recorded, align: bool | None = None) -> list[RgbdFrame]:
    """Every frame of the recording, each with its simulated capture pose."""
    poses = iter(f.base_T_ee for f in rec.frames)
    with RealSenseCamera(lambda: next(poses), file=rec.path, align=align) as camera:
        assert isinstance(camera, Camera)
        assert camera.depth_scale == pytest.approx(DEPTH_UNIT_M, rel=1e-6)
        played = [camera.capture() for _ in rec.frames]
        with pytest.raises(CameraError, match="recording has ended"):
            camera.capture()
    return played


def test_playback_returns_the_rendered_frames(recorded: Recorded) -> None:
    for sim, played in zip(recorded.frames, _play(recorded), strict=True):
        assert played.rgb.dtype == np.uint8
        assert np.array_equal(played.rgb, sim.rgb)
        assert played.depth.dtype == np.float32
        assert np.array_equal(played.depth > 0, sim.depth > 0)
        valid = sim.depth > 0
        assert np.abs(played.depth - sim.depth)[valid].max() <= DEPTH_UNIT_M
        for key in ("fx", "fy", "cx", "cy"):
            assert getattr(played.intrinsics, key) == pytest.approx(
                getattr(sim.intrinsics, key), abs=1e-3
            )
        assert (played.intrinsics.width, played.intrinsics.height) == (
            sim.intrinsics.width,
            sim.intrinsics.height,
        )
        assert played.t == pytest.approx(sim.t, abs=1e-6)
        assert np.array_equal(played.base_T_ee, sim.base_T_ee)


def test_board_detector_finds_the_same_pose_in_the_playback(recorded: Recorded) -> None:
    # measured: 6e-5 mm and 2e-6 deg apart (seeds 1, 3, 7, 11); the depth differs only by
    # float32 rounding (6e-8 m), the colour not at all
    localizer = recorded.localizer
    for sim, played in zip(recorded.frames, _play(recorded), strict=True):
        trans, rot = pose_error(
            localizer.locate(played).base_T_board, localizer.locate(sim).base_T_board
        )
        assert trans < 1e-5
        assert np.degrees(rot) < 1e-3


def test_rs_align_on_a_registered_recording_moves_the_pose_little(recorded: Recorded) -> None:
    # rs.align splats each depth pixel onto the colour pixels its rounded corners cover, so on
    # already-registered depth it leaves holes (6 % of the valid pixels) and neighbours' values
    # (4 %); measured up to 0.13 mm and 0.09 deg from the simulator's pose (seeds 1, 3, 7, 11)
    localizer = recorded.localizer
    sim, played = recorded.frames[0], _play(recorded, align=True)[0]
    assert np.array_equal(played.rgb, sim.rgb)
    trans, rot = pose_error(
        localizer.locate(played).base_T_board, localizer.locate(sim).base_T_board
    )
    assert trans < 0.5e-3
    assert np.degrees(rot) < 0.2


def test_a_missing_recording_is_bad_input_naming_the_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere.db3"
    with pytest.raises(InputError) as err:
        RealSenseCamera(lambda: np.eye(4), file=path)
    assert str(path) in str(err.value)
    assert "\n" not in str(err.value)


def test_an_unreadable_recording_is_bad_input_naming_the_file(tmp_path: Path) -> None:
    path = tmp_path / "junk.db3"
    path.write_bytes(b"not a recording")
    with pytest.raises(InputError) as err:
        RealSenseCamera(lambda: np.eye(4), file=path)
    assert str(path) in str(err.value)
    assert "\n" not in str(err.value)


def test_recorder_refuses_what_pyrealsense_cannot_write(tmp_path: Path, recorded: Recorded) -> None:
    intrinsics = recorded.frames[0].intrinsics
    with pytest.raises(InputError, match=r"\.db3"):
        RealSenseRecorder(tmp_path / "overhead.bag", intrinsics)
    frame = recorded.frames[0]
    with (
        RealSenseRecorder(tmp_path / "again.db3", intrinsics) as recorder,
        pytest.raises(InputError, match="does not follow"),
    ):
        recorder.write(frame)
        recorder.write(frame)
