"""The simulated world: the `Robot`, `Gripper` and `Camera` interfaces, the judge, the truth.

``World(seed)`` draws the board pose from the placement region (raised by ``board_shim``, if any),
builds and compiles the scene, puts the arm at its home pose with the fingers open, and lets the
objects settle in their holders; then ``t = 0``. The controller callback runs at 1 kHz inside
``robot.step(dt)``. Skills get ``world.robot``, ``world.gripper`` and ``world.camera`` only;
``world.truth`` and ``world.judge`` are for tests, benchmarks and reports.

``World(seed, robot_errors=...)`` makes the arm a real one's (sim.robot_errors): noisy, offset
torque sensors, a lag between the commanded and the applied torque, friction and masses the
controller's model does not know, encoder offsets and a cycle of latency. They change what the
controller is told and what the arm does; ``world.data``, ``ee_pose()`` and ``truth`` stay true.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from configs.errors import InputError, RgcError
from control.interfaces import Controller, RobotState
from control.transforms import make_T, rot_x, rot_y
from sim.camera import SimCamera
from sim.gripper import GripperMemory, SimGripper
from sim.judge import Judge, JudgeMemory
from sim.panda import PandaNames, perturb_dynamics
from sim.physics import TIMESTEP
from sim.robot_cycle import command, sense
from sim.robot_errors import RobotErrors
from sim.scene import (
    SceneExtras,
    WorldConfig,
    build_scene_spec,
    load_world_config,
    sample_board_pose,
)
from sim.taskboard import TaskBoardSensors
from sim.truth import Truth

_STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
#: the board's firmware samples its switches every this many 1 ms cycles (200 Hz)
JUDGE_EVERY = 5
#: spawn key of the measured torques' noise stream; ``World.rng`` (the camera's noise) is apart
_TAU_NOISE_STREAM = 0x7A0
#: cycles of torque noise drawn at once (SimRobot._draw_noise)
NOISE_BLOCK = 1000


class RobotFault(RgcError):
    """The robot refused a command (like libfranka's reflexes): non-finite torques."""


class SimulationUnstable(RgcError):
    """The physics diverged (MuJoCo's bad position, velocity or acceleration warning) and
    MuJoCo reset the world to its initial state: the run cannot go on from there (nothing it
    did would still stand)."""


_DIVERGED = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
)


def _instability(model: mujoco.MjModel, data: mujoco.MjData, t: float) -> str:
    """What diverged, for the one-line error: the joint of MuJoCo's divergence warning."""
    joint, where = -1, ""
    for warning in _DIVERGED:
        if data.warning[warning].number > 0:
            index = int(data.warning[warning].lastinfo)  # a qpos address for BADQPOS, else a dof
            if warning == mujoco.mjtWarning.mjWARN_BADQPOS:
                joint = int(np.searchsorted(model.jnt_qposadr, index, side="right")) - 1
            elif 0 <= index < model.nv:
                joint = int(model.dof_jntid[index])
            break
    if 0 <= joint < model.njnt:
        name = model.joint(joint).name or f"joint {joint}"
        where = f" at {name} (body {model.body(int(model.jnt_bodyid[joint])).name})"
    return (
        f"the simulation went unstable{where} at t = {t:.3f} s: MuJoCo reset the world to its "
        "initial state, so the run stops here"
    )


@dataclass(frozen=True)
class RobotMemory:
    """What SimRobot carries from one cycle to the next, besides the physics.

    Attributes:
        tau_commanded: the last commanded torques after clipping, Nm.
        tau_applied: the actuator lag's output, the torques the joints get, Nm.
        tau_noise: this cycle's noise on the measured torques, Nm.
        noise_rng: the state of the torque noise's generator.
        noise_block: the noise drawn ahead (cycles x 7, Nm), and ``noise_next``, the row of
            the next cycle's.
        previous: the last cycle's state (what a controller with latency sees), or None.
        cycles: 1 ms cycles run since the World was built.
    """

    tau_commanded: NDArray[np.float64]
    tau_applied: NDArray[np.float64]
    tau_noise: NDArray[np.float64]
    noise_rng: dict[str, Any]
    noise_block: NDArray[np.float64]
    noise_next: int
    previous: RobotState | None
    cycles: int


@dataclass(frozen=True)
class WorldSnapshot:
    """Everything needed to put a World back exactly where it was."""

    physics: NDArray[np.float64]
    gripper: GripperMemory
    judge: JudgeMemory
    rng_state: dict[str, Any]
    robot: RobotMemory


class SimRobot:
    """The `Robot` interface over MuJoCo (see control.interfaces), with the World's errors.

    Each 1 ms cycle: the controller computes from this cycle's state (or, with
    ``latency_cycles = 1``, the previous cycle's); the command is clipped to Franka's limits,
    goes through the actuator lag to the joints (``d.ctrl``), and the physics steps. The state
    reports ``q`` plus the encoder offsets and, as ``tau_measured``, the torque the joints got
    (``qfrc_actuator``) plus the sensor offsets and this cycle's noise.
    """

    def __init__(self, world: World) -> None:
        self._w = world
        m, names = world.model, PandaNames()
        self._qadr = np.array([m.joint(j).qposadr[0] for j in names.arm_joints], dtype=np.int64)
        self._vadr = np.array([m.joint(j).dofadr[0] for j in names.arm_joints], dtype=np.int64)
        self._act = np.array([m.actuator(a).id for a in names.arm_actuators])
        self._finger_act = m.actuator(names.finger_actuator).id
        # Views of the physics arrays (an MjData keeps its buffers for its life; the World's
        # data is never replaced): a MuJoCo array's attribute costs a microsecond, every cycle.
        # The state is read from them by sim.robot_cycle.sense; the command goes in by a slice
        # where the actuators are contiguous (fancy indexing costs a microsecond more).
        d = world.data
        self._qpos, self._qvel, self._qfrc, self._ctrl = d.qpos, d.qvel, d.qfrc_actuator, d.ctrl
        self._ai = _index(self._act)
        self._finger_q = tuple(int(a) for a in world._finger_qadr)
        self._limit = np.asarray(world.config.robot.arm.torque_limit, dtype=float)
        self._brake_torque = world.config.robot.arm.brake_torque
        self.controller: Controller | None = None
        self.tau_commanded = np.zeros(7)
        self._zero = np.zeros(7)
        self._cycles = 0
        # The errors, each None (or False) when it is nil, so that the nominal cycle does
        # exactly what it did before errors existed.
        e = world.robot_errors
        self._q_offset = np.array(e.joint_offset_rad) if any(e.joint_offset_rad) else None
        self._tau_offset = np.array(e.tau_offset_nm) if any(e.tau_offset_nm) else None
        self._tau_rms = np.array(e.tau_noise_nm) if any(e.tau_noise_nm) else None
        self._q_offset_or_zero = np.zeros(7) if self._q_offset is None else self._q_offset
        self._tau_offset_or_zero = np.zeros(7) if self._tau_offset is None else self._tau_offset
        self._noise_rng = np.random.default_rng(
            np.random.SeedSequence(world.seed, spawn_key=(_TAU_NOISE_STREAM,))
        )
        self._tau_noise = np.zeros(7)
        self._noise_block = np.zeros((0, 7))
        self._noise_next = 0
        self._lag_decay = math.exp(-TIMESTEP / e.actuator_lag_s) if e.actuator_lag_s else None
        self._tau_applied = np.zeros(7)
        self._coulomb = np.array(e.coulomb_friction)
        self._latency = e.latency_cycles == 1
        self._previous: RobotState | None = None
        self._draw_noise()
        self._engage_brakes(True)

    # -- the Robot protocol ------------------------------------------------------------------
    def state(self) -> RobotState:
        q, dq, tau = sense(
            self._qpos, self._qvel, self._qfrc, self._qadr, self._vadr,
            self._q_offset_or_zero, self._tau_offset_or_zero,
            self._zero if self._tau_rms is None else self._tau_noise,
        )  # fmt: skip
        a, b = self._finger_q
        qpos = self._qpos
        return RobotState(
            t=float(self._w.data.time),
            q=q,
            dq=dq,
            tau_measured=tau,
            tau_commanded=self.tau_commanded.copy(),
            gripper_width=float(qpos[a] + qpos[b]),  # as World._finger_width
        )

    def set_controller(self, controller: Controller | None) -> None:
        self.controller = controller
        self._engage_brakes(controller is None)

    def _engage_brakes(self, engaged: bool) -> None:
        # The brakes are friction on the joints (a constraint, hence implicit and stable), not
        # the motors, so they are not bound by the torque limits. Released, the joints keep
        # their own Coulomb friction (sim.robot_errors; none by default).
        self._w.model.dof_frictionloss[self._vadr] = (
            self._brake_torque if engaged else self._coulomb
        )

    @property
    def brakes_engaged(self) -> bool:
        return self.controller is None

    def step(self, dt: float) -> None:
        n = round(dt / TIMESTEP)
        if n < 1 or abs(n * TIMESTEP - dt) > 1e-9:
            raise InputError(f"step dt must be a positive multiple of {TIMESTEP} s, got {dt}")
        for _ in range(n):
            self._cycle()

    # -- one 1 ms cycle ----------------------------------------------------------------------
    def _cycle(self) -> None:
        w, d = self._w, self._w.data
        if self.controller is not None or self._latency:
            seen = self.state()
            if self._latency:  # hand on the last cycle's state, keep this one for the next
                seen, self._previous = (seen if self._previous is None else self._previous), seen
        if self.controller is not None:
            tau = np.asarray(self.controller.compute(seen), dtype=float)
        else:
            tau = self._zero
        lagged, finite = self._lag_decay is not None, False
        if tau.shape == (7,):
            tau, applied, finite = command(
                tau, self._limit, self._tau_applied, self._lag_decay or 0.0, lagged
            )
        if tau.shape != (7,) or not finite:
            self.set_controller(None)
            raise RobotFault(f"controller commanded invalid torques {tau!r}; brakes engaged")
        self.tau_commanded = tau
        if lagged:
            self._tau_applied = applied
        ctrl = self._ctrl
        ctrl[self._ai] = applied
        ctrl[self._finger_act] = w.gripper.update(TIMESTEP)
        t = d.time
        mujoco.mj_step(w.model, d)
        if d.time < t:  # a bad acceleration made MuJoCo reset the world (its clock to 0)
            self.set_controller(None)
            raise SimulationUnstable(_instability(w.model, d, t))
        self._cycles += 1
        self._draw_noise()
        if w.sensors is not None and self._cycles % JUDGE_EVERY == 0:
            w.judge.update(float(d.time), w.sensors.read(d))

    def _draw_noise(self) -> None:
        """This cycle's torque noise: the next row of a block drawn ``NOISE_BLOCK`` cycles at a
        time (a Generator fills a block element by element: the same numbers, and the same
        generator state after it, as a draw of 7 each cycle; at a quarter of the cost: 0.9 us
        a cycle against 3.8)."""
        if self._tau_rms is not None:
            i = self._noise_next
            if i == len(self._noise_block):
                block = self._noise_rng.standard_normal((NOISE_BLOCK, 7))
                self._noise_block, i = block * self._tau_rms, 0
            self._tau_noise = self._noise_block[i]
            self._noise_next = i + 1

    def _clock_restarts(self, t_old: float) -> None:
        """The World's clock goes back from ``t_old`` to 0 (after settling): so does the
        remembered state's, which stays one cycle before the clock."""
        if self._previous is not None:
            self._previous = replace(self._previous, t=self._previous.t - t_old)

    # -- memory for snapshots ----------------------------------------------------------------
    def memory(self) -> RobotMemory:
        """A copy of what the robot carries between cycles."""
        return RobotMemory(
            tau_commanded=self.tau_commanded.copy(),
            tau_applied=self._tau_applied.copy(),
            tau_noise=self._tau_noise.copy(),
            noise_rng=self._noise_rng.bit_generator.state,
            noise_block=self._noise_block.copy(),
            noise_next=self._noise_next,
            previous=_copy_state(self._previous),
            cycles=self._cycles,
        )

    def set_memory(self, mem: RobotMemory) -> None:
        """Put back what ``memory()`` returned (the controller is left as it is)."""
        self.tau_commanded = mem.tau_commanded.copy()
        self._tau_applied = mem.tau_applied.copy()
        self._tau_noise = mem.tau_noise.copy()
        self._noise_rng.bit_generator.state = mem.noise_rng
        self._noise_block = mem.noise_block.copy()
        self._noise_next = mem.noise_next
        self._previous = _copy_state(mem.previous)
        self._cycles = mem.cycles


def _index(addresses: NDArray[np.int_]) -> slice | NDArray[np.int_]:
    """``addresses`` as a slice where they are contiguous and increasing (a view, no copy)."""
    first, n = int(addresses[0]), len(addresses)
    if np.array_equal(addresses, np.arange(first, first + n)):
        return slice(first, first + n)
    return addresses


def _copy_state(s: RobotState | None) -> RobotState | None:
    if s is None:
        return None
    return RobotState(
        t=s.t,
        q=s.q.copy(),
        dq=s.dq.copy(),
        tau_measured=s.tau_measured.copy(),
        tau_commanded=s.tau_commanded.copy(),
        gripper_width=s.gripper_width,
    )


class World:
    """A seeded simulated cell: Panda, wrist camera, task board, judge.

    Args:
        seed: draws the board pose and seeds all sensor noise.
        config: defaults to the shipped configs/.
        base_T_board: place the board here instead of drawing its pose.
        with_board: ``False`` builds the robot and table alone (no board, no judge input).
        extras: adds test fixtures to the scene spec before it is compiled.
        board_shim: raises the board pose that the World draws by this much (m, >= 0): the
            board on a shim, with the seed's own x, y and yaw. Only with a drawn pose (not with
            ``base_T_board``). A shimmed world's sensor noise is that of a world handed its
            board pose: drawing the shimmed pose does not advance ``rng``.
        board_tilt_deg: the board rests tilted by these angles about its own x and y axes
            (deg): turned about the centre of its bottom face and raised so that its lowest
            corner stands on the table (a table that is not level, a crumb under the board).
            Like ``board_shim``, only with a drawn pose, and it leaves ``rng`` untouched.
        robot_errors: the simulated arm's errors (sim.robot_errors); ``None`` (or
            ``RobotErrors()``) for none, which leaves the World bit-identical to one built
            without. The torque noise comes from its own stream of ``seed``, so the camera's
            noise (``rng``) is the same with or without it.

    Raises:
        InputError: ``board_shim`` negative or not finite, or given with ``base_T_board``;
            ``robot_errors`` not a RobotErrors.
    """

    def __init__(
        self,
        seed: int = 0,
        config: WorldConfig | None = None,
        base_T_board: NDArray[np.float64] | None = None,
        *,
        with_board: bool = True,
        extras: SceneExtras | None = None,
        board_shim: float = 0.0,
        board_tilt_deg: tuple[float, float] = (0.0, 0.0),
        robot_errors: RobotErrors | None = None,
    ) -> None:
        if robot_errors is not None and not isinstance(robot_errors, RobotErrors):
            raise InputError(f"robot_errors must be a RobotErrors, got {type(robot_errors)}")
        if not (math.isfinite(board_shim) and board_shim >= 0.0):
            raise InputError(f"board_shim must be a finite height >= 0 m, got {board_shim}")
        if not all(math.isfinite(a) and abs(a) <= 10.0 for a in board_tilt_deg):
            raise InputError(f"board_tilt_deg: two angles within 10 deg, got {board_tilt_deg}")
        tilted = any(a != 0.0 for a in board_tilt_deg)
        if (board_shim != 0.0 or tilted) and base_T_board is not None:
            raise InputError(
                "board_shim and board_tilt_deg change the drawn board pose: not with base_T_board"
            )
        self.seed = seed
        self.robot_errors = robot_errors if robot_errors is not None else RobotErrors()
        self.config = config or load_world_config()
        self.rng = np.random.default_rng(seed)
        if base_T_board is None:
            base_T_board = self._draw_board_pose(board_shim, board_tilt_deg)
        self.base_T_board = np.array(base_T_board, dtype=float)
        self.has_board = with_board
        self.spec = build_scene_spec(self.config, self.base_T_board if with_board else None, extras)
        if self.robot_errors.changes_dynamics:
            perturb_dynamics(self.spec, self.robot_errors)
        self.model = self.spec.compile()
        self.data = mujoco.MjData(self.model)
        self._names = PandaNames()
        self._finger_qadr = [self.model.joint(j).qposadr[0] for j in self._names.finger_joints]
        self._finger_vadr = [self.model.joint(j).dofadr[0] for j in self._names.finger_joints]
        self._ee_body = self.model.body(self._names.ee_body).id
        self._fk_data: mujoco.MjData | None = None
        self._put_robot_home()
        self.sensors = TaskBoardSensors(self.model, self.config.board) if with_board else None
        self.judge = Judge()
        self.gripper = SimGripper(self.config.robot.hand, self._finger_width)
        self.robot = SimRobot(self)
        self.camera = SimCamera(
            self.model,
            self.data,
            self.config.camera,
            self.rng,
            self.reported_ee_pose,
            lambda: self.data.time,
        )
        self.truth = Truth(self)
        self._settle(self.config.cell.settle_time)
        self._initial = self.snapshot()

    def _draw_board_pose(self, shim: float, tilt_deg: tuple[float, float]) -> NDArray[np.float64]:
        """``base_T_board`` from the placement region, raised by ``shim`` (m) and tilted.

        Unperturbed, the pose is the first draw of ``rng``. A shimmed or tilted board takes the
        same x, y and yaw from a fresh generator of the seed and leaves ``rng`` untouched, as
        when the pose was handed in as ``base_T_board``: so every seed's world sees exactly the
        sensor noise it saw before ``board_shim`` existed.
        """
        housing = self.config.board.housing.size
        perturbed = shim != 0.0 or any(a != 0.0 for a in tilt_deg)
        rng = self.rng if not perturbed else np.random.default_rng(self.seed)
        base_T_board = sample_board_pose(rng, self.config.cell.placement, housing[2])
        base_T_board[2, 3] += shim
        if any(a != 0.0 for a in tilt_deg):
            R = rot_y(math.radians(tilt_deg[1])) @ rot_x(math.radians(tilt_deg[0]))
            bottom = np.array([0.0, 0.0, -housing[2]])  # the bottom face's centre, board frame
            tilt = make_T(R, bottom - R @ bottom)
            corners = [
                R @ np.array([sx * housing[0] / 2, sy * housing[1] / 2, 0.0])
                for sx in (-1, 1)
                for sy in (-1, 1)
            ]
            lift = -min(c[2] for c in corners)  # the lowest corner back onto the table
            base_T_board = base_T_board @ tilt
            base_T_board[2, 3] += lift
        return base_T_board

    def _put_robot_home(self) -> None:
        m, d = self.model, self.data
        for name, q in zip(self._names.arm_joints, self.config.robot.arm.home_q, strict=True):
            d.qpos[m.joint(name).qposadr[0]] = q
        half = self.config.robot.hand.max_width / 2
        for name in self._names.finger_joints:
            d.qpos[m.joint(name).qposadr[0]] = half
        mujoco.mj_forward(m, d)

    def _settle(self, duration: float) -> None:
        steps = round(duration / TIMESTEP)
        if steps:
            judge = self.judge
            self.judge = Judge()  # settling is before the trial's clock exists
            self.robot.step(steps * TIMESTEP)
            self.judge = judge
        self.robot._clock_restarts(float(self.data.time))
        self.data.time = 0.0
        mujoco.mj_forward(self.model, self.data)

    def _finger_width(self) -> tuple[float, float]:
        """Finger distance (m) and its rate (m/s), from the state (qpos, qvel).

        Not from derived quantities such as tendon lengths, which mj_step leaves one step
        behind: so a restored snapshot replays exactly.
        """
        q, v = self.data.qpos, self.data.qvel
        a, b = self._finger_qadr
        va, vb = self._finger_vadr
        return float(q[a] + q[b]), float(v[va] + v[vb])

    # -- accessors ---------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time, s (the judge's clock)."""
        return float(self.data.time)

    def ee_pose(self) -> NDArray[np.float64]:
        """``base_T_ee``: the hand TCP pose from the true joint angles (the truth)."""
        return make_T(self.data.xmat[self._ee_body].reshape(3, 3), self.data.xpos[self._ee_body])

    def reported_ee_pose(self) -> NDArray[np.float64]:
        """``base_T_ee`` as the robot reports it: forward kinematics of the joint angles its
        encoders read (``robot_errors.joint_offset_rad`` off the true ones), what a camera
        frame is stamped with on a real robot. The true pose when the encoders have no offset.
        """
        offset = self.robot_errors.joint_offset_rad
        if not any(offset):
            return self.ee_pose()
        if self._fk_data is None:
            self._fk_data = mujoco.MjData(self.model)
        fk = self._fk_data
        fk.qpos[:] = self.data.qpos
        fk.qpos[self.robot._qadr] += np.asarray(offset)
        mujoco.mj_kinematics(self.model, fk)
        return make_T(fk.xmat[self._ee_body].reshape(3, 3), fk.xpos[self._ee_body])

    # -- reset, snapshot, restore ------------------------------------------------------------
    def snapshot(self) -> WorldSnapshot:
        size = mujoco.mj_stateSize(self.model, _STATE_SPEC)
        physics = np.empty(size)
        mujoco.mj_getState(self.model, self.data, physics, _STATE_SPEC)
        return WorldSnapshot(
            physics=physics,
            gripper=GripperMemory(**vars(self.gripper.mem)),
            judge=self.judge.snapshot(),
            rng_state=self.rng.bit_generator.state,
            robot=self.robot.memory(),
        )

    def restore(self, snap: WorldSnapshot) -> None:
        """Put the world back to ``snap``; the robot's brakes are engaged (no controller)."""
        mujoco.mj_setState(self.model, self.data, snap.physics, _STATE_SPEC)
        mujoco.mj_forward(self.model, self.data)  # fresh poses for readers
        # mj_forward leaves its own solution as the solver's warm start: put back the saved one
        # so that the replay is exact.
        mujoco.mj_setState(self.model, self.data, snap.physics, _STATE_SPEC)
        self.gripper.mem = GripperMemory(**vars(snap.gripper))
        self.judge.restore(snap.judge)
        self.rng.bit_generator.state = snap.rng_state
        self.robot.set_controller(None)
        self.robot.set_memory(snap.robot)

    def reset(self) -> None:
        """Back to t = 0 of this seed: objects in their holders, arm at home, judge cleared."""
        self.restore(self._initial)

    def close(self) -> None:
        self.camera.close()
