"""The Pinocchio model's dynamics agree with the simulated robot's (M, C dq + g, ID), also
with two threads computing at once."""

from __future__ import annotations

import sys
import threading

import mujoco
import numpy as np

from control.model import RobotModel
from sim.world import World


def test_mass_matrix_bias_and_inverse_dynamics_match_mujoco() -> None:
    world = World(seed=0, with_board=False)
    m, d = world.model, world.data
    model = RobotModel()
    rng = np.random.default_rng(7)
    M_full = np.zeros((m.nv, m.nv))
    for _ in range(20):
        q = rng.uniform(model.q_lower + 0.1, model.q_upper - 0.1)
        dq = rng.normal(0.0, 0.5, 7)
        width = float(rng.uniform(0.0, 0.08))
        d.qpos[:7], d.qpos[7:9] = q, width / 2
        d.qvel[:] = 0.0
        d.qvel[:7] = dq
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, d, M_full)
        assert np.allclose(model.mass_matrix(q, width), M_full[:7, :7], atol=1e-6)
        bias = model.coriolis(q, dq, width) + model.gravity(q, width)
        assert np.allclose(bias, d.qfrc_bias[:7], atol=1e-6)
        ddq = rng.normal(0.0, 1.0, 7)
        expected = M_full[:7, :7] @ ddq + d.qfrc_bias[:7]
        assert np.allclose(model.inverse_dynamics(q, dq, ddq, width), expected, atol=1e-6)


def test_two_threads_computing_at_once_each_get_their_own_results() -> None:
    # On a real robot the 1 kHz loop's controllers and the tree's IK and FK use one model at
    # once; a shared Pinocchio Data gave one thread the other's pose or gravity.
    model = RobotModel()
    qa, qb = model.home_q.copy(), model.home_q + 0.3
    expected = [(model.fk(q), model.dynamics(q, np.zeros(7), 0.08).g) for q in (qa, qb)]
    wrong = [0, 0]

    def work(i: int, q: np.ndarray) -> None:
        T, g = expected[i]
        for _ in range(5000):
            wrong[i] += not np.array_equal(model.fk(q), T)
            wrong[i] += not np.array_equal(model.dynamics(q, np.zeros(7), 0.08).g, g)

    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-5)  # switch threads often
    try:
        threads = [threading.Thread(target=work, args=(i, q)) for i, q in enumerate((qa, qb))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    finally:
        sys.setswitchinterval(interval)
    assert wrong == [0, 0]
