import os
import shutil
from pathlib import Path

import pytest
from helpers import REPO, SHARED, write
from hypothesis import settings

# CI runs the property tests on the same examples every time (derandomized); local runs explore
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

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


@pytest.fixture
def ptree(tree):
    write(
        tree / "profiles" / "short.yaml",
        """
        description: short carpet
        overrides:
          kicks/default.yaml:
            profiles:
              long_straight: {distance: 3.0}
          formations/default.yaml:
            roles:
              forward: {offset: [2.0, 0.5]}
        """,
    )
    write(
        tree / "profiles" / "shorter.yaml",
        """
        base: short
        overrides:
          kicks/default.yaml:
            profiles:
              long_straight: {distance: 2.8}
        """,
    )
    write(
        tree / "profiles" / "broken.yaml",
        """
        overrides:
          kicks/default.yaml:
            profiles:
              long_straight: {distance: -1}
        """,
    )
    return tree


@pytest.fixture(scope="session")
def shipped():
    """The shipped config tree, loaded once for the whole session (read-only)."""
    from engine.config import load_tree

    return load_tree(REPO)


@pytest.fixture(scope="session")
def baseline():
    """The shipped baseline opponent, `baselines/simple`, loaded once (read-only)."""
    from engine.config import load_tree

    return load_tree(REPO / "baselines" / "simple")


@pytest.fixture(scope="session")
def det(shipped):
    """The shipped default detector."""
    return shipped.detectors["default"]
