"""`rgc skills`: the tree author's reference of every node kind and skill, with the parameters'
units, ranges and meanings, the ports and the names the user's configs allow; the README's copy
of it is the generated text; a MoveLinear without a distance is refused."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from rgc.cli import main
from rgc.commands.skills import (
    END_MARKER,
    START_MARKER,
    markdown_reference,
    readme_block,
)
from skills.base import SkillParams
from skills.context import SkillConfigs
from skills.motion import MoveLinearParams
from skills.registry import get_skill, skill_names
from skills.retry_adapt import RetryAdaptPoseParams
from trees.kinds import kind_names

README = Path(__file__).resolve().parents[2] / "README.md"
UNITS = {"", "m", "s", "N", "Nm", "rad", "deg", "m/s", "m/s^2", "m, deg"}


def _params_classes() -> dict[str, type]:
    classes = {name: get_skill(name).Params for name in skill_names()}
    classes["retry_adapt"] = RetryAdaptPoseParams
    return classes


def _out(capsys, *argv: str) -> list[str]:
    assert main(["skills", *argv]) == 0
    return capsys.readouterr().out.splitlines()


def _row(lines: list[str], name: str) -> list[str]:
    """The columns of the table row that starts with ``name``."""
    rows = [line.split("  ") for line in lines if line.strip().startswith(name + " ")]
    assert rows, f"no row for {name}"
    return [c.strip() for c in rows[0] if c.strip()]


def test_rgc_skills_lists_every_registered_skill_and_kind(capsys) -> None:
    lines = _out(capsys)
    listed = {line.split()[0] for line in lines if line.startswith("  ")}
    assert {*kind_names(), "subtree"} <= listed
    assert set(skill_names()) <= listed
    assert {"sequence", "selector", "parallel", "retry", "timeout", "retry_adapt"} <= listed
    # each with its one-line summary
    assert "straight approach/retreat" in " ".join(_row(lines, "MoveLinear"))


def test_move_linear_shows_distance_as_required_in_metres_with_its_range(capsys) -> None:
    lines = _out(capsys, "MoveLinear")
    assert lines[0].startswith("MoveLinear (skill): ")
    row = _row(lines, "distance")
    assert row[:5] == ["distance", "float", "required", "[-0.5, 0.5]", "m"]
    assert "signed length of the line" in row[5]
    assert _row(lines, "speed")[1:5] == ["float", "0.05", "(0, 0.5]", "m/s"]
    assert _row(lines, "board_pose")[:4] == ["board_pose", "input", "ndarray", "no"]


def test_move_to_task_pose_lists_the_task_pose_names(capsys) -> None:
    lines = _out(capsys, "MoveToTaskPose")
    assert _row(lines, "task")[:3] == ["task", "str", "required"]
    valid = " ".join(lines[lines.index(next(x for x in lines if x.startswith("valid task"))) :])
    assert "configs/task_poses.yaml" in valid
    names = SkillConfigs.load().task_poses.tasks
    assert "button_blue" in names
    for name in names:
        assert name in valid


def test_insert_lists_the_pcac_task_names(capsys) -> None:
    lines = _out(capsys, "Insert")
    assert _row(lines, "pcac")[:3] == ["pcac", "str", "insert_key"]
    valid = " ".join(lines[lines.index(next(x for x in lines if x.startswith("valid pcac"))) :])
    assert "configs/pcac.yaml" in valid
    for name in SkillConfigs.load().pcac:
        assert name in valid
    assert "insert_key" in valid and "turn_key" in valid


def test_a_decorator_shows_its_options_with_their_docs(capsys) -> None:
    lines = _out(capsys, "timeout")
    assert _row(lines, "duration")[:2] == ["duration", "required"]
    assert "robot's clock" in _row(lines, "duration")[2]
    lines = _out(capsys, "retry_adapt")
    assert _row(lines, "delta")[1:5] == ["float", "0.001", "[0, 0.02]", "m"]
    assert _row(lines, "offset")[:3] == ["offset", "output", "ndarray"]


@pytest.mark.parametrize(
    ("name", "near"), [("MoveLinaer", "MoveLinear"), ("movetotaskpose", "MoveToTaskPose")]
)
def test_an_unknown_name_exits_2_with_one_line_naming_the_closest(capsys, name, near) -> None:
    assert main(["skills", name]) == 2
    captured = capsys.readouterr()
    err = captured.err.strip().splitlines()
    assert len(err) == 1
    assert err[0].startswith(
        f"rgc: error: unknown skill or node kind '{name}'; did you mean {near}"
    )
    assert captured.out == ""


def test_a_move_linear_without_distance_fails_validate_naming_the_place(
    tmp_path: Path, capsys
) -> None:
    line = "          - MoveLinear: {params: {axis: z, speed: 0.05}}"
    text = (
        "main: t\ntrees:\n  t:\n    root:\n      sequence:\n        children:\n"
        f"          - GripperMove: {{}}\n{line}\n"
    )
    path = tmp_path / "no_distance.yaml"
    path.write_text(text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1
    col = line.index("{axis") + 1
    assert err[0].startswith(f"rgc: error: {path}:8:{col}: MoveLinear: distance: required")
    assert err[0].endswith("the signed length of the line, m")
    # given, it loads
    path.write_text(text.replace("speed: 0.05", "speed: 0.05, distance: -0.04"))
    assert main(["validate", str(path)]) == 0


def test_move_linear_params_need_a_distance() -> None:
    with pytest.raises(ValueError, match="distance: required"):
        MoveLinearParams()
    assert MoveLinearParams(distance=0.0).distance == 0.0


def test_a_final_stretch_needs_a_speed_below_the_lines() -> None:
    with pytest.raises(ValueError, match="final_distance: needs final_speed"):
        MoveLinearParams(distance=-0.05, final_distance=0.01)
    with pytest.raises(ValueError, match=r"final_speed: 0\.3 m/s is not below the line's speed"):
        MoveLinearParams(distance=-0.05, speed=0.3, final_distance=0.01, final_speed=0.3)
    p = MoveLinearParams(distance=-0.05, speed=0.3, final_distance=0.01, final_speed=0.1)
    assert (p.final_distance, p.final_speed) == (0.01, 0.1)


@pytest.mark.parametrize("name", sorted(_params_classes()))
def test_every_parameter_has_a_meaning_and_a_unit(name: str) -> None:
    for f in dataclasses.fields(_params_classes()[name]):
        where = f"{name}.{f.name}"
        assert str(f.metadata.get("doc", "")).strip(), f"{where} has no doc"
        assert f.metadata.get("unit") in UNITS, f"{where}: unit {f.metadata.get('unit')!r}"
        if f.name.endswith("_deg"):
            assert f.metadata["unit"] == "deg", where
        if f.name.endswith("_s"):
            assert f.metadata["unit"] == "s", where


@pytest.mark.parametrize("name", sorted(_params_classes()))
def test_a_parameter_marked_required_is_refused_when_left_out(name: str) -> None:
    cls = _params_classes()[name]
    required = [f.name for f in dataclasses.fields(cls) if f.metadata.get("required")]
    if required:
        with pytest.raises(ValueError, match=f"^({'|'.join(required)}):"):
            cls()
    else:
        cls()  # every default is usable


def test_the_timeout_keeps_its_bound_and_has_a_doc() -> None:
    (timeout,) = dataclasses.fields(SkillParams)
    assert (timeout.metadata["lo"], timeout.metadata["open_lo"]) == (0.0, True)
    assert timeout.metadata["unit"] == "s" and timeout.metadata["doc"]


def test_markdown_prints_the_whole_reference(capsys) -> None:
    assert main(["skills", "--markdown"]) == 0
    out = capsys.readouterr().out
    assert out == markdown_reference()
    for name in [*kind_names(), "subtree"]:
        assert f"#### `{name}`" in out
    assert "| `distance` | float | required | [-0.5, 0.5] | m |" in out


def test_the_readme_carries_the_generated_reference() -> None:
    text = README.read_text(encoding="utf-8")
    a, b = readme_block(text)
    assert text[a:b].strip() == markdown_reference().strip(), (
        "README.md's skills reference is stale: run `rgc skills --write-readme README.md`"
    )
    assert text.index(END_MARKER) < text.index("## The simulated world (`sim/`)")


def test_write_readme_replaces_only_the_block(tmp_path: Path, capsys) -> None:
    path = tmp_path / "README.md"
    path.write_text(f"# title\n\n{START_MARKER}\nSTALE TEXT\n{END_MARKER}\n\n## after\n")
    assert main(["skills", "--write-readme", str(path)]) == 0
    text = path.read_text()
    assert text.startswith(f"# title\n\n{START_MARKER}\n") and text.endswith("\n## after\n")
    assert "STALE TEXT" not in text and "### Skills and node kinds reference" in text
    capsys.readouterr()
    assert main(["skills", "--write-readme", str(path)]) == 0
    assert "up to date" in capsys.readouterr().out
    path.write_text("# no markers\n")
    assert main(["skills", "--write-readme", str(path)]) == 2
    assert "skills-reference:start" in capsys.readouterr().err
