"""Straight-line hand motions under Cartesian impedance: approach, retreat, small moves.

The set point moves from the start pose to the goal along a jerk-limited profile (Ruckig, one
DoF on the path parameter), position on the straight line and orientation by the geodesic
(Pinocchio exp/log). Being an impedance, a motion that meets an obstacle pushes with a bounded
force instead of fighting it: tau = g + eta + J^T (K e + D (v_ref - v)) + nullspace term.

With a final stretch (``final_distance``, ``final_speed``) the profile is two: a transit at
``speed`` that reaches the stretch's start at its speed, then the stretch at it to rest, its
ramps as long as the transit's. A descent then crosses the air fast and meets the part as
slowly as a line all at the final speed would.

Once the set point has arrived, an integral term (``hold_integral_rate`` times K, limited to
``hold_integral_limit`` N and a tenth of it in Nm) takes out the steady error that joint
friction and the model's mass errors leave: on a real arm they are a few newtons at the hand,
millimetres at 2000 N/m. It does not act while the set point moves.

The set point keeps the joints within ``joint_velocity_scale`` of their velocity limits: each
cycle the joint velocities that the profile's full-speed twist asks for, J^+ v_ref, are
measured against the limits, and where one would pass its share the profile plays slower (its
time advances at a rate sigma < 1, which falls at ``GOVERNOR_DOWN`` per s and comes back at
``GOVERNOR_UP``). A line's speed is a hand speed; near a wrist singularity the same 0.25 m/s
asked joint 5 for 2.97 rad/s, 1.14 of its limit (seeds 9316, 9317, real). Where no joint comes
near its share, sigma stays 1 and the arithmetic is the plain profile's.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from ruckig import InputParameter, Result, Ruckig, Trajectory

from control.interfaces import RobotState
from control.kernels import arc_reference, line_reference, line_torque
from control.model import Dynamics, RobotModel
from control.saturation import TorqueLimiter, check_state

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]

#: how fast the profile's rate may fall and come back, 1/s (from 1 to 0.5 in 25 ms, back in
#: 0.1 s): the set point's speed changes by at most 2 % of the line's per 1 ms cycle, which the
#: impedance follows without a kick
GOVERNOR_DOWN = 20.0
GOVERNOR_UP = 5.0
#: the damping of the Jacobian's pseudo-inverse, (J J^T + _EPS I)^-1 J
_EPS = 1e-6


def _profile(
    s0: float, s1: float, v_max: float, a_max: float, v0: float = 0.0, v1: float = 0.0
) -> Trajectory:
    """A jerk-limited 1-DoF Ruckig profile from ``s0`` at speed ``v0`` to ``s1`` at ``v1``:
    peak ``v_max``, ``a_max``, its jerk ten times ``a_max`` per second."""
    inp = InputParameter(1)
    inp.current_position, inp.target_position = [s0], [s1]
    inp.current_velocity, inp.target_velocity = [v0], [v1]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v_max], [a_max], [10.0 * a_max]
    profile = Trajectory(1)
    if Ruckig(1).calculate(inp, profile) not in (Result.Working, Result.Finished):
        raise ValueError("no profile for the line")
    return profile


class ChainedProfile:
    """Two Ruckig profiles played one after the other, as one (``duration``, ``at_time``)."""

    def __init__(self, first: Trajectory, second: Trajectory) -> None:
        self.first, self.second = first, second
        self._t1 = first.duration
        self.duration = first.duration + second.duration

    def at_time(self, t: float) -> tuple[list[float], list[float], list[float]]:
        if t < self._t1:
            return self.first.at_time(t)
        return self.second.at_time(t - self._t1)


class CartesianLineController:
    """Moves the hand from where it is at start to ``base_T_goal``; a `Controller`.

    Args:
        model: the robot model.
        base_T_goal: target hand pose.
        speed: peak speed along the line, m/s (rotation scaled to the same duration).
        stiffness: translational N/m and rotational Nm/rad.
        previous_user_torque: gravity-free torque of the controller this one replaces, Nm.
        hold_integral_rate: the integral gain over the stiffness once arrived, 1/s (0: none).
        hold_integral_limit: the integral force's limit, N (torque: a tenth of it, Nm).
        acceleration: peak acceleration along the line, m/s^2, its jerk ten times that per
            second (None: 4 x speed per second, reached in 0.25 s whatever the speed).
        joint_velocity_scale: the share of each joint's velocity limit the set point may ask
            for (the joint trajectories' ``velocity_scale``, configs/motion.yaml).
        final_distance: the line's last this many m run at no more than ``final_speed`` (a
            fast transit, a slow arrival); 0: the whole line at ``speed``.
        final_speed: the arrival's speed, m/s (with ``final_distance``).
    """

    def __init__(
        self,
        model: RobotModel,
        base_T_goal: Mat,
        speed: float = 0.05,
        stiffness: tuple[float, float] = (2000.0, 120.0),
        previous_user_torque: Vec | None = None,
        dt: float = 0.001,
        hold_integral_rate: float = 0.0,
        hold_integral_limit: float = 10.0,
        acceleration: float | None = None,
        joint_velocity_scale: float = 0.8,
        final_distance: float = 0.0,
        final_speed: float | None = None,
    ) -> None:
        if not 0.0 < joint_velocity_scale <= 1.0:
            raise ValueError(f"joint_velocity_scale must be in (0, 1], got {joint_velocity_scale}")
        if final_distance < 0.0 or (final_distance > 0.0 and not (final_speed or 0.0) > 0.0):
            raise ValueError(
                f"final_distance {final_distance} m needs a positive final_speed, got {final_speed}"
            )
        self.final_distance = final_distance
        self.final_speed = final_speed
        self.model = model
        self.goal = np.asarray(base_T_goal, dtype=float)
        self.acceleration = acceleration
        self.K_I_rate = hold_integral_rate
        self._i_limit = np.array([hold_integral_limit] * 3 + [hold_integral_limit / 10.0] * 3)
        self._integral = np.zeros(6)  # of K_I e over the hold: N and Nm
        #: the integral accumulates while True; the skill that started the motion clears it
        #: when it ends (whatever comes next may push the hand on purpose: a grasp, a press)
        self.integrating = True
        self.speed = speed
        self.K = np.array([stiffness[0]] * 3 + [stiffness[1]] * 3, dtype=float)
        self.dt = dt
        self.limiter = TorqueLimiter(
            model.tau_max, model.arm.torque_rate_limit, dt, previous_user_torque
        )
        self.started = False
        #: time along the profile since the start, s: the robot's time since then less what
        #: the joint velocity governor held it back (``lag``)
        self.t = 0.0
        self.lag = 0.0
        #: the profile's rate now (1: full speed)
        self.rate = 1.0
        self._share = joint_velocity_scale
        self._inv_v_max = 1.0 / np.asarray(model.v_max, dtype=float)
        self.duration = 0.0
        self.error = np.zeros(6)
        self.dyn: Dynamics | None = None

    @property
    def done(self) -> bool:
        return self.started and self.t >= self.duration

    def _start(self, state: RobotState, p: Vec, R: Mat) -> None:
        self.p0, self.R0 = p.copy(), R.copy()
        self.dp = self.goal[:3, 3] - p
        self.w = pin.log3(R.T @ self.goal[:3, :3])  # rotation vector in the start hand frame
        length, angle = self._path()
        # path parameter s in [0, 1]: translation at `speed`, rotation at most 0.5 rad/s
        v = min(self.speed / max(length, 1e-9), 0.5 / max(angle, 1e-9), 5.0)
        # ramps in 0.25 s; with an acceleration, in speed / acceleration (the same path
        # acceleration, acceleration / length, where the translation sets the pace)
        a = 4.0 * v if self.acceleration is None else v * self.acceleration / self.speed
        self._profile = self._make_profile(length, v, a)
        self.duration = self._profile.duration
        M = self.model.mass_matrix(state.q, state.gripper_width)
        dyn = self.model.dynamics(state.q, state.dq, state.gripper_width)
        Lambda = np.linalg.inv(dyn.J @ np.linalg.solve(M, dyn.J.T))
        self.D = 2.0 * np.sqrt(self.K * np.abs(np.diag(Lambda)))
        self.posture = state.q.copy()
        self.t0 = state.t
        self.started = True

    def _make_profile(self, length: float, v: float, a: float) -> Trajectory | ChainedProfile:
        """The path parameter's profile: one rest-to-rest Ruckig profile at ``v`` (1/s) and
        ``a`` (1/s^2), or, with a final distance, a transit at ``v`` that arrives at the final
        stretch's start at its speed, then that stretch at it to rest."""
        if self.final_distance <= 0.0 or self.final_speed is None:
            return _profile(0.0, 1.0, v, a)
        v2 = min(v, self.final_speed / max(length, 1e-9))
        s1 = 1.0 - self.final_distance / max(length, 1e-9)
        if v2 >= v or s1 <= 0.0:
            return _profile(0.0, 1.0, v2, a * v2 / v)
        transit = _profile(0.0, s1, v, a, v1=v2)
        low, high = transit.position_extrema[0].min, transit.position_extrema[0].max
        if low < -1e-9 or high > s1 + 1e-9:
            # too short a transit to reach the final speed without turning back: all slow
            return _profile(0.0, 1.0, v2, a * v2 / v)
        # the arrival's ramps as long as the transit's (its acceleration in the ratio of the
        # speeds): it stops as gently as a whole line at the final speed would
        arrival = _profile(s1, 1.0, v2, a * v2 / v, v0=v2)
        return ChainedProfile(transit, arrival)

    def _path(self) -> tuple[float, float]:
        """Length (m) and angle (rad) of the whole motion, for its duration."""
        return float(np.linalg.norm(self.dp)), float(np.linalg.norm(self.w))

    def reference(self, s: float, ds: float) -> tuple[Vec, Mat, Vec]:
        """Set point at path parameter s in [0, 1] moving at ds 1/s: p, R, twist (base)."""
        return line_reference(self.p0, self.dp, self.R0, self.w, s, ds)

    def compute(self, state: RobotState) -> Vec:
        check_state(state)
        dyn = self.model.dynamics(state.q, state.dq, state.gripper_width)
        self.dyn = dyn  # this cycle's, for a subclass (the model still holds this state)
        if not self.started:
            self._start(state, dyn.p, dyn.R)
        self.t = state.t - self.t0 - self.lag
        moving = self.t < self.duration
        s, ds, _ = self._profile.at_time(self.t if moving else self.duration)
        s, ds = s[0], (ds[0] if moving else 0.0)
        p_ref, R_ref, v_ref = self.reference(s, ds)
        # the governor (see the module), the error, the impedance, the hold's integral and
        # the nullspace term J^T (F - X tau_null) + tau_null, in one compiled call
        tau_user, self.error, self.rate, lost, self._integral = line_torque(
            dyn.J, dyn.p, dyn.R, dyn.eta, state.q, state.dq, p_ref, R_ref, v_ref,
            self.K, self.D, self.posture, _EPS, ds != 0.0,
            self.rate, self._share, self._inv_v_max, GOVERNOR_DOWN * self.dt,
            GOVERNOR_UP * self.dt, not moving and self.K_I_rate > 0.0, self.integrating,
            self._integral, self.K_I_rate * self.dt, self._i_limit,
        )  # fmt: skip
        if lost:
            self.lag += lost * self.dt
        return self.limiter(tau_user, dyn.g)

    def position_error(self) -> float:
        """Distance of the hand from the current set point, m."""
        return float(math.sqrt(self.error[0] ** 2 + self.error[1] ** 2 + self.error[2] ** 2))


class CartesianArcController(CartesianLineController):
    """Turns the hand rigidly by ``angle`` rad about an axis through ``pivot`` (base frame):
    the motion of a grasped handle on a hinge (the battery lid).

    Args:
        pivot: a point on the axis, m. axis: its direction (normalised here).
        turn_hand: False moves the hand along the arc without turning it (a pinch grip on
            the handle across the axis lets the handle pivot between the fingers).
    """

    def __init__(
        self,
        model: RobotModel,
        pivot: Vec,
        axis: Vec,
        angle: float,
        speed: float = 0.05,
        stiffness: tuple[float, float] = (1200.0, 60.0),
        previous_user_torque: Vec | None = None,
        dt: float = 0.001,
        turn_hand: bool = True,
        hold_integral_rate: float = 0.0,
        hold_integral_limit: float = 10.0,
        joint_velocity_scale: float = 0.8,
    ) -> None:
        self.turn_hand = turn_hand
        self.pivot = np.asarray(pivot, dtype=float)
        a = np.asarray(axis, dtype=float)
        self.axis = a / np.linalg.norm(a)
        self.angle = float(angle)
        super().__init__(
            model,
            np.eye(4),
            speed,
            stiffness,
            previous_user_torque,
            dt,
            hold_integral_rate,
            hold_integral_limit,
            joint_velocity_scale=joint_velocity_scale,
        )

    def _path(self) -> tuple[float, float]:
        radius = float(np.linalg.norm(np.cross(self.axis, self.p0 - self.pivot)))
        return radius * abs(self.angle), abs(self.angle) if self.turn_hand else 0.0

    def _start(self, state: RobotState, p: Vec, R: Mat) -> None:
        self.p0, self.R0 = p.copy(), R.copy()
        R1 = pin.exp3(self.angle * self.axis)
        self.goal = np.eye(4)
        self.goal[:3, :3] = R1 @ R if self.turn_hand else R
        self.goal[:3, 3] = self.pivot + R1 @ (p - self.pivot)
        super()._start(state, p, R)

    def reference(self, s: float, ds: float) -> tuple[Vec, Mat, Vec]:
        return arc_reference(
            self.pivot, self.axis, self.angle, self.p0, self.R0, s, ds, self.turn_hand
        )
