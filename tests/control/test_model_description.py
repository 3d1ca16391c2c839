"""A robot's own model (the FR3's served URDF with the Franka Hand's Desk values) builds the
model, IK and collision model that the Panda's does; the Panda default is unchanged."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from configs.assets import panda_description
from control.description import EE_FRAME, DescriptionError, RobotDescription, build_model
from control.environment import load_environment
from control.ik import solve_ik
from control.interfaces import RobotState
from control.joint_controller import JointTrajectoryController
from control.model import RobotModel
from control.motion_config import load_motion_config
from control.observer import MomentumObserver
from control.planner import CollisionChecker, Planner, plan_motion
from control.robot_config import load_robot_config
from control.transforms import rotation_angle

FR3_URDF = Path(__file__).parents[1] / "data" / "fr3.urdf"


@pytest.fixture(scope="module")
def fr3() -> RobotModel:
    return RobotModel(description=RobotDescription.franka_hand(FR3_URDF.read_text()))


@pytest.fixture(scope="module")
def panda() -> RobotModel:
    return RobotModel()


def _common_q(rng: np.random.Generator, a: RobotModel, b: RobotModel) -> np.ndarray:
    return rng.uniform(np.maximum(a.q_lower, b.q_lower), np.minimum(a.q_upper, b.q_upper))


def test_the_fr3_model_has_7_joints_and_the_urdfs_limits(fr3) -> None:
    assert (fr3.model.nq, fr3.model.nv, fr3.n_fingers) == (7, 7, 0)
    assert fr3.urdf is None and fr3.description is not None
    np.testing.assert_array_equal(
        fr3.q_lower, [-2.7501, -1.7918, -2.9065, -3.0481, -2.8101, 0.54092, -3.0196]
    )
    np.testing.assert_array_equal(
        fr3.q_upper, [2.7501, 1.7918, 2.9065, -0.1458, 2.8101, 4.5205, 3.0196]
    )
    np.testing.assert_array_equal(fr3.v_max, [2.62, 2.62, 2.62, 2.62, 5.26, 4.18, 5.26])
    np.testing.assert_array_equal(fr3.tau_max, [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0])
    arm = load_robot_config().arm  # no URDF field for these
    np.testing.assert_array_equal(fr3.a_max, arm.acceleration_limit)
    np.testing.assert_array_equal(fr3.j_max, arm.jerk_limit)
    assert fr3.within_limits(fr3.home_q)


def test_the_pandas_urdf_limits_are_those_of_robot_yaml(panda) -> None:
    # the simulated actuators take torque_limit from robot.yaml, the model the URDF's
    arm = load_robot_config().arm
    np.testing.assert_array_equal(panda.v_max, arm.velocity_limit)
    np.testing.assert_array_equal(panda.tau_max, arm.torque_limit)


def test_fr3_ee_pose_at_a_known_posture_is_the_hand_computed_one(fr3) -> None:
    # q4 = -pi/2 puts the forearm level and forward, q6 = pi/2 the flange straight down:
    # flange x = a4 + d5 + a7 = 0.0825 + 0.384 + 0.088, z = d1 + d3 + a4 - d_F
    # = 0.333 + 0.316 + 0.0825 - 0.107; the TCP 0.1034 below it, and q7 = pi/4 undoes the
    # hand's -45 deg: the TCP's x along the base's x, its z down
    q = np.array([0.0, 0.0, 0.0, -np.pi / 2, 0.0, np.pi / 2, np.pi / 4])
    base_T_ee = fr3.fk(q)
    np.testing.assert_allclose(base_T_ee[:3, 3], [0.5545, 0.0, 0.6245 - 0.1034], atol=1e-12)
    np.testing.assert_allclose(base_T_ee[:3, :3], np.diag([1.0, -1.0, -1.0]), atol=1e-12)
    pin.framesForwardKinematics(fr3.model, fr3.data, q)
    flange = fr3.data.oMf[fr3.model.getFrameId("link8")].translation
    np.testing.assert_allclose(flange, [0.5545, 0.0, 0.6245], atol=1e-12)


def _dh(q: np.ndarray) -> np.ndarray:
    """base_T_flange from Franka's (Craig's modified) Denavit-Hartenberg parameters."""
    a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088, 0.0]
    d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0, 0.107]
    alpha = [0.0, -np.pi / 2, np.pi / 2, np.pi / 2, -np.pi / 2, np.pi / 2, np.pi / 2, 0.0]
    T = np.eye(4)
    for i, theta in enumerate([*q, 0.0]):
        ca, sa, ct, st = np.cos(alpha[i]), np.sin(alpha[i]), np.cos(theta), np.sin(theta)
        T = T @ np.array(
            [
                [ct, -st, 0.0, a[i]],
                [st * ca, ct * ca, -sa, -sa * d[i]],
                [st * sa, ct * sa, ca, ca * d[i]],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return T


def test_fr3_and_panda_share_the_denavit_hartenberg_frames(fr3, panda) -> None:
    rng = np.random.default_rng(5)
    deviation = 0.0
    for _ in range(20):
        q = _common_q(rng, fr3, panda)
        q_panda = pin.neutral(panda.model)
        q_panda[:7] = q
        pin.framesForwardKinematics(fr3.model, fr3.data, q)
        pin.framesForwardKinematics(panda.model, panda.data, q_panda)
        for i in range(9):
            a = fr3.data.oMf[fr3.model.getFrameId(f"link{i}")].homogeneous
            b = panda.data.oMf[panda.model.getFrameId(f"panda_link{i}")].homogeneous
            deviation = max(deviation, float(np.abs(a - b).max()))
        deviation = max(deviation, float(np.abs(fr3.fk(q) - panda.fk(q)).max()))
        flange = fr3.data.oMf[fr3.model.getFrameId("link8")].homogeneous
        np.testing.assert_allclose(flange, _dh(q), atol=1e-12)
    assert deviation < 1e-14  # measured 2.1e-15 (rounding): the same frames


def test_the_hands_inertia_rides_on_the_flange(fr3) -> None:
    bare = RobotModel(
        description=RobotDescription(
            urdf=FR3_URDF.read_text(),
            flange_frame="link8",
            flange_T_ee=fr3.description.flange_T_ee,
            ee_mass=0.0,
            ee_com=np.zeros(3),
            ee_inertia=np.zeros((3, 3)),
        )
    )
    hand = fr3.description
    q = fr3.home_q + np.array([0.2, -0.3, 0.4, 0.3, -0.5, 0.2, 0.7])
    flange = fr3.model.getFrameId("link8")

    def com_height(q: np.ndarray) -> float:
        pin.framesForwardKinematics(bare.model, bare.data, q)
        return float(bare.data.oMf[flange].act(hand.ee_com)[2])

    # the hand's gravity torques: the gradient of its potential energy m g z_com(q)
    eps = 1e-6
    g_hand = [
        hand.ee_mass * 9.81 * (com_height(q + eps * e) - com_height(q - eps * e)) / (2 * eps)
        for e in np.eye(7)
    ]
    np.testing.assert_allclose(fr3.gravity(q) - bare.gravity(q), g_hand, atol=1e-7)
    # its inertia: J^T I J with the flange's body Jacobian and the hand's spatial inertia
    J = pin.computeFrameJacobian(bare.model, bare.data, q, flange, pin.LOCAL)
    I6 = pin.Inertia(hand.ee_mass, hand.ee_com, hand.ee_inertia).matrix()
    np.testing.assert_allclose(fr3.mass_matrix(q) - bare.mass_matrix(q), J.T @ I6 @ J, atol=1e-12)
    assert pin.computeTotalMass(fr3.model) == pytest.approx(pin.computeTotalMass(bare.model) + 0.73)


def test_fr3_gravity_differs_from_the_pandas_by_little(fr3, panda) -> None:
    # other link inertials (franka_description's FR3 vs example-robot-data's Panda), no
    # fingers (30 g): a fraction of a newton metre, far below the 87/12 Nm the joints give
    rng = np.random.default_rng(3)
    worst = 0.0
    for _ in range(20):
        q = _common_q(rng, fr3, panda)
        diff = np.abs(fr3.gravity(q) - panda.gravity(q, 0.08))
        worst = max(worst, float(diff.max()))
    g_home = np.abs(fr3.gravity(fr3.home_q) - panda.gravity(panda.home_q, 0.08))
    assert 0.05 < g_home.max() < 1.0  # 0.27 Nm at joint 4 (22.3 vs 22.0 Nm)
    assert worst < 2.0


def test_ik_on_the_fr3_reaches_a_pose_its_fk_gave(fr3) -> None:
    params = load_motion_config().ik
    rng = np.random.default_rng(11)
    for _ in range(4):
        goal = fr3.fk(rng.uniform(fr3.q_lower + 0.2, fr3.q_upper - 0.2))
        sol = solve_ik(fr3, goal, fr3.home_q, params, rng=rng)
        reached = fr3.fk(sol.q)
        assert np.linalg.norm(reached[:3, 3] - goal[:3, 3]) < 1e-4
        assert rotation_angle(reached[:3, :3].T @ goal[:3, :3]) < 0.01
        assert fr3.within_limits(sol.q)


def test_fr3_collision_checker_sees_a_folded_arm_and_a_free_home(fr3) -> None:
    env, cfg = load_environment(), load_motion_config()
    checker = CollisionChecker(fr3, env, None, cfg.planner.obstacle_padding)
    assert checker.colliding_pair(fr3.home_q) is None
    folded = np.array([0.0, -0.785, 0.0, -3.0, 0.0, 0.6, 0.785])  # the hand at the shoulder
    assert fr3.within_limits(folded)
    assert checker.colliding_pair(folded) == ("link1_0", "hand_0")
    goal = fr3.home_q.copy()
    goal[0] += 0.8
    path, trajectory = plan_motion(
        Planner(checker, cfg.planner), fr3.home_q, goal, cfg.trajectory, seed=1
    )
    np.testing.assert_array_equal(path.waypoints[-1], goal)
    assert np.all(np.abs(trajectory.dq) <= fr3.v_max + 1e-9)


def test_fr3_collision_shapes_are_the_pandas_with_open_fingers(fr3, panda) -> None:
    env = load_environment()
    active = frozenset({"table"})
    a = CollisionChecker(fr3, env, active=active)
    b = CollisionChecker(panda, env, active=active)
    names_a = [g.name for g in a.geom_model.geometryObjects]
    names_b = [g.name.removeprefix("panda_") for g in b.geom_model.geometryObjects]
    assert names_a == names_b

    def pairs(c: CollisionChecker, names: list[str]) -> set[frozenset[str]]:
        return {frozenset((names[p.first], names[p.second])) for p in c.geom_model.collisionPairs}

    assert pairs(a, names_a) == pairs(b, names_b)  # the SRDF's removals carried over
    rng = np.random.default_rng(8)
    q_panda = pin.neutral(panda.model)
    data_a, data_b = fr3.model.createData(), panda.model.createData()
    hits, deviation = 0, 0.0
    for _ in range(200):
        q = _common_q(rng, fr3, panda)
        q_panda[:7], q_panda[7:] = q, 0.04
        pin.updateGeometryPlacements(fr3.model, data_a, a.geom_model, a.geom_data, q)
        pin.updateGeometryPlacements(panda.model, data_b, b.geom_model, b.geom_data, q_panda)
        for ga, gb in zip(a.geom_data.oMg, b.geom_data.oMg, strict=True):
            deviation = max(deviation, float(np.abs(ga.homogeneous - gb.homogeneous).max()))
        hit = a.in_collision(q)
        assert hit == b.in_collision(q, 0.08)
        hits += hit
    assert deviation < 1e-12  # every shape where the Panda's is, the fingers fully open
    assert 10 < hits < 190


def test_controllers_run_on_the_7_dof_model(fr3) -> None:
    cfg = load_motion_config()
    goal = fr3.home_q + 0.1
    checker = CollisionChecker(fr3, load_environment())
    _, trajectory = plan_motion(Planner(checker, cfg.planner), fr3.home_q, goal, cfg.trajectory)
    controller = JointTrajectoryController(fr3, trajectory, cfg.joint_controller)
    observer = MomentumObserver(fr3)
    q = fr3.home_q
    g = fr3.gravity(q)
    state = RobotState(
        t=0.0, q=q, dq=np.zeros(7), tau_measured=g, tau_commanded=g, gripper_width=0.05
    )
    tau = controller.compute(state)
    assert tau.shape == (7,) and np.all(np.isfinite(tau))
    np.testing.assert_allclose(tau, g, atol=1e-6)  # at rest at the start: gravity only
    tau_ext = observer.update(state, g)
    assert tau_ext.shape == (7,) and np.all(np.isfinite(tau_ext))
    # the finger width changes nothing: the hand is rigid
    np.testing.assert_array_equal(fr3.gravity(q, 0.0), fr3.gravity(q, 0.08))


def test_a_description_from_libfranka_state_fields_is_the_franka_hands(fr3) -> None:
    hand = fr3.description
    d = RobotDescription.from_libfranka(
        FR3_URDF.read_text(),
        F_T_EE=hand.flange_T_ee.flatten(order="F"),
        m_ee=0.73,
        F_x_Cee=[-0.01, 0.0, 0.03],
        I_ee=hand.ee_inertia.flatten(order="F"),
    )
    np.testing.assert_array_equal(d.flange_T_ee, hand.flange_T_ee)
    np.testing.assert_array_equal(d.ee_inertia, hand.ee_inertia)
    assert d.flange_T_ee[2, 3] == 0.1034 and d.flange_T_ee[0, 1] > 0  # -45 deg about z


def test_bad_descriptions_are_refused_saying_why() -> None:
    text = FR3_URDF.read_text()
    hand = RobotDescription.franka_hand(text)
    with pytest.raises(DescriptionError, match=r"flange frame 'flange' not found.*'link8'"):
        build_model(RobotDescription.franka_hand(text, flange_frame="flange"))
    with pytest.raises(DescriptionError, match="9 degrees of freedom"):
        build_model(RobotDescription.franka_hand(panda_description().urdf.read_text()))
    with pytest.raises(DescriptionError, match="does not parse"):
        build_model(RobotDescription.franka_hand("<robot name='x'><link"))
    with pytest.raises(DescriptionError, match="rigid transform"):
        RobotDescription(text, "link8", 2 * np.eye(4), 0.73, hand.ee_com, hand.ee_inertia)
    with pytest.raises(DescriptionError, match="positive semidefinite"):
        RobotDescription(text, "link8", np.eye(4), 0.73, hand.ee_com, -np.eye(3))
    with pytest.raises(DescriptionError, match="ee_mass"):
        RobotDescription(text, "link8", np.eye(4), -1.0, hand.ee_com, hand.ee_inertia)
    assert not hand.flange_T_ee.flags.writeable  # a value: its arrays are read only


def test_the_ee_frame_is_the_panda_hand_tcp(fr3) -> None:
    assert fr3.model.frames[fr3.ee_frame].name == EE_FRAME == "panda_hand_tcp"
    assert fr3.model.frames[fr3.ee_frame].parentJoint == 7


def test_the_panda_default_is_unchanged(panda) -> None:
    # computed with control/model.py before robot descriptions existed (and bit-identical to
    # it when this test was written)
    q = panda.home_q + np.array([0.1, -0.2, 0.3, 0.2, -0.1, 0.3, -0.2])
    dq = np.array([0.3, -0.2, 0.1, 0.4, -0.5, 0.2, 0.6])
    assert (panda.model.nq, panda.n_fingers, panda.description) == (9, 2, None)
    before_fk = [
        [0.6454707917252211, 0.35010432952422144, 0.6788183965376982, 0.28363013850620933],
        [0.5581382307234004, -0.8229109212986958, -0.10629831142724641, 0.15241399979059347],
        [0.5213915730375476, 0.4474869540620453, -0.7265715749392517, 0.6851249395923027],
    ]
    before_g = [
        8.8817841970012523e-16, 5.2633176638486461, -7.6884560100461359, 18.565366076199680,
        0.28219526593390271, 2.6826542026147813, -0.014992511510357142,
    ]  # fmt: skip
    before_m_diag = [
        0.5530048116490608, 1.8050964125942905, 1.2489034798627916, 0.9991611757305301,
        0.03516210951933967, 0.05386830282989625, 0.006702901967360946,
    ]  # fmt: skip
    before_c = [
        0.10567602180637703, -0.3526621511160819, -0.17905240628332297, 0.010825510205126676,
        0.004356224458380353, -0.025281085755503252, 0.002006804625685015,
    ]  # fmt: skip
    np.testing.assert_allclose(panda.fk(q, 0.05)[:3], before_fk, rtol=0, atol=1e-12)
    np.testing.assert_allclose(panda.gravity(q, 0.05), before_g, rtol=0, atol=1e-12)
    M = panda.mass_matrix(q, 0.05)
    np.testing.assert_allclose(np.diag(M), before_m_diag, rtol=0, atol=1e-12)
    assert M[0, 3] == pytest.approx(0.22936992020706745, abs=1e-12)
    np.testing.assert_allclose(panda.coriolis(q, dq, 0.05), before_c, rtol=0, atol=1e-12)
    assert pin.computeTotalMass(panda.model) == pytest.approx(16.822132, abs=1e-12)
