import os
import shutil
from pathlib import Path

import pytest
from hypothesis import settings

# CI runs the property tests on the same examples every time (derandomized); local runs explore
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"
CONFIG_ITEMS = (
    "team.yaml",
    "field.yaml",
    "detectors",
    "formations",
    "set_plays",
    "kicks",
    "sim",
    "venues",
)


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    """A private copy of the shipped config tree that a test may break."""
    root = tmp_path / "cfg"
    root.mkdir()
    for item in CONFIG_ITEMS:
        src = REPO / item
        if src.is_dir():
            shutil.copytree(src, root / item)
        else:
            shutil.copy(src, root / item)
    return root


@pytest.fixture
def shared_data() -> Path:
    data = SHARED / "data"
    if not data.is_dir():
        pytest.skip(f"shared data folder {data} is absent")
    return data
