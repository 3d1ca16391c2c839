"""The arm's kinematics and dynamics in Pinocchio: the simulated Panda, or a robot's own model.

By default the model is the Panda of example-robot-data, from the URDF that MuJoCo loads too. It
keeps the hand's two finger joints (9 DoF), so gravity and inertia match the simulated robot for
any finger opening. Built from a ``RobotDescription`` (the URDF a Franka robot serves and its end
effector, control.description), the model has the arm's 7 joints only, the end effector rigid on
the flange. Every method takes the 7 arm joint positions (and the finger distance, used only
where the model has fingers) and returns the arm's 7-DoF quantities. Jacobians are
LOCAL_WORLD_ALIGNED: the velocity of the ``ee`` frame's origin and its angular velocity, both in
the base frame.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from configs.assets import panda_description
from control.description import EE_FRAME, N_ARM, RobotDescription, build_model
from control.kernels import symmetric_from_upper
from control.robot_config import ArmConfig, load_robot_config

Vec = NDArray[np.float64]
Mat = NDArray[np.float64]
PANDA_FLANGE = "panda_link8"  # the flange frame of example-robot-data's Panda


@dataclass(slots=True)
class Dynamics:
    """What a 1 kHz controller needs from the model, computed in one pass.

    Attributes:
        p: ``ee`` position in the base frame, m.
        R: ``ee`` orientation, base_R_ee.
        J: 6x7 frame Jacobian, LOCAL_WORLD_ALIGNED.
        g: 7 gravity torques, Nm.
        eta: 7 Coriolis and centrifugal torques C(q, dq) dq, Nm.
    """

    p: Vec
    R: Mat
    J: Mat
    g: Vec
    eta: Vec


class _Scratch(threading.local):
    """One thread's Pinocchio data and configuration buffers of a model (built on first use
    in each thread)."""

    def __init__(self, model: pin.Model) -> None:
        self.data = model.createData()
        self.q = pin.neutral(model)
        self.v = np.zeros(model.nv)


class RobotModel:
    """Pinocchio model of the arm with its limits.

    Joint position, velocity and torque limits come from the model's URDF (its ``<limit>``
    elements: ``lowerPositionLimit``/``upperPositionLimit``, ``velocityLimit``,
    ``effortLimit``). A URDF has no field for acceleration and jerk: those, the home posture,
    the armature and the torque rate limit come from ``arm`` (configs/robot.yaml). The Panda's
    URDF carries the same velocity and torque limits as configs/robot.yaml.

    Args:
        arm: the arm's configured limits; None: configs/robot.yaml's.
        description: the robot's own model (the URDF it serves and its end effector); None:
            the Panda of example-robot-data with its hand and fingers.

    Attributes:
        description: the description the model was built from, None for the Panda.
        urdf: the Panda's URDF file; None for a described robot.
        n_fingers: the model's finger joints after the arm's 7 (2 for the Panda, else 0).
        ee_frame, flange_frame: the ids of the TCP's frame and the flange's.
        q_lower, q_upper: joint position limits, rad.
        v_max: joint velocity limits, rad/s.
        a_max, j_max: joint acceleration (rad/s^2) and jerk (rad/s^3) limits.
        tau_max: joint torque limits, Nm.

    Raises:
        DescriptionError: the description makes no 7-joint arm with its flange.
    """

    def __init__(
        self, arm: ArmConfig | None = None, description: RobotDescription | None = None
    ) -> None:
        self.arm = arm or load_robot_config().arm
        self.description = description
        self.urdf: Path | None
        if description is None:
            self.urdf = panda_description().urdf
            self.model = pin.buildModelFromUrdf(str(self.urdf))
        else:
            self.urdf = None
            self.model = build_model(description)
        self.n_fingers = self.model.nq - N_ARM
        self.model.armature[:N_ARM] = self.arm.armature
        self._scratch = _Scratch(self.model)
        self.ee_frame = self.model.getFrameId(EE_FRAME)
        self.flange_frame = self.model.getFrameId(
            PANDA_FLANGE if description is None else description.flange_frame
        )
        self.q_lower = self.model.lowerPositionLimit[:N_ARM].copy()
        self.q_upper = self.model.upperPositionLimit[:N_ARM].copy()
        self.v_max = self.model.velocityLimit[:N_ARM].copy()
        self.a_max = np.asarray(self.arm.acceleration_limit)
        self.j_max = np.asarray(self.arm.jerk_limit)
        self.tau_max = self.model.effortLimit[:N_ARM].copy()
        self.home_q = np.asarray(self.arm.home_q)

    # Each thread computes in a Data of its own: on a real robot the 1 kHz loop's controllers
    # and the tree's IK and FK use this model at the same time (tests/control/test_model.py).
    @property
    def data(self) -> pin.Data:
        """This thread's Pinocchio data (the results of this thread's last computation)."""
        return self._scratch.data

    @property
    def _q(self) -> Vec:
        return self._scratch.q

    @property
    def _v(self) -> Vec:
        return self._scratch.v

    def load(self, q: Vec, width: float, dq: Vec | None = None) -> tuple[Vec, Vec]:
        """Write the arm state into the model's full configuration and velocity (the fingers at
        ``width`` m apart, where the model has them).

        Returns this thread's q and v arrays of the model (reused: read them, do not keep
        them).
        """
        s = self._scratch
        s.q[:N_ARM] = q
        if self.n_fingers:
            s.q[N_ARM:] = 0.5 * width
        if dq is not None:
            s.v[:N_ARM] = dq
        return s.q, s.v

    def frame_pose(self, q: Vec, frame: int, width: float = 0.08) -> Mat:
        """``base_T_frame`` of the model's frame ``frame`` (an id) at joint positions ``q``."""
        q_full, _ = self.load(q, width)
        d = self.data
        pin.framesForwardKinematics(self.model, d, q_full)
        oMf = d.oMf[frame]
        T = np.eye(4)
        T[:3, :3] = oMf.rotation
        T[:3, 3] = oMf.translation
        return T

    def fk(self, q: Vec, width: float = 0.08) -> Mat:
        """``base_T_ee`` at joint positions ``q`` (rad)."""
        return self.frame_pose(q, self.ee_frame, width)

    def gravity(self, q: Vec, width: float = 0.08) -> Vec:
        """g(q), Nm."""
        self.load(q, width)
        return pin.computeGeneralizedGravity(self.model, self.data, self._q)[:N_ARM].copy()

    def mass_matrix(self, q: Vec, width: float = 0.08) -> Mat:
        """M(q), kg m^2 (symmetric)."""
        self.load(q, width)
        # CRBA fills the upper triangle: mirrored (a copy, exact)
        return symmetric_from_upper(pin.crba(self.model, self.data, self._q), N_ARM)

    def coriolis(self, q: Vec, dq: Vec, width: float = 0.08) -> Vec:
        """C(q, dq) dq, Nm."""
        self.load(q, width, dq)
        nle = pin.nonLinearEffects(self.model, self.data, self._q, self._v)
        g = pin.computeGeneralizedGravity(self.model, self.data, self._q)
        return (nle - g)[:N_ARM].copy()

    def inverse_dynamics(self, q: Vec, dq: Vec, ddq: Vec, width: float = 0.08) -> Vec:
        """M(q) ddq + C(q, dq) dq + g(q), Nm (recursive Newton-Euler)."""
        self.load(q, width, dq)
        a = np.zeros(self.model.nv)
        a[:N_ARM] = ddq
        return pin.rnea(self.model, self.data, self._q, self._v, a)[:N_ARM].copy()

    def dynamics(self, q: Vec, dq: Vec, width: float) -> Dynamics:
        """Pose, Jacobian, g and C dq in one lean pass: the 1 kHz fast path.

        One Pinocchio pass (``computeAllTerms``: kinematics, Jacobians, the mass matrix, the
        nonlinear terms and gravity). The returned arrays are new each call (safe to keep);
        the mass matrix stays in this thread's ``data.M`` (upper triangle) until the next
        computation, for the momentum observer (``MomentumObserver.update(loaded=True)``).
        """
        m, fid = self.model, self.ee_frame
        q_full, v = self.load(q, width, dq)
        d = self._scratch.data
        pin.computeAllTerms(m, d, q_full, v)
        oMf = pin.updateFramePlacement(m, d, fid)
        J = pin.getFrameJacobian(m, d, fid, pin.LOCAL_WORLD_ALIGNED)[:, :N_ARM]
        g = d.g[:N_ARM].copy()
        return Dynamics(p=oMf.translation, R=oMf.rotation, J=J, g=g, eta=d.nle[:N_ARM] - g)

    def within_limits(self, q: Vec, margin: float = 0.0) -> bool:
        """Whether ``q`` lies inside the joint limits shrunk by ``margin`` rad."""
        return bool(np.all(q >= self.q_lower + margin) and np.all(q <= self.q_upper - margin))
