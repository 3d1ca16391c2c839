"""The torque a controller starts from when it takes over from another: the gravity-free
torque the running controller last commanded, exact (the torque rate limit's start)."""

from __future__ import annotations

import numpy as np

from skills.motion import MoveLinear

from .fakes import make_cell


def _moving(robot) -> None:
    """A ``motion`` script: joint 2 turns at 0.5 rad/s, so gravity changes every cycle."""
    robot.dq[:] = 0.0
    robot.dq[1] = 0.5
    robot.q = robot.q + robot.dq * 0.001


def test_the_next_controller_starts_from_the_running_ones_gravity_free_torque(
    model, configs
) -> None:
    cell = make_cell(model, configs)
    cell.robot.motion = _moving
    first = MoveLinear("first", cell.ctx, axis="z", frame="tool", distance=0.02)
    first.tick_once()
    cell.robot.step(0.01)
    running = cell.ctx.controller
    s = cell.robot.state()
    assert np.array_equal(running.limiter.last, s.tau_commanded)
    # the encoders are a cycle ahead of the state the controller saw: their gravity is not
    # the one its torque was computed with
    from_encoders = s.tau_commanded - model.gravity(s.q, s.gripper_width)
    assert np.abs(from_encoders - running.limiter.previous).max() > 1e-4
    second = MoveLinear("second", cell.ctx, axis="z", frame="tool", distance=-0.02)
    assert np.array_equal(second.previous_user_torque(), running.limiter.previous)


def test_a_controller_set_but_not_yet_run_hands_on_where_it_would_start(model, configs) -> None:
    cell = make_cell(model, configs)
    cell.robot.motion = _moving
    first = MoveLinear("first", cell.ctx, axis="z", frame="tool", distance=0.02)
    first.tick_once()
    cell.robot.step(0.01)
    second = MoveLinear("second", cell.ctx, axis="z", frame="tool", distance=-0.02)
    second.tick_once()  # set, not yet run
    waiting = cell.ctx.controller
    third = MoveLinear("third", cell.ctx, axis="z", frame="tool", distance=0.01)
    assert np.array_equal(third.previous_user_torque(), waiting.limiter.previous)


def test_after_the_brakes_the_next_controller_starts_from_no_torque(model, configs) -> None:
    cell = make_cell(model, configs)
    first = MoveLinear("first", cell.ctx, axis="z", frame="tool", distance=0.02)
    first.tick_once()
    cell.robot.step(0.01)
    first.set_controller(None)  # the brakes
    cell.robot.step(0.01)
    s = cell.robot.state()
    second = MoveLinear("second", cell.ctx, axis="z", frame="tool", distance=-0.02)
    np.testing.assert_array_equal(
        second.previous_user_torque(), -model.gravity(s.q, s.gripper_width)
    )
