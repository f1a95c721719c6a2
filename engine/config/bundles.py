"""Bundles: a resolved config (a tree with its profile merged) as one YAML file with a content
hash, for copying to robots; checked against its hash and unpacked into a tree again. The team's
comments travel with it: files are merged and written with ruamel.yaml's round trip, so a
bundle unpacks into files that read like the ones the team wrote. The hash covers the data only
(`tree.digest`), so comments and layout never change it.

    villa_bundle: 1
    profile: eindhoven
    sha256: 1df6...
    files:
      kicks/default.yaml:
        # the team's comments, as in the tree
        profiles: ...
"""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from ..files import write_atomic
from .errors import ConfigError, ConfigInvalid
from .profiles import BASE, resolved_files, valid_target
from .tree import TeamConfig, digest
from .yaml_loader import YamlProblem, load_document


def content_hash(files: dict[str, Any]) -> str:
    """The bundle's hash: `digest` of its resolved files' data."""
    return digest(files)


def _round_trip() -> Any:
    from ruamel.yaml import YAML

    y = YAML()  # round trip: comments, key order and quoting survive
    y.width = 4096  # no re-wrapping of the team's flow lists
    y.preserve_quotes = True
    return y


def _merged(original: Any, resolved: Any) -> Any:
    """`resolved` written into the round-trip `original`, keeping its comments where the keys
    are the same; values that differ (a profile's) replace the original's."""
    if isinstance(original, dict) and isinstance(resolved, dict):
        for k in [k for k in original if k not in resolved]:
            del original[k]
        for k, v in resolved.items():
            original[k] = _merged(original[k], v) if k in original else v
        return original
    return original if original == resolved else resolved


def bundle_text(root: Path, profile: str | None) -> str:
    """The resolved config as one YAML file with a content hash and the tree's comments."""
    from ruamel.yaml.comments import CommentedMap

    files, _ = resolved_files(root, profile)
    y = _round_trip()
    kept = CommentedMap()
    for rel, data in files.items():
        path = Path(root) / rel
        original = y.load(path.read_text(encoding="utf-8")) if path.is_file() else None
        kept[rel] = _merged(original, data) if isinstance(original, dict) else data
    doc = CommentedMap(
        [("villa_bundle", 1), ("profile", profile or BASE), ("sha256", content_hash(files))]
    )
    doc["files"] = kept
    buf = io.StringIO()
    y.dump(doc, buf)
    return buf.getvalue()


def read_bundle(path: Path) -> tuple[dict, str]:
    """The bundle's header and its text, after checking its form and its hash."""
    try:  # the loader of every config file: its size, alias and file-kind limits
        bundle = load_document(path)
    except YamlProblem as exc:
        raise ConfigInvalid([exc.error]) from None
    doc = bundle.data
    text = Path(path).read_text(encoding="utf-8-sig")
    if (
        not isinstance(doc, dict)
        or doc.get("villa_bundle") != 1
        or not isinstance(doc.get("files"), dict)
    ):
        raise ConfigInvalid(
            [
                ConfigError(
                    str(path), 0, 0, "", "not a villa bundle (`villa config bundle` makes one)"
                )
            ]
        )
    if content_hash(doc["files"]) != doc.get("sha256"):
        raise ConfigInvalid(
            [
                ConfigError(
                    str(path),
                    0,
                    0,
                    "sha256",
                    "content hash does not match: the bundle was changed or damaged; make it "
                    "again with `villa config bundle`",
                )
            ]
        )
    for rel in doc["files"]:
        if not valid_target(rel):
            raise ConfigInvalid([ConfigError(str(path), 0, 0, f"files.{rel}", "not a tree file")])
    return doc, text


def load_bundle(path: Path, workdir: Path) -> TeamConfig:
    """A bundle checked against its hash, unpacked into `workdir` (comments kept) and loaded."""
    _, text = read_bundle(path)
    y = _round_trip()

    def dump(data: Any) -> str:
        buf = io.StringIO()
        y.dump(data, buf)
        return buf.getvalue()

    return _write_tree(y.load(text)["files"], workdir, dump, str(path))


def unpack_files(files: dict[str, Any], workdir: Path, source: str) -> TeamConfig:
    """Resolved tree files (plain data, no comments) written into `workdir`, loaded as a tree."""
    return _write_tree(files, workdir, lambda d: yaml.safe_dump(d, sort_keys=False), source)


def _write_tree(
    files: dict[str, Any], workdir: Path, dump: Callable[[Any], str], source: str
) -> TeamConfig:
    """Each tree file dumped into `workdir` (atomically), then the tree loaded and checked."""
    from .tree import load_tree

    for rel, data in files.items():
        if not valid_target(rel):
            raise ConfigInvalid([ConfigError(source, 0, 0, f"files.{rel}", "not a tree file")])
        write_atomic(Path(workdir) / rel, dump(data))  # it makes the folders
    return load_tree(workdir)
