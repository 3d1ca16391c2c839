"""configs/touch.yaml: the board belief's prior, the probe, the guarded move and the touches."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

from configs import config_path
from configs.schema import bounds, load

_POS = bounds(lo=0.0, open_lo=True)


@dataclass(frozen=True)
class PriorConfig:
    """The camera's 1-sigma, board frame."""

    xyz_mm: tuple[float, float, float] = field(default=(3.0, 3.0, 2.0), metadata=_POS)
    rpy_deg: tuple[float, float, float] = field(default=(0.3, 0.3, 0.4), metadata=_POS)

    @property
    def sigma_xyz(self) -> np.ndarray:
        return np.asarray(self.xyz_mm) * 1e-3

    @property
    def sigma_rpy(self) -> np.ndarray:
        return np.radians(self.rpy_deg)


@dataclass(frozen=True)
class ProbeConfig:
    """The closed fingertip pads as a probe, hand frame, m."""

    tip: float = field(default=0.0112, metadata=bounds(lo=0.0))
    half_x: float = field(default=0.00875, metadata=bounds(lo=0.0))
    pad_thickness: float = field(default=0.006, metadata=bounds(lo=0.0))

    def support(self, direction_hand: np.ndarray, width: float) -> float:
        """How far the pads reach from the TCP in a horizontal hand-frame direction, m."""
        u = np.asarray(direction_hand, dtype=float)
        return float(self.half_x * abs(u[0]) + (width / 2 + self.pad_thickness) * abs(u[1]))


@dataclass(frozen=True)
class GuardedConfig:
    speed: float = field(default=0.01, metadata=bounds(lo=0.0, hi=0.1, open_lo=True))
    force: float = field(default=4.0, metadata=bounds(lo=0.5, hi=30.0))
    tare_s: float = field(default=0.4, metadata=bounds(lo=0.0))
    confirm_s: float = field(default=0.005, metadata=bounds(lo=0.0))
    stiffness: tuple[float, float] = field(default=(1500.0, 100.0), metadata=_POS)


@dataclass(frozen=True)
class SigmaConfig:
    surface: float = field(default=0.0003, metadata=_POS)
    edge: float = field(default=0.0004, metadata=_POS)


@dataclass(frozen=True)
class TouchConfig:
    """One touch of RefineBoard: a top-face point or a point of the housing's side."""

    kind: Literal["surface", "edge"]
    xy: tuple[float, float]
    normal: tuple[float, float] = (0.0, 0.0)
    #: the hand's yaw about the board normal (task_poses.yaml convention), deg; None: the
    #: least turn from the hand's present orientation
    yaw_deg: float | None = None

    def __post_init__(self) -> None:
        n = float(np.hypot(*self.normal))
        if self.kind == "edge" and abs(n - 1.0) > 1e-6:
            raise ValueError(f"an edge's normal must be a unit vector, got {list(self.normal)}")


@dataclass(frozen=True)
class TouchConfigs:
    """configs/touch.yaml."""

    prior: PriorConfig = field(default_factory=PriorConfig)
    probe: ProbeConfig = field(default_factory=ProbeConfig)
    guarded: GuardedConfig = field(default_factory=GuardedConfig)
    sigma: SigmaConfig = field(default_factory=SigmaConfig)
    clearance: float = field(default=0.02, metadata=bounds(lo=0.0, open_lo=True))
    #: a contact further than this many standard deviations from the belief's prediction is
    #: something else than the feature (an outlier): left out
    gate: float = field(default=4.0, metadata=bounds(lo=1.0))
    depth: float = field(default=0.008, metadata=bounds(lo=0.0, open_lo=True))
    touches: dict[str, TouchConfig] = field(default_factory=dict)


def load_touch_config(path: str | Path | None = None) -> TouchConfigs:
    return load(TouchConfigs, path or config_path("touch.yaml"))
