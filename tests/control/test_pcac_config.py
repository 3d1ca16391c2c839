"""configs/pcac.yaml: every task loads; wrong values are refused with the file and key named."""

from __future__ import annotations

from pathlib import Path

import pytest

from configs.errors import ConfigError
from control.pcac_config import load_pcac_config


def test_shipped_tasks_load_and_are_hybrid_per_axis() -> None:
    tasks = load_pcac_config()
    press = tasks["press_button"]
    assert press.force_axes == (False, False, True, False, False, False)
    assert press.force[2] == 16.0
    assert tasks["insert_key"].wiggle.enabled
    assert not tasks["hold"].wiggle.enabled


def _write(tmp_path: Path, task_yaml: str) -> Path:
    path = tmp_path / "pcac.yaml"
    path.write_text("defaults:\n  stiffness: [1000, 1000, 1000, 50, 50, 50]\ntasks:\n" + task_yaml)
    return path


@pytest.mark.parametrize(
    ("task", "message"),
    [
        ("  t: {stiffness: {x: -1}}\n", r"tasks\.t\.stiffness\[0\]: must be >= 0\.0, got -1"),
        ("  t: {force: {w: 3}}\n", r"tasks\.t\.force\.w: unknown axis"),
        ("  t: {force_kp: [1, 2, 3]}\n", r"tasks\.t\.force_kp: expected 6 values"),
        ("  t: {force: {z: 5}}\n", r"tasks\.t: axis 'z' has both a stiffness"),
        ("  t: {gain: 3}\n", r"tasks\.t\.gain: unknown key"),
        ("  t: {wiggle: {frequency_hz: 0}}\n", r"tasks\.t\.wiggle\.frequency_hz: must be > 0"),
    ],
)
def test_bad_values_name_the_file_and_key(tmp_path: Path, task: str, message: str) -> None:
    path = _write(tmp_path, task)
    with pytest.raises(ConfigError, match=message) as info:
        load_pcac_config(path)
    assert str(info.value).startswith(str(path))
