"""Where the built-in trees are, and how a TREE argument is found."""

from __future__ import annotations

from pathlib import Path

from configs.errors import InputError

TREES_DIR: Path = Path(__file__).resolve().parent
DEFAULT_TREE: Path = TREES_DIR / "taskboard.yaml"


def resolve_tree(arg: str | None) -> Path:
    """Return the tree file a command-line TREE argument names.

    ``None`` is the built-in ``trees/taskboard.yaml``. A path that does not exist as given but
    starts with ``trees/`` is looked up among the built-in trees, so ``rgc run
    trees/tasks/key.yaml`` works from any working directory.

    Raises:
        InputError: no such file.
    """
    if arg is None:
        candidates = [DEFAULT_TREE]
    else:
        given = Path(arg)
        candidates = [given]
        if not given.is_absolute() and given.parts[:1] == ("trees",):
            candidates.append(TREES_DIR.joinpath(*given.parts[1:]))
    for path in candidates:
        if path.is_file():
            return path
    raise InputError(f"{candidates[0]}: no such tree file")
