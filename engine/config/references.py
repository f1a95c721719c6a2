"""References across config files (a formation naming a kick strategy, an area naming a role, a
detector naming a colour class or a feature, team.yaml naming a formation) checked once the files
themselves are valid, with did-you-mean.

A reference is declared on the model field itself, `Annotated[str, Ref("kick_strategies", "kick
strategy")]`, and `refs_in` finds every one in a validated model, so the checks live in one
walker (B-Human's modules declare what they require; the framework checks it centrally). A `Ref`
names a table of the tree (`TREE_TABLES`) or, `local`, a mapping of the file's own model (a
formation's roles, a detector's colours). What a field alone cannot say (names unique across
files, feature names by object type, the roles of the formations that use a set play) is checked
by hand below.
"""

from __future__ import annotations

import functools
import types
import typing
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pydantic import BaseModel

from .errors import ConfigError, ConfigInvalid, did_you_mean
from .yaml_loader import Document

if TYPE_CHECKING:
    from .tree import _Loader

# tree table -> the family whose files define it (checked only once all of them loaded)
TREE_TABLES = {
    "kick_profiles": "kicks",
    "kick_strategies": "kicks",
    "set_plays": "set_plays",
    "venues": "venues",
    "formations": "formations",
    "detectors": "detectors",
    "sims": "sim",
}


@dataclass(frozen=True)
class Ref:
    """Field metadata: the value names an entry of `table` (a tree table, or with `local` a
    mapping field of the file's root model); `kind` names it in messages."""

    table: str
    kind: str
    local: bool = False


def refs_in(model: BaseModel, path: tuple = ()) -> Iterator[tuple[tuple, Ref, str]]:
    """Every (key path, Ref, name) declared in a validated model, nested models included."""
    for name, annotation, ref in _ref_fields(type(model)):
        yield from _walk(annotation, ref, getattr(model, name), path + (name,))


@functools.cache
def _ref_fields(model: type[BaseModel]) -> tuple[tuple[str, Any, Ref | None], ...]:
    """The fields of `model` that hold a reference somewhere inside (the rest are not walked)."""
    fields = []
    for name, f in model.model_fields.items():
        ref = next((m for m in f.metadata if isinstance(m, Ref)), None)
        if ref is not None or _reaches_ref(f.annotation):
            fields.append((name, f.annotation, ref))
    return tuple(fields)


_REACHES: dict[int, tuple[Any, bool]] = {}  # id(type) -> (the type, kept alive; the answer)


def _reaches_ref(tp: Any) -> bool:
    """Whether a value of type `tp` can hold a Ref'd name (Any: it might)."""
    hit = _REACHES.get(id(tp))
    if hit is not None and hit[0] is tp:
        return hit[1]
    base, ref = _ref_of(tp)
    if ref is not None or base is Any:
        answer = True
    elif isinstance(base, type) and issubclass(base, BaseModel):
        answer = bool(_ref_fields(base))
    else:
        answer = any(_reaches_ref(a) for a in typing.get_args(base) if a is not Ellipsis)
    _REACHES[id(tp)] = (tp, answer)
    return answer


def _ref_of(tp: Any) -> tuple[Any, Ref | None]:
    """The type without its Annotated metadata, and the Ref in it (also inside `X | None`)."""
    if typing.get_origin(tp) is typing.Annotated:
        base, *meta = typing.get_args(tp)
        return base, next((m for m in meta if isinstance(m, Ref)), None)
    if typing.get_origin(tp) in (typing.Union, types.UnionType):
        for arg in typing.get_args(tp):
            base, ref = _ref_of(arg)
            if ref is not None:
                return base, ref
    return tp, None


def _walk(tp: Any, ref: Ref | None, value: Any, path: tuple) -> Iterator[tuple[tuple, Ref, str]]:
    tp, inner = _ref_of(tp)
    ref = ref or inner
    if value is None:
        return
    if ref is not None and isinstance(value, str):
        yield path, ref, value
        return
    if isinstance(value, BaseModel):
        yield from refs_in(value, path)
        return
    if not _reaches_ref(tp):
        return
    args = typing.get_args(tp)
    if isinstance(value, dict):
        key_tp, val_tp = args if len(args) == 2 else (Any, Any)
        _, key_ref = _ref_of(key_tp)
        for k, v in value.items():
            if key_ref is not None:
                yield path + (k,), key_ref, k
            yield from _walk(val_tp, None, v, path + (k,))
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            item = (
                args[0]
                if args
                and not (
                    typing.get_origin(tp) is tuple and len(args) > 1 and args[-1] is not Ellipsis
                )
                else (args[i] if i < len(args) else Any)
            )
            yield from _walk(item, None, v, path + (i,))


_Err = Callable[[ConfigError], None]
_Ref = Callable[..., None]


def cross_checks(ld: _Loader, files: dict[str, dict[str, Path]], team_path: Path) -> None:
    """Every declared reference of every loaded file, then the checks no field can declare."""
    from .detectors import FEATURES, DetectorConfig
    from .formations import FormationConfig
    from .set_plays import SetPlayConfig
    from .sim import SimConfig

    m, docs, err = ld.models, ld.docs, ld.errors.append
    # references into a family are checked only when all its files loaded: otherwise a name
    # defined in a broken file would be reported missing everywhere
    loaded = {fam: all(p in m for p in paths.values()) for fam, paths in files.items()}

    def ref(
        doc: Document,
        path: tuple,
        kind: str,
        name: str,
        known: Any,
        note: str = "",
        family: str | None = None,
    ) -> None:
        if family is not None and not loaded[family]:
            return
        known = list(known)
        if name not in known:
            err(doc.error(path, f"unknown {kind} '{name}'{note}; {did_you_mean(name, known)}"))

    profiles, strategies = _kick_names(ld, files)
    tables = {
        "kick_profiles": profiles,
        "kick_strategies": strategies,
        "set_plays": files["set_plays"],
        "venues": files["venues"],
        "formations": files["formations"],
        "detectors": files["detectors"],
        "sims": files["sim"],
    }
    for p, model in m.items():
        for path, r, name in refs_in(model):
            if r.local:
                ref(docs[p], path, r.kind, name, getattr(model, r.table))
            else:
                ref(docs[p], path, r.kind, name, tables[r.table], family=TREE_TABLES[r.table])
    for p in files["detectors"].values():
        if isinstance(det := m.get(p), DetectorConfig):
            _check_features(docs[p], det, FEATURES, err, ref)
    for p in files["formations"].values():
        if isinstance(f := m.get(p), FormationConfig):
            _check_formation(docs[p], f, err, ref)
            _check_set_play_roles(p, f, files, m, docs, ref, SetPlayConfig)
    for p in files["sim"].values():
        if isinstance(sc := m.get(p), SimConfig):
            _check_jerseys(docs[p], sc, err)
    _check_is_a_tree(ld, files, team_path)


def _kick_names(
    ld: _Loader, files: dict[str, dict[str, Path]]
) -> tuple[dict[str, Path], dict[str, Path]]:
    """Kick profile and strategy names over all kicks files (one namespace, each defined once)."""
    from .kicks import KicksFile

    profiles: dict[str, Path] = {}
    strategies: dict[str, Path] = {}
    for p in files["kicks"].values():
        kf = ld.models.get(p)
        if not isinstance(kf, KicksFile):
            continue
        for table, names, key in (
            (profiles, kf.profiles, "profiles"),
            (strategies, kf.strategies, "strategies"),
        ):
            for n in names:
                if n in table:
                    ld.errors.append(
                        ld.docs[p].error(
                            (key, n),
                            f"'{n}' is also defined in {ld.display(table[n])}; names must be "
                            "unique",
                            key=True,
                        )
                    )
                table.setdefault(n, p)
    return profiles, strategies


def _check_formation(doc: Document, f: Any, err: _Err, ref: _Ref) -> None:
    """Areas (and the areas and role lists of rules) name roles and areas that exist."""
    _check_areas(doc, f.areas, ("areas",), err)
    for i, rule in enumerate(f.rules):
        base = ("rules", i, "then")
        if rule.then.areas is not None:
            _check_areas(doc, rule.then.areas, base + ("areas",), err)
        area_names = [a.name for a in (rule.then.areas or f.areas)]
        for an in rule.then.roles or {}:
            ref(doc, base + ("roles", an), "area", an, area_names)


def _check_jerseys(doc: Document, sc: Any, err: _Err) -> None:
    for side in ("home", "away"):
        if side not in sc.vision.jerseys or side not in sc.vision.jersey_classes:
            err(
                doc.error(
                    ("vision",),
                    f"vision.jerseys and vision.jersey_classes need an entry for '{side}'",
                )
            )


def _check_is_a_tree(ld: _Loader, files: dict[str, dict[str, Path]], team_path: Path) -> None:
    if (
        not team_path.exists()
        and "team.yaml" not in ld.overlay
        and "default" not in files["formations"]
    ):
        ld.errors.append(
            ConfigError(
                str(ld.display(ld.root)),
                0,
                0,
                "",
                "no formation 'default' (formations/default.yaml) and no team.yaml naming another; "
                "is this a config tree?",
            )
        )


def detector_file_errors(doc: Document, det: Any) -> list:
    """The checks a detector file gets in a tree, for one given by its path (`--detector
    FILE`): its colour classes named where it defines them, its feature names by object."""
    from .detectors import FEATURES

    errors: list = []

    def ref(doc: Document, path: tuple, kind: str, name: str, known: Any, *_: Any) -> None:
        known = list(known)
        if name not in known:
            errors.append(doc.error(path, f"unknown {kind} '{name}'; {did_you_mean(name, known)}"))

    for path, r, name in refs_in(det):
        if r.local:
            ref(doc, path, r.kind, name, getattr(det, r.table))
    _check_features(doc, det, FEATURES, errors.append, ref)
    return errors


def load_detector_file(path: Path) -> Any:
    """A detector file outside a tree, validated as a tree validates its own (raises
    ConfigInvalid with every problem)."""
    from .detectors import DetectorConfig
    from .documents import load_validated

    det, doc = load_validated(path, DetectorConfig)
    errors = detector_file_errors(doc, det)
    if errors:
        raise ConfigInvalid(errors)
    return det


def _check_features(doc: Document, det: Any, features: dict, err: _Err, ref: _Ref) -> None:
    """Feature names by object type, each listed once."""
    for obj in features:
        od = getattr(det, obj)
        if od is None:
            continue
        for i, chk in enumerate(od.checks):
            ref(doc, (obj, "checks", i, "feature"), f"{obj} feature", chk.feature, features[obj])
        seen: set[str] = set()
        for i, feat in enumerate(od.features):
            ref(doc, (obj, "features", i, "name"), f"{obj} feature", feat.name, features[obj])
            if feat.name in seen:
                err(
                    doc.error(
                        (obj, "features", i, "name"), f"feature '{feat.name}' is listed twice"
                    )
                )
            seen.add(feat.name)


def _check_set_play_roles(
    p: Path, f: Any, files: Any, m: Any, docs: Any, ref: _Ref, set_play_cls: Any
) -> None:
    """The roles a set play names exist in each formation that uses it."""
    for sp in f.set_plays:
        sp_path = files["set_plays"].get(sp)
        play = m.get(sp_path) if sp_path else None
        if not isinstance(play, set_play_cls):
            continue
        roles = list(f.roles) + ["chaser", "keeper"]
        note = f" in formation '{p.stem}', which uses this set play"
        for j, part in enumerate(play.participants):
            ref(docs[sp_path], ("participants", j, "role"), "role", part.role, roles, note)
            if part.action.pass_to is not None:
                ref(
                    docs[sp_path],
                    ("participants", j, "action", "pass_to"),
                    "role",
                    part.action.pass_to,
                    roles,
                    note,
                )


def _check_areas(doc: Document, areas: list, base: tuple, err: _Err) -> None:
    """Area names unique, roles listed once per area, the last area matching any ball."""
    names: set[str] = set()
    for i, area in enumerate(areas):
        if area.name in names:
            err(doc.error(base + (i, "name"), f"area name '{area.name}' is used twice"))
        names.add(area.name)
        seen: set[str] = set()
        for j, r in enumerate(area.roles):
            if r in seen:
                err(doc.error(base + (i, "roles", j), f"role '{r}' is listed twice in this area"))
            seen.add(r)
    last = areas[-1]
    if any(
        b is not None for b in (last.ball_x.min, last.ball_x.max, last.ball_y.min, last.ball_y.max)
    ):
        err(
            doc.error(
                base + (len(areas) - 1,),
                "the last area must match any ball position "
                "(give it no ball_x/ball_y) so every ball has an area",
            )
        )
