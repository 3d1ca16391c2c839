"""`rgc run --robot`: what it refuses before anything connects or moves (no robot needed)."""

from __future__ import annotations

import io
from pathlib import Path

import pytest

from rgc.cli import main


def _one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_a_robot_run_needs_a_camera(capsys) -> None:
    assert main(["run", "--robot", "172.16.0.2", "--yes"]) == 2
    assert "--camera SERIAL or --camera-file" in _one_line_error(capsys)


def test_a_missing_recording_is_named(tmp_path: Path, capsys) -> None:
    missing = tmp_path / "nothing.db3"
    assert main(["run", "--robot", "172.16.0.2", "--camera-file", str(missing), "--yes"]) == 2
    assert str(missing) in _one_line_error(capsys)


def test_the_arm_moves_only_when_confirmed(tmp_path: Path, capsys, monkeypatch) -> None:
    recording = tmp_path / "view.db3"
    recording.write_bytes(b"")
    args = ["run", "--robot", "172.16.0.2", "--camera-file", str(recording)]
    # no terminal to ask on: refused, with the way to confirm
    monkeypatch.setattr("sys.stdin", io.StringIO(""))
    assert main(args) == 2
    assert "confirm with --yes" in _one_line_error(capsys)
    # a terminal, and the answer is no
    tty = io.StringIO("n\n")
    tty.isatty = lambda: True  # type: ignore[method-assign]
    monkeypatch.setattr("sys.stdin", tty)
    assert main(args) == 2
    assert "not confirmed" in _one_line_error(capsys)


def test_one_camera_at_a_time() -> None:
    with pytest.raises(SystemExit) as done:
        main(["run", "--robot", "h", "--camera", "1", "--camera-file", "f.db3"])
    assert done.value.code == 2
