"""Profiles: tournament-time overlays deep-merged over a config tree (`profiles/NAME.yaml`), the
active profile (switched atomically under a lock, with the previous one kept for rollback), and
resolved bundles for copying to robots.

    # profiles/eindhoven.yaml
    description: hall B - short carpet, warm light
    base: null                  # or another profile to build on
    overrides:
      kicks/default.yaml:
        profiles: {long_straight: {distance: 3.5}}
      team.yaml: {formation: default}
"""

from __future__ import annotations

import contextlib
import copy
import difflib
import fcntl
import json
import os
import re
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import Field

from ..files import write_atomic
from .base import ConfigModel
from .documents import Layer, load_validated
from .errors import ConfigError, ConfigInvalid, did_you_mean
from .tree import FAMILIES, ROOT_FILES, TeamConfig, check_tree_docs, tree_files
from .yaml_loader import Document

PROFILES = "profiles"
STATE_DIR = ".villa"
STATE_FILE = "active.json"
BASE = "base"  # the name of "no profile" on the command line


class ProfileFile(ConfigModel):
    """One file under `profiles/`."""

    description: str = Field(default="", description="What the profile is for")
    base: str | None = Field(default=None, description="Another profile this one builds on")
    overrides: dict[str, dict[str, Any]] = Field(
        default_factory=dict,
        description="Tree file (e.g. 'kicks/default.yaml') -> values to "
        "deep-merge over it; mappings merge, other values "
        "replace",
    )


def profile_names(root: Path) -> list[str]:
    folder = Path(root) / PROFILES
    return sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []


PROFILE_NAME = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_.-]*")


def check_profile_name(root: Path, name: str) -> None:
    """A profile is a name of a file inside `profiles/`, nothing else (no path, no '..')."""
    if not isinstance(name, str) or not PROFILE_NAME.fullmatch(name) or ".." in name:
        raise ConfigInvalid(
            [
                ConfigError(
                    str(Path(root) / PROFILES),
                    0,
                    0,
                    "",
                    f"'{name}' is not a profile name: a profile is a file profiles/NAME.yaml, "
                    f"named by NAME alone (letters, digits, '_', '-', '.'); known: "
                    f"{', '.join([BASE, *profile_names(root)])}",
                )
            ]
        )


def valid_target(rel: str) -> bool:
    if rel in (f"{n}.yaml" for n in ROOT_FILES):
        return True
    parts = rel.split("/")
    return len(parts) == 2 and parts[0] in FAMILIES and parts[1].endswith((".yaml", ".yml"))


def override_errors(root: Path, doc: Document, at: tuple, overrides: dict) -> list[ConfigError]:
    """Problems with the tree files that `overrides` (found at path `at` of `doc`) name."""
    errors = []
    existing = [f.relative_to(root).as_posix() for f in tree_files(root)]
    for rel in overrides:
        close = difflib.get_close_matches(rel, existing, n=1, cutoff=0.85)
        if rel not in existing and close:
            errors.append(
                doc.error(
                    at + (rel,),
                    f"'{rel}' is not in the tree; did you mean '{close[0]}'? (overrides that "
                    "add a file must give all of it)",
                    key=True,
                )
            )
        elif not valid_target(rel):
            errors.append(
                doc.error(
                    at + (rel,),
                    f"'{rel}' is not a file of a config tree (team.yaml, field.yaml or "
                    f"FAMILY/NAME.yaml with FAMILY one of {', '.join(FAMILIES)})",
                    key=True,
                )
            )
    return errors


def layers_for(root: Path, name: str | None) -> tuple[dict[str, list[Layer]], list[str]]:
    """Profile layers by tree file, base-most first, and the chain of profile names; raises
    ConfigInvalid for a missing, invalid or circular profile."""
    root = Path(root)
    if name is None or name == BASE:
        return {}, []
    chain: list[tuple[str, Document]] = []
    seen: list[str] = []
    current: str | None = name
    while current is not None:
        if current in seen:
            raise ConfigInvalid(
                [
                    ConfigError(
                        str(root / PROFILES / f"{current}.yaml"),
                        0,
                        0,
                        "base",
                        "profiles build on each other in a circle: "
                        + " -> ".join(seen + [current]),
                    )
                ]
            )
        seen.append(current)
        check_profile_name(root, current)
        path = root / PROFILES / f"{current}.yaml"
        if not path.exists():
            known = profile_names(root)
            raise ConfigInvalid(
                [
                    ConfigError(
                        str(path),
                        0,
                        0,
                        "",
                        f"no profile '{current}' in {root / PROFILES}; "
                        f"{did_you_mean(current, [*known, BASE])}",
                    )
                ]
            )
        prof, doc = load_validated(path, ProfileFile)
        errors = override_errors(root, doc, ("overrides",), prof.overrides)
        if errors:
            raise ConfigInvalid(errors)
        chain.append((current, doc))
        current = prof.base
    overlay: dict[str, list[Layer]] = {}
    for _, doc in reversed(chain):
        for rel in doc.data.get("overrides", {}) or {}:
            overlay.setdefault(rel, []).append((doc, ("overrides", rel)))
    return overlay, [n for n, _ in reversed(chain)]


def resolve(
    root: Path, profile: str | None
) -> tuple[TeamConfig | None, list[ConfigError], dict[Path, Document]]:
    """The tree with a profile merged over it, validated like the base tree."""
    try:
        overlay, _ = layers_for(root, profile)
    except ConfigInvalid as exc:
        return None, exc.errors, {}
    return check_tree_docs(root, overlay=overlay)


def load(root: Path, profile: str | None) -> TeamConfig:
    config, errors, _ = resolve(root, profile)
    if errors:
        raise ConfigInvalid(errors)
    return config  # type: ignore[return-value]


# -- the active profile ---------------------------------------------------------------------


@dataclass(frozen=True)
class State:
    active: str | None = None
    previous: str | None = None
    changed_at: float | None = None

    def as_dict(self) -> dict:
        return {"active": self.active, "previous": self.previous, "changed_at": self.changed_at}


def state_path(root: Path) -> Path:
    return Path(root) / STATE_DIR / STATE_FILE


def read_state(root: Path) -> State:
    """The tree's profile state; none yet means base. A damaged state file is an error, not a
    silent base (a robot would play the wrong config): ConfigInvalid naming the file."""
    p = state_path(root)
    if not p.exists() and not p.parent.is_file():
        return State()

    def bad(why: str) -> ConfigInvalid:
        return ConfigInvalid(
            [
                ConfigError(
                    str(p),
                    0,
                    0,
                    "",
                    f"{why}; repair it with `villa config use PROFILE` (or `base`)",
                )
            ]
        )

    if p.parent.is_file():
        raise bad(f"{p.parent} is a file, not the profile-state folder")
    try:
        d = json.loads(p.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise bad(f"the profile state is not readable JSON ({exc.__class__.__name__})") from None
    if not isinstance(d, dict):
        raise bad("the profile state is not a JSON object")
    for key in ("active", "previous"):
        v = d.get(key)
        if v is not None and (not isinstance(v, str) or not PROFILE_NAME.fullmatch(v)):
            raise bad(f"'{key}' is {v!r}, not a profile name")
    t = d.get("changed_at")
    if t is not None and not isinstance(t, (int, float)):
        raise bad(f"'changed_at' is {t!r}, not a time")
    return State(d.get("active"), d.get("previous"), t)


def active_profile(root: Path) -> str | None:
    return read_state(root).active


@contextlib.contextmanager
def locked(root: Path) -> Iterator[None]:
    """An exclusive lock on the tree's profile state (two swaps never interleave)."""
    folder = Path(root) / STATE_DIR
    if folder.exists() and not folder.is_dir():
        raise ConfigInvalid(
            [
                ConfigError(
                    str(folder), 0, 0, "", "is a file, not the profile-state folder; move it away"
                )
            ]
        )
    try:
        folder.mkdir(exist_ok=True)
        fh = open(folder / "lock", "a+")
    except OSError as exc:  # a read-only tree: nothing can be swapped, say so
        raise ConfigInvalid(
            [ConfigError(str(folder), 0, 0, "", f"cannot lock the profile state: {exc.strerror}")]
        ) from None
    with fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)


def use(root: Path, name: str) -> State:
    """Make `name` (or 'base') the active profile if the resolved config is valid; raises
    ConfigInvalid (and changes nothing) otherwise."""
    with locked(root):  # validated under the lock: an edit meanwhile cannot slip in
        return _switch(root, name)


def _switch(root: Path, name: str, old: State | None = None) -> State:
    target = None if name == BASE else name
    if target is not None:
        check_profile_name(root, target)
    _, errors, _ = resolve(root, target)
    if errors:
        raise ConfigInvalid(errors)
    if old is None:
        try:
            old = read_state(root)
        except ConfigInvalid:
            old = State()  # a damaged state is replaced by this swap
    new = State(target, old.active, time.time())
    write_atomic(state_path(root), json.dumps(new.as_dict(), indent=2) + "\n")
    return new


def rollback(root: Path) -> State:
    """Switch back to the previous profile (validated again first)."""
    with locked(root):  # read and switch under one lock
        old = read_state(root)
        if old.changed_at is None:
            raise ConfigInvalid(
                [ConfigError(str(state_path(root)), 0, 0, "", "no profile swap to roll back")]
            )
        return _switch(root, old.previous or BASE, old)


# -- show, explain, diff, bundle ------------------------------------------------------------


def resolved_files(root: Path, profile: str | None) -> tuple[dict[str, Any], dict[str, Document]]:
    """Tree file -> resolved data, and the documents (for explaining), of a valid config."""
    config, errors, docs = resolve(root, profile)
    if errors:
        raise ConfigInvalid(errors)
    return files_of(root, docs)


def files_of(root: Path, docs: dict[Path, Document]) -> tuple[dict[str, Any], dict[str, Document]]:
    """Tree file -> data (a copy), and tree file -> document, of a checked tree's documents."""
    out, by_rel = {}, {}
    for path, doc in sorted(docs.items()):
        rel = Path(path).relative_to(root).as_posix()
        out[rel] = copy.deepcopy(doc.data)
        by_rel[rel] = doc
    return out, by_rel


def state_mtime(root: Path) -> float | None:
    try:
        return os.stat(state_path(root)).st_mtime_ns
    except OSError:
        return None
