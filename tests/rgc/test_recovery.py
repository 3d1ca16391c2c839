"""Task-level recovery through a Fallback: a task that fails backs off, finds the board again
by touch (the shipped ``relocalize``) and is tried once more; the judge then sees it done."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgc.runner import RunOptions, run_tree
from sim.faults import draw_faults, load_fault_profile

#: the first press aims 30 mm beside the blue button's cap: the pads reach the top face, not
#: the cap, and PressButton fails ("no contact within 7 mm": the cap would have stopped them
#: sooner); the fallback relocalizes and runs the shipped press once more. The approach is
#: the shipped press's: on seed 3 the board stands 29 cm from the base, and the nominal way
#: took the elbow to its limit 12 mm above the line's end
TREE = """
include: [rgc:tasks/localize.yaml, rgc:tasks/buttons.yaml]
main: t
trees:
  t:
    root:
      sequence:
        children:
          - subtree: {tree: localize}
          - selector:
              name: start
              children:
                - sequence:
                    name: press beside
                    children:
                      - GripperMove: {name: close, params: {width: 0.0}}
                      - MoveToTaskPose: {name: over cap, params: {task: button_blue,
                                         height: 0.05, shift: [0.03, 0.0, 0.0],
                                         approach: 0.048, symmetric: true,
                                         symmetric_policy: fallback}}
                      - MoveLinear: {name: down, params: {axis: z, frame: board,
                                     distance: -0.05, hold_integral: false}}
                      - PressButton: {name: press, params: {max_travel: 0.007}}
                - sequence:
                    name: press again
                    children:
                      - subtree: {tree: relocalize}
                      - subtree: {tree: press_button, params: {button: button_blue}}
"""


@pytest.mark.slow
def test_a_failed_task_is_retried_once_after_relocalizing_and_the_judge_sees_it(
    tmp_path: Path,
) -> None:
    tree = tmp_path / "recover.yaml"
    tree.write_text(TREE)
    faults = draw_faults(load_fault_profile("real"), 3)
    report = run_tree(tree, RunOptions(seed=3, quiet=True, faults=faults))
    records = {r.name: r for r in report.skills}
    # beside the cap the hand either presses air or is stopped on the way down, 3 mm short
    # (which of the two depends on where the touch's estimate puts the board: at 516c41b,
    # 0.3 mm and 0.19 deg from the camera's, the line down was stopped)
    first = records["press"] if records["press"].status == "FAILURE" else records["down"]
    assert first.status == "FAILURE"
    assert "no contact" in first.message or "short of the line's end" in first.message
    assert records["relocalize/refine by touch"].status == "SUCCESS" or any(
        r.name.endswith("refine by touch #2") and r.status == "SUCCESS" for r in report.skills
    )
    assert report.status == "SUCCESS", report.failure
    assert report.judge.started and report.judge.events["start_button"] is not None
