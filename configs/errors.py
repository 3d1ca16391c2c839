"""The small typed hierarchy of errors that the command line turns into one-line messages."""

from __future__ import annotations


class RgcError(Exception):
    """Base of every error rgc raises on purpose (never a bug)."""


class InputError(RgcError):
    """Bad input from the user: a file, a parameter, a pose. The CLI exits 2 on it."""


class ConfigError(InputError):
    """A configuration value is missing or invalid.

    Args:
        source: the file (or other origin) the value came from.
        where: the place inside it, e.g. ``depth.noise.sigma`` or ``line 12, column 3``.
        problem: what is wrong and what was expected.
    """

    def __init__(self, source: str, where: str, problem: str) -> None:
        self.source = source
        self.where = where
        self.problem = problem
        place = f"{source}: {where}" if where else source
        super().__init__(f"{place}: {problem}")


class AssetError(RgcError):
    """A required asset (robot model, mesh, reference image) cannot be found."""
