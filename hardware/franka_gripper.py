"""The ``Gripper`` protocol on the Franka Hand (pylibfranka 0.21's ``Gripper``).

libfranka's gripper calls hold Python's GIL while they block (``hardware.gripper_process``
says how much), so the hand's client runs in a process of its own: commands go to it as JSON
lines and return at once (skills never block); a reader thread here keeps its latest state,
so ``width()`` and ``state()`` never wait on the network or on that process. ``stop()`` ends
a running move or grasp.
"""

from __future__ import annotations

import json
import subprocess
import sys
import threading

from control.interfaces import GripperState
from hardware.torque_guard import RobotFault

CONNECT_TIMEOUT_S = 20.0


class FrankaGripper:
    """The Franka Hand at ``host`` as a ``Gripper``."""

    def __init__(self, host: str) -> None:
        from hardware.franka_robot import _franka

        _franka()  # a clear error here if the extra is not installed
        self.host = host
        self._process = subprocess.Popen(
            [sys.executable, "-m", "hardware.gripper_process", host],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            bufsize=1,
        )
        self._lock = threading.Lock()
        self._ready = threading.Event()
        self._width = self._max_width = 0.0
        self._grasped, self._last_ok = False, True
        self._submitted = self._done = 0
        #: why the last command failed (or the link broke), or None
        self.last_error: str | None = None
        self._alive = True
        self._reader = threading.Thread(target=self._read, name="franka-hand", daemon=True)
        self._reader.start()
        if not self._ready.wait(CONNECT_TIMEOUT_S) or not self._alive:
            reason = self.last_error or f"gripper {host}: no answer in {CONNECT_TIMEOUT_S:.0f} s"
            self.close()
            raise RobotFault(reason)

    def move(self, width: float, speed: float) -> None:
        self._send("move", width, speed)

    def grasp(self, width: float, force: float, eps: float = 0.005, speed: float = 0.05) -> None:
        self._send("grasp", width, speed, force, eps, eps)

    def stop(self) -> None:
        self._send("stop")

    def width(self) -> float:
        return self._width

    def state(self) -> GripperState:
        with self._lock:
            return GripperState(
                width=self._width,
                max_width=self._max_width,
                is_grasped=self._grasped,
                busy=self._submitted > self._done,
                last_ok=self._last_ok,
            )

    def close(self) -> None:
        if self._process.poll() is None:
            try:
                self._send("close")
                self._process.wait(timeout=10.0)
            except (RobotFault, subprocess.TimeoutExpired):
                self._process.kill()
                self._process.wait()
        self._reader.join(timeout=2.0)

    def _send(self, *command: object) -> None:
        if not self._alive or self._process.stdin is None:
            raise RobotFault(self.last_error or f"gripper {self.host}: the connection is gone")
        if command[0] in ("move", "grasp"):
            with self._lock:  # busy at once: a skill polling state() must see the command
                self._submitted += 1
        try:
            self._process.stdin.write(json.dumps(command) + "\n")
            self._process.stdin.flush()
        except (BrokenPipeError, OSError):
            self._alive = False
            raise RobotFault(f"gripper {self.host}: its client process is gone") from None

    def _read(self) -> None:
        assert self._process.stdout is not None
        for line in self._process.stdout:
            message = json.loads(line)
            with self._lock:
                if "state" in message or "ready" in message:
                    state = message.get("state") or message["ready"]
                    self._width, self._max_width, self._grasped = state
                    self._grasped = bool(self._grasped)
                if "done" in message:
                    self._done += 1
                    self._last_ok = bool(message["done"])
                if message.get("error"):
                    self.last_error = message["error"]
                    if set(message) == {"error"}:  # the connection itself failed
                        self._alive = False
            if "ready" in message:
                self._ready.set()
        self._alive = False
        self._ready.set()
