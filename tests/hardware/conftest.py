"""The test cell without a robot: franka-sim (the libfranka protocol on MuJoCo) on 127.0.0.1.

The hardware tests are marked ``hardware`` and left out of the default ``pytest`` (they need
the extra ``rgc[franka]`` and franka-sim's own virtual environment, which
``tools/franka-sim/setup.sh`` creates); run them with ``pytest -m hardware tests/hardware``.
franka-sim's ports are fixed (robot 1337, gripper 1338), so one server runs at a time: each
test module that needs one starts its own with the flags it needs and stops it after.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
SERVE = ROOT / "tools" / "franka-sim" / "serve.sh"
SETUP = ROOT / "tools" / "franka-sim" / "setup.sh"
HOST = "127.0.0.1"


def pytest_ignore_collect(collection_path: Path, config: pytest.Config) -> bool | None:
    """Without ``-m hardware`` these modules are not even imported: the default install has
    neither pylibfranka nor pyrealsense2."""
    expr = config.getoption("markexpr") or ""
    selected = "hardware" in expr and "not hardware" not in expr
    if collection_path.suffix == ".py" and collection_path.name.startswith("test_"):
        return None if selected else True
    return None


def _port_open(port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(0.2)
        return s.connect_ex((HOST, port)) == 0


class FrankaSim:
    """A running franka-sim; ``log`` holds its output."""

    def __init__(self, process: subprocess.Popen[bytes], log: Path) -> None:
        self.process = process
        self.log = log
        self.host = HOST

    def text(self) -> str:
        return self.log.read_text(errors="replace")


def start_franka_sim(log: Path, *args: str, timeout: float = 90.0) -> FrankaSim:
    """Start franka-sim with ``args`` and wait until its simulation loop runs."""
    if _port_open(1337):
        pytest.fail("port 1337 is taken: another franka-sim (or robot server) runs here")
    subprocess.run([str(SETUP)], check=True, capture_output=True)
    out = log.open("wb")
    process = subprocess.Popen(
        [str(SERVE), *args], stdout=out, stderr=subprocess.STDOUT, start_new_session=True
    )
    sim = FrankaSim(process, log)
    deadline = time.monotonic() + timeout
    while "simulation loop" not in sim.text():
        if process.poll() is not None or time.monotonic() > deadline:
            stop_franka_sim(sim)
            pytest.fail(f"franka-sim did not start: {sim.text()[-2000:]}")
        time.sleep(0.2)
    return sim


def stop_franka_sim(sim: FrankaSim) -> None:
    if sim.process.poll() is None:
        os.killpg(sim.process.pid, signal.SIGINT)
        try:
            sim.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(sim.process.pid, signal.SIGKILL)
            sim.process.wait()
    deadline = time.monotonic() + 10
    while _port_open(1337) and time.monotonic() < deadline:
        time.sleep(0.1)


@pytest.fixture(scope="module")
def franka_sim_factory(
    tmp_path_factory: pytest.TempPathFactory,
) -> Iterator[Callable[..., FrankaSim]]:
    """Start one franka-sim for this module (with the module's flags); stopped after it."""
    started: list[FrankaSim] = []

    def start(*args: str) -> FrankaSim:
        log = tmp_path_factory.mktemp("franka-sim") / "server.log"
        started.append(start_franka_sim(log, *args))
        move_to_ready(HOST)
        return started[-1]

    yield start
    for sim in started:
        stop_franka_sim(sim)


def move_to_ready(
    host: str, goal: Callable[[Any, Any], Any] | None = None, softer: float = 1.0
) -> None:
    """Bring franka-sim's arm from where it is to the ready pose (configs/robot.yaml's home),
    or to ``goal(model, q)`` (joint positions, rad), slowly, under a joint impedance with
    Franka's example gains (stiffness divided by ``softer``, damping by its root) whose set
    point travels.

    franka-sim starts with joints 1 and 3 in line (q2 = 0), where the joint trajectory
    controller's per-joint damping (from the mass matrix's diagonal) could not damp their
    counter-rotation and, with the network loop's delay, oscillated; a user starts from the
    ready pose, and so do these tests. (An earlier modal damping held there but was reverted
    for a touch's approach that went unstable in simulation; issue 15's, the factorization
    design computed once at the motion's start, ran 96 whole-board runs without one.)
    """
    import dataclasses

    import numpy as np

    from control.joint_impedance import JointImpedance
    from hardware.franka_config import load_franka_config
    from hardware.franka_robot import FrankaRobot

    robot = FrankaRobot(host, dataclasses.replace(load_franka_config(), realtime="ignore"))
    try:
        q0 = robot.state().q.copy()
        home = robot.model.home_q if goal is None else goal(robot.model, q0)
        check = robot.config.check
        K, D = np.array(check.stiffness) / softer, np.array(check.damping) / np.sqrt(softer)
        hold = JointImpedance(robot.model, q0, K, D)
        robot.set_controller(hold)
        steps = 300  # 3 s
        for k in range(1, steps + 51):
            s = min(k / steps, 1.0)
            hold.q_d = q0 + (3 * s**2 - 2 * s**3) * (home - q0)
            robot.step(0.01)
        assert np.abs(robot.state().q - home).max() < 0.02 * softer, robot.state().q
    finally:
        robot.set_controller(None)
        robot.close()


@pytest.fixture
def move_slowly() -> Callable[..., None]:
    """``move_to_ready``, for a test that needs the arm somewhere first."""
    return move_to_ready
