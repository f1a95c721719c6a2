"""Load and validate a config tree: YAML with line marks -> pydantic models -> cross-file checks.

A tree is a folder holding `team.yaml`, `field.yaml` and the family folders `detectors/`,
`formations/`, `set_plays/` and `kicks/` (one YAML file per named config; the name is the file's
stem; `kicks/` files each hold named profiles and strategies).
"""

from __future__ import annotations

import copy
import dataclasses
import difflib
import functools
import os
import types
import typing
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import BaseModel, Field, TypeAdapter, ValidationError

from .base import ConfigModel
from .detectors import FEATURES, DetectorConfig
from .errors import ConfigError, ConfigInvalid
from .field import FieldConfig
from .formations import FormationConfig
from .kicks import KickProfile, KicksFile, KickStrategy
from .scene import VenueFile
from .set_plays import SetPlayConfig
from .sim import SimConfig
from .yaml_loader import Document, YamlProblem, load_document

FAMILIES: dict[str, type[ConfigModel]] = {
    "detectors": DetectorConfig,
    "formations": FormationConfig,
    "set_plays": SetPlayConfig,
    "kicks": KicksFile,
    "sim": SimConfig,
    "venues": VenueFile,
}
YAML_SUFFIXES = (".yaml", ".yml")


class TeamFile(ConfigModel):
    """`team.yaml`: which named configs the team plays with."""

    name: str = Field(default="villa", description="Team name")
    number: int = Field(default=0, ge=0, le=255, description="SPL team number")
    formation: str = Field(default="default", description="Formation name from `formations/`")
    detector: str | None = Field(
        default="default", description="Detector name from `detectors/` (null: none)"
    )
    sim: str | None = Field(
        default="default",
        description="Simulation settings from `sim/` (null: the built-in defaults)",
    )


ROOT_FILES: dict[str, type[ConfigModel]] = {"team": TeamFile, "field": FieldConfig}


@dataclass(frozen=True)
class TeamConfig:
    """A whole validated config tree. `sources` maps 'family/name' to the file it came from."""

    root: Path
    team: TeamFile
    field: FieldConfig
    detectors: dict[str, DetectorConfig]
    formations: dict[str, FormationConfig]
    set_plays: dict[str, SetPlayConfig]
    kick_profiles: dict[str, KickProfile]
    kick_strategies: dict[str, KickStrategy]
    sims: dict[str, SimConfig] = field(default_factory=dict)
    venues: dict[str, VenueFile] = field(default_factory=dict)
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def formation(self) -> FormationConfig:
        return self.formations[self.team.formation]

    @property
    def detector(self) -> DetectorConfig:
        if self.team.detector is None:
            raise KeyError("team.yaml names no detector")
        return self.detectors[self.team.detector]

    @property
    def sim(self) -> SimConfig:
        return self.sims[self.team.sim] if self.team.sim else SimConfig()


def shipped_root() -> Path:
    """The config tree shipped with villa (the repository root, beside `engine/`)."""
    return Path(__file__).resolve().parents[2]


def default_root() -> Path:
    env = os.environ.get("VILLA_CONFIG_ROOT")
    return Path(env) if env else shipped_root()


# ---------------------------------------------------------------------------------------------
# pydantic errors -> file:line:col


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


def did_you_mean(name: str, known: Iterable[str]) -> str:
    known = sorted(set(known))
    close = difflib.get_close_matches(str(name), known, n=1, cutoff=0.6)
    hint = f"did you mean '{close[0]}'? " if close else ""
    return f"{hint}known: {', '.join(known) if known else '(none)'}"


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


def _message(err: dict, model: type[BaseModel], loc: tuple, data_loc: tuple) -> tuple[str, bool]:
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


# ---------------------------------------------------------------------------------------------
# tree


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


def family_of(path: Path) -> str | None:
    """The family a file belongs to, from its folder (or its name for team/field)."""
    if path.parent.name in FAMILIES:
        return path.parent.name
    if path.stem in ROOT_FILES:
        return path.stem
    return None


def tree_files(root: Path) -> list[Path]:
    files = [root / f"{name}.yaml" for name in ROOT_FILES if (root / f"{name}.yaml").exists()]
    for fam in FAMILIES:
        folder = root / fam
        if folder.is_dir():
            files += sorted(p for p in folder.iterdir() if p.suffix in YAML_SUFFIXES)
    return files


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


class _Loader:
    """Collects documents, models and errors for one tree, with optional profile layers."""

    def __init__(self, root: Path, overlay: dict[str, list[Layer]] | None = None):
        self.root = root
        self.overlay = overlay or {}
        self.errors: list[ConfigError] = []
        self.docs: dict[Path, Document] = {}
        self.models: dict[Path, ConfigModel] = {}

    def relpath(self, path: Path) -> str:
        try:
            return path.relative_to(self.root).as_posix()
        except ValueError:
            return path.as_posix()

    def display(self, path: Path) -> str:
        return display_path(path)

    def load(self, path: Path, family: str, context: dict | None) -> ConfigModel | None:
        layers = self.overlay.get(self.relpath(path), [])
        if not path.exists() and layers:  # a file that only a profile defines
            first = layers[0]
            doc = Document(first[0].file, {}, dict(first[0].marks), dict(first[0].key_marks))
            doc.origin[()] = (first[0], first[1])
        else:
            try:
                doc = cached_document(path, self.display(path))
            except YamlProblem as exc:
                self.errors.append(exc.error)
                return None
        for layer in layers:
            merge_layer(doc, layer)
        self.docs[path] = doc
        model_cls = FAMILIES.get(family) or ROOT_FILES[family]
        model, errors = validate_document(doc, model_cls, context)
        self.errors += doc.problems + errors
        if model is not None and not doc.problems:
            self.models[path] = model
        return model


def load_tree(root: Path | str | None = None) -> TeamConfig:
    """Load and check the whole tree; raise ConfigInvalid listing every problem."""
    config, errors = check_tree(root)
    if errors:
        raise ConfigInvalid(errors)
    assert config is not None
    return config


def check_tree(
    root: Path | str | None = None,
    only: Iterable[Path] | None = None,
    extra: dict[Path, str] | None = None,
    overlay: dict[str, list[Layer]] | None = None,
) -> tuple[TeamConfig | None, list[ConfigError]]:
    """Validate a tree. `only` limits reported errors to those files; `extra` adds files outside
    the tree with their family; `overlay` merges profile layers over files (by path in the tree).
    Returns the config (None when anything is wrong) and the errors."""
    config, errors, _ = check_tree_docs(root, only, extra, overlay)
    return config, errors


def check_tree_docs(
    root: Path | str | None = None,
    only: Iterable[Path] | None = None,
    extra: dict[Path, str] | None = None,
    overlay: dict[str, list[Layer]] | None = None,
) -> tuple[TeamConfig | None, list[ConfigError], dict[Path, Document]]:
    """`check_tree`, also returning the (merged) documents by path."""
    root = Path(root) if root is not None else default_root()
    ld = _Loader(root, overlay)
    if not root.is_dir():
        return (
            None,
            [
                ConfigError(
                    str(root),
                    0,
                    0,
                    "",
                    "config root is not a folder; pass --root DIR or set VILLA_CONFIG_ROOT",
                )
            ],
            {},
        )
    field_path = root / "field.yaml"
    field_cfg = (
        ld.load(field_path, "field", None)
        if field_path.exists() or "field.yaml" in ld.overlay
        else FieldConfig()
    )
    names = (field_cfg or FieldConfig()).names()
    context = {"names": names}
    team_path = root / "team.yaml"
    team = (
        ld.load(team_path, "team", context)
        if team_path.exists() or "team.yaml" in ld.overlay
        else TeamFile()
    )

    files: dict[str, dict[str, Path]] = {fam: {} for fam in FAMILIES}
    paths = [p for p in tree_files(root) if p.parent.name in FAMILIES]
    paths += [p for p, fam in (extra or {}).items() if fam in FAMILIES and p not in paths]
    paths += [
        root / rel
        for rel in sorted(ld.overlay)
        if "/" in rel and rel.split("/")[0] in FAMILIES and root / rel not in paths
    ]
    fam_of = {p: (extra or {}).get(p) or p.parent.name for p in paths}
    for p in paths:
        files[fam_of[p]][p.stem] = p
        ld.load(p, fam_of[p], context)

    _cross_checks(ld, files, team if isinstance(team, TeamFile) else None, team_path)

    errors = ld.errors
    if only is not None:
        wanted = {ld.display(Path(p)) for p in only}
        errors = [e for e in errors if e.file in wanted]
    if ld.errors:
        return None, errors, ld.docs
    m = ld.models
    kicks_profiles, kicks_strategies, sources = {}, {}, {}
    for p in files["kicks"].values():
        kf: KicksFile = m[p]  # type: ignore[assignment]
        for n, prof in kf.profiles.items():
            kicks_profiles[n] = prof
            sources[f"kicks/{n}"] = ld.display(p)
        for n, strat in kf.strategies.items():
            kicks_strategies[n] = strat
            sources[f"kick_strategies/{n}"] = ld.display(p)
    for fam in ("detectors", "formations", "set_plays", "sim", "venues"):
        for stem, p in files[fam].items():
            sources[f"{fam}/{stem}"] = ld.display(p)
    config = TeamConfig(
        root=root,
        team=team,
        field=field_cfg,  # type: ignore[arg-type]
        detectors={s: m[p] for s, p in files["detectors"].items()},  # type: ignore[misc]
        formations={s: m[p] for s, p in files["formations"].items()},  # type: ignore[misc]
        set_plays={s: m[p] for s, p in files["set_plays"].items()},  # type: ignore[misc]
        kick_profiles=kicks_profiles,
        kick_strategies=kicks_strategies,
        sims={s: m[p] for s, p in files["sim"].items()},  # type: ignore[misc]
        venues={s: m[p] for s, p in files["venues"].items()},
        sources=sources,
    )  # type: ignore[misc]
    return config, errors, ld.docs


def _cross_checks(
    ld: _Loader, files: dict[str, dict[str, Path]], team: TeamFile | None, team_path: Path
) -> None:
    m, docs = ld.models, ld.docs
    err = ld.errors.append

    # references into a family are checked only when all its files loaded: otherwise a name
    # defined in a broken file would be reported missing everywhere
    loaded = {fam: all(p in m for p in paths.values()) for fam, paths in files.items()}

    def ref(
        doc: Document,
        path: tuple,
        kind: str,
        name: str,
        known: Iterable[str],
        note: str = "",
        family: str | None = None,
    ) -> None:
        if family is not None and not loaded[family]:
            return
        known = list(known)
        if name not in known:
            err(doc.error(path, f"unknown {kind} '{name}'{note}; {did_you_mean(name, known)}"))

    # kicks: one namespace over all files
    profiles: dict[str, Path] = {}
    strategies: dict[str, Path] = {}
    for p in files["kicks"].values():
        kf = m.get(p)
        if not isinstance(kf, KicksFile):
            continue
        for table, names, key in (
            (profiles, kf.profiles, "profiles"),
            (strategies, kf.strategies, "strategies"),
        ):
            for n in names:
                if n in table:
                    err(
                        docs[p].error(
                            (key, n),
                            f"'{n}' is also defined in "
                            f"{ld.display(table[n])}; names must be unique",
                            key=True,
                        )
                    )
                table.setdefault(n, p)
    for p in files["kicks"].values():
        kf = m.get(p)
        if not isinstance(kf, KicksFile):
            continue
        for sn, strat in kf.strategies.items():
            base = ("strategies", sn)
            for i, k in enumerate(strat.kicks):
                ref(docs[p], base + ("kicks", i), "kick", k, profiles, family="kicks")
            ref(
                docs[p],
                base + ("default_kick",),
                "kick",
                strat.default_kick,
                profiles,
                family="kicks",
            )
            for k in strat.clearance_overrides:
                ref(docs[p], base + ("clearance_overrides", k), "kick", k, profiles, family="kicks")
            for i, k in enumerate(strat.passing.kicks):
                ref(docs[p], base + ("passing", "kicks", i), "kick", k, profiles, family="kicks")

    # detectors
    for p in files["detectors"].values():
        det = m.get(p)
        if not isinstance(det, DetectorConfig):
            continue
        if det.auto_gain is not None:
            ref(
                docs[p],
                ("auto_gain", "reference"),
                "colour class",
                det.auto_gain.reference,
                det.colors,
            )
        for obj in FEATURES:
            od = getattr(det, obj)
            if od is None:
                continue
            ref(docs[p], (obj, "color"), "colour class", od.color, det.colors)
            for i, chk in enumerate(od.checks):
                ref(
                    docs[p],
                    (obj, "checks", i, "feature"),
                    f"{obj} feature",
                    chk.feature,
                    FEATURES[obj],
                )
            seen: set[str] = set()
            for i, feat in enumerate(od.features):
                ref(
                    docs[p],
                    (obj, "features", i, "name"),
                    f"{obj} feature",
                    feat.name,
                    FEATURES[obj],
                )
                if feat.name in seen:
                    err(
                        docs[p].error(
                            (obj, "features", i, "name"), f"feature '{feat.name}' is listed twice"
                        )
                    )
                seen.add(feat.name)

    # formations and the set plays they use
    for p in files["formations"].values():
        f = m.get(p)
        if not isinstance(f, FormationConfig):
            continue
        d = docs[p]
        ref(d, ("kick_strategy",), "kick strategy", f.kick_strategy, strategies, family="kicks")
        _check_areas(d, f.areas, ("areas",), f.roles, err, ref)
        for i, r in enumerate(f.kickoff_roles):
            ref(d, ("kickoff_roles", i), "role", r, f.roles)
        for i, rule in enumerate(f.rules):
            base = ("rules", i, "then")
            eff = rule.then
            if eff.areas is not None:
                _check_areas(d, eff.areas, base + ("areas",), f.roles, err, ref)
            area_names = [a.name for a in (eff.areas or f.areas)]
            for an, roles in (eff.roles or {}).items():
                ref(d, base + ("roles", an), "area", an, area_names)
                for j, r in enumerate(roles):
                    ref(d, base + ("roles", an, j), "role", r, f.roles)
            for rn in eff.offsets or {}:
                ref(d, base + ("offsets", rn), "role", rn, f.roles)
            if eff.kick_strategy is not None:
                ref(
                    d,
                    base + ("kick_strategy",),
                    "kick strategy",
                    eff.kick_strategy,
                    strategies,
                    family="kicks",
                )
        for i, sp in enumerate(f.set_plays):
            ref(d, ("set_plays", i), "set play", sp, files["set_plays"], family="set_plays")
            sp_path = files["set_plays"].get(sp)
            play = m.get(sp_path) if sp_path else None
            if isinstance(play, SetPlayConfig):
                roles = list(f.roles) + ["chaser", "keeper"]
                sd = docs[sp_path]
                for j, part in enumerate(play.participants):
                    note = f" in formation '{p.stem}', which uses this set play"
                    ref(sd, ("participants", j, "role"), "role", part.role, roles, note)
                    if part.action.pass_to is not None:
                        ref(
                            sd,
                            ("participants", j, "action", "pass_to"),
                            "role",
                            part.action.pass_to,
                            roles,
                            note,
                        )
    for p in files["set_plays"].values():
        play = m.get(p)
        if isinstance(play, SetPlayConfig):
            for j, part in enumerate(play.participants):
                if part.action.kick is not None:
                    ref(
                        docs[p],
                        ("participants", j, "action", "kick"),
                        "kick",
                        part.action.kick,
                        profiles,
                        family="kicks",
                    )

    for p in files["sim"].values():
        sc = m.get(p)
        if isinstance(sc, SimConfig):
            ref(
                docs[p],
                ("vision", "venue"),
                "venue",
                sc.vision.venue,
                files["venues"],
                family="venues",
            )
            for side in ("home", "away"):
                if side not in sc.vision.jerseys or side not in sc.vision.jersey_classes:
                    err(
                        docs[p].error(
                            ("vision",),
                            f"vision.jerseys and vision.jersey_classes need an entry for '{side}'",
                        )
                    )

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
                "no formation 'default' (formations/default.yaml) and no "
                "team.yaml naming another; is this a config tree?",
            )
        )
    if team is not None and team_path in docs:
        ref(
            docs[team_path],
            ("formation",),
            "formation",
            team.formation,
            files["formations"],
            family="formations",
        )
        if team.detector is not None:
            ref(
                docs[team_path],
                ("detector",),
                "detector",
                team.detector,
                files["detectors"],
                family="detectors",
            )
        if team.sim is not None:
            ref(docs[team_path], ("sim",), "sim config", team.sim, files["sim"], family="sim")


def _check_areas(doc: Document, areas: list, base: tuple, roles: dict, err, ref) -> None:
    names: set[str] = set()
    for i, area in enumerate(areas):
        if area.name in names:
            err(doc.error(base + (i, "name"), f"area name '{area.name}' is used twice"))
        names.add(area.name)
        seen: set[str] = set()
        for j, r in enumerate(area.roles):
            ref(doc, base + (i, "roles", j), "role", r, roles)
            if r in seen:
                err(doc.error(base + (i, "roles", j), f"role '{r}' is listed twice in this area"))
            seen.add(r)
    last = areas[-1]
    bounded = [
        b
        for b in (last.ball_x.min, last.ball_x.max, last.ball_y.min, last.ball_y.max)
        if b is not None
    ]
    if bounded:
        err(
            doc.error(
                base + (len(areas) - 1,),
                "the last area must match any ball position (give "
                "it no ball_x/ball_y) so every ball has an area",
            )
        )


def check_paths(
    paths: Iterable[Path | str], root: Path | str | None = None, family: str | None = None
) -> list[ConfigError]:
    """Validate files or folders. A file inside a config tree is checked in that tree's context;
    a loose file needs `family`. A folder is validated as a whole tree."""
    errors: list[ConfigError] = []
    by_root: dict[Path, tuple[list[Path], dict[Path, str]]] = {}
    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            if any((p / fam).is_dir() for fam in FAMILIES) or any(
                (p / f"{n}.yaml").exists() for n in ROOT_FILES
            ):
                errors += check_tree(p)[1]
                continue
            if p.name in FAMILIES:
                files = [f for f in sorted(p.iterdir()) if f.suffix in YAML_SUFFIXES]
                if not files:
                    errors.append(ConfigError(str(p), 0, 0, "", "folder holds no .yaml files"))
                for f in files:
                    only, extra = by_root.setdefault(p.parent, ([], {}))
                    only.append(f)
                continue
            errors.append(
                ConfigError(
                    str(p),
                    0,
                    0,
                    "",
                    "folder is neither a config tree nor a "
                    "family folder (detectors/, formations/, "
                    "set_plays/, kicks/)",
                )
            )
            continue
        fam = family or family_of(p)
        if not p.exists():
            errors.append(ConfigError(str(p), 0, 0, "", "no such file; check the path"))
            continue
        if fam is None and p.parent.name == "profiles":  # a profile: resolved over its tree
            from .profiles import resolve

            errors += resolve(p.parent.parent, p.stem)[1]
            continue
        if fam is None:
            errors.append(
                ConfigError(
                    str(p),
                    0,
                    0,
                    "",
                    "cannot tell which config family this file "
                    "is; put it under a family folder "
                    f"({', '.join(f + '/' for f in FAMILIES)}) "
                    "or profiles/, or pass --family",
                )
            )
            continue
        in_tree = (p.parent.name == fam and fam in FAMILIES) or (
            fam in ROOT_FILES and p.stem == fam
        )
        tree = (
            (p.parent.parent if fam in FAMILIES else p.parent)
            if in_tree
            else Path(root)
            if root is not None
            else default_root()
        )
        only, extra = by_root.setdefault(tree, ([], {}))
        only.append(p)
        if not in_tree:
            if fam in ROOT_FILES:
                ld = _Loader(tree)
                ld.load(p, fam, {"names": FieldConfig().names()})
                errors += ld.errors
                only.remove(p)
            else:
                extra[p] = fam
    for tree, (only, extra) in by_root.items():
        if only:
            errors += check_tree(tree, only=only, extra=extra)[1]
    return sorted(set(errors))
