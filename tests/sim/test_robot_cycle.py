"""SimRobot's compiled cycle (sim.robot_cycle) is its NumPy arithmetic, bit for bit."""

from __future__ import annotations

import numpy as np

from sim.robot_cycle import command, sense


def test_the_state_is_the_numpy_sum_of_what_the_sensors_add() -> None:
    rng = np.random.default_rng(0)
    qpos, qvel, qfrc = rng.normal(size=30), rng.normal(size=28), rng.normal(size=28)
    qadr, vadr = np.arange(7, dtype=np.int64) + 9, np.array([0, 2, 4, 6, 8, 10, 12])
    q_off, tau_off, noise = rng.normal(size=7), rng.normal(size=7), rng.normal(size=7)
    q, dq, tau = sense(qpos, qvel, qfrc, qadr, vadr, q_off, tau_off, noise)
    expected_tau = qfrc[vadr].copy()
    expected_tau += tau_off
    expected_tau += noise
    np.testing.assert_array_equal(q, qpos[qadr] + q_off)
    np.testing.assert_array_equal(dq, qvel[vadr])
    np.testing.assert_array_equal(tau, expected_tau)
    zero = np.zeros(7)  # no errors: the physics' own numbers
    q, _, tau = sense(qpos, qvel, qfrc, qadr, vadr, zero, zero, zero)
    np.testing.assert_array_equal(q, qpos[qadr])
    np.testing.assert_array_equal(tau, qfrc[vadr])
    q[0] = 99.0  # new arrays, not views
    assert qpos[qadr[0]] != 99.0


def test_the_command_is_clipped_and_lagged_as_numpy_does_it() -> None:
    rng = np.random.default_rng(1)
    limit = np.array([87.0] * 4 + [12.0] * 3)
    applied = rng.normal(0.0, 30.0, 7)
    for _ in range(100):
        tau = rng.normal(0.0, 60.0, 7)
        clipped = np.minimum(np.maximum(tau, -limit), limit)
        got, out, finite = command(tau, limit, applied, 0.6, True)
        assert finite
        np.testing.assert_array_equal(got, clipped)
        np.testing.assert_array_equal(out, clipped + (applied - clipped) * 0.6)
        got, out, _ = command(tau, limit, applied, 0.0, False)
        np.testing.assert_array_equal(out, clipped)
    tau[2] = np.inf
    assert not command(tau, limit, applied, 0.6, True)[2]
    big = np.full(7, 1e308)  # a sum that overflows is no fault: every element is finite
    assert command(big, limit, applied, 0.6, True)[2]
