"""The installed package: the console script, its contract, the robot assets, MUJOCO_GL."""

from __future__ import annotations

import importlib.metadata
import os
import subprocess
import sys
from pathlib import Path

import pytest

from configs import assets
from configs.errors import AssetError

RGC = Path(sys.executable).with_name("rgc")
SUBCOMMANDS = ["run", "bench", "validate", "show", "detect", "calibrate", "sim"]


def rgc(*args: str, cwd: Path | None = None, env: dict[str, str] | None = None):
    return subprocess.run(
        [str(RGC), *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=120
    )


def test_console_script_is_installed_next_to_the_interpreter() -> None:
    assert RGC.is_file(), f"'rgc' not installed beside {sys.executable}"


def test_help_lists_every_subcommand_of_the_contract(tmp_path: Path) -> None:
    result = rgc("--help", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    for name in SUBCOMMANDS:
        assert name in result.stdout


def test_version_is_the_distribution_version(tmp_path: Path) -> None:
    result = rgc("--version", cwd=tmp_path)
    assert result.returncode == 0
    assert result.stdout.strip() == f"rgc {importlib.metadata.version('rgc')}"


def test_validate_of_a_missing_file_is_one_line_exit_2(tmp_path: Path) -> None:
    result = rgc("validate", "/nonexistent.yaml", cwd=tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert "/nonexistent.yaml" in lines[0]
    assert "Traceback" not in result.stderr


def test_unknown_option_is_one_line_exit_2(tmp_path: Path) -> None:
    result = rgc("run", "--sed", "3", cwd=tmp_path)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1
    assert "--sed" in result.stderr


def test_panda_urdf_and_meshes_are_found() -> None:
    panda = assets.panda_description()
    assert panda.urdf.name == "panda.urdf" and panda.urdf.is_file()
    assert panda.srdf.is_file()
    urdf_text = panda.urdf.read_text()
    for link in range(8):
        mesh = panda.collision_mesh_dir / f"link{link}.stl"
        assert mesh.is_file()
        assert f"collision/link{link}.stl" in urdf_text
    uri = assets.PANDA_PACKAGE_URI + "meshes/collision/hand.stl"
    assert panda.resolve_uri(uri).is_file()


def test_missing_robot_data_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_such_distribution(name: str):
        raise importlib.metadata.PackageNotFoundError(name)

    assets.panda_description.cache_clear()
    monkeypatch.setattr(importlib.metadata, "distribution", no_such_distribution)
    try:
        with pytest.raises(AssetError, match="pip install 'example-robot-data"):
            assets.panda_description()
    finally:
        assets.panda_description.cache_clear()


def _mujoco_gl_after_import(env_gl: str | None) -> str:
    """MUJOCO_GL as a fresh interpreter sees it after ``import sim``."""
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    if env_gl is not None:
        env["MUJOCO_GL"] = env_gl
    code = (
        "import os, sys, sim\n"
        "assert 'mujoco' not in sys.modules, 'sim imported mujoco before choosing the GL'\n"
        "print(os.environ['MUJOCO_GL'])\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120
    )
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_sim_selects_egl_before_mujoco_is_imported() -> None:
    assert _mujoco_gl_after_import(None) == "egl"


def test_a_users_mujoco_gl_choice_is_kept() -> None:
    assert _mujoco_gl_after_import("osmesa") == "osmesa"
