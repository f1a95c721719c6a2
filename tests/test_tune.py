"""`villa tune`: CMA-ES over numbers of the tree, resumable, reproducible, file:line errors, and
a best candidate that `villa config use` accepts."""

import json
import shutil
import textwrap

import pytest
from click.testing import CliRunner
from helpers import REPO

from engine.config import ConfigInvalid
from engine.config.profiles import load as load_profile
from engine.sweep.tune import load_tune, run_tune
from villa_cli.main import cli

TUNE = """\
opponent: {root: %s}
minutes: 0.2
seed: 4
population: 4
objective: {metric: goal difference, games: 2}
parameters:
  - {name: clearance, file: kicks/default.yaml, path: strategies.default.slow_kick_clearance,
     min: 0.1, max: 1.5}
  - {name: defender_x, file: formations/default.yaml, path: roles.defender.offset.0,
     min: -3.0, max: -1.0}
"""
TARGET = (1.2, -2.6)  # the synthetic objective's best point


def tune_file(tmp_path, text=None):
    p = tmp_path / "tune.yaml"
    p.write_text(textwrap.dedent(text or TUNE % (REPO / "baselines" / "simple")))
    return p


def synthetic(played):
    """Games whose 'goal difference' is minus the squared distance of the candidate's values
    (read back from its resolved config, so the overrides must really reach the tree) to
    TARGET, in units of each range."""

    def play(games, todo):
        for cell, i, extra in todo:
            played.append((extra["generation"], extra["candidate"], i))
            c = cell.config.kick_strategies["default"].slow_kick_clearance
            x = cell.config.formations["default"].roles["defender"].offset[0]
            loss = ((c - TARGET[0]) / 1.4) ** 2 + ((x - TARGET[1]) / 2.0) ** 2
            yield {
                "type": "game",
                "cell": cell.name,
                "hash": cell.hash,
                "index": i,
                "seed": 0,
                "us_home": True,
                "us": {"goals": -loss},
                "them": {"goals": 0},
                **extra,
            }

    return play


def test_cma_es_improves_a_synthetic_objective_within_a_small_budget(tmp_path, tree):
    t = load_tune(tune_file(tmp_path), tree)
    assert t.start == [0.25, -1.8]  # the tree's values
    start_loss = ((0.25 - TARGET[0]) / 1.4) ** 2 + ((-1.8 - TARGET[1]) / 2.0) ** 2
    played = []
    result = run_tune(t, tmp_path / "out", budget=4 * 2 * 8, play=synthetic(played))
    assert len(result.generations) == 8 and len(played) == 64
    assert -result.best_objective < start_loss / 4
    first = max(result.generations[0].objectives)
    assert max(result.generations[-1].objectives) > first
    assert all(
        0.1 <= v[0] <= 1.5 and -3.0 <= v[1] <= -1.0 for g in result.generations for v in g.values
    )


def test_a_resumed_tune_replays_the_same_generations(tmp_path, tree):
    t = load_tune(tune_file(tmp_path), tree)
    out = tmp_path / "out"
    full = run_tune(t, out, budget=24, play=synthetic([]))
    history = (out / "history.jsonl").read_text().splitlines(keepends=True)
    (out / "history.jsonl").write_text("".join(history[:10]) + history[10][:30])  # cut
    played = []
    again = run_tune(t, out, budget=24, play=synthetic(played))
    assert len(played) == 24 - 9  # only what the cut history lacked
    assert [g.values for g in again.generations] == [g.values for g in full.generations]
    assert again.best_values == full.best_values
    played.clear()
    more = run_tune(t, out, budget=32, play=synthetic(played))  # a bigger budget goes on
    assert len(more.generations) == 4 and {p[0] for p in played} == {3}


@pytest.mark.slow
def test_tune_plays_real_games_and_writes_a_profile_config_use_accepts(tmp_path, tree):
    out = tmp_path / "out"
    r = CliRunner().invoke(
        cli,
        [
            "--root",
            str(tree),
            "tune",
            str(tune_file(tmp_path)),
            "--out",
            str(out),
            "--budget",
            "8",
            "--workers",
            "1",
        ],
    )
    assert r.exit_code == 0, r.output
    assert (out / "convergence.png").read_bytes()[:4] == b"\x89PNG"
    games = [json.loads(x) for x in (out / "history.jsonl").read_text().splitlines()[1:]]
    assert len(games) == 8 and {g["generation"] for g in games} == {0}
    (tree / "profiles").mkdir(exist_ok=True)
    shutil.copy(out / "best.yaml", tree / "profiles" / "tuned.yaml")
    cfg = load_profile(tree, "tuned")
    best = next(line for line in r.output.splitlines() if line.startswith("best:"))
    c = cfg.kick_strategies["default"].slow_kick_clearance
    x, y = cfg.formations["default"].roles["defender"].offset
    assert f"clearance {c:g}" in best and f"defender_x {x:g}" in best and y == 1.5
    assert 0.1 <= c <= 1.5 and -3.0 <= x <= -1.0


@pytest.mark.parametrize(
    "edit, line, message",
    [
        (("path: roles.defender.offset.0", "path: roles.defendr.offset.0"), 9, "no value at"),
        (("path: roles.defender.offset.0", "path: roles.defender.x_clamp"), 9, "not a number"),
        (("metric: goal difference", "metric: goals"), 5, "unknown metric 'goals'"),
        (("min: -3.0, max: -1.0", "min: -1.0, max: -3.0"), 9, "must be below max"),
        (("name: defender_x", "name: clearance"), 1, "parameter name 'clearance' is given twice"),
        (
            (
                "formations/default.yaml, path: roles.defender.offset.0",
                "kicks/default.yaml, path: strategies.default.slow_kick_clearance",
            ),  # noqa: E501
            1,
            "slow_kick_clearance is tuned twice",
        ),
    ],
)
def test_bad_tune_files_get_file_and_line(tmp_path, tree, edit, line, message):
    text = (TUNE % (REPO / "baselines" / "simple")).replace(*edit)
    p = tune_file(tmp_path, text)
    with pytest.raises(ConfigInvalid) as exc:
        load_tune(p, tree)
    shown = "\n".join(str(e) for e in exc.value.errors)
    assert message in shown and f"tune.yaml:{line}" in shown
    r = CliRunner().invoke(cli, ["--root", str(tree), "tune", str(p), "--out", str(tmp_path / "o")])
    assert r.exit_code == 1 and "Traceback" not in r.output and not (tmp_path / "o").exists()
