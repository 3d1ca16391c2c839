"""MuJoCo and Pinocchio load the same Panda and agree, so Pinocchio controllers fit this world."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

import sim  # noqa: F401  (selects MUJOCO_GL before mujoco renders)
from configs.assets import panda_description
from control.robot_config import load_robot_config
from sim.panda import ARM_ACTUATOR_PREFIX, ARM_JOINTS, EE_BODY, FINGER_JOINTS, panda_spec


@pytest.fixture(scope="module")
def models():
    model = panda_spec(load_robot_config()).compile()
    pmodel = pin.buildModelFromUrdf(str(panda_description().urdf))
    return model, mujoco.MjData(model), pmodel, pmodel.createData()


def test_every_urdf_link_is_a_body(models) -> None:
    model, _, pmodel, _ = models
    links = {f.name for f in pmodel.frames if f.type == pin.FrameType.BODY}
    bodies = {model.body(i).name for i in range(model.nbody)}
    assert links <= bodies


def test_hand_pose_and_gravity_agree_at_100_random_configurations(models) -> None:
    model, data, pmodel, pdata = models
    assert [model.joint(i).name for i in range(model.njnt)] == [*ARM_JOINTS, *FINGER_JOINTS]
    ee_frame, ee_body = pmodel.getFrameId(EE_BODY), model.body(EE_BODY).id
    rng = np.random.default_rng(42)
    for _ in range(100):
        q = rng.uniform(pmodel.lowerPositionLimit, pmodel.upperPositionLimit)
        data.qpos[:] = q
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        pin.framesForwardKinematics(pmodel, pdata, q)
        oMf = pdata.oMf[ee_frame]
        assert np.allclose(data.xpos[ee_body], oMf.translation, atol=1e-6)
        assert np.allclose(data.xmat[ee_body].reshape(3, 3), oMf.rotation, atol=1e-6)
        g = pin.computeGeneralizedGravity(pmodel, pdata, q)
        assert np.allclose(data.qfrc_bias, g, atol=1e-6)


def test_torque_actuators_have_frankas_limits(models) -> None:
    model = models[0]
    limits = [model.actuator(ARM_ACTUATOR_PREFIX + j).ctrlrange[1] for j in ARM_JOINTS]
    assert limits == [87.0] * 4 + [12.0] * 3
