"""Explaining a resolved config: where one value comes from (the file and line that set it, and
what it overrides), the key nearest a mistyped one, and what differs between two profiles."""

from __future__ import annotations

import difflib
from pathlib import Path
from typing import Any

from .documents import cached_document, display_path
from .errors import format_path
from .profiles import resolved_files
from .yaml_loader import YamlProblem


def explain(root: Path, profile: str | None, key: str) -> list[dict]:
    """Where a value comes from. `key` is 'FILE:dotted.path' (e.g.
    'kicks/default.yaml:profiles.long_straight.distance') or a dotted path searched in every
    file. Returns, for each match, the resolved value and the file and line that set it."""
    files, docs = resolved_files(root, profile)
    rel, _, dotted = key.rpartition(":") if ":" in key else ("", "", key)
    out = []
    for name, data in files.items():
        if rel and name != rel:
            continue
        path = tuple(int(p) if p.isdigit() else p for p in dotted.split(".") if p)
        node: Any = data
        try:
            for p in path:
                node = node[p]
        except (KeyError, IndexError, TypeError):
            continue
        doc = docs[name]
        src, where = doc.source(path)
        line, _ = src.mark(where)
        base_doc = None
        base_path = Path(root) / name
        if src is not doc or doc.origin.get(()) is not None:
            try:
                base_doc = (
                    cached_document(base_path, display_path(base_path))
                    if base_path.exists()
                    else None
                )
            except YamlProblem:
                base_doc = None
        under = None
        if base_doc is not None:
            node_b: Any = base_doc.data
            try:
                for p in path:
                    node_b = node_b[p]
                under = {"value": node_b, "file": base_doc.file, "line": base_doc.mark(path)[0]}
            except (KeyError, IndexError, TypeError):
                under = None
        out.append(
            {
                "file": name,
                "key": format_path(path),
                "value": node,
                "set_by": src.file,
                "line": line,
                "overrides": under,
            }
        )
    return out


def key_hint(root: Path, profile: str | None, key: str) -> str:
    """The resolved config's key nearest to a mistyped `--explain` key."""
    files, _ = resolved_files(root, profile)
    keys = [
        f"{rel}:{'.'.join(str(p) for p in path)}"
        for rel, data in files.items()
        for path in _flatten(data)
    ]
    want = key if ":" in key else None
    pool = keys if want else [k.split(":", 1)[1] for k in keys]
    close = difflib.get_close_matches(key, pool, n=1, cutoff=0.6)
    if close:
        return f"did you mean '{close[0]}'?"
    return "keys are FILE:dotted.key, e.g. kicks/default.yaml:profiles.long_straight.distance"


def _flatten(data: Any, path: tuple = ()) -> dict[tuple, Any]:
    if isinstance(data, dict):
        out = {}
        for k, v in data.items():
            out.update(_flatten(v, path + (k,)))
        return out or {path: {}}
    return {path: data}


def diff(root: Path, a: str | None, b: str | None) -> list[tuple[str, str, Any, Any]]:
    """(file, key, value in a, value in b) for every resolved value that differs; a missing
    value is None."""
    fa, _ = resolved_files(root, a)
    fb, _ = resolved_files(root, b)
    out = []
    for rel in sorted(set(fa) | set(fb)):
        la, lb = _flatten(fa.get(rel, {})), _flatten(fb.get(rel, {}))
        for path in sorted(set(la) | set(lb), key=lambda p: [str(x) for x in p]):
            va, vb = la.get(path), lb.get(path)
            if va != vb:
                out.append((rel, format_path(path), va, vb))
    return out
