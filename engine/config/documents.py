"""Config documents: one YAML file validated against its model, a per-process parse cache, and
profile layers deep-merged over a document with the origin of every replaced value."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

from .errors import ConfigInvalid
from .locate import validate_document
from .yaml_loader import Document, YamlProblem, load_document


def load_validated(
    path: Path | str, model: Any, context: dict | None = None
) -> tuple[Any, Document]:
    """Parse one YAML file and validate it against a model (pydantic or stdlib dataclass);
    raise ConfigInvalid with every problem, duplicate keys included."""
    try:
        doc = load_document(path, display=display_path(Path(path)))
    except YamlProblem as exc:
        raise ConfigInvalid([exc.error]) from None
    obj, errors = validate_document(doc, model, context)
    errors = doc.problems + errors
    if errors:
        raise ConfigInvalid(errors)
    return obj, doc


def display_path(path: Path) -> str:
    """A path as users see it in messages: relative to the working directory when inside it."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


_DOCS: dict[tuple, Document] = {}


def cached_document(path: Path, display: str) -> Document:
    """A parsed file, parsed once per (path, modification time, size) in this process; a copy,
    so profile layers can merge into it."""
    st = path.stat() if path.is_file() else None
    key = (str(path.resolve()), display, st.st_mtime_ns if st else None, st.st_size if st else None)
    doc = _DOCS.get(key) if st else None
    if doc is None:
        doc = load_document(path, display=display)  # raises YamlProblem
        if st:
            if len(_DOCS) > 512:
                _DOCS.clear()
            _DOCS[key] = doc
    return Document(doc.file, copy.deepcopy(doc.data), doc.marks, doc.key_marks, list(doc.problems))


Layer = tuple[Document, tuple]  # a profile document and the path of its overrides for a file


def merge_layer(doc: Document, layer: Layer) -> None:
    """Deep-merge a profile's overrides into a document (mappings merge, anything else is
    replaced), remembering where each replaced value came from."""
    pdoc, prefix = layer
    over = pdoc.data
    for k in prefix:
        over = over[k]

    def walk(base: dict, over: dict, path: tuple) -> None:
        for k, v in over.items():
            p = path + (k,)
            if isinstance(v, dict) and isinstance(base.get(k), dict):
                walk(base[k], v, p)
            else:
                base[k] = copy.deepcopy(v)
                doc.origin = {q: o for q, o in doc.origin.items() if q[: len(p)] != p}
                doc.origin[p] = (pdoc, prefix + p)

    if not isinstance(doc.data, dict) or not isinstance(over, dict):
        return
    walk(doc.data, over, ())
