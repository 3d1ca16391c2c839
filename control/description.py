"""The robot as it describes itself: the arm's URDF and the end effector mounted on its flange.

A Franka robot serves the URDF of its arm (libfranka's ``Robot::load_model``: links ``link0`` to
``link7`` and the flange ``link8``, no hand), and Desk holds the end effector's parameters that
libfranka reports in its robot state: ``F_T_EE`` (the TCP in the flange frame), ``m_ee``,
``F_x_Cee`` (the centre of mass in the flange frame) and ``I_ee`` (the inertia about that centre
of mass). ``build_model`` turns both into the Pinocchio model that control/ works on: the arm's
links, the end effector's inertia added to the flange's body, and the frame ``EE_FRAME`` at the
TCP, the name every module uses for ``ee``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from configs.errors import InputError

EE_FRAME = "panda_hand_tcp"
N_ARM = 7
Vec = NDArray[np.float64]
Mat = NDArray[np.float64]


class DescriptionError(InputError):
    """A robot description that cannot make a model: bad end effector values, a URDF that does
    not parse, lacks the flange or is no 7-joint arm."""


def _array(name: str, value: ArrayLike, shape: tuple[int, ...]) -> NDArray[np.float64]:
    a = np.array(value, dtype=float)
    if a.shape != shape or not np.all(np.isfinite(a)):
        raise DescriptionError(f"{name} must be a finite array of shape {shape}, got {a.shape}")
    a.flags.writeable = False
    return a


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """The arm's URDF and its end effector, as the robot and Desk describe them.

    Attributes:
        urdf: the arm's URDF text (mesh files need not resolve: the model uses none).
        flange_frame: the URDF's frame of the flange (F), ``link8`` on a Franka arm.
        flange_T_ee: 4x4 pose of the TCP (``ee``) in the flange frame (libfranka's ``F_T_EE``).
        ee_mass: the end effector's mass, kg (``m_ee``).
        ee_com: its centre of mass in the flange frame, m (``F_x_Cee``).
        ee_inertia: its 3x3 rotational inertia about the centre of mass, axes of the flange
            frame, kg m^2 (``I_ee``).
        hand_geometry: the end effector is a Franka Hand: the planner gives it the hand's and
            the fingers' collision shapes (the fingers fully open).

    Raises:
        DescriptionError: a value of the wrong shape, not finite, a pose that is no rigid
            transform, a negative mass or an inertia that is not symmetric positive semidefinite.
    """

    urdf: str
    flange_frame: str
    flange_T_ee: Mat
    ee_mass: float
    ee_com: Vec
    ee_inertia: Mat
    hand_geometry: bool = True

    def __post_init__(self) -> None:
        T = _array("flange_T_ee", self.flange_T_ee, (4, 4))
        R = T[:3, :3]
        if not (
            np.allclose(R.T @ R, np.eye(3), atol=1e-6)
            and np.linalg.det(R) > 0
            and np.allclose(T[3], [0.0, 0.0, 0.0, 1.0])
        ):
            raise DescriptionError("flange_T_ee must be a rigid transform (rotation, translation)")
        inertia = _array("ee_inertia", self.ee_inertia, (3, 3))
        if not np.allclose(inertia, inertia.T, atol=1e-12) or np.linalg.eigvalsh(inertia)[0] < 0:
            raise DescriptionError("ee_inertia must be symmetric positive semidefinite")
        if not (np.isfinite(self.ee_mass) and self.ee_mass >= 0.0):
            raise DescriptionError(f"ee_mass must be >= 0 kg, got {self.ee_mass}")
        object.__setattr__(self, "flange_T_ee", T)
        object.__setattr__(self, "ee_com", _array("ee_com", self.ee_com, (3,)))
        object.__setattr__(self, "ee_inertia", inertia)
        object.__setattr__(self, "ee_mass", float(self.ee_mass))

    @classmethod
    def franka_hand(cls, urdf: str, flange_frame: str = "link8") -> RobotDescription:
        """A Franka arm with the Franka Hand at Desk's defaults for it.

        The TCP 0.1034 m out of the flange and turned -45 deg about its z axis (the hand is
        mounted so); 0.73 kg, the centre of mass at (-0.01, 0, 0.03) m in the flange frame and
        the inertia diag(0.001, 0.0025, 0.0017) kg m^2. franka_description's
        ``end_effectors/franka_hand/inertials.yaml`` has the same numbers in the hand's frame,
        turned -45 deg from the flange's (its centre of mass lies 8 mm from this one).
        """
        c, s = np.cos(-np.pi / 4), np.sin(-np.pi / 4)
        flange_T_ee = np.array(
            [[c, -s, 0.0, 0.0], [s, c, 0.0, 0.0], [0.0, 0.0, 1.0, 0.1034], [0.0, 0.0, 0.0, 1.0]]
        )
        return cls(
            urdf=urdf,
            flange_frame=flange_frame,
            flange_T_ee=flange_T_ee,
            ee_mass=0.73,
            ee_com=np.array([-0.01, 0.0, 0.03]),
            ee_inertia=np.diag([0.001, 0.0025, 0.0017]),
        )

    @classmethod
    def from_libfranka(
        cls,
        urdf: str,
        F_T_EE: ArrayLike,
        m_ee: float,
        F_x_Cee: ArrayLike,
        I_ee: ArrayLike,
        *,
        flange_frame: str = "link8",
        hand_geometry: bool = True,
    ) -> RobotDescription:
        """From a libfranka robot state's fields: ``F_T_EE`` and ``I_ee`` are column-major
        arrays of 16 and 9 values, as libfranka gives them."""
        return cls(
            urdf=urdf,
            flange_frame=flange_frame,
            flange_T_ee=np.reshape(np.asarray(F_T_EE, dtype=float), (4, 4), order="F"),
            ee_mass=m_ee,
            ee_com=np.asarray(F_x_Cee, dtype=float),
            ee_inertia=np.reshape(np.asarray(I_ee, dtype=float), (3, 3), order="F"),
            hand_geometry=hand_geometry,
        )


def build_model(description: RobotDescription) -> pin.Model:
    """The Pinocchio model of a described robot: 7 joints, the end effector's inertia on the
    flange's body and the frame ``EE_FRAME`` at ``flange * flange_T_ee``.

    Raises:
        DescriptionError: the URDF does not parse, has no frame ``flange_frame``, already has
            a frame ``EE_FRAME``, or its joints are not the 7 revolute joints of an arm.
    """
    try:
        model = pin.buildModelFromXML(description.urdf)
    except ValueError as e:
        raise DescriptionError(f"the robot's URDF does not parse: {e}") from None
    joints = [model.names[j] for j in range(1, model.njoints)]
    if model.nq != N_ARM or model.nv != N_ARM:
        raise DescriptionError(
            f"the robot's URDF has {model.nv} degrees of freedom (joints {joints}); "
            f"an arm of {N_ARM} revolute joints without a hand is expected"
        )
    if not model.existFrame(description.flange_frame):
        bodies = [f.name for f in model.frames if f.type == pin.BODY]
        raise DescriptionError(
            f"flange frame '{description.flange_frame}' not found in the robot's URDF. "
            f"Available links: {bodies}"
        )
    if model.existFrame(EE_FRAME):
        raise DescriptionError(f"the robot's URDF already has a frame '{EE_FRAME}'")
    flange_id = model.getFrameId(description.flange_frame)
    flange = model.frames[flange_id]
    joint = flange.parentJoint
    joint_T_flange = flange.placement
    flange_I_ee = pin.Inertia(description.ee_mass, description.ee_com, description.ee_inertia)
    model.inertias[joint] = model.inertias[joint] + joint_T_flange.act(flange_I_ee)
    T = description.flange_T_ee
    joint_T_ee = joint_T_flange * pin.SE3(T[:3, :3], T[:3, 3])
    model.addFrame(pin.Frame(EE_FRAME, joint, flange_id, joint_T_ee, pin.OP_FRAME))
    return model
