"""configs/app_baseline.yaml: the board pose the app baseline was taught at, and how far a
person putting the board back misses it.

Loaded here, at the bottom of the rooms, because two rooms read the one file: the skills (the
app tree's ``TaughtBoard`` writes the taught pose as its belief) and the simulator (``rgc
bench --placement`` puts the board there, or there plus a person's error). Neither may import
the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from configs.paths import config_path
from configs.schema import bounds, load


@dataclass(frozen=True)
class TaughtPose:
    """Where the board stood when the app was taught, base frame.

    Attributes:
        xyz: the board frame's origin (the centre of its top face), m.
        yaw_deg: the board's turn about the table normal, deg.
    """

    xyz: tuple[float, float, float]
    yaw_deg: float = field(default=0.0, metadata=bounds(lo=-180.0, hi=180.0))

    def __post_init__(self) -> None:
        if self.xyz[2] <= 0.0:
            raise ValueError(
                f"xyz: the board's top face is above the table (z > 0), got {self.xyz}"
            )

    @property
    def base_T_board(self) -> NDArray[np.float64]:
        """The taught pose as a 4x4 transform (level: a turn about z only)."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        T = np.eye(4)
        T[:2, :2] = [[c, -s], [s, c]]
        T[:3, 3] = self.xyz
        return T


@dataclass(frozen=True)
class ReplacementError:
    """A person's error putting the board back: uniform within these half-ranges.

    Attributes:
        xy_mm: along each of the base frame's x and y, mm.
        yaw_deg: about the table normal, deg.
    """

    xy_mm: float = field(default=3.0, metadata=bounds(lo=0.0, hi=50.0))
    yaw_deg: float = field(default=1.0, metadata=bounds(lo=0.0, hi=45.0))


@dataclass(frozen=True)
class AppBaseline:
    """configs/app_baseline.yaml."""

    taught: TaughtPose
    replaced: ReplacementError = field(default_factory=ReplacementError)


def load_app_baseline(path: str | Path | None = None) -> AppBaseline:
    return load(AppBaseline, path or config_path("app_baseline.yaml"))
