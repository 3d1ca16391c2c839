"""IK reaches what is reachable, precisely, and says why when it cannot."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

import control.ik as ik_module
from control.ik import IkError, _solve_from, solve_ik
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.transforms import rotation_angle


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def test_ik_reaches_100_random_reachable_poses(model) -> None:
    params = load_motion_config().ik
    rng = np.random.default_rng(123)
    margin = 0.15
    lo, hi = model.q_lower + margin, model.q_upper - margin
    for _ in range(100):
        goal = model.fk(rng.uniform(lo, hi))  # reachable by construction
        q_now = np.clip(model.home_q + rng.normal(0.0, 0.3, 7), lo, hi)
        sol = solve_ik(model, goal, q_now, params, rng=rng)
        reached = model.fk(sol.q)
        assert np.linalg.norm(reached[:3, 3] - goal[:3, 3]) < 1e-4
        assert rotation_angle(reached[:3, :3].T @ goal[:3, :3]) < 0.01
        assert model.within_limits(sol.q)


def test_ik_prefers_the_solution_nearest_the_current_configuration(model) -> None:
    params = load_motion_config().ik
    q_now = model.home_q + np.array([0.1, 0.1, -0.1, 0.1, 0.0, 0.1, 0.1])
    goal = model.fk(q_now)
    sol = solve_ik(model, goal, q_now, params)
    assert np.linalg.norm(sol.q - q_now) < 1e-3


def test_an_unreachable_pose_fails_with_a_reason(model) -> None:
    params = load_motion_config().ik
    goal = np.eye(4)
    goal[:3, 3] = [1.5, 0.0, 0.4]
    with pytest.raises(IkError, match=r"no joint configuration reaches the goal .* mm"):
        solve_ik(model, goal, model.home_q, params)
    goal[0, 3] = np.nan
    with pytest.raises(IkError, match="finite"):
        solve_ik(model, goal, model.home_q, params)


def test_refused_solutions_make_ik_look_further(model) -> None:
    params = load_motion_config().ik
    q_now = model.home_q.copy()
    goal = model.fk(q_now)
    first = solve_ik(model, goal, q_now, params)
    other = solve_ik(
        model,
        goal,
        q_now,
        params,
        accept=lambda q: np.linalg.norm(q - first.q) > 0.05,
    )
    assert np.linalg.norm(other.q - first.q) > 0.05
    assert np.linalg.norm(model.fk(other.q)[:3, 3] - goal[:3, 3]) < 1e-4
    with pytest.raises(IkError, match="refused"):
        solve_ik(model, goal, q_now, params, accept=lambda q: False)


def test_accept_is_asked_nearest_first_and_the_nearest_it_takes_wins(model) -> None:
    # the same answer as offering every solution: the nearest that accept takes
    params = load_motion_config().ik
    rng = np.random.default_rng(11)
    checked = 0
    for _ in range(10):
        q_now = np.clip(model.home_q + rng.normal(0.0, 0.4, 7), model.q_lower, model.q_upper)
        goal = model.fk(np.clip(q_now + rng.normal(0.0, 0.5, 7), model.q_lower, model.q_upper))
        asked: list[np.ndarray] = []

        def accept(q: np.ndarray, asked: list[np.ndarray] = asked) -> bool:
            asked.append(q)
            return len(asked) > 1  # the nearest is refused

        try:
            sol = solve_ik(model, goal, q_now, params, rng=np.random.default_rng(0), accept=accept)
        except IkError:
            continue
        if sol.iterations == 0:
            continue  # the closed form answered: its own order
        d = [float(np.linalg.norm(q - q_now)) for q in asked]
        assert d == sorted(d) and len(asked) == 2
        np.testing.assert_array_equal(sol.q, asked[1])
        checked += 1
    assert checked >= 5


def test_a_seed_stuck_short_of_the_goal_is_given_up_and_would_not_have_moved(model) -> None:
    # From this seed the iteration stops 0.12 m short (a local minimum) and moves no joint by
    # 1e-12 rad for 20 iterations: it is given up there; run on, it would not have moved.
    params = load_motion_config().ik
    lo = model.q_lower + params.joint_limit_margin
    hi = model.q_upper - params.joint_limit_margin
    goal_T = model.fk(model.home_q + np.array([0.3, 0.2, 0.0, 0.3, 0.0, 0.2, 0.0]))
    goal = pin.SE3(goal_T[:3, :3], goal_T[:3, 3])
    seed = np.array([-1.965, 0.822, -2.231, -1.895, 0.097, 1.607, 0.501])
    stuck = _solve_from(model, goal, seed, params, lo, hi)
    assert stuck.iterations < params.max_iterations
    assert stuck.position_error > 0.1
    on = dataclasses.replace(params, max_iterations=stuck.iterations + 200)
    ik_module._STUCK_ITERATIONS, keep = 10**9, ik_module._STUCK_ITERATIONS  # no giving up
    try:
        longer = _solve_from(model, goal, seed, on, lo, hi)
    finally:
        ik_module._STUCK_ITERATIONS = keep
    assert longer.iterations == on.max_iterations
    assert np.abs(longer.q - stuck.q).max() < 1e-9
    assert longer.position_error == pytest.approx(stuck.position_error, abs=1e-9)
