"""The ``Robot`` protocol on a real Franka (pylibfranka 0.21): the 1 kHz loop in its own thread.

pylibfranka 0.21 has no callback API: ``start_torque_control()`` returns a handle whose
``readOnce()`` blocks until the robot's next state (1 kHz) and whose ``writeOnce()`` sends the
command for that cycle. A dedicated thread runs that loop and calls the active controller on
each state; the tree (the main thread, 100 Hz) only swaps the controller and waits in
``step(dt)`` until the robot's clock has moved by ``dt``, so it never blocks the loop. With no
controller the thread only reads the state, and the robot holds itself on its brakes.

Torques: our controllers return the total joint torque, gravity included (the simulated
robot's convention, ``control.interfaces.Controller``). A Franka adds its own gravity
compensation, so the loop sends ``tau - g_robot(q)``. A robot that serves no gravity vector
(franka-sim: its physics cancels gravity itself and ``Model.gravity`` answers zeros) is
compensated by our own model instead, and its ``tau_J`` then lacks gravity as well, which is
added back so that the controllers see one convention.

Every command passes the ``TorqueGuard`` first; a breach, a reflex of the robot, a control
exception or a controller's error ends the control session (the robot brakes) and is raised
from the next ``step`` as a ``RobotFault`` with its reason. Nothing recovers by itself:
``recover()`` (``rgc robot recover HOST``) runs libfranka's automatic error recovery on
request.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from control.interfaces import Controller, RobotState
from control.model import RobotModel
from hardware.fci_model import fetch_urdf
from hardware.franka_config import FrankaConfig
from hardware.loop_stats import LoopReport, LoopStats
from hardware.robot_model import model_from_robot
from hardware.torque_guard import RobotFault, TorqueGuard, explain_reflex

Vec = NDArray[np.float64]
GravitySource = Literal["robot", "model"]


def _franka():  # imported late: the extra rgc[franka] is optional
    try:
        import pylibfranka
    except ImportError as exc:
        raise RobotFault(
            f"pylibfranka is not installed ({exc}): pip install 'rgc[franka]'"
        ) from None
    return pylibfranka


def error_names(errors: object) -> list[str]:
    """The names of the active errors of a libfranka ``Errors`` ("[a, b]" as text)."""
    text = str(errors).strip().strip("[]")
    return [e.strip().strip('"') for e in text.split(",") if e.strip()]


class FrankaRobot:
    """A Franka arm on pylibfranka, as a ``Robot``.

    Args:
        host: the robot's address (its FCI network interface).
        config: configs/franka.yaml.
        model: the robot model the controllers use; None: built from the URDF the robot
            serves and the end effector its state reports (``hardware.robot_model``).
        width: where the gripper's current width comes from (the hand has its own
            connection); None: the state reports 0.
    """

    def __init__(
        self,
        host: str,
        config: FrankaConfig,
        model: RobotModel | None = None,
        width: Callable[[], float] | None = None,
    ) -> None:
        pf = _franka()
        self.host = host
        self.config = config
        # before pylibfranka connects: the robot serves one client at a time
        urdf = fetch_urdf(host) if model is None else None
        self._width = width or (lambda: 0.0)
        realtime = (
            pf.RealtimeConfig.kEnforce
            if config.realtime == "enforce"
            else pf.RealtimeConfig.kIgnore
        )
        try:
            self._robot = pf.Robot(host, realtime)
            c = config.collision
            self._robot.set_collision_behavior(
                list(c.lower_torque), list(c.upper_torque), list(c.lower_force), list(c.upper_force)
            )
            self._franka_model = self._robot.load_model()
            raw = self._robot.read_once()
        except (pf.NetworkException, pf.RealtimeException, pf.CommandException) as exc:
            raise RobotFault(f"robot {host}: {exc}") from None
        if urdf is not None:
            model, self.end_effector = model_from_robot(urdf, raw, config.franka_hand)
        else:
            self.end_effector = "end effector: as the given model has it"
        self.model: RobotModel = model
        errors = error_names(raw.current_errors)
        if errors:
            raise RobotFault(
                f"robot {host} is in error ({', '.join(errors)}): clear the cause, then "
                f"`rgc robot recover {host}`"
            )
        g = np.asarray(self._franka_model.gravity(raw), dtype=float)
        #: whose gravity vector the robot compensates itself with
        self.gravity_source: GravitySource = "robot" if np.any(np.abs(g) > 1e-9) else "model"
        self.guard = TorqueGuard(
            model.tau_max,
            model.arm.torque_rate_limit,
            model.v_max,
            torque_fraction=config.guard.torque_fraction,
            rate_fraction=config.guard.torque_rate_fraction,
            velocity_fraction=config.guard.velocity_fraction,
        )
        self.stats = LoopStats()
        self._lock = threading.Condition()
        self._state = self._convert(raw)
        self._state_wall = time.perf_counter()  # when the last state came
        self._controller: Controller | None = None
        self._fault: str | None = None
        self._closing = False
        self._mark = self._state.t
        self._wake_at = 0.0
        self._previous_switch = sys.getswitchinterval()
        sys.setswitchinterval(config.switch_interval)
        self.priority_note = ""
        self._prioritised = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="franka-1kHz", daemon=True)
        self._thread.start()
        self._prioritised.wait(timeout=1.0)

    # --- the Robot protocol -------------------------------------------------------------

    def state(self) -> RobotState:
        with self._lock:
            return self._state

    def set_controller(self, controller: Controller | None) -> None:
        """Make ``controller`` the 1 kHz controller (from the next cycle); None: stop it and
        let the robot hold on its brakes."""
        with self._lock:
            self._controller = controller
            self._lock.notify_all()

    def step(self, dt: float) -> None:
        """Wait until the robot's clock is ``dt`` past the previous step (at once if the tree
        is already late); raise ``RobotFault`` if the robot stopped, or if no state came for
        ``guard.state_timeout`` (a robot's clock may run slower than the wall's, as
        franka-sim's does when the loop lags: only silence is a fault)."""
        target = self._mark + dt
        timeout = self.config.guard.state_timeout
        deadline = time.perf_counter() + dt + timeout
        with self._lock:
            self._wake_at = target - 5e-4  # the loop wakes this thread then, not every cycle
            while self._fault is None and self._state.t < target - 5e-4:
                woke = self._lock.wait(timeout=max(deadline - time.perf_counter(), 0.0))
                if woke or self._state.t >= target - 5e-4:
                    continue
                silence = time.perf_counter() - self._state_wall
                if silence < timeout:  # states still come: the robot's clock is slow
                    deadline = time.perf_counter() + timeout - silence
                    continue
                self._fault = f"no state from robot {self.host} for {silence * 1e3:.0f} ms"
            fault, now = self._fault, self._state.t
        if fault is not None:
            raise RobotFault(fault)
        self._mark = target if now < target + dt else now

    # --- beyond the protocol ------------------------------------------------------------

    @property
    def fault(self) -> str | None:
        """Why the robot stopped, until ``recover``; None while it runs."""
        return self._fault

    def mode(self) -> str:
        """The robot's mode in its last state (libfranka's ``RobotMode``: Idle, Move, Reflex)."""
        return self._mode

    def loop_report(self) -> LoopReport | None:
        return self.stats.report()

    def recover(self) -> None:
        """Clear a reflex with libfranka's automatic error recovery (an explicit request)."""
        self.set_controller(None)
        pf = _franka()
        try:
            self._robot.automatic_error_recovery()
        except (pf.CommandException, pf.NetworkException) as exc:
            raise RobotFault(f"robot {self.host}: error recovery failed: {exc}") from None
        with self._lock:
            self._fault = None
            self._lock.notify_all()

    def robot_gravity(self, state: RobotState) -> Vec:
        """The gravity torques the robot compensates itself, Nm."""
        return self.model.gravity(state.q, state.gripper_width)

    def close(self) -> None:
        with self._lock:
            self._closing = True
            self._controller = None
            self._lock.notify_all()
        self._thread.join(timeout=2.0)
        sys.setswitchinterval(self._previous_switch)
        # disconnect now, not when the garbage is collected: a robot serves one client at a
        # time, and the next connection (a new run, franka-sim's next test) waits for this one
        self._robot = self._franka_model = None

    # --- the loop thread ----------------------------------------------------------------

    def _convert(self, raw: object, g_robot: Vec | None = None) -> RobotState:
        """Our state from libfranka's; with a robot that serves no gravity, the measured and
        commanded torques gain our model's gravity (see the module docstring)."""
        self._mode = raw.robot_mode.name
        q = np.array(raw.q, dtype=float)
        width = float(self._width())
        tau_j = np.array(raw.tau_J, dtype=float)
        tau_d = np.array(raw.tau_J_d, dtype=float)
        if self.gravity_source == "model":
            g = self.model.gravity(q, width)
            tau_j, tau_d = tau_j + g, tau_d + g
        elif g_robot is not None:
            tau_d = tau_d + g_robot
        return RobotState(
            t=raw.time.to_sec(),
            q=q,
            dq=np.array(raw.dq, dtype=float),
            tau_measured=tau_j,
            tau_commanded=tau_d,
            gripper_width=width,
        )

    def _publish(self, state: RobotState, fault: str | None = None) -> None:
        with self._lock:
            if state is not self._state:
                self._state, self._state_wall = state, time.perf_counter()
            if fault is not None and self._fault is None:
                self._fault = fault
            self._lock.notify_all()

    def _prioritise(self) -> None:
        """Give this (the loop's) thread SCHED_FIFO at ``config.loop_priority`` when real time
        is enforced, as libfranka's own control loop does; ``priority_note`` says what it got.
        A refusal stops the robot with the reason."""
        priority = self.config.loop_priority
        if priority == 0 or self.config.realtime == "ignore":
            # franka-sim shares the machine: a FIFO loop would starve the robot it talks to
            # (measured on 2 cores: 337 Hz and a velocity stop instead of 927 Hz)
            why = "loop_priority 0" if priority == 0 else "realtime: ignore"
            self.priority_note = f"normal scheduling ({why})"
            return
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        except (OSError, AttributeError) as exc:
            self.priority_note = (
                f"normal scheduling: SCHED_FIFO {priority} refused ({exc}); raise the rtprio "
                "limit (README: Running on a real Franka)"
            )
            self._publish(self._state, f"the 1 kHz loop cannot run in real time: {exc}")
            return
        self.priority_note = f"SCHED_FIFO priority {priority}"

    def _serve(self) -> None:
        self._prioritise()
        self._prioritised.set()
        while True:
            with self._lock:
                if self._closing:
                    return
                active = self._controller is not None and self._fault is None
            try:
                if active:
                    self._control()
                else:
                    self._idle_read()
            except Exception as exc:  # a bug here must stop the run, not the thread silently
                self._publish(self._state, f"the control loop failed: {type(exc).__name__}: {exc}")
                time.sleep(0.01)

    def _idle_read(self) -> None:
        pf = _franka()
        try:
            raw = self._robot.read_once()
        except pf.NetworkException as exc:
            self._publish(self._state, f"robot {self.host}: {exc}")
            time.sleep(0.01)
            return
        g = np.asarray(self._franka_model.gravity(raw)) if self.gravity_source == "robot" else None
        self._publish(self._convert(raw, g))
        with self._lock:  # 100 Hz while idle; a new controller wakes it at once
            if self._controller is None and not self._closing:
                self._lock.wait(timeout=0.009)

    def _control(self) -> None:
        """One torque-control session: until the controller is None, or a fault."""
        pf = _franka()
        state, sent, step = self._state, None, None
        try:
            handle = self._robot.start_torque_control()
            self.stats.clear()
            while True:
                raw, period = handle.readOnce()
                wall = time.perf_counter()
                g_robot = (
                    np.asarray(self._franka_model.gravity(raw), dtype=float)
                    if self.gravity_source == "robot"
                    else None
                )
                state = self._convert(raw, g_robot)
                with self._lock:
                    self._state, self._state_wall = state, wall
                    controller = None if self._closing else self._controller
                    if state.t >= self._wake_at:
                        self._lock.notify_all()
                if controller is None:
                    self._finish(handle, pf)
                    return
                try:
                    tau = np.asarray(controller.compute(state), dtype=float)
                    g = g_robot if g_robot is not None else self.robot_gravity(state)
                    before = np.array(raw.tau_J_d, dtype=float) if sent is None else sent
                    command = self.guard.limit_rate(tau - g, before)
                    self.guard.check(state, command + g, command, before)
                except Exception as exc:  # the guard's stop or a controller's error
                    reason = (
                        str(exc)
                        if isinstance(exc, RobotFault)
                        else (
                            f"controller {type(controller).__name__}: {type(exc).__name__}: {exc}"
                        )
                    )
                    self._publish(state, reason)
                    self._finish(handle, pf)
                    return
                handle.writeOnce(pf.Torques(command.tolist()))
                step, sent = command - before, command
                self.stats.record(
                    wall,
                    period.to_sec(),
                    time.perf_counter() - wall,
                    raw.control_command_success_rate,
                )
        except (pf.ControlException, pf.CommandException, pf.NetworkException) as exc:
            self._publish(state, self._reason(exc, state, step, pf))

    def _finish(self, handle: object, pf: object) -> None:
        """End the session: the robot takes over and brakes."""
        done = pf.Torques([0.0] * 7)
        done.motion_finished = True
        try:
            handle.writeOnce(done)
        except (pf.ControlException, pf.CommandException) as exc:
            self._publish(self._state, f"robot {self.host}: {exc}")

    def _reason(self, exc: Exception, state: RobotState, step: Vec | None, pf: object) -> str:
        try:
            errors = error_names(self._robot.read_once().last_motion_errors)
        except Exception:  # the link itself is gone
            errors = []
        if not errors:
            return f"robot {self.host}: {type(exc).__name__}: {exc}"
        return explain_reflex(errors, state, step, (self.model.q_lower, self.model.q_upper))
