"""The Pinocchio model's dynamics agree with the simulated robot's (M, C dq + g, ID)."""

from __future__ import annotations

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
