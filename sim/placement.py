"""Where a run's board is put: drawn from the placement region, or at the app baseline's
taught pose, exactly or as a person puts it back (``rgc bench/run --placement``).

- ``random`` (the default): the World draws the pose from configs/world.yaml's region, as it
  always has (the config is left as it is: the same reports per seed).
- ``taught``: exactly at configs/app_baseline.yaml's taught pose.
- ``replaced``: the taught pose plus a person's error, uniform within that file's
  ``replaced`` half-ranges, drawn from a stream of the seed of its own.

The board still goes through the World's own draw, from a region shrunk to the one pose
(``rng.uniform(a, a)`` is ``a``): so the World's generator advances as with a drawn pose (its
camera noise is that of the seed's random placement), and the fault profile's shim and tilt
apply on top, as they do to a drawn pose.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal, get_args

import numpy as np

from configs.app_baseline import AppBaseline, load_app_baseline
from configs.errors import InputError
from sim.scene import PlacementConfig, WorldConfig

Placement = Literal["random", "taught", "replaced"]
PLACEMENTS: tuple[str, ...] = get_args(Placement)
#: spawn key of the person's error's stream (the World draws from ``default_rng(seed)``, the
#: faults from their own streams)
_STREAM = 0xB0A2D


@dataclass(frozen=True)
class PersonError:
    """How far a person put the board from the taught pose: base-frame x, y (m), yaw (deg)."""

    dx: float = 0.0
    dy: float = 0.0
    dyaw_deg: float = 0.0


def check_placement(placement: str) -> Placement:
    """``placement`` if it is one; InputError naming the choices otherwise."""
    if placement not in PLACEMENTS:
        raise InputError(
            f"unknown board placement {placement!r}; expected one of {list(PLACEMENTS)}"
        )
    return placement  # type: ignore[return-value]


def person_error(seed: int, app: AppBaseline) -> PersonError:
    """The error of the person who put the board back for run ``seed``."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(_STREAM,)))
    xy = app.replaced.xy_mm * 1e-3
    dx, dy = rng.uniform(-xy, xy, size=2)
    dyaw = rng.uniform(-app.replaced.yaw_deg, app.replaced.yaw_deg)
    return PersonError(float(dx), float(dy), float(dyaw))


def placement_region(
    placement: str, seed: int, app: AppBaseline | None = None
) -> PlacementConfig | None:
    """The one-pose region of a taught or replaced board (None: ``random``, the World's own).

    ``app``: default configs/app_baseline.yaml.

    Raises:
        InputError: an unknown placement; a bad configs/app_baseline.yaml.
    """
    if check_placement(placement) == "random":
        return None
    app = app or load_app_baseline()
    x, y, _ = app.taught.xyz
    yaw = app.taught.yaw_deg
    if placement == "replaced":
        e = person_error(seed, app)
        x, y, yaw = x + e.dx, y + e.dy, yaw + e.dyaw_deg
    return PlacementConfig(x=(x, x), y=(y, y), yaw_deg=(yaw, yaw))


def placed_config(
    placement: str, seed: int, base: WorldConfig, app: AppBaseline | None = None
) -> WorldConfig:
    """``base`` with the board placed for run ``seed`` (``base`` itself for ``random``)."""
    region = placement_region(placement, seed, app)
    if region is None:
        return base
    return dataclasses.replace(base, cell=dataclasses.replace(base.cell, placement=region))


def run_placement(placement: str, seed: int, app: AppBaseline | None = None) -> dict[str, Any]:
    """How run ``seed``'s board was put, for its report (JSON-ready): the placement's name and,
    for ``replaced``, the person's error this seed drew (mm, deg)."""
    out: dict[str, Any] = {"name": check_placement(placement)}
    if placement == "replaced":
        e = person_error(seed, app or load_app_baseline())
        out["person_error"] = {
            "dx_mm": round(e.dx * 1e3, 3),
            "dy_mm": round(e.dy * 1e3, 3),
            "dyaw_deg": round(e.dyaw_deg, 4),
        }
    return out


def describe(placement: str, app: AppBaseline | None = None) -> dict[str, Any]:
    """The placement for a bench's summary (JSON-ready): its name, a phrase, and for the
    taught ones the taught pose and the person's half-ranges."""
    if check_placement(placement) == "random":
        return {"name": placement, "description": "drawn per seed from the placement region"}
    app = app or load_app_baseline()
    t, r = app.taught, app.replaced
    out: dict[str, Any] = {
        "name": placement,
        "taught": {"xyz": list(t.xyz), "yaw_deg": t.yaw_deg},
    }
    if placement == "taught":
        out["description"] = "exactly at the app's taught pose"
    else:
        out["description"] = (
            f"the app's taught pose plus a person's error, uniform within +-{r.xy_mm:g} mm "
            f"along x and y and +-{r.yaw_deg:g} deg of yaw, per seed"
        )
        out["replaced"] = {"xy_mm": r.xy_mm, "yaw_deg": r.yaw_deg}
    return out
