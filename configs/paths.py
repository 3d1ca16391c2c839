"""Where the shipped configuration files are, whatever the working directory."""

from __future__ import annotations

from pathlib import Path

from configs.errors import ConfigError

CONFIG_DIR: Path = Path(__file__).resolve().parent


def config_path(name: str) -> Path:
    """Return the path of a shipped config file, e.g. ``config_path("camera.yaml")``.

    Raises:
        ConfigError: no such file; the message lists the files that exist.
    """
    path = CONFIG_DIR / name
    if not path.is_file():
        available = sorted(p.name for p in CONFIG_DIR.iterdir() if p.suffix in {".yaml", ".png"})
        raise ConfigError(str(path), "", f"no such config file. Available: {available}")
    return path
