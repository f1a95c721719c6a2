"""What several test modules share that is not a fixture: the repository's paths and a writer of
small files (conftest.py holds the fixtures; pytest advises against importing it)."""

import textwrap
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


def write(path: Path, text: str) -> Path:
    """`text`, dedented, written to `path` (parents made)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path
