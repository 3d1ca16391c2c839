"""BehaviorTree.CPP v4 XML: exported for Groot2, read back by the same front end as YAML."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from configs.errors import ConfigError
from rgc.cli import main
from trees.export import to_xml
from trees.paths import DEFAULT_TREE, TREES_DIR
from trees.spec import NodeSpec, parse_tree_file

SHIPPED = [
    DEFAULT_TREE,
    TREES_DIR / "taskboard_fast.yaml",
    TREES_DIR / "app.yaml",
    *sorted((TREES_DIR / "tasks").glob("*.yaml")),
]


def _shape(spec: NodeSpec) -> tuple:
    """Everything a run builds from a node, recursively."""
    return (
        spec.kind,
        spec.name,
        spec.params,
        dict(spec.ports),
        dict(spec.options),
        tuple(_shape(c) for c in spec.children),
    )


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_yaml_to_xml_to_yaml_gives_the_same_parsed_tree(path: Path, tmp_path: Path) -> None:
    spec = parse_tree_file(path)
    xml = tmp_path / (path.stem + ".xml")
    xml.write_text(to_xml(spec.root, spec.main))
    root = ET.parse(xml).getroot()
    assert root.get("BTCPP_format") == "4" and root.get("main_tree_to_execute") == spec.main
    again = parse_tree_file(xml)
    assert again.main == spec.main
    assert _shape(again.root) == _shape(spec.root)


def test_an_exported_tree_runs_and_benches_from_its_xml(tmp_path: Path) -> None:
    xml = tmp_path / "buttons.xml"
    assert main(["show", "rgc:tasks/buttons.yaml", "--xml", str(xml)]) == 0
    assert main(["run", str(xml), "--seed", "1", "--quiet"]) == 0
    out = tmp_path / "bench"
    assert main(["bench", str(xml), "--runs", "1", "--seed-base", "1", "--workers", "1",
                 "--out", str(out)]) == 0  # fmt: skip
    (run,) = json.loads((out / "results.json").read_text())["runs"]
    assert run["tree"] == str(xml.resolve()) and run["judge"]["started"]


# A tree in the style of published BT.CPP v4 trees (one subtree per task, remapped ports,
# Groot's model of the subtree's ports), written here for rgc's skills.
BTCPP = """\
<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" main_tree_to_execute="Cell">
  <BehaviorTree ID="Cell">
    <Sequence>
      <LocateBoard name="locate" board_pose="{pose}"/>
      <SubTree ID="PressButton" name="start" button="button_blue" board="{pose}"/>
      <ReactiveFallback name="either">
        <Inverter><ForceFailure><GripperMove width="0.02"/></ForceFailure></Inverter>
        <ReactiveSequence name="reactive">
          <Delay delay_msec="250"><GripperMove name="late" width="0.01"/></Delay>
          <ForceSuccess><GripperMove name="maybe" width="0.03"/></ForceSuccess>
        </ReactiveSequence>
      </ReactiveFallback>
      <Fallback>
        <RetryUntilSuccessful num_attempts="2">
          <Timeout msec="1500"><Action ID="GripperMove" name="open" width="0.08"/></Timeout>
        </RetryUntilSuccessful>
        <KeepRunningUntilFailure><GripperMove name="close" width="0.0"/></KeepRunningUntilFailure>
      </Fallback>
      <Parallel success_count="1" failure_count="1">
        <GripperMove name="a"/>
        <GripperMove name="b"/>
      </Parallel>
      <SubTree ID="Shared" _autoremap="true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="PressButton">
    <Sequence name="press">
      <MoveToTaskPose task="{button}" height="0.05" board_pose="{board}"/>
      <MoveLinear axis="z" frame="board" distance="-0.05" board_pose="{board}"/>
      <PressButton force="{force}" hold_s="0.3"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Shared">
    <MoveHome board_pose="{pose}"/>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="PressButton">
      <input_port name="button" default="button_red"/>
      <input_port name="force" default="10.0"/>
      <input_port name="board"/>
    </SubTree>
  </TreeNodesModel>
</root>
"""


def _write(tmp_path: Path, text: str, name: str = "tree.xml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_btcpp_constructs_map_onto_rgc_nodes(tmp_path: Path) -> None:
    tf = parse_tree_file(_write(tmp_path, BTCPP))
    assert tf.main == "Cell"
    nodes = {n.name: n for n in tf.root.iterate()}
    assert nodes["either"].kind == "selector" and nodes["either"].options["memory"] is False
    assert nodes["reactive"].kind == "sequence" and nodes["reactive"].options["memory"] is False
    kinds = [n.kind for n in tf.root.iterate()]
    for kind in ("inverter", "force_failure", "force_success", "delay", "retry", "timeout",
                 "keep_running_until_failure", "parallel", "MoveHome"):  # fmt: skip
        assert kind in kinds, kind
    delay = next(n for n in tf.root.iterate() if n.kind == "delay")
    assert delay.options["duration"] == pytest.approx(0.25)
    retry = next(n for n in tf.root.iterate() if n.kind == "retry")
    assert retry.options["num_failures"] == 2
    assert retry.children[0].options["duration"] == pytest.approx(1.5)
    assert retry.children[0].children[0].name == "open"  # <Action ID=...> names its skill
    parallel = next(n for n in tf.root.iterate() if n.kind == "parallel")
    assert parallel.options["policy"] == "one"
    # the subtree's literal argument and its model's default; the remapped port
    move = nodes["start/MoveToTaskPose"]
    assert move.params.task == "button_blue"
    assert move.ports["board_pose"] == "pose"
    assert nodes["start/PressButton"].params.force == 10.0
    # a subtree's own keys are its own: "board" is remapped, the offset stays inside it
    assert move.ports["offset"] == "_private/start/MoveToTaskPose/offset"
    # _autoremap: the subtree sees the caller's keys by their names
    assert nodes["Shared/MoveHome"].ports["board_pose"] == "pose"


def test_an_unremapped_subtree_key_stays_in_the_subtree(tmp_path: Path) -> None:
    text = BTCPP.replace(' board="{pose}"', "")
    with pytest.raises(ConfigError, match=r"reads blackboard key 'start/board'"):
        parse_tree_file(_write(tmp_path, text))
    text = BTCPP.replace(' _autoremap="true"', "")
    nodes = {n.name: n for n in parse_tree_file(_write(tmp_path, text)).root.iterate()}
    assert nodes["Shared/MoveHome"].ports["board_pose"] == "Shared/pose"


def test_validate_show_and_run_read_xml_alike(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, BTCPP)
    assert main(["validate", str(path)]) == 0
    assert "valid, main tree 'Cell'" in capsys.readouterr().out
    assert main(["show", str(path)]) == 0
    out = capsys.readouterr().out
    assert "start/press" in out and "[-] reactive" in out


@pytest.mark.parametrize(
    ("old", "new", "where", "message"),
    [
        # a misspelt node: its line and the closest known name
        (
            '<PressButton force="{force}"',
            '<PressButtn force="{force}"',
            ":31:",
            "unknown node type 'PressButtn' at 31:7, did you mean PressButton?",
        ),
        # several trees, none named to run
        (
            ' main_tree_to_execute="Cell"',
            "",
            ":2:1:",
            "several BehaviorTrees and no main_tree_to_execute; trees: ['Cell', 'PressButton'",
        ),
        ('num_attempts="2"', 'num_attempts="-1"', ":15:9:", "num_attempts -1 (forever)"),
        ('success_count="1"', 'success_count="3"', ":20:7:", "success_count 3 of 2 children"),
        (
            '<GripperMove width="0.02"/>',
            '<Script code="x:=1"/>',
            ":8:33:",
            "BT.CPP scripting is not supported",
        ),
        (
            '<GripperMove name="a"/>',
            '<GripperMove name="a" _skipIf="x"/>',
            ":21:9:",
            "scripting ('_skipIf') is not supported",
        ),
        ('height="0.05"', 'height="high"', ":29:", "height: expected a number, got 'high'"),
        ('<Sequence name="press">', '<Sequence name="press">\n  <oops', ":30:", "invalid XML"),
    ],
)
def test_xml_mistakes_give_one_line_with_file_line_and_column(
    tmp_path: Path, capsys, old: str, new: str, where: str, message: str
) -> None:
    assert old in BTCPP
    path = _write(tmp_path, BTCPP.replace(old, new, 1))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert f"{path}{where}" in err[0] or f"{path.resolve()}{where}" in err[0], err[0]
    assert message in err[0], err[0]


ONE_TREE = """\
<root BTCPP_format="4">
  <BehaviorTree ID="OnlyOne">
    <Sequence>
      <LocateBoard/>
      <MoveHome/>
    </Sequence>
  </BehaviorTree>
</root>
"""


def test_one_behavior_tree_needs_no_main_tree_to_execute(tmp_path: Path) -> None:
    tf = parse_tree_file(_write(tmp_path, ONE_TREE))
    assert tf.main == "OnlyOne"
    assert [n.kind for n in tf.root.iterate()] == ["sequence", "LocateBoard", "MoveHome"]


OTHER_PROJECT = """\
<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <DetectObject target="{obj}"/>
      <GripperMove width="0.08"/>
      <Fallback>
        <MoveBase goal="{goal}"/>
        <MoveToTaskPos task="key"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
</root>
"""


def test_a_tree_of_another_projects_nodes_lists_every_unknown_one(tmp_path: Path, capsys) -> None:
    path = _write(tmp_path, OTHER_PROJECT)
    assert main(["validate", str(path)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert f"{path.resolve()}:4:7:" in line
    assert "'DetectObject' at 4:7" in line
    assert "'MoveBase' at 7:9" in line
    assert "'MoveToTaskPos' at 8:9, did you mean MoveToTaskPose?" in line
    assert "GripperMove" not in line.split("unknown node types")[1].split("(")[0]
