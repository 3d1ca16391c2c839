"""The checks every torque command passes before it is sent, and the reasons for a stop.

The robot has its own reflexes; these catch what we can see first (a command beyond the
joint's torque or torque-rate limit, a joint faster than allowed, a non-finite number) and
name the joint, so that a stop says which limit and where. After a reflex of the robot,
``explain_reflex`` names the likeliest joint from the last state and command.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from configs.errors import RgcError
from control.interfaces import RobotState

Vec = NDArray[np.float64]


#: the share of the torque-rate limit that is kept clear, as libfranka's ``kLimitEps``
RATE_MARGIN = 0.01


class RobotFault(RgcError):
    """The robot stopped: a reflex, a control exception, a guard's limit or a lost link."""


class TorqueGuard:
    """Checks a command against the robot's limits (shares of them, configs/franka.yaml).

    Args:
        tau_max: torque limit per joint, Nm.
        tau_rate_max: torque-rate limit, Nm/s.
        v_max: velocity limit per joint, rad/s.
    """

    def __init__(
        self,
        tau_max: Vec,
        tau_rate_max: float,
        v_max: Vec,
        torque_fraction: float = 1.0,
        rate_fraction: float = 1.0,
        velocity_fraction: float = 0.95,
    ) -> None:
        self.tau_max = np.asarray(tau_max, dtype=float) * torque_fraction
        self.rate_max = float(tau_rate_max) * rate_fraction
        self.v_max = np.asarray(v_max, dtype=float) * velocity_fraction

    def limit_rate(self, command: Vec, before: Vec) -> Vec:
        """``command`` with its change from ``before`` (the previous cycle's) within the rate
        limit over one 1 ms cycle, less libfranka's margin, as libfranka's ``limitRate`` (which
        its callback API applies by default; the robot judges each cycle as 1 ms, so a late
        cycle must not take a bigger step), and within the torque limit: the robot limits the
        torque it is sent (without gravity), our controllers the total, and the two differ by
        the gravity torque."""
        step = self.rate_max * (1.0 - RATE_MARGIN) * 1e-3
        limited = before + np.clip(command - before, -step, step)
        return np.clip(limited, -self.tau_max, self.tau_max)

    def check(self, state: RobotState, tau: Vec, sent: Vec, sent_before: Vec) -> None:
        """Raise ``RobotFault`` naming the joint if ``tau`` (the controller's request, the
        total torque, Nm) or ``sent`` (what goes to the robot, after its own gravity
        compensation) breaks a limit, or the state's velocity does; ``sent_before`` was sent
        one cycle earlier."""
        if not np.all(np.isfinite(sent)):
            j = int(np.flatnonzero(~np.isfinite(sent))[0])
            raise RobotFault(f"joint {j + 1}: the controller commanded {sent[j]} Nm")
        over = np.abs(state.dq) - self.v_max
        if np.any(over > 0.0):
            j = int(np.argmax(over))
            raise RobotFault(
                f"joint {j + 1}: velocity {state.dq[j]:+.3f} rad/s beyond the allowed "
                f"{self.v_max[j]:.3f} rad/s"
            )
        over = np.maximum(np.abs(tau), np.abs(sent)) - self.tau_max
        if np.any(over > 1e-9):
            j = int(np.argmax(over))
            raise RobotFault(
                f"joint {j + 1}: commanded torque {tau[j]:+.2f} Nm beyond the limit "
                f"{self.tau_max[j]:.1f} Nm"
            )
        rate = np.abs(sent - sent_before) / 1e-3
        if np.any(rate > self.rate_max * (1.0 + 1e-6)):
            j = int(np.argmax(rate))
            raise RobotFault(
                f"joint {j + 1}: commanded torque rate {rate[j]:.0f} Nm/s beyond the limit "
                f"{self.rate_max:.0f} Nm/s"
            )


def explain_reflex(
    errors: list[str], state: RobotState | None, step: Vec | None, q_limits: tuple[Vec, Vec]
) -> str:
    """One line: the robot's errors, each with its likeliest joint where the error names one
    kind of signal (position, velocity, torque, torque rate, external torque).

    Args:
        errors: the robot's error names (libfranka's ``last_motion_errors``).
        state: the last state before the stop.
        step: the last change of the command sent, Nm (for a torque discontinuity).
        q_limits: the joints' lower and upper position limits, rad.
    """
    if not errors:
        return "the robot stopped the motion without naming an error"
    parts = []
    for name in errors:
        joint = None if state is None else _joint_of(name, state, step, q_limits)
        parts.append(name if joint is None else f"{name} (joint {joint + 1})")
    return "robot reflex: " + ", ".join(parts)


def _joint_of(
    name: str, state: RobotState, step: Vec | None, q_limits: tuple[Vec, Vec]
) -> int | None:
    lower, upper = q_limits
    if "position_limits" in name:
        return int(np.argmin(np.minimum(state.q - lower, upper - state.q)))
    if "velocity" in name and "cartesian" not in name:
        return int(np.argmax(np.abs(state.dq)))
    if "torque_discontinuity" in name and step is not None:
        return int(np.argmax(np.abs(step)))
    if "tau_j_range" in name or name == "joint_reflex":
        return int(np.argmax(np.abs(state.tau_measured - state.tau_commanded)))
    return None
