"""Reading world snapshots from YAML (or JSON) files, with file:line errors."""

from __future__ import annotations

import math
from pathlib import Path

from ..config import ConfigInvalid, TeamConfig
from ..config.documents import load_validated
from ..config.errors import repeated
from ..config.yaml_loader import Document
from .world import WorldSnapshot


def load_world(path: Path | str, config: TeamConfig | None = None) -> WorldSnapshot:
    """A WorldSnapshot from a YAML file; raises ConfigInvalid with every problem."""
    names = config.field.names() if config is not None else {}
    loaded, doc = load_validated(path, WorldSnapshot, {"names": names})
    world: WorldSnapshot = loaded
    dup = sorted(repeated(r.number for r in world.robots))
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
        errors += _off_the_carpet(world, doc, config)
        if errors:
            raise ConfigInvalid(errors)
    return world


# assumed: how far beyond the carpet a localisation error or a robot carried off may put a
# position; anything farther is a mistake in the file (millimetres, another frame)
OFF_CARPET = 1.0  # m


def _off_the_carpet(world: WorldSnapshot, doc: Document, config: TeamConfig) -> list:
    """Errors for positions no game can hold: beyond the carpet (field and border strip) by
    more than OFF_CARPET."""
    f = config.field
    hx, hy = f.length / 2 + f.border_strip, f.width / 2 + f.border_strip
    points: list[tuple[tuple, tuple[float, float] | None]] = [(("ball",), world.ball)]
    for i, r in enumerate(world.robots):
        points += [(("robots", i, "pose"), r.pose[:2]), (("robots", i, "ball"), r.ball)]
    points += [(("opponents", i), p) for i, p in enumerate(world.opponents)]
    errors = []
    for at, p in points:
        if p is None:
            continue
        out = math.hypot(max(abs(p[0]) - hx, 0.0), max(abs(p[1]) - hy, 0.0))
        if out > OFF_CARPET:  # (beyond 100 m, lengths are refused as millimetres already)
            errors.append(
                doc.error(
                    at,
                    f"({p[0]:g}, {p[1]:g}) lies {out:.1f} m beyond the carpet ({f.length:g} x "
                    f"{f.width:g} m field, {f.border_strip:g} m border)",
                )
            )
    return errors
