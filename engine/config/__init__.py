"""Config loading and validation: YAML with line marks -> pydantic models -> one TeamConfig."""

from .errors import ConfigError, ConfigInvalid
from .tree import TeamConfig, check_paths, check_tree, default_root, load_tree, shipped_root

__all__ = [
    "ConfigError",
    "ConfigInvalid",
    "TeamConfig",
    "check_paths",
    "check_tree",
    "default_root",
    "load_tree",
    "shipped_root",
]
