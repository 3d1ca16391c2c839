"""Locate the Franka Panda description shipped by the ``example-robot-data`` distribution.

example-robot-data 6.x installs its robots as data files (a cmeel prefix) without a Python
module, so the files are found through the distribution's record in ``importlib.metadata``.
Both Pinocchio (control/) and MuJoCo (sim/) load the same URDF from here, so their kinematics
and dynamics agree.
"""

from __future__ import annotations

import importlib.metadata
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from configs.errors import AssetError

DISTRIBUTION = "example-robot-data"
PANDA_PACKAGE_URI = "package://example-robot-data/robots/panda_description/"


@dataclass(frozen=True)
class PandaDescription:
    """Paths of the Panda model files.

    Attributes:
        root: the ``panda_description`` folder.
        urdf: ``urdf/panda.urdf`` (collision meshes as STL, visual meshes as DAE).
        srdf: ``srdf/panda.srdf`` (disabled collision pairs, the default posture).
        collision_mesh_dir: folder of the STL collision meshes.
    """

    root: Path
    urdf: Path
    srdf: Path
    collision_mesh_dir: Path

    def resolve_uri(self, uri: str) -> Path:
        """Map a ``package://example-robot-data/robots/panda_description/...`` URI to a path."""
        if uri.startswith(PANDA_PACKAGE_URI):
            return self.root / uri[len(PANDA_PACKAGE_URI) :]
        return Path(uri)


@cache
def panda_description() -> PandaDescription:
    """Find the Panda URDF, SRDF and meshes of the installed example-robot-data.

    Raises:
        AssetError: the distribution is not installed, or its Panda files are missing.
    """
    try:
        dist = importlib.metadata.distribution(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise AssetError(
            f"the Panda model comes from the '{DISTRIBUTION}' package, which is not installed; "
            f"run: pip install '{DISTRIBUTION}>=6'"
        ) from None
    urdf = next(
        (
            Path(str(f.locate()))
            for f in dist.files or []
            if f.as_posix().endswith("robots/panda_description/urdf/panda.urdf")
        ),
        None,
    )
    if urdf is None or not urdf.is_file():
        raise AssetError(
            f"'{DISTRIBUTION}' {dist.version} is installed but has no "
            "robots/panda_description/urdf/panda.urdf; reinstall it"
        )
    root = urdf.parent.parent
    description = PandaDescription(
        root=root,
        urdf=urdf,
        srdf=root / "srdf" / "panda.srdf",
        collision_mesh_dir=root / "meshes" / "collision",
    )
    missing = [p for p in (description.srdf, description.collision_mesh_dir) if not p.exists()]
    if missing:
        raise AssetError(f"'{DISTRIBUTION}' {dist.version} lacks {', '.join(map(str, missing))}")
    return description
