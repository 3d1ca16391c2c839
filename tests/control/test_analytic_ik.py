"""The closed form on a Franka arm: exact, inside the limits, nearest first, the fallback where
the least squares' seeds converge nowhere; and only where the model's kinematics are a
Franka's."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from control.analytic_ik import Q4_MAX, FrankaIk, franka_ik
from control.ik import IkError, solve_ik
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.transforms import rotation_angle


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def closed_form(model) -> FrankaIk:
    ik = franka_ik(model)
    assert ik is not None, "the Panda's model is a Franka's"
    return ik


def _errors(model: RobotModel, q: np.ndarray, goal: np.ndarray) -> tuple[float, float]:
    T = model.fk(q)
    return float(np.linalg.norm(T[:3, 3] - goal[:3, 3])), rotation_angle(T[:3, :3].T @ goal[:3, :3])


def test_candidates_reach_the_goal_exactly_within_the_limits_nearest_first(
    model, closed_form
) -> None:
    rng = np.random.default_rng(7)
    margin = 0.01
    for _ in range(30):
        goal = model.fk(rng.uniform(model.q_lower + 0.1, model.q_upper - 0.1))
        q_ref = np.clip(model.home_q + rng.normal(0.0, 0.3, 7), model.q_lower, model.q_upper)
        found = list(closed_form.candidates(goal, q_ref, 60, margin, (1e-5, 1e-4)))
        assert found, "a goal reached from inside the limits has closed-form solutions"
        distances = [float(np.linalg.norm(q - q_ref)) for q, _, _ in found]
        assert distances == sorted(distances)
        for q, e_pos, _ in found:
            assert np.all(q >= model.q_lower + margin) and np.all(q <= model.q_upper - margin)
            p, r = _errors(model, q, goal)
            assert p < 1e-8 and r < 1e-6  # the model's own FK (the angle by arccos: 1e-8 rad)
            assert e_pos == pytest.approx(p, abs=1e-12)


def test_where_no_seed_converges_the_closed_form_answers(model) -> None:
    # Least squares held to one iteration and no extra seeds converges from no seed; the
    # closed form then gives the solution (iterations 0), and without it the goal fails.
    params = dataclasses.replace(load_motion_config().ik, max_iterations=1, extra_seeds=0)
    q_goal = model.home_q + np.array([0.3, -0.2, 0.2, 0.3, -0.2, 0.2, 0.3])
    goal = model.fk(q_goal)
    sol = solve_ik(model, goal, model.home_q, params)
    assert sol.iterations == 0
    p, r = _errors(model, sol.q, goal)
    assert p < 1e-8 and r < 1e-6
    with pytest.raises(IkError, match="no joint configuration reaches"):
        solve_ik(model, goal, model.home_q, dataclasses.replace(params, q7_samples=0))


def test_refused_solutions_give_the_next_nearest_candidate(model, closed_form) -> None:
    goal = model.fk(model.home_q)
    found = closed_form.candidates(goal, model.home_q, 60, 0.01, (1e-5, 1e-4))
    first = next(found)[0]
    assert np.linalg.norm(first - model.home_q) < 1e-6
    hit = closed_form.solve(
        goal, model.home_q, 60, 0.01, (1e-5, 1e-4), accept=lambda q: np.linalg.norm(q) > 4.0
    )
    assert hit is not None and np.linalg.norm(hit[0]) > 4.0
    p, r = _errors(model, hit[0], goal)
    assert p < 1e-8 and r < 1e-6


def test_the_closed_form_has_no_elbow_straighter_than_q4_max(model, closed_form) -> None:
    # It takes one branch of an arccosine: this configuration (q4 = -0.25 rad) is not among
    # its solutions for its own pose; the damped least squares finds it.
    params = load_motion_config().ik
    q = np.array([0.2, 0.3, -0.1, -0.25, 0.1, 0.9, 0.4])
    goal = model.fk(q)
    found = list(closed_form.candidates(goal, q, 60, 0.01, (1e-5, 1e-4)))
    assert found and all(c[3] <= Q4_MAX for c, _, _ in found)
    assert min(np.linalg.norm(c - q) for c, _, _ in found) > 0.5
    sol = solve_ik(model, goal, q + 0.05, params, rng=np.random.default_rng(0))
    assert np.linalg.norm(sol.q - q) < 0.02  # the same arm pose, within the redundancy


def test_a_model_that_is_not_a_franka_gets_no_closed_form() -> None:
    other = RobotModel()
    # another arm: the elbow's link 2 cm longer than a Franka's
    placement = other.model.jointPlacements[4]
    placement.translation = placement.translation + np.array([0.02, 0.0, 0.0])
    other.model.jointPlacements[4] = placement
    assert franka_ik(other) is None
    params = load_motion_config().ik
    goal = other.fk(other.home_q + 0.1)
    sol = solve_ik(other, goal, other.home_q, params, rng=np.random.default_rng(0))
    assert sol.iterations > 0
    assert _errors(other, sol.q, goal)[0] < 1e-4
