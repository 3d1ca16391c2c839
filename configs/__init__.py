"""The user's interfaces of the paper (Fig. 4) and the world, as YAML data files.

This package also holds the few pieces every other package needs and that must not depend on
any of them: locating config files and robot assets, loading YAML into validated dataclasses,
and the error types that carry a file and a place.
"""

from configs.errors import AssetError, ConfigError, InputError, RgcError
from configs.paths import CONFIG_DIR, config_path

__all__ = [
    "CONFIG_DIR",
    "AssetError",
    "ConfigError",
    "InputError",
    "RgcError",
    "config_path",
]
