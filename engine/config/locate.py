"""Pydantic validation errors mapped to file:line:column, key path and a plain message (with
did-you-mean for unknown keys), for models and stdlib dataclasses alike."""

from __future__ import annotations

import dataclasses
import functools
import types
import typing
from typing import Any

from pydantic import BaseModel, TypeAdapter, ValidationError

from .errors import ConfigError, did_you_mean
from .yaml_loader import Document


def _unwrap(tp: Any) -> list[Any]:
    """The concrete types behind Annotated / Optional / Union."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        out = []
        for arg in typing.get_args(tp):
            if arg is not type(None):
                out.extend(_unwrap(arg))
        return out
    return [tp]


def _fields(cls: Any) -> dict[str, Any] | None:
    """Field name -> annotation of a pydantic model or a stdlib dataclass; None otherwise."""
    if isinstance(cls, type) and issubclass(cls, BaseModel):
        return {n: f.annotation for n, f in cls.model_fields.items()}
    if isinstance(cls, type) and dataclasses.is_dataclass(cls):
        hints = typing.get_type_hints(cls, include_extras=True)
        return {f.name: hints[f.name] for f in dataclasses.fields(cls)}
    return None


def _is_tag_of(fields: dict[str, Any], comp: Any) -> bool:
    """True when `comp` is a value of one of the fields' Literal types: a discriminated union's
    tag, which pydantic puts into error locations ('gaussian' of `model`, 'ball' of `kind`)."""
    for ann in fields.values():
        for t in _unwrap(ann):
            if typing.get_origin(t) is typing.Literal and comp in typing.get_args(t):
                return True
    return False


def _descend(tp: Any, comp: Any) -> Any:
    for cand in _unwrap(tp):
        fields = _fields(cand)
        if fields is not None:
            if isinstance(comp, str) and comp in fields:
                return fields[comp]
            if _is_tag_of(fields, comp):
                return cand
            continue
        origin, args = typing.get_origin(cand), typing.get_args(cand)
        if origin in (list, tuple) and isinstance(comp, int) and args:
            return (
                args[comp]
                if origin is tuple and args[-1] is not Ellipsis and comp < len(args)
                else args[0]
            )
        if origin is dict and isinstance(comp, str) and len(args) == 2:
            return args[1]
    return None


def _allowed_keys(model: type[BaseModel], loc: tuple) -> list[str]:
    tp: Any = model
    for comp in loc:
        tp = _descend(tp, comp)
        if tp is None:
            return []
    for cand in _unwrap(tp):
        fields = _fields(cand)
        if fields is not None:
            return list(fields)
    return []


def _is_tag(tp: Any, comp: Any) -> bool:
    """True when `comp` is a discriminated union's tag at type `tp` (pydantic puts it in `loc`)."""
    for cand in _unwrap(tp):
        fields = _fields(cand)
        if (
            fields is not None
            and not (isinstance(comp, str) and comp in fields)
            and _is_tag_of(fields, comp)
        ):
            return True
    return False


@functools.cache
def _adapter(cls: Any) -> TypeAdapter:
    return TypeAdapter(cls)


def _data_path(data: Any, loc: tuple, model: Any = None) -> tuple:
    """Map a pydantic location to a path in the data, skipping union tags."""
    path: list = []
    tp = model
    for i, comp in enumerate(loc):
        last = i == len(loc) - 1
        if tp is not None and _is_tag(tp, comp):
            tp = _descend(tp, comp)
            continue
        tp = _descend(tp, comp) if tp is not None else None
        if isinstance(data, dict) and comp in data:
            data = data[comp]
            path.append(comp)
        elif isinstance(data, list) and isinstance(comp, int) and 0 <= comp < len(data):
            data = data[comp]
            path.append(comp)
        elif last:
            path.append(comp)
        # else: a tag such as 'gaussian' or a validator name; not a key in the file
    return tuple(path)


def _message(err: Any, model: type[BaseModel], loc: tuple, data_loc: tuple) -> tuple[str, bool]:
    kind = err["type"]
    msg = err["msg"]
    if kind in ("extra_forbidden", "unexpected_keyword_argument"):
        key = data_loc[-1] if data_loc else "?"
        return (
            f"unknown key '{key}'; {did_you_mean(str(key), _allowed_keys(model, loc[:-1]))}",
            True,
        )
    if kind == "missing":
        if isinstance(loc[-1], int):
            return f"too few items: expected {loc[-1] + 1} or more, got {loc[-1]}", False
        return f"missing required key '{loc[-1]}'", False
    if kind == "too_long":
        return (
            f"too many items: expected at most {err.get('ctx', {}).get('max_length', '?')}",
            False,
        )
    if kind in ("model_type", "dict_type", "dataclass_type", "dataclass_args_type"):
        return "expected a mapping of keys to values here", False
    for prefix in ("Value error, ", "Assertion failed, "):
        if msg.startswith(prefix):
            msg = msg[len(prefix) :]
    if kind in ("finite_number",):
        msg = "must be a finite number (not .inf or .nan)"
    got = err.get("input")
    if not kind.startswith("value_error") and (
        isinstance(got, (str, int, float, bool)) or got is None
    ):
        msg = f"{msg}, got {got!r}"
    return msg, False


def validate_document(
    doc: Document, model: Any, context: dict | None = None
) -> tuple[Any, list[ConfigError]]:
    """Validate a loaded document against a pydantic model or a stdlib dataclass; return the
    validated object or every error."""
    if not isinstance(doc.data, dict):
        return None, [
            doc.error(
                (),
                f"expected a mapping of keys at the top of the file, got "
                f"{type(doc.data).__name__}; see `villa schema`",
            )
        ]
    try:
        if isinstance(model, type) and issubclass(model, BaseModel):
            return model.model_validate(doc.data, context=context), []
        return _adapter(model).validate_python(doc.data, context=context), []
    except ValidationError as exc:
        errors = []
        for err in exc.errors(include_url=False):
            loc = tuple(err["loc"])
            path = _data_path(doc.data, loc, model)
            if err["type"] == "missing" and path and isinstance(path[-1], int):
                path = path[:-1]  # a short list: point at the list itself
            message, on_key = _message(err, model, loc, path)
            errors.append(doc.error(path, message, key=on_key))
        return None, errors
    except RecursionError:
        return None, [doc.error((), "nested too deeply to be a config file")]
