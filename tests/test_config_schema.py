"""YAML → validated dataclasses: every bad value is named by file and key."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import pytest

from configs.errors import ConfigError
from configs.schema import bounds, build, load


@dataclass(frozen=True)
class Noise:
    sigma: float = field(default=0.0, metadata=bounds(lo=0.0))
    kind: Literal["gauss", "none"] = "gauss"


@dataclass(frozen=True)
class Cam:
    width: int = field(metadata=bounds(lo=1))
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    noise: Noise = field(default_factory=Noise)
    names: list[str] = field(default_factory=list)
    scale: float | None = None

    def __post_init__(self) -> None:
        if self.width % 2:
            raise ValueError("width must be even")


def test_valid_mapping_builds_nested_dataclasses() -> None:
    cam = build(Cam, {"width": 640, "xyz": [1, 2, 3.5], "noise": {"sigma": 0.1}}, "c.yaml")
    assert cam == Cam(width=640, xyz=(1.0, 2.0, 3.5), noise=Noise(sigma=0.1))
    assert isinstance(cam.xyz[0], float)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({}, "c.yaml: width: missing required key"),
        ({"width": 640, "noise": {"sigma": -1}}, "c.yaml: noise.sigma: must be >= 0.0, got -1"),
        ({"width": 640, "xyz": [1, 2]}, "c.yaml: xyz: expected 3 values, got 2"),
        ({"width": 640, "xyz": [1, "a", 3]}, "c.yaml: xyz[1]: expected a number, got 'a'"),
        ({"width": 640, "noise": {"kind": "x"}}, "c.yaml: noise.kind: expected one of"),
        ({"width": 640, "widht": 3}, "c.yaml: widht: unknown key; expected one of"),
        ({"width": True}, "c.yaml: width: expected an integer, got True"),
        ({"width": 641}, "c.yaml: (top level): width must be even"),
        ({"width": 640, "names": "a"}, "c.yaml: names: expected a list"),
    ],
)
def test_bad_values_name_file_and_key(data: dict, message: str) -> None:
    with pytest.raises(ConfigError) as info:
        build(Cam, data, "c.yaml")
    assert str(info.value).startswith(message)


def test_yaml_syntax_error_names_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("camera:\n  width: 640\n  xyz: [1, 2\n")
    with pytest.raises(ConfigError, match=r"bad.yaml: line \d+, column \d+: invalid YAML"):
        load(Cam, path, "camera")


def test_missing_section_is_named(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text("other: {}\n")
    with pytest.raises(ConfigError, match=r"c\.yaml: camera: missing section"):
        load(Cam, path, "camera")
