"""A line's joint path, followed as the line controller holds the arm: in the limits or not."""

from __future__ import annotations

import numpy as np
import pytest

from control.line_reach import line_in_limits
from control.model import RobotModel

#: the hand looking down in front of the robot, the elbow bent
Q = np.array([0.0, 0.2, 0.0, -1.2, 0.0, 1.4, 0.785])


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def _moved(model: RobotModel, q: np.ndarray, shift: tuple[float, float, float]) -> np.ndarray:
    T = model.fk(q)
    T[:3, 3] += shift
    return T


def test_a_short_line_down_is_in_the_limits(model) -> None:
    assert line_in_limits(model, Q, [_moved(model, Q, (0.0, 0.0, -0.05))], 0.1)


def test_a_line_that_straightens_the_elbow_past_its_limit_is_not(model) -> None:
    assert line_in_limits(model, Q, [_moved(model, Q, (0.05, 0.0, 0.0))], 0.1)
    assert not line_in_limits(model, Q, [_moved(model, Q, (0.10, 0.0, 0.0))], 0.1)


def test_a_turn_of_the_hand_that_takes_joint_7_past_its_limit_is_not(model) -> None:
    q = Q.copy()
    q[6] = model.q_upper[6] - 0.15
    turn = np.zeros(7)
    turn[6] = 0.3
    assert line_in_limits(model, q, [model.fk(q - turn)], 0.1)
    assert not line_in_limits(model, q, [model.fk(q + turn)], 0.1)


def test_lines_one_after_the_other_are_followed_from_where_the_last_ended(model) -> None:
    down = _moved(model, Q, (0.0, 0.0, -0.05))
    out = down.copy()
    out[0, 3] += 0.10
    assert line_in_limits(model, Q, [down], 0.1)
    assert not line_in_limits(model, Q, [down, out], 0.1)
