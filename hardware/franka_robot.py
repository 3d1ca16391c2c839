"""The ``Robot`` protocol on a real Franka (pylibfranka 0.21): the 1 kHz loop in its own thread.

pylibfranka 0.21 has no callback API: ``start_torque_control()`` returns a handle whose
``readOnce()`` blocks until the robot's next state (1 kHz) and whose ``writeOnce()`` sends the
command for that cycle. Those calls run in a process of their own (``hardware.fci_link``:
pylibfranka holds the GIL while it waits); a thread here waits for each state from it,
calls the active controller and hands the torque back. The tree (the main thread, 100 Hz)
only swaps the controller and waits in ``step(dt)`` until the robot's clock has moved by
``dt``, so it never blocks the loop. With no controller the thread only reads the state, and
the robot holds itself on its brakes.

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
from types import SimpleNamespace
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from control.interfaces import Controller, RobotState
from control.model import RobotModel
from hardware.fci_link import FciLink, LinkError, LinkState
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
        _franka()  # here, not in the link's process: a missing extra is one line
        self.host = host
        self.config = config
        # before pylibfranka connects: the robot serves one client at a time
        urdf = fetch_urdf(host) if model is None else None
        self._width = width or (lambda: 0.0)
        c = config.collision
        try:
            self._link = FciLink(
                host,
                config.realtime,
                (
                    list(c.lower_torque),
                    list(c.upper_torque),
                    list(c.lower_force),
                    list(c.upper_force),
                ),
                priority=config.loop_priority if config.realtime == "enforce" else 0,
            )
        except LinkError as exc:
            raise RobotFault(str(exc)) from None
        first = self._link.first
        raw = LinkState.from_dict(first)
        if urdf is not None:
            model, self.end_effector = model_from_robot(
                urdf, SimpleNamespace(**first), config.franka_hand
            )
        else:
            self.end_effector = "end effector: as the given model has it"
        self.model: RobotModel = model
        errors = first["current_errors"]
        if errors:
            self._link.close()
            raise RobotFault(
                f"robot {host} is in error ({', '.join(errors)}): clear the cause, then "
                f"`rgc robot recover {host}`"
            )
        g = raw.gravity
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
        self._in_session = False  # the loop runs a torque-control session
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
        with self._lock:  # the loop leaves its session first (the link serves one at a time)
            self._lock.wait_for(lambda: not self._in_session, timeout=2.0)
        try:
            self._link.recover()
        except LinkError as exc:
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
        self._link.close()

    # --- the loop thread ----------------------------------------------------------------

    def _convert(self, raw: LinkState) -> RobotState:
        """Our state from libfranka's; with a robot that serves no gravity, the measured and
        commanded torques gain our model's gravity (see the module docstring)."""
        self._mode = raw.mode
        q = raw.q
        width = float(self._width())
        tau_j, tau_d = raw.tau_J, raw.tau_J_d
        if self.gravity_source == "model":
            g = self.model.gravity(q, width)
            tau_j, tau_d = tau_j + g, tau_d + g
        else:
            tau_d = tau_d + raw.gravity
        return RobotState(
            t=raw.time,
            q=q,
            dq=raw.dq,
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
        try:
            raw = LinkState.from_dict(self._link.read())
        except LinkError as exc:
            self._publish(self._state, str(exc))
            time.sleep(0.01)
            return
        self._publish(self._convert(raw))
        with self._lock:  # 100 Hz while idle; a new controller wakes it at once
            if self._controller is None and not self._closing:
                self._lock.wait(timeout=0.009)

    def _control(self) -> None:
        """One torque-control session: until the controller is None, or a fault."""
        link, state, sent, step = self._link, self._state, None, None
        try:
            with self._lock:
                self._in_session = True
            link.start()
            self.stats.clear()
            while True:
                raw = link.wait_state(self.config.guard.state_timeout)
                wall = time.perf_counter()
                state = self._convert(raw)
                with self._lock:
                    self._state, self._state_wall = state, wall
                    controller = None if self._closing else self._controller
                    if state.t >= self._wake_at:
                        self._lock.notify_all()
                if controller is None:
                    link.send(np.zeros(7), finish=True)
                    return
                try:
                    tau = np.asarray(controller.compute(state), dtype=float)
                    g = raw.gravity if self.gravity_source == "robot" else self.robot_gravity(state)
                    before = raw.tau_J_d if sent is None else sent
                    command = self.guard.limit_rate(tau - g, before)
                    # the controller's own request is judged, not the limited command: a
                    # request beyond a joint's torque stops on its first cycle, where the
                    # limited one would reach the limit only after the joint had sped up
                    # (12 ms at the rate limit; on a busy machine its velocity tripped first)
                    self.guard.check(state, tau, command, before)
                except Exception as exc:  # the guard's stop or a controller's error
                    reason = (
                        str(exc)
                        if isinstance(exc, RobotFault)
                        else (
                            f"controller {type(controller).__name__}: {type(exc).__name__}: {exc}"
                        )
                    )
                    self._publish(state, reason)
                    link.send(np.zeros(7), finish=True)
                    return
                link.send(command)
                step, sent = command - before, command
                self.stats.record(wall, raw.period, time.perf_counter() - wall, raw.success_rate)
        except LinkError as exc:
            self._publish(state, self._reason(exc, state, step))
        finally:
            with self._lock:
                self._in_session = False
                self._lock.notify_all()

    def _reason(self, exc: LinkError, state: RobotState, step: Vec | None) -> str:
        if exc.kind == "LinkError":
            return f"robot {self.host}: {exc}"
        if not exc.errors:
            return f"robot {self.host}: {exc.kind}: {exc}"
        return explain_reflex(exc.errors, state, step, (self.model.q_lower, self.model.q_upper))
