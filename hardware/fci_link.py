"""The robot's link (pylibfranka's ``Robot``) in a process of its own.

pylibfranka 0.21 holds the GIL while ``readOnce()`` waits for the robot's next packet (and
``read_once()`` while it waits for a state): in the tree's process the 1 kHz loop kept the
tree off the interpreter for most of each millisecond (on franka-sim the main thread was held
80 % of the time), and a silent robot froze the tree until libfranka's own 2 s receive
timeout. So the link lives in a child process, ``python -m hardware.fci_link HOST REALTIME
FD``, that does only the robot's I/O, over a socket pair: each cycle it reads the state and
sends it; the loop thread in the tree's process waits for it (a socket read lets go of the
GIL), computes the torque with the controllers, which stay in the tree's process, and sends
it back; the child writes it to the robot. The robot's model (its gravity vector) is
evaluated in the child on each state.

The protocol: messages of a 1-byte kind and a 4-byte length, then the payload. Parent to
child: ``j`` a JSON command (``["read"]``, ``["recover"]``, ``["start"]``, ``["close"]``;
the first message is ``["connect", collision thresholds]``), ``t`` a cycle's command (8
doubles: 7 gravity-free torques, Nm, and the finish flag). Child to parent: ``j`` a JSON reply
(``["ok", VALUE]`` or ``["error", KIND, MESSAGE, ERRORS]``), ``s`` a cycle's state
(``_STATE`` doubles). The child imports only pylibfranka and numpy.
"""

from __future__ import annotations

import contextlib
import json
import socket
import struct
import subprocess
import sys
import threading
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]

#: libfranka's RobotMode names, by the code a cycle's state carries
MODES = ("Other", "Idle", "Move", "Guiding", "Reflex", "UserStopped", "AutomaticErrorRecovery")
#: a cycle's state: time, mode, command success rate, period, q, dq, tau_J, tau_J_d, gravity
_STATE = 4 + 5 * 7
_HEADER = struct.Struct("<cI")


class LinkError(Exception):
    """The robot or the link failed; ``kind`` is libfranka's exception class name
    (NetworkException, ControlException, ...) or LinkError, ``errors`` the robot's last motion
    errors."""

    def __init__(self, kind: str, message: str, errors: list[str] | None = None) -> None:
        super().__init__(message)
        self.kind = kind
        self.errors = errors or []


@dataclass(frozen=True)
class LinkState:
    """One robot state, as the loop needs it (libfranka's ``RobotState`` fields, SI units)."""

    time: float
    mode: str
    q: Vec
    dq: Vec
    tau_J: Vec
    tau_J_d: Vec
    gravity: Vec  # the robot's own gravity vector (zeros where it serves none)
    success_rate: float
    period: float  # s since the previous state (0 outside a control session)

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> LinkState:
        """A state as a JSON reply carries it (``read``, and the first state)."""
        return cls(
            time=d["time"],
            mode=d["mode"],
            q=np.array(d["q"], dtype=float),
            dq=np.array(d["dq"], dtype=float),
            tau_J=np.array(d["tau_J"], dtype=float),
            tau_J_d=np.array(d["tau_J_d"], dtype=float),
            gravity=np.array(d["gravity"], dtype=float),
            success_rate=d["success_rate"],
            period=0.0,
        )


def error_names(errors: object) -> list[str]:
    """The names of the active errors of a libfranka ``Errors`` ("[a, b]" as text)."""
    text = str(errors).strip().strip("[]")
    return [e.strip().strip('"') for e in text.split(",") if e.strip()]


def _send(sock: socket.socket, kind: bytes, payload: bytes) -> None:
    sock.sendall(_HEADER.pack(kind, len(payload)) + payload)


def _recv_exact(sock: socket.socket, n: int) -> bytes:
    data = b""
    while len(data) < n:
        chunk = sock.recv(n - len(data))
        if not chunk:
            raise EOFError
        data += chunk
    return data


def _recv(sock: socket.socket) -> tuple[bytes, bytes]:
    kind, n = _HEADER.unpack(_recv_exact(sock, _HEADER.size))
    return kind, _recv_exact(sock, n)


class FciLink:
    """The parent's end: connect (in the child), read, run a torque-control session, recover.

    Args:
        host: the robot's address.
        realtime: libfranka's real-time requirement, "enforce" or "ignore".
        collision: (lower torque, upper torque, lower force, upper force) thresholds.
        priority: SCHED_FIFO priority of the link's process (0: the normal scheduler); a
            refusal fails the connection.
        timeout: s to wait for the connection.

    Attributes:
        first: the state read on connecting, as a dict, with the end-effector fields that
            ``hardware.robot_model`` needs (``m_ee``, ``F_T_EE``, ``F_x_Cee``, ``I_ee``) and
            the robot's ``current_errors``.

    Raises:
        LinkError: the robot refused the connection (with its message).
    """

    def __init__(
        self,
        host: str,
        realtime: str,
        collision: tuple[list[float], ...],
        priority: int = 0,
        timeout: float = 30.0,
    ) -> None:
        self._asking = threading.Lock()
        self._sock, child = socket.socketpair()
        self._process = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "hardware.fci_link",
                host,
                realtime,
                str(priority),
                str(child.fileno()),
            ],
            pass_fds=(child.fileno(),),
        )
        child.close()
        try:
            self.first: dict[str, Any] = self._ask(
                ["connect", [list(c) for c in collision]], timeout
            )
        except LinkError:
            self.close()  # the child has ended or is told to: reap it
            raise

    # -- commands ----------------------------------------------------------------------------
    def _receive(self, timeout: float, silence: str) -> tuple[bytes, bytes]:
        """The child's next message; ``silence`` is the error when none comes in time."""
        self._sock.settimeout(timeout)
        try:
            return _recv(self._sock)
        except TimeoutError:
            raise LinkError("LinkError", silence) from None
        except (EOFError, OSError):
            raise LinkError("LinkError", "the robot's link process ended") from None

    def _reply(self, timeout: float) -> Any:
        kind, payload = self._receive(
            timeout, f"the robot's link did not answer in {timeout:.1f} s"
        )
        if kind != b"j":
            raise LinkError("LinkError", f"the robot's link sent {kind!r} where a reply was due")
        reply = json.loads(payload)
        if reply[0] == "error":
            raise LinkError(*reply[1:])
        return reply[1]

    def _ask(self, command: list[Any], timeout: float = 10.0) -> Any:
        with self._asking:  # one exchange at a time (the loop reads, the tree recovers)
            try:
                _send(self._sock, b"j", json.dumps(command).encode())
            except OSError:
                raise LinkError("LinkError", "the robot's link process ended") from None
            return self._reply(timeout)

    def read(self) -> dict[str, Any]:
        """A state while no control session runs (a dict as ``first``)."""
        return self._ask(["read"])

    def recover(self) -> None:
        """libfranka's automatic error recovery."""
        self._ask(["recover"], timeout=30.0)

    # -- the control session -----------------------------------------------------------------
    def start(self) -> None:
        """Start a torque-control session: from now on ``wait_state`` and ``send`` alternate,
        each cycle, until ``send(..., finish=True)`` or an error."""
        self._ask(["start"])

    def wait_state(self, timeout: float) -> LinkState:
        """The next cycle's state (waits without the GIL).

        Raises:
            LinkError: the robot's error, or no state within ``timeout`` s.
        """
        kind, payload = self._receive(
            timeout, f"no state from the robot for {timeout * 1e3:.0f} ms"
        )
        if kind == b"j":
            reply = json.loads(payload)
            raise (
                LinkError(*reply[1:])
                if reply[0] == "error"
                else LinkError("LinkError", f"unexpected reply {reply!r} in a control session")
            )
        s = np.frombuffer(payload, dtype="<f8")
        code = int(s[1])
        return LinkState(
            time=float(s[0]),
            mode=MODES[code] if 0 <= code < len(MODES) else "Other",
            success_rate=float(s[2]),
            period=float(s[3]),
            q=s[4:11].copy(),
            dq=s[11:18].copy(),
            tau_J=s[18:25].copy(),
            tau_J_d=s[25:32].copy(),
            gravity=s[32:39].copy(),
        )

    def send(self, torque: Vec, finish: bool = False) -> None:
        """This cycle's torque (gravity-free, Nm); ``finish`` ends the session (the robot
        brakes) and waits until the child has left it."""
        command = np.empty(8)
        command[:7] = torque
        command[7] = 1.0 if finish else 0.0
        try:
            _send(self._sock, b"t", command.astype("<f8").tobytes())
        except OSError:
            raise LinkError("LinkError", "the robot's link process ended") from None
        if finish:
            self._reply(5.0)

    def close(self) -> None:
        """Disconnect: the child ends (a robot serves one client at a time)."""
        if self._process.poll() is None:
            with contextlib.suppress(LinkError):
                self._ask(["close"], timeout=5.0)
            try:
                self._process.wait(timeout=5.0)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()
        self._sock.close()


# --- the child ------------------------------------------------------------------------------


def _as_dict(raw: Any, g: Any) -> dict[str, Any]:
    return {
        "time": raw.time.to_sec(),
        "mode": raw.robot_mode.name,
        "q": list(raw.q),
        "dq": list(raw.dq),
        "tau_J": list(raw.tau_J),
        "tau_J_d": list(raw.tau_J_d),
        "gravity": [float(v) for v in g],
        "m_ee": float(raw.m_ee),
        "F_T_EE": list(raw.F_T_EE),
        "F_x_Cee": list(raw.F_x_Cee),
        "I_ee": list(raw.I_ee),
        "current_errors": error_names(raw.current_errors),
        "success_rate": float(raw.control_command_success_rate),
    }


def _reply(sock: socket.socket, *message: Any) -> None:
    _send(sock, b"j", json.dumps(list(message)).encode())


def serve(host: str, realtime: str, priority: int, sock: socket.socket) -> int:
    import os

    import pylibfranka as pf

    robot = model = None
    if priority > 0:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
        except OSError as exc:
            _recv(sock)  # the connect command
            message = f"the robot's link cannot run in real time (SCHED_FIFO {priority}): {exc}"
            _reply(sock, "error", "RealtimeError", message, [])
            return 1
    while True:
        try:
            kind, payload = _recv(sock)
        except (EOFError, OSError):
            return 0  # the parent is gone: dropping the robot disconnects
        if kind != b"j":
            continue  # a cycle's command after its session ended
        command, *args = json.loads(payload)
        try:
            if command == "close":
                _reply(sock, "ok", None)
                return 0
            if command == "connect":
                robot = pf.Robot(
                    host,
                    pf.RealtimeConfig.kEnforce
                    if realtime == "enforce"
                    else pf.RealtimeConfig.kIgnore,
                )
                robot.set_collision_behavior(*args[0])
                model = robot.load_model()
                raw = robot.read_once()
                _reply(sock, "ok", _as_dict(raw, model.gravity(raw)))
            elif command == "read":
                raw = robot.read_once()
                _reply(sock, "ok", _as_dict(raw, model.gravity(raw)))
            elif command == "recover":
                robot.automatic_error_recovery()
                _reply(sock, "ok", None)
            elif command == "start":
                _session(pf, robot, model, sock)
        except Exception as exc:  # libfranka's (RuntimeErrors): the parent gets each as a reply
            _reply(sock, "error", type(exc).__name__, f"robot {host}: {exc}", [])
            if robot is None:
                return 1


def _session(pf: Any, robot: Any, model: Any, sock: socket.socket) -> None:
    """One torque-control session, until the parent finishes it or the robot fails. The
    session's handle lives only here: libfranka refuses a new one while any is alive."""
    handle = robot.start_torque_control()
    _reply(sock, "ok", None)
    stop = pf.Torques([0.0] * 7)
    stop.motion_finished = True
    modes = {name: float(k) for k, name in enumerate(MODES)}
    state = np.empty(_STATE)
    sock.settimeout(0.5)  # the tree's process stopped answering: the robot brakes
    try:
        while True:
            raw, period = handle.readOnce()
            state[0] = raw.time.to_sec()
            state[1] = modes.get(raw.robot_mode.name, 0.0)
            state[2] = raw.control_command_success_rate
            state[3] = period.to_sec()
            state[4:11] = raw.q
            state[11:18] = raw.dq
            state[18:25] = raw.tau_J
            state[25:32] = raw.tau_J_d
            state[32:39] = model.gravity(raw)
            _send(sock, b"s", state.astype("<f8").tobytes())
            try:
                kind, payload = _recv(sock)
            except TimeoutError:
                handle.writeOnce(stop)
                return
            if kind != b"t":
                handle.writeOnce(stop)
                return
            command = np.frombuffer(payload, dtype="<f8")
            if command[7]:
                handle.writeOnce(stop)
                _reply(sock, "ok", None)
                return
            handle.writeOnce(pf.Torques(command[:7].tolist()))
    except RuntimeError as exc:  # libfranka's Control-, Command-, NetworkException
        try:
            errors = error_names(robot.read_once().last_motion_errors)
        except Exception:  # the link itself is gone
            errors = []
        _reply(sock, "error", type(exc).__name__, str(exc), errors)
    finally:
        sock.settimeout(None)


if __name__ == "__main__":
    host, realtime, priority, fd = sys.argv[1:5]
    sys.exit(serve(host, realtime, int(priority), socket.socket(fileno=int(fd))))
