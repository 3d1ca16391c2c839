"""The Skill life of skills/base.py on a test-only skill: pre- and postconditions with reasons,
the timeout, failures raised in the hooks, the record over runs, events and output ports; and
the timeout's bound on every registered skill's parameters."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass, fields
from pathlib import Path

import pytest
from py_trees.blackboard import Blackboard
from py_trees.common import Status
from py_trees.ports import PortInformation

from configs.errors import ConfigError, InputError
from configs.schema import build
from skills.base import Skill, SkillFailure, SkillParams, coerce_strings, timeout_field
from skills.registry import get_skill, skill_names

from .fakes import TICK_S, make_cell, tick


@dataclass(frozen=True)
class ProbeParams(SkillParams):
    timeout_s: float = timeout_field(0.05)


class Probe(Skill, register=False):
    """A skill whose hooks the test scripts: ``steps`` is what ``step`` returns (or raises,
    or calls) tick by tick, RUNNING once it runs out."""

    Params = ProbeParams
    INPUT_PORTS = {}
    OUTPUT_PORTS = {"out": PortInformation(data_type=float, required=False)}

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.pre_reason: str | None = None
        self.post_reason: str | None = None
        self.start_error: Exception | None = None
        self.steps: list = []
        self.started = 0
        self.stepped = 0
        self.post_checks = 0
        self.finished: list[Status] = []

    def precondition(self) -> str | None:
        return self.pre_reason

    def start(self) -> None:
        self.started += 1
        if self.start_error is not None:
            raise self.start_error

    def step(self) -> Status:
        self.stepped += 1
        item = self.steps.pop(0) if self.steps else Status.RUNNING
        if isinstance(item, Exception):
            raise item
        if callable(item):
            return item()
        return item

    def postcondition(self) -> str | None:
        self.post_checks += 1
        return self.post_reason

    def finish(self, status: Status) -> None:
        self.finished.append(status)


@pytest.fixture
def cell(model, configs):
    return make_cell(model, configs)


@pytest.fixture
def probe(cell) -> Probe:
    node = Probe("probe", cell.ctx)
    node.setup_ports({"out": "/out"})
    return node


def test_failed_precondition_fails_with_its_reason_and_never_starts(cell, probe) -> None:
    probe.pre_reason = "the fingers are closed"
    assert tick(probe, cell.robot, max_ticks=5) == Status.FAILURE
    assert probe.started == 0 and probe.stepped == 0
    assert cell.ctx.records["probe"].message == "precondition: the fingers are closed"
    assert cell.observer.texts == [
        "start (attempt 1)",
        "FAILURE precondition: the fingers are closed",
    ]
    assert probe.finished == [Status.FAILURE]


def test_running_past_the_timeout_fails_after_timeout_s_of_robot_time(cell, probe) -> None:
    status = tick(probe, cell.robot, max_ticks=100)
    rec = cell.ctx.records["probe"]
    assert status == Status.FAILURE
    assert rec.message == "timeout after 0.05 s"
    # it failed on the first tick after 0.05 s had passed on the robot's clock
    assert 0.05 < rec.t_end - rec.t_start <= 0.05 + TICK_S + 1e-9
    assert cell.observer.texts[-1] == "FAILURE timeout after 0.05 s"


def test_timeout_given_as_a_keyword_parameter_is_the_one_enforced(cell) -> None:
    node = Probe("slow", cell.ctx, timeout_s=0.2)
    assert node.params.timeout_s == 0.2
    assert tick(node, cell.robot, max_ticks=100) == Status.FAILURE
    rec = cell.ctx.records["slow"]
    assert rec.message == "timeout after 0.2 s"
    assert 0.2 < rec.t_end - rec.t_start <= 0.2 + TICK_S + 1e-9


def test_postcondition_is_checked_after_success_and_fails_with_its_reason(cell, probe) -> None:
    probe.steps = [Status.RUNNING, Status.SUCCESS]
    probe.post_reason = "nothing held"
    assert tick(probe, cell.robot, max_ticks=10) == Status.FAILURE
    assert probe.post_checks == 1  # not while RUNNING
    assert cell.ctx.records["probe"].message == "postcondition: nothing held"


def test_postcondition_holding_lets_the_success_stand(cell, probe) -> None:
    probe.steps = [Status.RUNNING, Status.SUCCESS]
    assert tick(probe, cell.robot, max_ticks=10) == Status.SUCCESS
    assert probe.post_checks == 1
    assert cell.ctx.records["probe"].status == "SUCCESS"


def test_skill_failure_raised_in_step_fails_with_that_reason(cell, probe) -> None:
    probe.steps = [Status.RUNNING, SkillFailure("the key jammed at 40 deg")]
    assert tick(probe, cell.robot, max_ticks=10) == Status.FAILURE
    assert cell.ctx.records["probe"].message == "the key jammed at 40 deg"
    assert probe.feedback_message == "the key jammed at 40 deg"
    assert probe.post_checks == 0


def test_an_rgc_error_raised_in_start_fails_with_its_message(cell, probe) -> None:
    probe.start_error = InputError("no trajectory: waypoint 1 outside the joint limits")
    assert tick(probe, cell.robot, max_ticks=10) == Status.FAILURE
    assert probe.stepped == 0
    rec = cell.ctx.records["probe"]
    assert rec.message == "no trajectory: waypoint 1 outside the joint limits"


def test_record_follows_two_runs_of_the_same_node(cell, probe) -> None:
    def done() -> Status:
        probe.feedback_message = "done"
        return Status.SUCCESS

    probe.steps = [Status.RUNNING, done]
    assert tick(probe, cell.robot, max_ticks=10) == Status.SUCCESS
    rec = cell.ctx.records["probe"]
    # first tick after the runner's first 10 ms step; success on the second tick
    assert (rec.attempts, rec.status, rec.message) == (1, "SUCCESS", "done")
    assert rec.t_start == pytest.approx(0.010) and rec.t_end == pytest.approx(0.020)

    cell.robot.step(0.5)  # the tree does something else meanwhile
    probe.steps = [Status.RUNNING, Status.RUNNING, SkillFailure("blocked")]
    assert tick(probe, cell.robot, max_ticks=10) == Status.FAILURE
    assert rec is cell.ctx.records["probe"]
    assert (rec.attempts, rec.status, rec.message) == (2, "FAILURE", "blocked")
    assert rec.t_start == pytest.approx(0.530) and rec.t_end == pytest.approx(0.550)

    events = cell.observer.of("event")
    assert [text for _, _, text in events] == [
        "start (attempt 1)",
        "SUCCESS done",
        "start (attempt 2)",
        "FAILURE blocked",
    ]
    assert {who for _, who, _ in events} == {"probe"}
    assert [t for t, _, _ in events] == pytest.approx([0.010, 0.020, 0.530, 0.550])
    assert probe.finished == [Status.SUCCESS, Status.FAILURE]


def test_preemption_records_invalid_and_cleans_up(cell, probe) -> None:
    tick(probe, cell.robot, max_ticks=2)
    assert probe.status == Status.RUNNING
    probe.stop(Status.INVALID)
    rec = cell.ctx.records["probe"]
    assert rec.status == "INVALID" and rec.t_end == pytest.approx(0.020)
    assert probe.finished == [Status.INVALID]
    assert cell.observer.texts[-1] == "INVALID"


def test_output_writes_the_port_and_tells_the_observers(cell, probe) -> None:
    def write() -> Status:
        probe.output("out", 1.5)
        return Status.SUCCESS

    probe.steps = [write]
    assert tick(probe, cell.robot, max_ticks=5) == Status.SUCCESS
    assert Blackboard.get("/out") == 1.5
    assert cell.observer.of("output") == [("probe", "out", 1.5)]


def test_a_missing_input_port_fails_with_the_port_name(model, configs) -> None:
    class Reader(Skill, register=False):
        INPUT_PORTS = {"pose": PortInformation(data_type=float)}
        OUTPUT_PORTS = {}

        def start(self) -> None:
            self.input("pose")

    cell = make_cell(model, configs)
    node = Reader("reader", cell.ctx)
    node.setup_ports({"pose": "/pose"})
    assert tick(node, cell.robot, max_ticks=5) == Status.FAILURE
    assert cell.ctx.records["reader"].message.startswith("input port 'pose' has no data")


# -- the timeout's bound, for every registered skill ------------------------------------------

#: what a skill's Params needs besides its defaults to be valid at all
_REQUIRED = {
    "MoveToTaskPose": {"task": "button_blue"},
    "MoveLinear": {"distance": 0.05},
    "ObserveFeature": {"task": "keyhole"},
}


@pytest.mark.parametrize("name", skill_names())
def test_every_skill_refuses_a_timeout_that_is_not_positive(name: str) -> None:
    params_cls = get_skill(name).Params
    assert "timeout_s" in {f.name for f in fields(params_cls)}
    base = _REQUIRED.get(name, {})
    valid = build(params_cls, {**base, "timeout_s": 1.5}, f"skill {name}")
    assert valid.timeout_s == 1.5
    assert build(params_cls, base, f"skill {name}").timeout_s > 0.0
    for bad in (0, 0.0, -1.0):
        with pytest.raises(ConfigError) as err:
            build(params_cls, {**base, "timeout_s": bad}, f"skill {name}")
        assert err.value.where == "timeout_s"
        assert "must be > 0" in err.value.problem
    # the same through the text of an XML attribute
    text = coerce_strings(params_cls, {**base, "timeout_s": "-2"})
    with pytest.raises(ConfigError, match="timeout_s"):
        build(params_cls, text, f"skill {name}")


def test_the_skill_library_is_all_registered() -> None:
    assert {
        "Grasp",
        "GripperMove",
        "Insert",
        "LocateBoard",
        "MoveArc",
        "MoveHome",
        "MoveLinear",
        "MoveToTaskPose",
        "PressButton",
        "PullOut",
        "Turn",
    } <= set(skill_names())


def test_the_skills_and_their_fakes_run_without_the_simulator() -> None:
    # tests/conftest.py imports sim for the whole suite, so check in a fresh interpreter
    fakes = Path(__file__).with_name("fakes.py")
    code = (
        "import importlib.util, sys\n"
        f"spec = importlib.util.spec_from_file_location('fakes', {str(fakes)!r})\n"
        "sys.modules['fakes'] = module = importlib.util.module_from_spec(spec)\n"
        "spec.loader.exec_module(module)\n"
        "import skills.registry\n"
        "skills.registry.skill_names()\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in ('sim', 'mujoco')))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
