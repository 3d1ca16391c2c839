"""The planner's environment model (configs/environment.yaml): obstacles and attached shapes,
each named and switchable.

Every shape has a unique name and an ``active`` flag (default true): the shapes that are there
when a run starts. The world state of a run is the set of active names; the ``UpdateWorld``
skill (skills/world_model.py) switches shapes on and off as the tree changes the board (the
battery lid opened, the plug moved, a part held in the hand), and the planner is built for
the board pose and that set (``control.planner.CollisionChecker``).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from configs import config_path
from configs.errors import InputError
from configs.schema import bounds, load
from control.pose import Pose

Mat = NDArray[np.float64]


class UnknownShapeError(InputError):
    """A shape name that the environment model does not have.

    Attributes:
        name: the name asked for.
    """

    def __init__(self, name: str, message: str) -> None:
        self.name = name
        super().__init__(message)


@dataclass(frozen=True)
class ShapeConfig:
    """A primitive: box (full sizes), cylinder (radius, length along z), sphere (radius).

    Attributes:
        name: unique among all shapes of the environment (what ``UpdateWorld`` names).
        type, size: the primitive and its sizes, m.
        pose: the shape's centre in its frame (obstacles) or in its link's frame (attached).
        frame: an obstacle's frame: ``base`` or ``board`` (placed at the estimated board pose).
        link: an attached shape's robot link.
        active: there when a run starts; false: only once ``UpdateWorld`` adds it.
    """

    name: str
    type: Literal["box", "cylinder", "sphere"]
    size: tuple[float, ...] = field(metadata=bounds(lo=0.0, open_lo=True))
    pose: Pose = field(default_factory=lambda: Pose(xyz=(0.0, 0.0, 0.0)))
    frame: Literal["base", "board"] = "base"
    link: str = ""
    active: bool = True

    def __post_init__(self) -> None:
        if not self.name.strip():
            raise ValueError("a shape needs a name")
        expected = {"box": 3, "cylinder": 2, "sphere": 1}[self.type]
        if len(self.size) != expected:
            raise ValueError(f"{self.name}: a {self.type} needs {expected} size values")


@dataclass(frozen=True)
class EnvironmentConfig:
    """configs/environment.yaml: obstacles (fixed in the base or board frame) and attached
    shapes (fixed to a robot link), with unique names across both lists."""

    obstacles: list[ShapeConfig] = field(default_factory=list)
    attached: list[ShapeConfig] = field(default_factory=list)

    def __post_init__(self) -> None:
        names = self.names
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"shape names must be unique, repeated: {sorted(dup)}")
        for s in self.obstacles:
            if s.link:
                raise ValueError(
                    f"obstacle {s.name} has a link ('{s.link}'): a shape fixed to a robot link "
                    "belongs under attached"
                )
        for s in self.attached:
            if not s.link:
                raise ValueError(f"attached shape {s.name} needs a link")
            if s.frame != "base":
                raise ValueError(
                    f"attached shape {s.name} has frame '{s.frame}': its pose is in its link's "
                    "frame (leave frame out)"
                )

    @property
    def names(self) -> list[str]:
        """Every shape's name: the obstacles', then the attached shapes', in file order."""
        return [s.name for s in [*self.obstacles, *self.attached]]

    @property
    def default_active(self) -> frozenset[str]:
        """The names of the shapes that are there when a run starts (``active: true``)."""
        return frozenset(s.name for s in [*self.obstacles, *self.attached] if s.active)

    def unknown_shape(self, name: str) -> str | None:
        """Why ``name`` is not a shape of this model (one line, with the closest names and
        every known one), or None if it is."""
        names = self.names
        if name in names:
            return None
        near = difflib.get_close_matches(name, names, n=3, cutoff=0.6)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        return (
            f"unknown shape '{name}' in configs/environment.yaml{hint} (known: {', '.join(names)})"
        )

    def require(self, names: Iterable[str]) -> None:
        """Raises UnknownShapeError naming the first of ``names`` this model lacks."""
        known = set(self.names)
        for name in names:
            if name not in known:
                raise UnknownShapeError(name, str(self.unknown_shape(name)))

    def shape(self, name: str) -> ShapeConfig:
        """The shape called ``name``.

        Raises:
            UnknownShapeError: no such shape.
        """
        self.require([name])
        return next(s for s in [*self.obstacles, *self.attached] if s.name == name)


def load_environment(path: str | Path | None = None) -> EnvironmentConfig:
    return load(EnvironmentConfig, path or config_path("environment.yaml"))


def _active(env: EnvironmentConfig, active: Iterable[str] | None) -> frozenset[str]:
    if active is None:
        return env.default_active
    active = frozenset(active)
    env.require(sorted(active))
    return active


def obstacle_poses(
    env: EnvironmentConfig, base_T_board: Mat | None, active: Iterable[str] | None = None
) -> list[tuple[ShapeConfig, Mat]]:
    """Each active obstacle with its pose in the base frame; board shapes only with a board
    pose. ``active``: the names of the shapes there now (None: the file's ``active`` flags).

    Raises:
        UnknownShapeError: a name of ``active`` is no shape of ``env``.
    """
    names = _active(env, active)
    out = []
    for shape in env.obstacles:
        if shape.name not in names:
            continue
        if shape.frame == "board":
            if base_T_board is None:
                continue
            out.append((shape, base_T_board @ shape.pose.T))
        else:
            out.append((shape, shape.pose.T))
    return out


def attached_shapes(
    env: EnvironmentConfig, active: Iterable[str] | None = None
) -> tuple[ShapeConfig, ...]:
    """The active attached shapes, in file order (``active`` as for ``obstacle_poses``)."""
    names = _active(env, active)
    return tuple(s for s in env.attached if s.name in names)
