"""Write an offline MJCF of the FR3 for franka-sim from franka-sim's own bundled fr3.urdf.

franka-sim fetches its FR3 model from the network unless ``$FR3_MJCF`` names a local MJCF.
This builds one from the URDF that franka-sim ships (the same URDF its server serves through
GetRobotModel, so the client's Pinocchio model and the simulated arm share kinematics and
inertias):

- the URDF's meshes are dropped (the package:// meshes are not shipped);
- each link gets one capsule, named ``linkN_collision`` (franka-sim's self-collision monitor
  looks for that name), from its joint to the next joint, radius ``RADII[N]``;
- contacts are excluded between links fewer than three apart (neighbours touch by build);
- each joint gets an armature and a damping like the Menagerie FR3's.

Runs in franka-sim's own virtual environment (its MuJoCo): ``python fr3_mjcf.py OUT.xml``.
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import franka_sim
import mujoco
import numpy as np

#: capsule radius of link0..link7, m (enveloping the FR3's castings, a little inside)
RADII = (0.07, 0.065, 0.065, 0.06, 0.06, 0.06, 0.05, 0.045)
ARMATURE = 0.1  # kg m^2, reflected rotor inertia (as the Menagerie Panda's joints)
DAMPING = 1.0  # N m s/rad


def fr3_urdf() -> Path:
    return Path(franka_sim.__file__).resolve().parent / "models" / "fr3.urdf"


def stripped_urdf(path: Path) -> str:
    """The URDF without its visual and collision meshes."""
    root = ET.parse(path).getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                link.remove(el)
    mujoco_el = ET.SubElement(root, "mujoco")
    ET.SubElement(mujoco_el, "compiler", {"discardvisual": "true", "fusestatic": "false"})
    return ET.tostring(root, encoding="unicode")


def main(out: str) -> None:
    model = mujoco.MjModel.from_xml_string(stripped_urdf(fr3_urdf()))
    tmp = Path(out).with_suffix(".raw.xml")
    mujoco.mj_saveLastXML(str(tmp), model)
    tree = ET.parse(tmp)
    tmp.unlink()
    root = tree.getroot()
    bodies = {b.get("name"): b for b in root.iter("body")}
    for n in range(8):
        body = bodies[f"link{n}"]
        child = bodies.get(f"link{n + 1}")
        end = np.zeros(3) if child is None else np.array(child.get("pos", "0 0 0").split(), float)
        if n == 7:
            end = np.array([0.0, 0.0, 0.107])  # the flange
        if np.linalg.norm(end) < 1e-3:  # a joint at the link's origin: a short vertical capsule
            end = np.array([0.0, 0.0, -0.08 if n in (2, 4, 6) else 0.08])
        if n == 4:  # the elbow's housing only: the forearm is link5's
            end = np.array([-0.0825, 0.08, 0.0])
        if n == 5:  # the forearm reaches back from joint 5 towards the elbow along -z
            end = np.array([0.0, 0.0, -0.25])
        geom = ET.Element(
            "geom",
            {
                "name": f"link{n}_collision",
                "type": "capsule",
                "fromto": f"0 0 0 {end[0]:.4f} {end[1]:.4f} {end[2]:.4f}",
                "size": f"{RADII[n]}",
                "rgba": "0.9 0.9 0.9 1",
                "contype": "1",
                "conaffinity": "1",
            },
        )
        body.insert(0, geom)
    for joint in root.iter("joint"):
        joint.set("armature", f"{ARMATURE}")
        joint.set("damping", f"{DAMPING}")
    contact = ET.SubElement(root, "contact")
    for i in range(8):
        for j in range(i + 1, min(i + 3, 8)):
            ET.SubElement(contact, "exclude", {"body1": f"link{i}", "body2": f"link{j}"})
    tree.write(out)
    mujoco.MjModel.from_xml_path(out)  # it compiles
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1])
