"""The Franka Hand's libfranka client, in a process of its own (``hardware.franka_gripper``).

pylibfranka 0.21's ``Gripper`` holds Python's GIL while it blocks: ``read_once()`` waits for
the hand's next state (measured: 16.5 ms at a time, the whole interpreter stopped), and
``move``/``grasp`` block until the fingers stop. In the robot's process that starves the 1 kHz
loop (measured with ``rgc run``: the controller ran every 10-70 ms and the arm oscillated), so
the hand gets this process: ``python -m hardware.gripper_process HOST``. It speaks JSON lines:
commands on stdin (``["move", width, speed]``, ``["grasp", width, speed, force, eps_in,
eps_out]``, ``["stop"]``, ``["close"]``), and on stdout first ``{"ready": STATE}`` or
``{"error": REASON}``, then ``{"state": STATE}`` at the hand's rate and ``{"done": OK,
"error": REASON}`` after each command, where STATE is ``[width, max_width, is_grasped]``.
"""

from __future__ import annotations

import json
import queue
import sys
import threading


def _say(lock: threading.Lock, message: dict) -> None:
    with lock:
        sys.stdout.write(json.dumps(message) + "\n")
        sys.stdout.flush()


def serve(host: str) -> int:
    lock = threading.Lock()
    try:
        import pylibfranka as pf

        gripper = pf.Gripper(host)
        raw = gripper.read_once()
    except Exception as exc:  # reported to the parent as one line
        _say(lock, {"error": f"gripper {host}: {exc}"})
        return 1
    _say(lock, {"ready": [raw.width, raw.max_width, raw.is_grasped]})
    closing = threading.Event()
    work: queue.Queue[list | None] = queue.Queue()

    def read() -> None:
        while not closing.is_set():
            try:
                s = gripper.read_once()
            except Exception as exc:
                _say(lock, {"error": f"gripper {host}: {exc}"})
                return
            _say(lock, {"state": [s.width, s.max_width, s.is_grasped]})

    def run() -> None:
        while (job := work.get()) is not None:
            name, *args = job
            try:
                ok, error = bool(getattr(gripper, name)(*args)), None
            except Exception as exc:  # libfranka's CommandException and the like
                ok, error = False, f"gripper {host}: {name}: {exc}"
            _say(lock, {"done": ok, "error": error})

    threads = [threading.Thread(target=read, daemon=True), threading.Thread(target=run)]
    for t in threads:
        t.start()
    for line in sys.stdin:
        command = json.loads(line)
        if command[0] == "close":
            break
        if command[0] == "stop":
            try:
                gripper.stop()
            except Exception as exc:
                _say(lock, {"error": f"gripper {host}: stop: {exc}"})
        elif command[0] in ("move", "grasp"):
            work.put(command)
    closing.set()
    work.put(None)
    threads[1].join(timeout=5.0)
    return 0


if __name__ == "__main__":
    sys.exit(serve(sys.argv[1]))
