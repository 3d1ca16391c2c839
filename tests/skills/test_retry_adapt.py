"""RetryAdaptPose (Algorithm 1) on fake children: attempts, adapted offsets, giving up."""

from __future__ import annotations

import numpy as np
import py_trees
import pytest
from py_trees.common import Status

from skills.retry_adapt import RetryAdaptPose, RetryAdaptPoseParams, adapted_offset


def _decorated(queue: list[Status], **params) -> RetryAdaptPose:
    py_trees.blackboard.Blackboard.clear()
    child = py_trees.behaviours.StatusQueue(name="insert", queue=queue, eventually=None)
    node = RetryAdaptPose("retry", child, params=RetryAdaptPoseParams(**params))
    node.setup_ports({"offset": "/offset"})
    return node


def _run(node: RetryAdaptPose, ticks: int = 50) -> tuple[Status, list[np.ndarray]]:
    offsets = []
    for _ in range(ticks):
        node.tick_once()
        offsets.append(np.array(py_trees.blackboard.Blackboard.get("/offset")))
        if node.status in (Status.SUCCESS, Status.FAILURE):
            break
    return node.status, offsets


def test_success_on_the_third_attempt_with_alternating_x_offsets() -> None:
    node = _decorated([Status.FAILURE, Status.FAILURE, Status.SUCCESS], n_max=5, delta=0.002)
    status, offsets = _run(node)
    assert status == Status.SUCCESS
    assert node.failures == 2
    # attempt 1 ran at offset 0 (written at start); each failure moved the next attempt
    assert np.allclose(offsets, [[0.002, 0, 0], [-0.002, 0, 0], [-0.002, 0, 0]])
    assert "attempt 3" in node.feedback_message


def test_gives_up_after_n_max_attempts() -> None:
    node = _decorated([Status.FAILURE] * 10, n_max=3, delta=0.001)
    status, _ = _run(node)
    assert status == Status.FAILURE
    assert node.failures == 3


def test_running_child_keeps_the_decorator_running() -> None:
    node = _decorated([Status.RUNNING, Status.RUNNING, Status.SUCCESS], n_max=2)
    node.tick_once()
    assert node.status == Status.RUNNING and node.failures == 0


@pytest.mark.parametrize(
    ("pattern", "axis", "expected"),
    [
        ("alternating", "x", [0.001, -0.001, 0.002, -0.002]),
        ("linear", "y", [0.001, 0.002, 0.003, 0.004]),
    ],
)
def test_offsets_grow_with_the_attempt_number(pattern: str, axis: str, expected: list) -> None:
    p = RetryAdaptPoseParams(delta=0.001, axis=axis, pattern=pattern)
    i = "xyz".index(axis)
    assert [adapted_offset(n, p)[i] for n in range(1, 5)] == pytest.approx(expected)
    assert np.count_nonzero(adapted_offset(3, p)) == 1


def test_spiral_offsets_spread_in_the_plane_and_grow() -> None:
    p = RetryAdaptPoseParams(delta=0.001, pattern="spiral")
    pts = np.array([adapted_offset(n, p) for n in range(1, 9)])
    assert np.all(pts[:, 2] == 0.0)
    radii = np.linalg.norm(pts[:, :2], axis=1)
    assert np.all(np.diff(radii) > 0)
    angles = np.arctan2(pts[:, 1], pts[:, 0])
    assert len(set(np.round(angles, 3))) == len(angles)
