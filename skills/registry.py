"""Skills by name, as trees refer to them; unknown names come back with the closest known."""

from __future__ import annotations

import difflib

from configs.errors import InputError
from skills.base import Skill

_SKILLS: dict[str, type[Skill]] = {}


def register(cls: type[Skill]) -> type[Skill]:
    """Class decorator: make ``cls`` available to trees under its class name."""
    _SKILLS[cls.__name__] = cls
    return cls


def skill_names() -> list[str]:
    _load_library()
    return sorted(_SKILLS)


def closest(name: str, n: int = 3) -> list[str]:
    return difflib.get_close_matches(name, skill_names(), n=n, cutoff=0.5)


def get_skill(name: str) -> type[Skill]:
    """The skill class registered as ``name``.

    Raises:
        InputError: unknown name, with the closest known names.
    """
    _load_library()
    if name not in _SKILLS:
        near = closest(name)
        hint = f"; did you mean {', '.join(near)}?" if near else ""
        raise InputError(f"unknown skill '{name}'{hint}")
    return _SKILLS[name]


def _load_library() -> None:
    # importing the library modules runs their @register decorators
    from skills import contact, gripper, locate, motion, taught, touch, world_model  # noqa: F401
