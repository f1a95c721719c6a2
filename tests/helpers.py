"""What several test modules share that is not a fixture: the repository's paths, a writer of
small files and a tree with its formation changed (conftest.py holds the fixtures; pytest advises
against importing it)."""

import dataclasses
import textwrap
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


def write(path: Path, text: str) -> Path:
    """`text`, dedented, written to `path` (parents made)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


def with_formation(cfg, **fields):
    """The tree `cfg` with these fields of its default formation changed (its other formations
    kept)."""
    formations = dict(cfg.formations)
    formations["default"] = formations["default"].model_copy(update=fields)
    return dataclasses.replace(cfg, formations=formations)
