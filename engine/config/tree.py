"""Load and validate a config tree: YAML with line marks -> pydantic models -> cross-file checks.

A tree is a folder holding `team.yaml`, `field.yaml` and the family folders `detectors/`,
`formations/`, `set_plays/` and `kicks/` (one YAML file per named config; the name is the file's
stem; `kicks/` files each hold named profiles and strategies).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, cast

from pydantic import Field

from .base import ConfigModel
from .detectors import DetectorConfig
from .documents import Layer, cached_document, display_path, merge_layer
from .errors import ConfigError, ConfigInvalid
from .field import FieldConfig
from .formations import FormationConfig
from .kicks import KickProfile, KicksFile, KickStrategy
from .locate import validate_document
from .references import Ref, cross_checks
from .scene import VenueFile
from .set_plays import SetPlayConfig
from .sim import SimConfig
from .yaml_loader import Document, YamlProblem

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
    formation: Annotated[str, Ref("formations", "formation")] = Field(
        default="default", description="Formation name from `formations/`"
    )
    detector: Annotated[str | None, Ref("detectors", "detector")] = Field(
        default="default", description="Detector name from `detectors/` (null: none)"
    )
    sim: Annotated[str | None, Ref("sims", "sim config")] = Field(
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
    sims: dict[str, SimConfig] = dataclasses.field(default_factory=dict)
    venues: dict[str, VenueFile] = dataclasses.field(default_factory=dict)
    sources: dict[str, str] = dataclasses.field(default_factory=dict)

    def content_hash(self) -> str:
        """A hash of everything the tree configures (hex, 16 characters): two trees that differ
        in any family, venues included, differ here."""
        parts = {}
        for f in dataclasses.fields(self):
            if f.name in ("root", "sources"):
                continue
            v = getattr(self, f.name)
            parts[f.name] = (
                {k: x.model_dump() for k, x in sorted(v.items())}
                if isinstance(v, dict)
                else v.model_dump()
            )
        return digest(parts)[:16]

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


def digest(data: Any) -> str:
    """The one content hash of villa: sha256 of the data as canonical JSON (sorted keys)."""
    return hashlib.sha256(
        json.dumps(data, sort_keys=True, separators=(",", ":")).encode()
    ).hexdigest()


def config_hash(config: TeamConfig) -> str:
    """A resolved config's content hash (16 hex characters)."""
    return config.content_hash()


def shipped_root() -> Path:
    """The config tree shipped with villa (the repository root, beside `engine/`)."""
    return Path(__file__).resolve().parents[2]


def default_root() -> Path:
    env = os.environ.get("VILLA_CONFIG_ROOT")
    return Path(env) if env else shipped_root()


# ---------------------------------------------------------------------------------------------
# tree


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
        return model  # type: ignore[no-any-return]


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
    names = cast(FieldConfig, field_cfg or FieldConfig()).names()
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

    cross_checks(ld, files, team_path)

    errors = ld.errors
    if only is not None:
        wanted = {ld.display(Path(p)) for p in only}
        errors = [e for e in errors if e.file in wanted]
    if ld.errors:
        return None, errors, ld.docs
    return _assemble(ld, root, team, field_cfg, files), errors, ld.docs


def _assemble(
    ld: _Loader, root: Path, team: Any, field_cfg: Any, files: dict[str, dict[str, Path]]
) -> TeamConfig:
    """The TeamConfig of a tree whose files all loaded, with the file each name came from."""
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
    return TeamConfig(
        root=root,
        team=team,
        field=field_cfg,
        detectors={s: m[p] for s, p in files["detectors"].items()},  # type: ignore[misc]
        formations={s: m[p] for s, p in files["formations"].items()},  # type: ignore[misc]
        set_plays={s: m[p] for s, p in files["set_plays"].items()},  # type: ignore[misc]
        kick_profiles=kicks_profiles,
        kick_strategies=kicks_strategies,
        sims={s: m[p] for s, p in files["sim"].items()},  # type: ignore[misc]
        venues={s: m[p] for s, p in files["venues"].items()},  # type: ignore[misc]
        sources=sources,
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
            errors += _check_folder(p, by_root)
        else:
            errors += _check_file(p, family, root, by_root)
    for tree, (only, extra) in by_root.items():
        if only:
            errors += check_tree(tree, only=only, extra=extra)[1]
    return sorted(set(errors))


_Pending = dict[Path, tuple[list[Path], dict[Path, str]]]  # tree -> (files to report, loose files)


def _check_folder(p: Path, by_root: _Pending) -> list[ConfigError]:
    """A whole tree now, or a family folder's files with its tree later."""
    if any((p / fam).is_dir() for fam in FAMILIES) or any(
        (p / f"{n}.yaml").exists() for n in ROOT_FILES
    ):
        return check_tree(p)[1]
    if p.name in FAMILIES:
        files = [f for f in sorted(p.iterdir()) if f.suffix in YAML_SUFFIXES]
        by_root.setdefault(p.parent, ([], {}))[0].extend(files)
        return [] if files else [ConfigError(str(p), 0, 0, "", "folder holds no .yaml files")]
    return [
        ConfigError(
            str(p),
            0,
            0,
            "",
            "folder is neither a config tree nor a family folder (detectors/, formations/, "
            "set_plays/, kicks/)",
        )
    ]


def _check_file(
    p: Path, family: str | None, root: Path | str | None, by_root: _Pending
) -> list[ConfigError]:
    """One file: a document kind, a profile, a root file, or a family file with its tree."""
    from .kinds import DOCUMENTS, check_document, document_kind

    fam = family or family_of(p) or document_kind(p)
    if not p.exists():
        return [ConfigError(str(p), 0, 0, "", "no such file; check the path")]
    if fam in DOCUMENTS:
        return check_document(p, fam, Path(root) if root is not None else default_root())
    if fam is None and p.parent.name == "profiles":  # a profile: resolved over its tree
        from .profiles import resolve

        return resolve(p.parent.parent, p.stem)[1]
    if fam is None:
        return [
            ConfigError(
                str(p),
                0,
                0,
                "",
                "cannot tell which config family this file is; put it under a family folder "
                f"({', '.join(f + '/' for f in FAMILIES)}) or profiles/, or pass --family (one "
                f"of {', '.join([*FAMILIES, *ROOT_FILES, *DOCUMENTS])})",
            )
        ]
    in_tree = (p.parent.name == fam and fam in FAMILIES) or (fam in ROOT_FILES and p.stem == fam)
    if in_tree:
        tree = p.parent.parent if fam in FAMILIES else p.parent
    else:
        tree = Path(root) if root is not None else default_root()
    if not in_tree and fam in ROOT_FILES:  # a loose team.yaml or field.yaml, on its own
        ld = _Loader(tree)
        ld.load(p, fam, {"names": FieldConfig().names()})
        return ld.errors
    only, extra = by_root.setdefault(tree, ([], {}))
    only.append(p)
    if not in_tree:
        extra[p] = fam
    return []
