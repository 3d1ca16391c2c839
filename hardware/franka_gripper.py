"""The ``Gripper`` protocol on the Franka Hand (pylibfranka 0.21's ``Gripper``).

libfranka's gripper commands block until the fingers stop; ours start a motion and return
(skills never block). A worker thread runs one command at a time, and a reader thread keeps
the latest state (the hand streams it over its own connection), so ``width()`` and
``state()`` never wait on the network. ``stop()`` is sent at once from the caller's thread, as
libfranka allows, and ends a running move or grasp.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

from control.interfaces import GripperState
from hardware.torque_guard import RobotFault


class FrankaGripper:
    """The Franka Hand at ``host`` as a ``Gripper``."""

    def __init__(self, host: str) -> None:
        from hardware.franka_robot import _franka

        self._pf = pf = _franka()
        self.host = host
        try:
            self._gripper = pf.Gripper(host)
            raw = self._gripper.read_once()
        except (pf.NetworkException, pf.CommandException) as exc:
            raise RobotFault(f"gripper {host}: {exc}") from None
        self._lock = threading.Lock()
        self._width, self._max_width, self._grasped = raw.width, raw.max_width, raw.is_grasped
        self._busy, self._last_ok = False, True
        #: why the last command failed, or None
        self.last_error: str | None = None
        self._closing = False
        self._jobs: list[Callable[[], bool]] = []
        self._wake = threading.Condition(self._lock)
        self._reader = threading.Thread(target=self._read, name="franka-hand-state", daemon=True)
        self._worker = threading.Thread(target=self._work, name="franka-hand-cmd", daemon=True)
        self._reader.start()
        self._worker.start()

    def move(self, width: float, speed: float) -> None:
        self._submit(lambda: self._gripper.move(width, speed))

    def grasp(self, width: float, force: float, eps: float = 0.005, speed: float = 0.05) -> None:
        self._submit(lambda: self._gripper.grasp(width, speed, force, eps, eps))

    def stop(self) -> None:
        with self._lock:
            self._jobs.clear()
        try:
            self._gripper.stop()
        except self._pf.CommandException as exc:
            self.last_error = str(exc)

    def width(self) -> float:
        with self._lock:
            return self._width

    def state(self) -> GripperState:
        with self._lock:
            return GripperState(
                width=self._width,
                max_width=self._max_width,
                is_grasped=self._grasped,
                busy=self._busy,
                last_ok=self._last_ok,
            )

    def close(self) -> None:
        with self._lock:
            self._closing = True
            self._wake.notify_all()
        self._worker.join(timeout=2.0)
        self._reader.join(timeout=2.0)
        if not self._reader.is_alive():
            self._gripper = None  # disconnect now (the hand serves one client at a time)

    def _submit(self, job: Callable[[], bool]) -> None:
        with self._lock:
            self._jobs.append(job)
            self._busy = True  # at once: a skill polling state() must see the command
            self._wake.notify_all()

    def _work(self) -> None:
        while True:
            with self._lock:
                while not self._jobs and not self._closing:
                    self._wake.wait()
                if self._closing:
                    return
                job = self._jobs.pop(0)
            try:
                ok, error = bool(job()), None
            except (self._pf.CommandException, self._pf.NetworkException) as exc:
                ok, error = False, str(exc)
            with self._lock:
                self._last_ok, self.last_error = ok, error
                self._busy = bool(self._jobs)

    def _read(self) -> None:
        while not self._closing:
            try:
                raw = self._gripper.read_once()
            except self._pf.NetworkException as exc:
                self.last_error = f"gripper {self.host}: {exc}"
                return
            with self._lock:
                self._width, self._max_width = raw.width, raw.max_width
                self._grasped = raw.is_grasped
