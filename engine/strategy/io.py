"""Reading world snapshots from YAML (or JSON) files, with file:line errors."""

from __future__ import annotations

from pathlib import Path

from ..config import ConfigInvalid, TeamConfig
from ..config.tree import validate_document
from ..config.yaml_loader import YamlProblem, load_document
from .world import WorldSnapshot


def load_world(path: Path | str, config: TeamConfig | None = None) -> WorldSnapshot:
    """A WorldSnapshot from a YAML file; raises ConfigInvalid with every problem."""
    try:
        doc = load_document(path)
    except YamlProblem as exc:
        raise ConfigInvalid([exc.error]) from None
    names = config.field.names() if config is not None else None
    world, errors = validate_document(doc, WorldSnapshot, {"names": names or {}})
    errors = doc.problems + errors
    if not errors:
        numbers = [r.number for r in world.robots]
        dup = sorted({n for n in numbers if numbers.count(n) > 1})
        if dup:
            errors.append(doc.error(("robots",), f"player number(s) {dup} listed twice"))
    if errors:
        raise ConfigInvalid(errors)
    return world
