"""The YAML tree format: valid trees load; every kind of mistake names file, line, column."""

from __future__ import annotations

from pathlib import Path

import pytest

from configs.errors import ConfigError
from rgc.cli import main
from trees.paths import TREES_DIR
from trees.spec import NodeSpec, parse_tree_file

GOOD = """\
main: demo
trees:
  demo:
    root:
      sequence:
        children:
          - LocateBoard: {}
          - subtree: {tree: press, params: {button: button_red}}
  press:
    params: {button: button_blue}
    root:
      retry_adapt:
        params: {n_max: 3, delta: 0.001}
        child:
          sequence:
            name: press ${button}
            children:
              - MoveToTaskPose: {params: {task: "${button}", height: 0.05}}
              - PressButton: {params: {force: 12.0}}
"""


def write(tmp_path: Path, text: str, name: str = "t.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_a_valid_tree_loads_with_subtree_parameters(tmp_path: Path) -> None:
    tf = parse_tree_file(write(tmp_path, GOOD))
    nodes = {n.name: n for n in tf.root.iterate()}
    move = nodes["press/MoveToTaskPose"]
    assert move.params.task == "button_red"
    # unwired ports use their own keys: retry_adapt writes the offset the motion reads
    assert move.ports == {"board_pose": "board_pose", "offset": "offset"}
    assert nodes["press/PressButton"].params.force == 12.0
    assert "press/press button_red" in nodes


@pytest.mark.parametrize(
    ("old", "new", "line", "message"),
    [
        (
            "PressButton: {params",
            "PresButton: {params",
            19,
            "unknown node 'PresButton'; did you mean PressButton",
        ),
        ("force: 12.0", "force: twelve", 19, "PressButton: force: expected a number, got 'twelve'"),
        ("force: 12.0", "force: 99.0", 19, "must be <= 40.0"),
        ("force: 12.0", "forse: 12.0", 19, "unknown key; expected one of"),
        ("{tree: press,", "{tree: presss,", 8, "unknown tree 'presss'"),
        (
            "params: {button: button_red}",
            "params: {buton: button_red}",
            8,
            "has no parameter 'buton'",
        ),
        ("          - LocateBoard: {}\n", "", 17, "reads blackboard key 'board_pose'"),
        ("n_max: 3", "n_max: 0", 13, "retry_adapt: n_max: must be >= 1"),
        ("children:\n          - Locate", "childs:\n          - Locate", 6, "unknown key 'childs'"),
        # names of the user's configs are checked when the tree loads, not after LocateBoard
        ('task: "${button}"', "task: button_gren", 18, "unknown task pose 'button_gren'"),
        ("force: 12.0", "pcac: pres_button", 19, "no PCAC task 'pres_button' in pcac.yaml"),
        ("force: 12.0", "pcac: hold, force: 12.0", 19, "controls axis z by stiffness"),
        # every skill keeps the base class's bound on its timeout
        ("force: 12.0", "timeout_s: -1", 19, "timeout_s: must be > 0.0"),
    ],
)
def test_mistakes_are_reported_with_the_right_line(
    tmp_path: Path, old: str, new: str, line: int, message: str
) -> None:
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(ConfigError) as info:
        parse_tree_file(path)
    text = str(info.value)
    assert text.startswith(f"{path.resolve()}:{line}:"), text
    assert message in text


NO_RETRY = """\
main: demo
trees:
  demo:
    root:
      sequence:
        children:
          - LocateBoard: {}
          - MoveToTaskPose: {params: {task: button_red}}
"""


def test_an_unwired_optional_input_nobody_writes_stays_private(tmp_path: Path) -> None:
    tf = parse_tree_file(write(tmp_path, NO_RETRY))
    move = next(n for n in tf.root.iterate() if n.skill == "MoveToTaskPose")
    assert move.ports["offset"] == "_private/MoveToTaskPose/offset"
    assert move.ports["board_pose"] == "board_pose"


def test_bad_yaml_syntax_gives_the_line(tmp_path: Path) -> None:
    path = write(tmp_path, GOOD.replace("{n_max: 3, delta: 0.001}", "{n_max: 3, delta: 0.001"))
    with pytest.raises(ConfigError, match=r"t\.yaml:1[34]:\d+: invalid YAML"):
        parse_tree_file(path)


def test_includes_bring_their_trees(tmp_path: Path) -> None:
    write(tmp_path, GOOD.replace("main: demo\n", "main: press\n"), "lib.yaml")
    main_file = write(
        tmp_path,
        "include: [lib.yaml]\nmain: top\ntrees:\n  top:\n    root:\n      sequence:\n"
        "        children:\n          - LocateBoard: {}\n          - subtree: {tree: press}\n",
    )
    tf = parse_tree_file(main_file)
    assert any(n.skill == "PressButton" for n in tf.root.iterate())


SHIPPED = [
    *sorted(TREES_DIR.glob("taskboard*.yaml")),
    TREES_DIR / "app.yaml",
    *sorted((TREES_DIR / "tasks").glob("*.yaml")),
]


def test_the_shipped_trees_are_there() -> None:
    names = {p.name for p in SHIPPED if p.is_file()}
    assert {p.name for p in TREES_DIR.glob("*.yaml")} <= names
    assert names == {
        "app.yaml",
        "taskboard.yaml",
        "taskboard_fast.yaml",
        "localize.yaml",
        "buttons.yaml",
        "key.yaml",
        "plug.yaml",
        "batteries.yaml",
    }


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_tree_validates_and_locates_the_board_first(path: Path) -> None:
    tf = parse_tree_file(path)
    leaves = [n for n in tf.root.iterate() if n.skill]
    # the app baseline is taught the board's pose instead (test_the_app_tree_...)
    assert leaves[0].skill == ("TaughtBoard" if path.name == "app.yaml" else "LocateBoard")
    if path.name == "localize.yaml":  # the camera, then touch
        assert [n.skill for n in leaves[:3]] == ["LocateBoard", "GripperMove", "RefineBoard"]
    else:
        assert {"GripperMove", "MoveToTaskPose", "PressButton"} <= {n.skill for n in leaves}


def test_the_app_tree_replays_the_taught_pose_without_localization_retries_or_recovery() -> None:
    app = parse_tree_file(TREES_DIR / "app.yaml").root
    kinds = [n.kind for n in app.iterate()]
    assert {"LocateBoard", "RefineBoard", "ObserveFeature", "retry_adapt", "selector"}.isdisjoint(
        kinds
    )
    assert kinds.count("TaughtBoard") == 1
    assert {n.ports["board_pose"] for n in app.iterate() if n.kind == "MoveToTaskPose"} == {
        "board_pose"
    }
    # the insertions are the default tree's Algorithm 1 children, parameter for parameter,
    # as are the picks, the lid and the presses (the same subtrees)
    board = parse_tree_file(TREES_DIR / "taskboard.yaml").root

    def leaves(root: NodeSpec, kind: str) -> dict[str, object]:
        return {n.name: n.params for n in root.iterate() if n.kind == kind}

    for kind in ("Insert", "Grasp", "PressButton", "MoveArc", "PullOut"):
        ours, theirs = leaves(app, kind), leaves(board, kind)
        assert ours and ours.items() <= theirs.items(), kind
    assert [n.name for n in app.iterate() if n.kind == "Insert"] == [
        "key/insert/insert",
        "plug/insert/insert",
        "batteries/cell 1/insert/insert",
        "batteries/cell 2/insert/insert",
    ]


def test_a_bad_subtree_argument_is_blamed_on_the_call_site(tmp_path: Path) -> None:
    path = write(tmp_path, GOOD.replace("{button: button_red}", "{button: button_gren}"))
    with pytest.raises(ConfigError) as info:
        parse_tree_file(path)
    text = str(info.value)
    # the call (line 8), then the line inside the subtree where the value is used (18)
    assert text.startswith(f"{path.resolve()}:8:"), text
    assert "subtree 'press' parameter 'button'" in text
    assert "unknown task pose 'button_gren'" in text
    assert f"(used at {path.resolve()}:18:" in text


def test_a_missing_include_says_where_it_looked_and_names_the_shipped_trees(
    tmp_path: Path,
) -> None:
    path = write(tmp_path, "include: [tasks/buttons.yaml]\n" + GOOD)
    with pytest.raises(ConfigError) as info:
        parse_tree_file(path)
    text = str(info.value)
    assert text.startswith(f"{path}:1:"), text
    assert f"looked for {tmp_path.resolve() / 'tasks' / 'buttons.yaml'}" in text
    assert "rgc:tasks/buttons.yaml" in text
    path = write(tmp_path, "include: [rgc:tasks/buttonz.yaml]\n" + GOOD)
    with pytest.raises(
        ConfigError, match=r"not a shipped tree .*shipped: \[.*'rgc:tasks/buttons.yaml'"
    ):
        parse_tree_file(path)


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"\x89PNG\r\n\x1a\n\x00\x00\xff", "not a text file in UTF-8 (byte 0x89 at 0)"),
        ("main: caf\u00e9\n".encode("latin-1"), "not a text file in UTF-8 (byte 0xe9 at 9)"),
        (b"main: a\x00b\n", "invalid YAML: unacceptable character #x0000"),
    ],
)
def test_a_file_that_is_not_yaml_text_gives_one_line_and_exit_2(
    tmp_path: Path, capsys, content: bytes, message: str
) -> None:
    path = tmp_path / "t.yaml"
    path.write_bytes(content)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert str(path) in err[0] and message in err[0]


MEMORY = """\
main: demo
trees:
  demo:
    root:
      sequence:
        name: reactive
        memory: false
        children:
          - LocateBoard: {}
          - parallel:
              name: both
              policy: one
              children:
                - GripperMove: {}
                - timeout: {duration: 2.5, child: {GripperMove: {name: close}}}
"""


def test_rgc_show_shows_memory_and_policy_as_they_run(tmp_path: Path, capsys) -> None:
    assert main(["show", str(write(tmp_path, MEMORY))]) == 0
    out = capsys.readouterr().out
    assert "[-] reactive" in out  # py_trees' mark of a sequence without memory
    assert "both (success on one)" in out
    assert "timeout <timeout 2.5 s>" in out


def test_rgc_validate_reports_one_line_and_exit_2(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, GOOD.replace("PressButton: {params", "PresButton: {params"))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and ":19:" in err[0] and "PresButton" in err[0]


def test_rgc_show_prints_the_tree_and_writes_dot(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, GOOD)
    assert main(["show", str(path)]) == 0
    out = capsys.readouterr().out
    assert "press/PressButton" in out and "LocateBoard" in out
    dot = tmp_path / "t.dot"
    assert main(["show", str(path), "--dot", str(dot)]) == 0
    assert dot.read_text().startswith("digraph tree {")
