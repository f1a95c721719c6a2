"""YAML documents villa reads besides the config tree's files: scenes (`villa render`), world
files (`villa decide`, `villa run --world`), sweeps (`villa sweep`) and tunes (`villa tune`),
checked one by one with file:line errors, in the context of a tree (its field's names; the tree
a sweep or tune changes)."""

from __future__ import annotations

from pathlib import Path

from .errors import ConfigError, ConfigInvalid

DOCUMENTS = ("scene", "world", "sweep", "tune")
_PREFIXES = {"world": "world", "sweep": "sweep", "tune": "tune", "scene": "scene"}


def document_kind(path: Path) -> str | None:
    """A document's kind from its folder (scenes/) or its name (world_*.yaml, sweep_*, ...)."""
    if path.parent.name == "scenes":
        return "scene"
    head = path.stem.split("_")[0]
    return _PREFIXES.get(head)


def check_document(path: Path, kind: str, root: Path) -> list[ConfigError]:
    """Every problem of one document of `kind`, read against the tree at `root`."""
    from .field import FieldConfig
    from .tree import check_tree

    config, _ = check_tree(root)
    field = config.field if config is not None else FieldConfig()
    try:
        if kind == "scene":
            from ..scene.io import load_scene

            load_scene(path, field)
        elif kind == "world":
            from ..strategy.io import load_world

            load_world(path, config)
        elif kind == "sweep":
            from ..sweep.spec import load_sweep

            load_sweep(path, root)
        elif kind == "tune":
            from ..sweep.tune import load_tune

            load_tune(path, root)
        else:  # pragma: no cover - the command line offers only DOCUMENTS
            raise ValueError(kind)
    except ConfigInvalid as exc:
        return list(exc.errors)
    return []
