"""Reading world snapshots from YAML (or JSON) files, with file:line errors."""

from __future__ import annotations

from pathlib import Path

from ..config import ConfigInvalid, TeamConfig
from ..config.documents import load_validated
from .world import WorldSnapshot


def load_world(path: Path | str, config: TeamConfig | None = None) -> WorldSnapshot:
    """A WorldSnapshot from a YAML file; raises ConfigInvalid with every problem."""
    names = config.field.names() if config is not None else {}
    world: WorldSnapshot
    world, doc = load_validated(path, WorldSnapshot, {"names": names})
    numbers = [r.number for r in world.robots]
    dup = sorted({n for n in numbers if numbers.count(n) > 1})
    if dup:
        raise ConfigInvalid([doc.error(("robots",), f"player number(s) {dup} listed twice")])
    if config is not None:
        from ..config.errors import did_you_mean

        known = config.set_plays
        named = [
            (("announced_set_play",), world.announced_set_play),
            (("previous", "set_play"), world.previous.set_play if world.previous else None),
        ]
        errors = [
            doc.error(at, f"unknown set play '{name}'; {did_you_mean(name, known)}")
            for at, name in named
            if name is not None and name not in known
        ]
        if errors:
            raise ConfigInvalid(errors)
    return world
