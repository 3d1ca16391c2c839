"""The judge on the physical board: buttons pushed by forces, start states checked."""

from __future__ import annotations

import numpy as np

from sim.world import World


def _push(world: World, body: str, force_n: float, seconds: float) -> None:
    b = world.model.body(body).id
    world.data.xfrc_applied[b, 2] = -force_n
    world.robot.step(seconds)
    world.data.xfrc_applied[b, 2] = 0.0
    world.robot.step(0.2)


def test_blue_press_starts_the_trial_and_red_alone_does_not_stop_it() -> None:
    world = World(seed=4)
    _push(world, "button_blue_cap", 1.0, 0.3)
    assert not world.judge.started  # 1 N does not close the switch
    _push(world, "button_blue_cap", 10.0, 0.3)
    assert world.judge.started
    assert world.judge.report(world.time)["events"]["start_button"] is not None
    _push(world, "button_red_cap", 10.0, 0.3)
    assert not world.judge.stopped  # no task latched yet
    assert world.judge.points == 1


def test_blue_press_is_ignored_with_the_plug_out_of_its_start_port() -> None:
    world = World(seed=4)
    plug = world.model.body("plug").id
    weight = float(world.model.body_subtreemass[plug] * 9.81)
    world.data.xfrc_applied[plug, 2] = 2.0 * weight  # lift it out and keep it up
    world.robot.step(0.3)
    assert not world.truth.switches().plug_in_start
    _push(world, "button_blue_cap", 10.0, 0.3)
    assert world.truth.switches().button_blue is False
    assert not world.judge.started
    assert np.isfinite(world.data.qpos).all()
