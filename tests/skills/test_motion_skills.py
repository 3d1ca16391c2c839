"""Free-space motion skills on fakes: MoveToTaskPose (eq. (1), height along the board normal,
the offset port, unknown tasks, goals out of reach) and MoveLinear (lines along board or tool
axes). The fake arm follows the joint trajectory perfectly, or is put at the line's end."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from py_trees.blackboard import Blackboard
from py_trees.common import Status

from control.cartesian import CartesianLineController
from control.ik import solve_ik
from control.joint_controller import JointTrajectoryController
from control.transforms import make_T, rot_x, rot_z, rotation_angle
from skills.context import SkillConfigs
from skills.motion import MoveArc, MoveLinear, MoveToTaskPose, MoveToTaskPoseParams
from skills.task_poses import base_T_task

from .fakes import follow_joint_trajectory, make_cell, tick

#: base_T_board: where the board lies, yawed 20 deg, its top face 4 cm above the table
BOARD = make_T(rot_z(np.radians(20.0)), [0.50, 0.05, 0.04])
#: a board tilted about its own x as well, so that its axes differ from the base's and tool's
TILTED_BOARD = make_T(rot_z(np.radians(20.0)) @ rot_x(np.radians(8.0)), [0.50, 0.05, 0.04])


def _expected(configs, board, task: str, height: float, offset=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Eq. (1) with the task pose raised ``height`` along the board's normal, then shifted
    by ``offset`` in the task frame."""
    T = base_T_task(board, configs.task_poses.tb_T(task))
    T[:3, 3] += height * board[:3, 2]
    T[:3, 3] += T[:3, :3] @ np.asarray(offset, dtype=float)
    return T


def _to_task(cell, board=BOARD, offset=None, **params) -> MoveToTaskPose:
    node = MoveToTaskPose("to_task", cell.ctx, **params)
    node.setup_ports({"board_pose": "/board_pose", "offset": "/offset"})
    if board is not None:
        Blackboard.set("/board_pose", np.array(board))
    if offset is not None:
        Blackboard.set("/offset", np.array(offset, dtype=float))
    return node


def _assert_pose_near(T: np.ndarray, goal: np.ndarray, mm: float = 1.0, deg: float = 0.5) -> None:
    assert np.linalg.norm(T[:3, 3] - goal[:3, 3]) < mm * 1e-3
    assert np.degrees(rotation_angle(T[:3, :3].T @ goal[:3, :3])) < deg


def _jtc(cell) -> JointTrajectoryController:
    (jtc,) = cell.observer.controllers
    assert isinstance(jtc, JointTrajectoryController)
    return jtc


@pytest.mark.parametrize("planned", [False, True])
def test_move_to_task_pose_ends_at_the_task_pose_raised_along_the_board_normal(
    model, configs, planned: bool
) -> None:
    cell = make_cell(model, configs)
    q_start = cell.robot.q.copy()
    node = _to_task(cell, task="button_blue", height=0.06, planned=planned)
    node.tick_once()
    jtc = _jtc(cell)
    goal = _expected(configs, BOARD, "button_blue", 0.06)
    np.testing.assert_allclose(node.goal_pose, goal, atol=1e-9)
    np.testing.assert_allclose(jtc.trajectory.q[0], q_start, atol=1e-9)
    _assert_pose_near(model.fk(jtc.trajectory.q[-1]), goal)
    if planned:  # the played trajectory is clear of the board and the table
        checker = cell.ctx.planner(BOARD).checker
        assert not any(checker.in_collision(q, 0.08) for q in jtc.trajectory.q[::20])

    cell.robot.motion = follow_joint_trajectory
    assert tick(node, cell.robot, max_ticks=600) == Status.SUCCESS
    _assert_pose_near(model.fk(cell.robot.q), goal)
    rec = cell.ctx.records["to_task"]
    assert rec.status == "SUCCESS" and rec.attempts == 1
    # it took at least the trajectory's duration of robot time
    assert rec.t_end - rec.t_start >= jtc.trajectory.duration


def test_the_offset_port_shifts_the_goal_by_that_task_frame_offset(model, configs) -> None:
    plain = make_cell(model, configs)
    node = _to_task(plain, task="plug_target", height=0.03, planned=False)
    node.tick_once()
    nominal = node.goal_pose

    Blackboard.clear()
    shifted = make_cell(model, configs)
    offset = [0.004, -0.003, 0.002]
    node = _to_task(shifted, offset=offset, task="plug_target", height=0.03, planned=False)
    node.tick_once()
    R_task = nominal[:3, :3]
    np.testing.assert_allclose(node.goal_pose[:3, 3] - nominal[:3, 3], R_task @ offset, atol=1e-12)
    np.testing.assert_allclose(node.goal_pose[:3, :3], R_task, atol=1e-12)
    _assert_pose_near(model.fk(_jtc(shifted).trajectory.q[-1]), nominal @ make_T(np.eye(3), offset))


def test_the_offset_port_adds_to_the_fixed_shift(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _to_task(
        cell,
        offset=[0.002, 0.0, 0.0],
        task="key",
        height=0.05,
        shift=(0.0, 0.003, 0.0),
        planned=False,
    )
    node.tick_once()
    goal = _expected(configs, BOARD, "key", 0.05, offset=(0.002, 0.003, 0.0))
    np.testing.assert_allclose(node.goal_pose, goal, atol=1e-12)
    _assert_pose_near(model.fk(_jtc(cell).trajectory.q[-1]), goal)


def test_an_unknown_task_fails_the_precondition_listing_the_known_tasks(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _to_task(cell, task="button_green", planned=False)
    assert tick(node, cell.robot, max_ticks=5) == Status.FAILURE
    message = cell.ctx.records["to_task"].message
    assert message.startswith("precondition: unknown task pose 'button_green'; known: [")
    for known in configs.task_poses.tasks:
        assert f"'{known}'" in message
    assert cell.observer.controllers == []


def test_check_refuses_an_unknown_task_when_the_tree_loads() -> None:
    shipped = SkillConfigs.load()
    assert MoveToTaskPose.check(MoveToTaskPoseParams(task="button_blue"), shipped) is None
    problem = MoveToTaskPose.check(MoveToTaskPoseParams(task="button_green"), shipped)
    assert problem is not None
    key, text = problem
    assert key == "task"
    assert text.startswith("unknown task pose 'button_green' in task_poses.yaml; known: [")
    assert all(f"'{known}'" in text for known in shipped.task_poses.tasks)


def test_a_goal_out_of_reach_fails_with_no_reachable_goal(model, configs) -> None:
    cell = make_cell(model, configs)
    far_board = make_T(np.eye(3), [1.6, 0.0, 0.04])
    node = _to_task(cell, board=far_board, task="button_blue", height=0.06, planned=False)
    assert tick(node, cell.robot, max_ticks=5) == Status.FAILURE
    message = cell.ctx.records["to_task"].message
    assert message.startswith("no reachable goal: no joint configuration reaches the goal")
    assert cell.observer.controllers == []


@pytest.mark.parametrize(("approach", "reached"), [(0.048, True), (0.45, False)])
def test_an_approach_out_of_reach_refuses_the_goal(model, configs, approach, reached) -> None:
    """The button's 5 cm above, its line down to 2 mm above the cap reachable from there; a
    line 45 cm down (through the table) is not, within 0.5 rad of the goal configuration."""
    cell = make_cell(model, configs)
    node = _to_task(cell, task="button_red", height=0.05, planned=False, approach=approach)
    status = tick(node, cell.robot, max_ticks=3)
    if reached:
        assert status == Status.RUNNING
        _assert_pose_near(model.fk(_jtc(cell).trajectory.q[-1]), node.goal_pose, mm=0.05)
    else:
        assert status == Status.FAILURE
        assert cell.ctx.records["to_task"].message.startswith("no reachable goal: the ")
        assert cell.observer.controllers == []


def test_the_wrist_room_is_searched_for_not_only_checked(model, configs) -> None:
    """A room that the IK's nearest solution lacks (its joint 7 0.3 rad too low for it): the
    IK searches on (seeds, the closed form's q7 samples) for one that has it, where the room
    used to be checked only after it and the goal refused."""
    plain = make_cell(model, configs)
    node = _to_task(plain, task="key", height=0.06, planned=False)
    node.tick_once()
    q7 = _jtc(plain).trajectory.q[-1][6]
    lo7 = model.q_lower[6] + 0.05
    room = lo7 - (q7 + 0.3)  # rad, negative: towards the lower limit
    Blackboard.clear()
    cell = make_cell(model, configs)
    node = _to_task(
        cell, task="key", height=0.06, planned=False, wrist_room_deg=float(np.degrees(room))
    )
    assert tick(node, cell.robot, max_ticks=3) == Status.RUNNING
    q_goal = _jtc(cell).trajectory.q[-1]
    assert q_goal[6] + room >= lo7 - 1e-9
    _assert_pose_near(model.fk(q_goal), node.goal_pose, mm=0.05)
    # more room than joint 7 has (5.8 rad): refused, saying what was asked
    Blackboard.clear()
    cell = make_cell(model, configs)
    node = _to_task(cell, task="key", height=0.06, planned=False, wrist_room_deg=-290.0)
    assert tick(node, cell.robot, max_ticks=3) == Status.FAILURE
    assert "each needs -290 deg of joint 7's travel" in cell.ctx.records["to_task"].message


def test_move_to_task_pose_without_a_board_pose_fails_naming_the_port(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _to_task(cell, board=None, task="button_blue", planned=False)
    assert tick(node, cell.robot, max_ticks=5) == Status.FAILURE
    assert cell.ctx.records["to_task"].message.startswith("input port 'board_pose' has no data")


# -- MoveLinear -------------------------------------------------------------------------------


def _line(cell, board=TILTED_BOARD, **params) -> MoveLinear:
    node = MoveLinear("line", cell.ctx, **params)
    node.setup_ports({"board_pose": "/board_pose"})
    if board is not None:
        Blackboard.set("/board_pose", np.array(board))
    return node


def _line_controller(cell) -> CartesianLineController:
    (c,) = cell.observer.controllers
    assert isinstance(c, CartesianLineController)
    return c


@pytest.mark.parametrize(("axis", "distance"), [("x", 0.03), ("z", -0.04)])
def test_move_linear_goes_distance_along_the_board_axis(model, configs, axis, distance) -> None:
    cell = make_cell(model, configs)
    start = model.fk(cell.robot.q)
    node = _line(cell, axis=axis, frame="board", distance=distance)
    node.tick_once()
    goal = start.copy()
    goal[:3, 3] += distance * TILTED_BOARD[:3, "xyz".index(axis)]
    c = _line_controller(cell)
    np.testing.assert_allclose(c.goal, goal, atol=1e-12)
    np.testing.assert_allclose(node.goal_pose, goal, atol=1e-12)

    # the impedance pulled the hand to the line's end: put the arm there, at rest
    cell.robot.arrive(solve_ik(model, goal, cell.robot.q, configs.motion.ik).q)
    assert tick(node, cell.robot, max_ticks=500) == Status.SUCCESS
    assert cell.ctx.records["line"].t_end - cell.ctx.records["line"].t_start >= c.duration


def test_an_acceleration_shortens_the_lines_ramps(model, configs) -> None:
    """6 cm at 0.25 m/s: 0.60 s ramping in 0.25 s as before, 0.47 s at 2 m/s^2."""
    durations = []
    for acceleration in (None, 2.0):
        cell = make_cell(model, configs)
        node = _line(cell, axis="z", distance=0.06, speed=0.25, acceleration=acceleration)
        tick(node, cell.robot, max_ticks=2)
        durations.append(_line_controller(cell).duration)
    assert durations[0] == pytest.approx(0.60, abs=0.01)
    assert durations[1] == pytest.approx(0.465, abs=0.01)


@pytest.mark.parametrize("settle", [True, False])
def test_a_line_without_settle_arrives_with_the_arm_still_moving(model, configs, settle) -> None:
    cell = make_cell(model, configs)
    goal = model.fk(cell.robot.q)
    goal[:3, 3] += 0.03 * TILTED_BOARD[:3, 2]
    node = _line(cell, axis="z", distance=0.03, settle=settle)
    node.tick_once()
    q_goal = solve_ik(model, goal, cell.robot.q, configs.motion.ik).q

    def at_the_end_turning_the_wrist(robot) -> None:  # on the line's end, joint 7 still turning
        robot.q = q_goal.copy()
        robot.dq = np.array([0.0] * 6 + [0.08])

    cell.robot.motion = at_the_end_turning_the_wrist
    status = tick(node, cell.robot, max_ticks=100)  # 1 s: the line's profile has run
    assert status == (Status.RUNNING if settle else Status.SUCCESS)


@pytest.mark.parametrize("settle", [True, False])
def test_a_task_pose_motion_without_settle_ends_once_played_and_within_the_goal(
    model, configs, settle
) -> None:
    """The trajectory played, the hand 0.6 mm short of its end and joint 7 still turning (its
    friction lag): with settle the motion waits for the arm; without, the hand is within the
    goal's 1 mm and 0.5 deg, and a line from the set point takes it the rest of the way."""
    cell = make_cell(model, configs)
    node = _to_task(cell, task="key", height=0.06, planned=False, settle=settle)
    node.tick_once()
    jtc = _jtc(cell)
    goal_q = jtc.trajectory.q[-1]
    T_end = model.fk(goal_q)
    short = T_end.copy()
    short[:3, 3] -= 0.0006 * BOARD[:3, 2]
    q_short = solve_ik(model, short, goal_q, configs.motion.ik).q

    def lagging(robot) -> None:
        if jtc.t >= jtc.trajectory.duration:
            robot.q, robot.dq = q_short.copy(), np.array([0.0] * 6 + [0.05])
        else:
            follow_joint_trajectory(robot)

    cell.robot.motion = lagging
    ticks = int(jtc.trajectory.duration / 0.01) + 20
    assert tick(node, cell.robot, max_ticks=ticks) == (Status.RUNNING if settle else Status.SUCCESS)

    # the line from the set point: its distance measured from the trajectory's end, not the hand
    line = _line(cell, board=BOARD, axis="z", distance=-0.06, start="set_point")
    line.tick_once()
    expected = T_end.copy()
    expected[:3, 3] -= 0.06 * BOARD[:3, 2]
    np.testing.assert_allclose(line.goal_pose, expected, atol=1e-12)
    from_hand = MoveLinear("from the hand", cell.ctx, axis="z", distance=-0.06)
    from_hand.setup_ports({"board_pose": "/board_pose"})
    from_hand.tick_once()
    assert np.linalg.norm(from_hand.goal_pose[:3, 3] - expected[:3, 3]) > 0.0005


def test_a_held_up_motion_fails_a_second_after_its_trajectory_instead_of_pushing_on(
    model, configs
) -> None:
    """The arm never moves (something holds it): the motion ends cartesian.hold_wait_s after
    its trajectory has played, and the postcondition says how far the hand is from the goal."""
    cell = make_cell(model, configs)
    node = _to_task(cell, task="key", height=0.06, planned=False)
    node.tick_once()
    duration = _jtc(cell).trajectory.duration
    assert tick(node, cell.robot, max_ticks=3000) == Status.FAILURE
    rec = cell.ctx.records["to_task"]
    assert "postcondition: hand" in rec.message and "from the goal" in rec.message
    waited = rec.t_end - rec.t_start - duration
    assert (
        configs.motion.cartesian.hold_wait_s <= waited < configs.motion.cartesian.hold_wait_s + 0.05
    )


def test_a_line_from_the_set_point_with_none_held_starts_from_the_hand(model, configs) -> None:
    cell = make_cell(model, configs)
    start = model.fk(cell.robot.q)
    node = _line(cell, axis="z", distance=0.03, start="set_point")  # the brakes hold the arm
    node.tick_once()
    np.testing.assert_allclose(node.goal_pose[:3, 3], start[:3, 3] + 0.03 * TILTED_BOARD[:3, 2])
    assert any("no set point held" in text for text in cell.observer.texts)


def test_move_linear_in_the_tool_frame_follows_the_hand_axis(model, configs) -> None:
    cell = make_cell(model, configs)
    start = model.fk(cell.robot.q)
    node = _line(cell, board=None, axis="z", frame="tool", distance=-0.05)
    node.tick_once()
    np.testing.assert_allclose(
        _line_controller(cell).goal[:3, 3], start[:3, 3] - 0.05 * start[:3, 2], atol=1e-12
    )


def test_move_linear_in_the_board_frame_without_a_board_pose_fails_clearly(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _line(cell, board=None, axis="z", frame="board", distance=0.02)
    assert tick(node, cell.robot, max_ticks=5) == Status.FAILURE
    assert cell.ctx.records["line"].message == "frame 'board' needs the board_pose port"
    assert cell.observer.controllers == []


def test_a_blocked_line_fails_its_postcondition_with_the_distance_short(model, configs) -> None:
    cell = make_cell(model, configs)
    node = _line(cell, axis="z", frame="board", distance=0.03)
    # the fake arm never moves: the line's time runs out with the hand where it started
    assert tick(node, cell.robot, max_ticks=900) == Status.FAILURE
    assert cell.ctx.records["line"].message == (
        "postcondition: hand stopped 30.0 mm short of the line's end (blocked?)"
    )


# -- MoveArc ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("holding", "grasped", "status"),
    [
        (True, True, Status.SUCCESS),
        (True, False, Status.FAILURE),  # the tab slipped out: the lid stayed behind
        (False, False, Status.SUCCESS),  # an arc that carries nothing does not ask
    ],
)
def test_an_arc_that_carries_a_grasp_fails_where_the_grasp_was_lost(
    model, configs, holding, grasped, status
) -> None:
    cell = make_cell(model, configs)
    hand = model.fk(cell.robot.q)
    pivot = np.linalg.inv(BOARD) @ np.append(hand[:3, 3] + [0.0, 0.05, 0.0], 1.0)
    node = MoveArc(
        "arc", cell.ctx, pivot=tuple(pivot[:3]), axis=(1.0, 0.0, 0.0), angle_deg=30.0,
        turn_hand=False, holding=holding,
    )  # fmt: skip
    node.setup_ports({"board_pose": "/board_pose"})
    Blackboard.set("/board_pose", np.array(BOARD))
    cell.gripper.grasp(0.02, 10.0, 0.002)
    tick(node, cell.robot, max_ticks=2)  # the controller's first cycle places the arc
    # the arc's end: the hand turned 30 deg about the board's x through the pivot
    centre, R1 = hand[:3, 3] + [0.0, 0.05, 0.0], pin.exp3(BOARD[:3, 0] * np.radians(30.0))
    goal = hand.copy()
    goal[:3, 3] = centre + R1 @ (hand[:3, 3] - centre)
    (c,) = cell.observer.controllers
    np.testing.assert_allclose(c.goal, goal, atol=1e-9)
    cell.robot.arrive(solve_ik(model, goal, cell.robot.q, configs.motion.ik).q)
    cell.gripper.is_grasped = grasped
    cell.gripper.finger_width = 0.02 if grasped else 0.0
    result = tick(node, cell.robot, max_ticks=1000)
    assert result == status, cell.ctx.records["arc"].message
    if status == Status.FAILURE:
        assert cell.ctx.records["arc"].message == (
            "postcondition: the grasp was lost on the way: the fingers at 0.0 mm hold nothing"
        )
