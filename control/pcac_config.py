"""PCAC parameters per task (configs/pcac.yaml), validated where they are loaded."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from configs import config_path
from configs.errors import ConfigError
from configs.schema import bounds, build, load_yaml

AXES: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")
Vec6 = tuple[float, float, float, float, float, float]
SIX_AXIS_KEYS: frozenset[str] = frozenset(
    {
        "stiffness",
        "stiffness_i",
        "free_damping",
        "force",
        "force_kp",
        "force_ki",
        "force_kd",
        "force_integral_limit",
        "speed_limit",
    }
)


@dataclass(frozen=True)
class WiggleParams:
    """The wiggle motion: orientation oscillation about the hand's x and y axes."""

    enabled: bool = False
    frequency_hz: float = field(default=2.0, metadata=bounds(lo=0.0, open_lo=True))
    amplitude_deg: float = field(default=1.0, metadata=bounds(lo=0.0, hi=10.0))
    phase_deg: float = 90.0


@dataclass(frozen=True)
class PcacParams:
    """The user's parameters of Algorithm 2 for one task (units: see configs/pcac.yaml)."""

    frame_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    stiffness: Vec6 = field(default=(1500.0,) * 3 + (80.0,) * 3, metadata=bounds(lo=0.0))
    stiffness_i: Vec6 = field(default=(0.0,) * 6, metadata=bounds(lo=0.0))
    damping_ratio: float = field(default=1.0, metadata=bounds(lo=0.0, open_lo=True))
    free_damping: Vec6 = field(default=(30.0,) * 3 + (1.0,) * 3, metadata=bounds(lo=0.0))
    force: Vec6 = (0.0,) * 6
    force_kp: Vec6 = field(default=(0.5,) * 6, metadata=bounds(lo=0.0))
    force_ki: Vec6 = field(default=(8.0,) * 6, metadata=bounds(lo=0.0))
    force_kd: Vec6 = field(default=(0.0,) * 6, metadata=bounds(lo=0.0))
    force_integral_limit: Vec6 = field(default=(40.0,) * 3 + (3.0,) * 3, metadata=bounds(lo=0.0))
    #: the hand's speed along a force-controlled axis at which its push has faded out, m/s and
    #: rad/s (the fade starts at SPEED_FADE_FROM of it; control.pcac)
    speed_limit: Vec6 = field(
        default=(0.5,) * 3 + (2.0,) * 3, metadata=bounds(lo=0.0, open_lo=True)
    )
    derivative_cutoff_hz: float = field(default=20.0, metadata=bounds(lo=0.0, open_lo=True))
    wiggle: WiggleParams = field(default_factory=WiggleParams)
    nullspace_stiffness: float = field(default=10.0, metadata=bounds(lo=0.0))
    nullspace_damping: float = field(default=2.0, metadata=bounds(lo=0.0))
    bias_window_s: float = field(default=0.05, metadata=bounds(lo=0.0, hi=1.0))

    def __post_init__(self) -> None:
        for i, axis in enumerate(AXES):
            if self.stiffness[i] > 0.0 and self.force[i] != 0.0:
                raise ValueError(
                    f"axis '{axis}' has both a stiffness ({self.stiffness[i]}) and a desired "
                    f"force ({self.force[i]}); set one of them to zero"
                )
        if self.derivative_cutoff_hz * 2 * math.pi * 0.001 > 0.5:
            raise ValueError("derivative_cutoff_hz is too high for a 1 kHz controller (<= 79 Hz)")

    @property
    def force_axes(self) -> tuple[bool, ...]:
        """Which task-frame axes are force-controlled (stiffness 0)."""
        return tuple(k == 0.0 for k in self.stiffness)


def _axes_to_list(value: Any, base: list[float], source: str, where: str) -> Any:
    """A mapping {axis: value} over ``base``, or a list of six, into a list of six."""
    if isinstance(value, dict):
        out = list(base)
        for axis, v in value.items():
            if axis not in AXES:
                raise ConfigError(
                    source, f"{where}.{axis}", f"unknown axis; expected one of {list(AXES)}"
                )
            out[AXES.index(axis)] = v
        return out
    if isinstance(value, list) and len(value) != 6:
        raise ConfigError(source, where, f"expected 6 values ({', '.join(AXES)}), got {len(value)}")
    return value


def _merge(defaults: dict, task: dict, source: str, where: str) -> dict:
    merged: dict[str, Any] = {}
    for key in set(defaults) | set(task):
        if key in SIX_AXIS_KEYS:
            base = _axes_to_list(defaults.get(key, [0.0] * 6), [0.0] * 6, source, f"defaults.{key}")
            merged[key] = (
                _axes_to_list(task[key], base, source, f"{where}.{key}") if key in task else base
            )
        elif (
            key == "wiggle"
            and isinstance(defaults.get(key), dict)
            and isinstance(task.get(key), dict)
        ):
            merged[key] = {**defaults[key], **task[key]}
        else:
            merged[key] = task.get(key, defaults.get(key))
    return merged


def load_pcac_config(path: str | Path | None = None) -> dict[str, PcacParams]:
    """All tasks of configs/pcac.yaml (or ``path``), each merged over ``defaults``.

    Raises:
        ConfigError: naming the file and the ``tasks.<name>.<key>`` of the first bad value.
    """
    path = Path(path) if path else config_path("pcac.yaml")
    source = str(path)
    data = load_yaml(path)
    if not isinstance(data, dict) or not isinstance(data.get("tasks"), dict):
        raise ConfigError(source, "tasks", "missing section: a mapping of task names")
    defaults = data.get("defaults") or {}
    if not isinstance(defaults, dict):
        raise ConfigError(source, "defaults", "expected a mapping")
    unknown = sorted(set(data) - {"defaults", "tasks"})
    if unknown:
        raise ConfigError(source, unknown[0], "unknown section; expected 'defaults' and 'tasks'")
    out: dict[str, PcacParams] = {}
    for name, task in data["tasks"].items():
        where = f"tasks.{name}"
        if task is None:
            task = {}
        if not isinstance(task, dict):
            raise ConfigError(source, where, "expected a mapping")
        out[name] = build(PcacParams, _merge(defaults, task, source, where), source, where)
    return out
