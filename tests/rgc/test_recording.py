"""A run recorded for rerun holds the robot and board by body-named paths, the camera, the
wrench, the gripper, the tree and each skill's log, and a blueprint that shows them, all read
back with rerun's own RRD reader."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
import rerun as rr
from rerun.chunk import RrdReader

from rgc.cli import main
from rgc.recording import skill_log_path

_GEOM_INDEX = re.compile(r"geom\d+")


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """One short run (locate the board, press blue) saved to an .rrd, and its report."""
    folder = tmp_path_factory.mktemp("recording")
    rrd, report = folder / "run.rrd", folder / "run.json"
    code = main(
        [
            "run",
            "trees/tasks/buttons.yaml",
            "--seed",
            "1",
            "--quiet",
            "--rrd",
            str(rrd),
            "--report",
            str(report),
        ]
    )
    assert code == 0
    return rrd, json.loads(report.read_text())


@pytest.fixture(scope="module")
def entities(recorded: tuple[Path, dict]) -> set[str]:
    return set(RrdReader(recorded[0]).store().schema().entity_paths())


def test_a_recorded_run_holds_robot_camera_wrench_gripper_and_tree(
    recorded: tuple[Path, dict], entities: set[str]
) -> None:
    assert recorded[1]["judge"]["started"]
    assert any(e.startswith("/world/robot/panda_link7") for e in entities)
    assert {"/world/camera/rgb", "/world/camera/depth", "/world/board_detected"} <= entities
    assert "/world/camera/rgb/sift_inliers" in entities
    assert "/wrench/estimated/z" in entities and "/wrench/desired/z" in entities
    assert {"/tree", "/state/gripper_width", "/log/judge", "/log/run", "/time"} <= entities
    # the board belief after each update: the camera's, then the touch fit
    assert "/world/board_estimate" in entities


def test_shapes_are_named_after_their_bodies_never_by_geom_index(entities: set[str]) -> None:
    assert "/world/scene/button_blue_cap/cylinder" in entities
    assert "/world/scene/board/top_0" in entities  # board_top_0 without its body's prefix
    assert "/world/robot/panda_link3/mesh" in entities
    bare = [e for e in entities if any(_GEOM_INDEX.fullmatch(p) for p in e.split("/"))]
    assert bare == []


def test_each_skill_logs_under_its_own_node_path(entities: set[str]) -> None:
    skills = {e for e in entities if e.startswith("/log/skills")}
    assert r"/log/skills/localize/locate\ board" in skills  # rerun escapes the space
    assert "/log/skills/press_button/retreat" in skills  # the subtree's prefix is a level
    assert "/log/skills" not in skills


def test_skill_log_paths_escape_each_level_of_the_node_name() -> None:
    assert skill_log_path("key/insert key (Algorithm 1)") == rr.new_entity_path(
        ["log", "skills", "key", "insert key (Algorithm 1)"]
    ).removeprefix("/")
    assert skill_log_path("press_button/retreat #2") == "log/skills/press_button/retreat\\ \\#2"


def test_the_saved_blueprint_shows_tree_gripper_and_every_log(
    recorded: tuple[Path, dict],
) -> None:
    reader = RrdReader(recorded[0])
    (blueprint,) = reader.blueprints()
    views, contents = set(), set()
    for chunk in reader.store(store=blueprint).stream().to_chunks():
        batch = chunk.to_record_batch()
        if "ViewBlueprint:class_identifier" in batch.schema.names:
            for kind, origin in zip(
                batch.column("ViewBlueprint:class_identifier").to_pylist(),
                batch.column("ViewBlueprint:space_origin").to_pylist(),
                strict=True,
            ):
                views.add((kind[0], origin[0]))
        if "ViewContents:query" in batch.schema.names:
            contents.update(q for qs in batch.column("ViewContents:query").to_pylist() for q in qs)
    assert {
        ("3D", "world"),
        ("2D", "world/camera"),
        ("TimeSeries", "wrench"),
        ("TimeSeries", "state"),
        ("TextDocument", "tree"),
        ("TextDocument", "time"),
        ("TextLog", "log"),
    } == views
    assert contents == {"$origin/**"}  # the log view takes log/skills/<node> and below
