"""`villa simulate game`, `villa simulate formation`, `villa replay`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from villa_cli.main import cli, fail, load_config
from villa_cli.strategy_cmds import check_formation

BASELINE = Path(__file__).resolve().parents[1] / "baselines" / "simple"


def load_other(path: Path | None):
    """A second config tree (an opponent), or exit 1 with its problems."""
    from engine.config import ConfigInvalid, load_tree
    root = path or BASELINE
    try:
        return load_tree(root)
    except ConfigInvalid as exc:
        for e in exc.errors:
            click.echo(str(e), err=True)
        fail(f"{len(exc.errors)} problem(s) in the config tree {root}")


def write_bytes(path: Path, data: bytes | str) -> None:
    from engine.files import write_atomic
    write_atomic(path, data)
    click.echo(f"wrote {path}")


def progress(length: float, label: str):
    return click.progressbar(length=int(length), label=label, file=sys.stderr,
                             hidden=not sys.stderr.isatty())


@cli.group()
def simulate() -> None:
    """Play simulated games between team configs, or draw a formation."""


@simulate.command("game")
@click.option("--home", "home_root", type=click.Path(file_okay=False, path_type=Path),
              help="Home config tree (default: --root or the shipped one).")
@click.option("--away", "away_root", type=click.Path(file_okay=False, path_type=Path),
              help="Away config tree (default: the shipped baseline, baselines/simple).")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--minutes", type=click.FloatRange(min=0, min_open=True),
              help="Length of each half (default: the sim config's).")
@click.option("--log", "log_file", type=click.Path(dir_okay=False, path_type=Path),
              help="Write the event log (JSON lines).")
@click.option("--gif", "gif_file", type=click.Path(dir_okay=False, path_type=Path),
              help="Write an animated GIF of the game.")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table",
              show_default=True)
@click.pass_context
def simulate_game(ctx, home_root, away_root, seed, minutes, log_file, gif_file, fmt) -> None:
    """Play one game and print its summary."""
    from engine.sim.game import Game
    home = load_other(home_root) if home_root else load_config(ctx)
    away = load_other(away_root)
    game = Game(home, away, seed=seed, minutes=minutes)
    with progress(2 * game.half_seconds, "playing") as bar:
        done = [0.0]

        def tick(t):
            bar.update(int(t - done[0]))
            done[0] = int(t)
        result = game.run(tick)
    if log_file:
        write_bytes(log_file, game.log_text())
    if gif_file:
        from engine.sim.replay import game_gif
        write_bytes(gif_file, game_gif(game.events, game.field))
    if fmt == "json":
        click.echo(json.dumps(result, indent=2))
        return
    h, a = result["home"], result["away"]
    click.echo(f"home {h['goals']} : {a['goals']} away   ({result['minutes']:.0f} min, seed {seed})")
    rows = [("goals", "goals", "{:d}"), ("shots", "shots", "{:d}"), ("passes", "passes", "{:d}"),
            ("kicks", "kicks", "{:d}"), ("possession", "possession", "{:.0%}"),
            ("role switches / min", "role_switches_per_min", "{:.1f}"),
            ("critical role re-filled after (s)", "refill_s", "{:.1f}"),
            ("penalties", "penalties", "{:d}"), ("hardware failures", "failures", "{:d}"),
            ("falls", "falls", "{:d}")]
    click.echo(f"{'':<36}{'home':>10}{'away':>10}")
    for label, key, spec in rows:
        cells = ["-" if x[key] is None else spec.format(x[key]) for x in (h, a)]
        click.echo(f"{label:<36}{cells[0]:>10}{cells[1]:>10}")


@simulate.command("formation")
@click.argument("name")
@click.option("--games", type=click.IntRange(1, 10000), default=10, show_default=True)
@click.option("--vs", "vs_root", type=click.Path(file_okay=False, path_type=Path),
              help="Opponent config tree (default: the shipped baseline).")
@click.option("--vs-formation", help="The opponent's formation (default: its team's).")
@click.option("--jobs", type=click.IntRange(1, 64), default=1, show_default=True)
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--minutes", type=click.FloatRange(min=0, min_open=True),
              help="Length of each half (default: the sim config's).")
@click.option("--picture", type=click.Path(dir_okay=False, path_type=Path),
              help="Write a PNG of where the ball was over the batch.")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table",
              show_default=True)
@click.option("--static", is_flag=True, help="Draw the role targets instead of playing games.")
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path),
              help="With --static: the PNG to write.")
@click.pass_context
def simulate_formation(ctx, name, games, vs_root, vs_formation, jobs, seed, minutes, picture,
                       fmt, static, out) -> None:
    """Play formation NAME in a batch of games against an opponent (sides swapped every other
    game), or, with --static, draw its role targets for a grid of ball positions."""
    config = load_config(ctx)
    name = check_formation(config, name)
    if static:
        if out is None:
            raise click.UsageError("--static needs --out FILE.png")
        import io

        from engine.pictures.formation import formation_sheet
        buf = io.BytesIO()
        formation_sheet(config, name).save(buf, format="PNG")
        write_bytes(out, buf.getvalue())
        return
    from engine.sim.batch import play_batch, summarize
    them = load_other(vs_root)
    if vs_formation is not None:
        check_formation(them, vs_formation)
    with progress(games, f"{games} games") as bar:
        records = play_batch(config, them, games, seed, jobs, minutes, name, vs_formation,
                             on_game=lambda r: bar.update(1))
    s = summarize(records)
    if picture:
        import numpy as np

        from engine.sim.replay import heat_map_png
        heat = np.sum([r.heat for r in records], axis=0)
        title = (f"formation {name}: where the ball was over {games} games "
                 f"(attacking right)  W {s['wins']} D {s['draws']} L {s['losses']}")
        write_bytes(picture, heat_map_png(heat, config.field, title))
    if fmt == "json":
        click.echo(json.dumps({**s, "results": [
            {"index": r.index, "seed": r.seed, "us_home": r.us_home, "us": r.us, "them": r.them}
            for r in records]}, indent=2))
        return
    click.echo(f"formation {name} vs {them.team.name} ({them.root}): {games} games, "
               f"seed {seed}")
    click.echo(f"wins {s['wins']}  draws {s['draws']}  losses {s['losses']}")
    click.echo(f"{'per game (mean +- 95% CI)':<36}{'mean':>9}{'+-':>8}")
    for metric, v in s["metrics"].items():
        if v["n"] == 0:
            click.echo(f"{metric:<36}{'-':>9}")
            continue
        fmt_ = "{:.0%}" if metric == "possession" else "{:.2f}"
        click.echo(f"{metric:<36}{fmt_.format(v['mean']):>9}{fmt_.format(v['ci95']):>8}"
                   f"{'' if v['n'] == games else f'  ({v[chr(110)]} games)'}")


@cli.command()
@click.argument("log_file", metavar="FILE.jsonl",
                type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option("--gif", "gif_file", type=click.Path(dir_okay=False, path_type=Path),
              required=True, help="The GIF to write.")
@click.option("--every", type=click.FloatRange(min=0.5), default=2.0, show_default=True,
              help="Seconds of game time between frames.")
@click.pass_context
def replay(ctx, log_file: Path, gif_file: Path, every: float) -> None:
    """Draw a logged game again as an animated GIF."""
    from engine.config.field import FieldConfig
    from engine.sim.replay import game_gif, read_log
    try:
        events = read_log(log_file)
        length, width = events[0].get("field", [9.0, 6.0])
        write_bytes(gif_file, game_gif(events, load_config(ctx).field.model_copy(
            update={"length": length, "width": width}) if events else FieldConfig(), every))
    except (ValueError, OSError, UnicodeDecodeError) as exc:
        fail(str(exc))
