"""Tuning: CMA-ES (the `cma` package) over named numbers of the config tree, each candidate
judged by its games against an opponent (the same seeds for every candidate: common random
numbers), each generation's games spread over a Dask cluster. The history is a resumable
JSON-lines stream; a run is reproducible from its seed and budget.

    # tune.yaml
    opponent: {root: baselines/simple}
    minutes: 2
    seed: 1
    objective: {metric: goal difference, games: 8}
    parameters:
      - {name: clearance, file: kicks/default.yaml,
         path: strategies.default.slow_kick_clearance, min: 0.1, max: 1.5}
      - {name: defender_x, file: formations/default.yaml, path: roles.defender.offset.0,
         min: -3.0, max: -1.0}
"""

from __future__ import annotations

import copy
import math
import warnings
from collections.abc import Callable, Iterable
from contextlib import ExitStack
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import Field, model_validator

from ..config.base import ConfigModel
from ..config.documents import load_validated
from ..config.errors import ConfigError, ConfigInvalid, repeated
from ..config.profiles import resolved_files
from ..config.yaml_loader import Document
from ..sim.batch import METRICS
from .run import Games, Stream, StreamMismatch, dask_client, play_on
from .spec import Cell, Opponent, Variant, check_formation, resolve_cell, resolve_opponent

SCORES = ("win rate", "points")  # besides the batch summary's metrics (goal difference is one)
NO_HEAT = np.zeros((0, 0))  # a game record read back from a stream has no heat map


class Parameter(ConfigModel):
    """One number of the tree to tune, within a range."""

    name: str = Field(min_length=1, description="Name shown in the history")
    file: str = Field(description="Tree file, e.g. 'kicks/default.yaml'")
    path: str = Field(
        description="Dotted path to the number in that file; integers index lists, e.g. "
        "'roles.defender.offset.0'"
    )
    min: float = Field(description="Lowest value tried (the field's unit)")
    max: float = Field(description="Highest value tried (the field's unit)")
    start: float | None = Field(default=None, description="First guess (default: the tree's)")

    @model_validator(mode="after")
    def _ordered(self) -> Parameter:
        if not self.min < self.max:
            raise ValueError(f"min {self.min} must be below max {self.max}")
        if self.start is not None and not self.min <= self.start <= self.max:
            raise ValueError(f"start {self.start} is outside [{self.min}, {self.max}]")
        return self


class Objective(ConfigModel):
    """What a candidate is judged by: a per-game score averaged over its games."""

    metric: str = Field(
        default="goal difference",
        description="'goal difference', 'win rate', 'points' (3 a win, 1 a draw) or a metric of "
        "the batch summary ('goals for', 'shots', 'possession', ...)",
    )
    maximize: bool = Field(default=True, description="Higher is better (false: lower is)")
    games: int = Field(default=8, ge=1, le=10000, description="Games per candidate")

    @model_validator(mode="after")
    def _known(self) -> Objective:
        known = list(SCORES) + [n for n, _ in METRICS]
        if self.metric not in known:
            raise ValueError(f"unknown metric '{self.metric}'; known: {', '.join(known)}")
        return self


class TuneFile(ConfigModel):
    """A tuning run: parameters, objective, opponent and the optimiser's settings."""

    description: str = Field(default="", description="What is tuned and why")
    minutes: float | None = Field(
        default=None, gt=0, description="Length of each half, min (default: the sim config's)"
    )
    seed: int = Field(default=0, ge=0, description="Seed of the games and of CMA-ES")
    formation: str | None = Field(default=None, description="Our formation (default: the team's)")
    opponent: Opponent = Field(default_factory=Opponent, description="The opponent")
    objective: Objective = Field(default_factory=Objective, description="The objective")
    parameters: list[Parameter] = Field(min_length=1, description="The numbers to tune")
    population: int | None = Field(
        default=None, ge=2, le=1000, description="Candidates a generation (default: CMA-ES's)"
    )
    sigma: float = Field(
        default=0.3, gt=0, le=1, description="First step, as a share of each parameter's range"
    )

    @model_validator(mode="after")
    def _distinct(self) -> TuneFile:
        twice = repeated(p.name for p in self.parameters)
        if twice:  # the history and the best profile name each parameter
            raise ValueError(f"parameter name '{twice[0]}' is given twice; name each once")
        same = repeated((p.file, p.path) for p in self.parameters)
        if same:
            raise ValueError(f"{same[0][0]}: {same[0][1]} is tuned twice; tune each number once")
        return self


def score(metric: str, rec: dict) -> float | None:
    """One game's score for the objective."""
    g, a = rec["us"]["goals"], rec["them"]["goals"]
    if metric == "win rate":
        return float(g > a)
    if metric == "points":
        return 3.0 if g > a else 1.0 if g == a else 0.0
    from ..sim.batch import GameRecord

    get = dict(METRICS)[metric]
    v = get(GameRecord(rec["index"], rec["seed"], rec["us_home"], rec["us"], rec["them"], NO_HEAT))
    return None if v is None else float(v)


def _parts(path: str) -> tuple:
    return tuple(int(p) if p.lstrip("-").isdigit() else p for p in path.split("."))


def _get(data: Any, parts: tuple) -> Any:
    for p in parts:
        data = data[p]
    return data


def overrides_for(base: dict[str, Any], params: list[Parameter], values: list[float]) -> dict:
    """Profile-style overrides setting each parameter's value. Overrides replace lists whole, so
    a list on the way is given in full, its other items as the tree has them."""
    over: dict[str, Any] = {}
    for p, v in zip(params, values):
        parts = _parts(p.path)
        node, src = over.setdefault(p.file, {}), base[p.file]
        for k, part in enumerate(parts[:-1]):
            src = src[part]
            if isinstance(src, list):
                if part not in node:
                    node[part] = copy.deepcopy(src)
                rest = parts[k + 1 :]
                _get(node[part], rest[:-1])[rest[-1]] = v
                break
            node = node.setdefault(part, {})
        else:
            node[parts[-1]] = v
    return over


@dataclass(frozen=True)
class Tune:
    spec: TuneFile
    path: Path
    root: Path
    doc: Document
    base: dict[str, Any]  # the tree's resolved files
    start: list[float]  # each parameter's first guess
    opponent: Cell

    def identity(self) -> dict:
        return {
            "tune": self.spec.model_dump(mode="json", exclude={"description"}),
            "start": self.start,
            "opponent": self.opponent.hash,
        }

    def candidate(self, name: str, values: list[float]) -> Cell:
        """The tree with these parameter values; problems name the parameter's line."""
        over = overrides_for(self.base, self.spec.parameters, values)
        marks = {
            ("overrides", p.file, *_parts(p.path)): self.doc.mark(("parameters", i))
            for i, p in enumerate(self.spec.parameters)
        }
        doc = Document(self.doc.file, {"overrides": over}, marks, dict(marks))
        return resolve_cell(self.root, doc, name, [((), Variant(name=name, overrides=over))])


def load_tune(path: Path, root: Path) -> Tune:
    """Read and check a tune file against the tree at `root` (file:line problems)."""

    spec, doc = load_validated(path, TuneFile)
    base, _ = resolved_files(root, None)
    errors: list[ConfigError] = []
    start = []
    for i, p in enumerate(spec.parameters):
        try:
            value = _get(base[p.file], _parts(p.path))
        except (KeyError, IndexError, TypeError):
            errors.append(
                doc.error(("parameters", i, "path"), f"no value at '{p.path}' in {p.file}")
            )
            continue
        if isinstance(value, bool) or not isinstance(value, int | float):
            errors.append(
                doc.error(
                    ("parameters", i, "path"),
                    f"'{p.path}' in {p.file} is {value!r}, not a number in SI units; tune a number",
                )
            )
            continue
        start.append(float(p.start if p.start is not None else min(max(value, p.min), p.max)))
    if errors:
        raise ConfigInvalid(errors)
    them = resolve_opponent(root, doc, spec.opponent)
    tune = Tune(spec, Path(path), Path(root), doc, base, start, them)
    first = tune.candidate("start", start)
    check_formation(doc, ("formation",), first, spec.formation)
    check_formation(doc, ("opponent", "formation"), them, spec.opponent.formation)
    return tune


def optimiser(tune: Tune):
    """CMA-ES over the parameters scaled to [0, 1], seeded from the tune's seed."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # cma warns that matplotlib is missing
        import cma
    s = tune.spec
    x0 = [(v - p.min) / (p.max - p.min) for v, p in zip(tune.start, s.parameters)]
    opts = {"bounds": [0.0, 1.0], "seed": s.seed % (2**31 - 1) + 1, "verbose": -9}
    if s.population is not None:
        opts["popsize"] = s.population
    if len(x0) == 1:  # cma needs two dimensions: a dummy one that nothing reads
        x0 = x0 + [0.5]
    return cma.CMAEvolutionStrategy(x0, s.sigma, opts)


def values_of(tune: Tune, x) -> list[float]:
    """Parameter values (their units) of a point in [0, 1]^n, rounded to 6 significant digits
    (so the history and the profile file give the same config)."""
    out = []
    for xi, p in zip(x, tune.spec.parameters):
        v = p.min + float(np.clip(xi, 0.0, 1.0)) * (p.max - p.min)
        out.append(float(f"{v:.6g}"))
    return out


def objective_of(metric: str, records: list[dict]) -> float:
    vals = [v for v in (score(metric, r) for r in records) if v is not None]
    return float(np.mean(vals)) if vals else math.nan


@dataclass
class Generation:
    """One generation: each candidate's parameter values and objective."""

    index: int
    values: list[list[float]]
    objectives: list[float]


@dataclass
class TuneResult:
    generations: list[Generation]
    best_values: list[float]
    best_objective: float
    best_generation: int
    overrides: dict


def _evaluated(tune: Tune, es, g: int, done: dict) -> tuple[list, list, list]:
    """Generation g's points, candidate configs, and the games still to play."""
    n = tune.spec.objective.games
    xs = es.ask()
    cands, todo = [], []
    for k, x in enumerate(xs):
        vals = values_of(tune, x)
        cell = tune.candidate(f"g{g}c{k}", vals)
        for i in range(n):
            rec = done.get((g, k, i))
            if rec is not None and rec["values"] != vals:
                raise StreamMismatch(
                    "the history's candidates differ from this optimiser's (another cma "
                    "version?); give another --out"
                )
            if rec is None:
                todo.append((cell, i, {"generation": g, "candidate": k, "values": vals}))
        cands.append((vals, cell))
    return xs, cands, todo


def run_tune(
    tune: Tune,
    out: Path,
    budget: int,
    cluster: str | None = None,
    workers: int = 2,
    on_generation: Callable[[Generation, int], None] | None = None,
    play: Callable[[Games, list], Iterable[dict]] | None = None,
) -> TuneResult:
    """Generations of CMA-ES within `budget` games (at least one generation); games already in
    `out`/history.jsonl are not played again. `play` replaces the cluster (tests)."""
    s = tune.spec
    es = optimiser(tune)
    n, metric = s.objective.games, s.objective.metric
    total = max(1, budget // (es.popsize * n))
    stream = Stream(Path(out) / "history.jsonl", tune.identity())
    done = {(r["generation"], r["candidate"], r["index"]): r for r in stream.records}
    games = Games(tune.opponent, s.seed, s.minutes, s.formation, s.opponent.formation)
    gens: list[Generation] = []
    with ExitStack() as stack:
        client = None
        for g in range(total):
            xs, cands, todo = _evaluated(tune, es, g, done)
            if todo:
                if play is None and client is None:
                    client = stack.enter_context(dask_client(cluster, workers))
                for rec in play(games, todo) if play is not None else play_on(client, games, todo):
                    stream.append(rec)
                    done[(rec["generation"], rec["candidate"], rec["index"])] = rec
            objs = [
                objective_of(metric, [done[(g, k, i)] for i in range(n)]) for k in range(len(xs))
            ]
            worst = max([abs(o) for o in objs if not math.isnan(o)] + [1.0]) * 10
            es.tell(
                xs, [worst if math.isnan(o) else -o if s.objective.maximize else o for o in objs]
            )
            gens.append(Generation(g, [v for v, _ in cands], objs))
            if on_generation is not None:
                on_generation(gens[-1], total)
    stream.close()
    sign = 1.0 if s.objective.maximize else -1.0
    g, k = max(
        ((gen.index, k) for gen in gens for k, o in enumerate(gen.objectives) if not math.isnan(o)),
        key=lambda gk: sign * gens[gk[0]].objectives[gk[1]],
        default=(0, 0),
    )
    vals = gens[g].values[k]
    return TuneResult(
        gens, vals, gens[g].objectives[k], g, overrides_for(tune.base, s.parameters, vals)
    )


def profile_text(tune: Tune, result: TuneResult) -> str:
    """The best candidate as a profile file (`villa config use` accepts it)."""
    import yaml

    s = tune.spec
    games = s.objective.games
    desc = (
        f"tuned by villa tune {tune.path.name}: {s.objective.metric} {result.best_objective:+.3f} "
        f"a game over {games} games (generation {result.best_generation + 1}); "
        + ", ".join(f"{p.name} {v:g}" for p, v in zip(s.parameters, result.best_values))
    )
    return yaml.safe_dump({"description": desc, "overrides": result.overrides}, sort_keys=False)
