"""`villa simulate game`, `villa simulate formation`, `villa replay`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from villa_cli.main import (
    FiniteRange,
    choose,
    cli,
    complete_formation,
    fail,
    fail_invalid,
    load_config,
    plural,
    write_out,
)
from villa_cli.strategy_cmds import check_formation

BASELINE = Path(__file__).resolve().parents[1] / "baselines" / "simple"


def load_other(path: Path | None):
    """A second config tree (an opponent), or exit 1 with its problems."""
    from engine.config import ConfigInvalid, load_tree

    root = path or BASELINE
    try:
        return load_tree(root)
    except ConfigInvalid as exc:
        fail_invalid(exc, f"in the config tree {root}")


def progress(length: float, label: str):
    return click.progressbar(
        length=int(length), label=label, file=sys.stderr, hidden=not sys.stderr.isatty()
    )


def perception_options(f):
    f = click.option(
        "--venue", help="Venue from venues/ for --perception vision (default: the sim config's)."
    )(f)
    f = click.option(
        "--perception",
        type=click.Choice(["abstract", "vision"]),
        default="abstract",
        show_default=True,
        help="abstract: the noise-and-misses model; vision: "
        "rendered cameras scored by the detector config.",
    )(f)
    return f


def detector_of(config, name: str | None, what: str):
    """The named detector, or None for no name."""
    return (
        None if name is None else config.detectors[choose(name, config.detectors, "detector", what)]
    )


def wdl(summary: dict) -> str:
    return f"{summary['wins']} / {summary['draws']} / {summary['losses']}"


def check_venue(config, venue: str | None, perception: str) -> None:
    if perception == "vision" and venue is not None:
        choose(venue, config.venues, "venue", "--venue")


@cli.group()
def simulate() -> None:
    """Play simulated games between team configs, or draw a formation."""


@simulate.command("game")
@click.option(
    "--home",
    "home_root",
    type=click.Path(file_okay=False, path_type=Path),
    help="Home config tree (default: --root or the shipped one).",
)
@click.option(
    "--away",
    "away_root",
    type=click.Path(file_okay=False, path_type=Path),
    help="Away config tree (default: the shipped baseline, baselines/simple).",
)
@click.option("--seed", type=int, default=0, show_default=True)
@click.option(
    "--minutes",
    type=FiniteRange(min=0, min_open=True),
    help="Length of each half (default: the sim config's).",
)
@click.option(
    "--log",
    "log_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the event log (JSON lines).",
)
@click.option(
    "--gif",
    "gif_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write an animated GIF of the game.",
)
@click.option(
    "--format", "fmt", type=click.Choice(["table", "json"]), default="table", show_default=True
)
@perception_options
@click.option("--detectors", "home_det", help="Home team's detector (vision; default: its own).")
@click.option(
    "--vs-detectors",
    "away_det",
    help="Away team's detector, from the home tree (vision; default: its own).",
)
@click.pass_context
def simulate_game(
    ctx,
    home_root,
    away_root,
    seed,
    minutes,
    log_file,
    gif_file,
    fmt,
    perception,
    venue,
    home_det,
    away_det,
) -> None:
    """Play one game and print its summary."""
    from engine.sim.game import Game

    home = load_other(home_root) if home_root else load_config(ctx)
    away = load_other(away_root)
    check_venue(home, venue, perception)
    dets = {
        k: v
        for k, v in (
            ("home", detector_of(home, home_det, "--detectors")),
            ("away", detector_of(home, away_det, "--vs-detectors")),
        )
        if v is not None
    }
    try:
        game = Game(
            home,
            away,
            seed=seed,
            minutes=minutes,
            perception=perception,
            venue=venue,
            detectors=dets,
        )
    except KeyError as exc:
        fail(str(exc).strip("'\""))
    with progress(2 * game.half_seconds, "playing") as bar:
        done = [0.0]

        def tick(t):
            bar.update(int(t - done[0]))
            done[0] = int(t)

        result = game.run(tick)
    if log_file:
        write_out(log_file, game.log_text())
    if gif_file:
        from engine.sim.replay import game_gif

        write_out(gif_file, game_gif(game.events, game.field))
    if fmt == "json":
        click.echo(json.dumps(result, indent=2))
        return
    h, a = result["home"], result["away"]
    click.echo(
        f"home {h['goals']} : {a['goals']} away   (2 x {result['minutes'] / 2:g} min, seed {seed})"
    )
    rows = [
        ("goals", "goals", "{:d}"),
        ("shots", "shots", "{:d}"),
        ("passes", "passes", "{:d}"),
        ("passes completed", "passes_completed", "{:d}"),
        ("passes intercepted", "passes_intercepted", "{:d}"),
        ("kicks", "kicks", "{:d}"),
        ("possession", "possession", "{:.0%}"),
        ("role switches", "role_switches", "{:d}"),
        ("role switches / min", "role_switches_per_min", "{:.1f}"),
        ("critical role re-filled after (s)", "refill_s", "{:.1f}"),
        ("penalties", "penalties", "{:d}"),
        ("hardware failures", "failures", "{:d}"),
        ("falls", "falls", "{:d}"),
    ]
    click.echo(f"{'':<36}{'home':>10}{'away':>10}")
    for label, key, spec in rows:
        cells = ["-" if x[key] is None else spec.format(x[key]) for x in (h, a)]
        click.echo(f"{label:<36}{cells[0]:>10}{cells[1]:>10}")
    if "vision" in h:
        for label, key, spec in (
            ("camera looks", "looks", "{:d}"),
            ("ball found when in view", "recall", "{:.0%}"),
            ("false ball detections", "false", "{:d}"),
            ("false ball detections / min", "false_per_min", "{:.1f}"),
            ("s chasing what is not the ball", "chasing_not_ball_s", "{:.1f}"),
        ):
            cells = [
                "-" if x["vision"][key] is None else spec.format(x["vision"][key]) for x in (h, a)
            ]
            click.echo(f"{label:<36}{cells[0]:>10}{cells[1]:>10}")
    if h["role_switches_per_min"] is None:
        click.echo("(rates a minute need a game of at least 1 min; counts are shown)")


@simulate.command("formation")
@click.argument("name", shell_complete=complete_formation)
@click.option("--games", type=click.IntRange(1, 10000), default=10, show_default=True)
@click.option(
    "--vs",
    "vs_root",
    type=click.Path(file_okay=False, path_type=Path),
    help="Opponent config tree (default: the shipped baseline).",
)
@click.option("--vs-formation", help="The opponent's formation (default: its team's).")
@click.option("--jobs", type=click.IntRange(1, 64), default=1, show_default=True)
@click.option("--seed", type=int, default=0, show_default=True)
@click.option(
    "--minutes",
    type=FiniteRange(min=0, min_open=True),
    help="Length of each half (default: the sim config's).",
)
@click.option(
    "--picture",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write a PNG of where the ball was over the batch.",
)
@click.option(
    "--format", "fmt", type=click.Choice(["table", "json"]), default="table", show_default=True
)
@click.option("--static", is_flag=True, help="Draw the role targets instead of playing games.")
@click.option(
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    help="With --static: the PNG to write.",
)
@perception_options
@click.option("--detectors", "det_a", help="Our detector (vision; default: the team's).")
@click.option(
    "--vs-detectors",
    "det_them",
    help="The opponent's detector, from our tree (vision; default: its own), as in "
    "`simulate game`.",
)
@click.option(
    "--compare-detectors",
    "det_b",
    help="A second detector for us: the batch is played again with it on the same "
    "seeds, and the two are compared.",
)
@click.pass_context
def simulate_formation(
    ctx,
    name,
    games,
    vs_root,
    vs_formation,
    jobs,
    seed,
    minutes,
    picture,
    fmt,
    static,
    out,
    perception,
    venue,
    det_a,
    det_them,
    det_b,
) -> None:
    """Play formation NAME in a batch of games against an opponent (sides swapped every other
    game), or, with --static, draw its role targets for a grid of ball positions."""
    config = load_config(ctx)
    name = check_formation(config, name)
    if out is not None and not static:
        raise click.UsageError("--out goes with --static; a batch's picture is --picture FILE.png")
    if static:
        if out is None:
            raise click.UsageError("--static needs --out FILE.png")
        import io

        from engine.pictures.formation import formation_sheet

        buf = io.BytesIO()
        formation_sheet(config, name).save(buf, format="PNG")
        write_out(out, buf.getvalue())
        return
    from engine.sim.batch import play_batch, summarize

    them = load_other(vs_root)
    if vs_formation is not None:
        check_formation(them, vs_formation)
    check_venue(config, venue, perception)
    if (det_a or det_b or det_them) and perception != "vision":
        raise click.UsageError(
            "--detectors, --vs-detectors and --compare-detectors need --perception vision"
        )
    them_det = detector_of(config, det_them, "--vs-detectors")
    first = (det_a or config.team.detector or "team") if perception == "vision" else name
    variants = [(first, detector_of(config, det_a, "--detectors"))]
    if det_b is not None:
        variants.append((det_b, detector_of(config, det_b, "--compare-detectors")))
    summaries = []
    for label, det in variants:
        with progress(games, plural(games, "game") + (f" ({label})" if det_b else "")) as bar:
            try:
                records = play_batch(
                    config,
                    them,
                    games,
                    seed,
                    jobs,
                    minutes,
                    name,
                    vs_formation,
                    on_game=lambda r: bar.update(1),
                    perception=perception,
                    venue=venue,
                    us_detector=det,
                    them_detector=them_det,
                )
            except KeyError as exc:
                fail(str(exc).strip("'\""))
        summaries.append((label, summarize(records), records))
    s0 = summaries[0][1]
    if picture:
        import numpy as np

        from engine.sim.replay import heat_map_png

        heat = np.sum([r.heat for r in summaries[0][2]], axis=0)
        title = (
            f"formation {name}, {plural(games, 'game')}: where the ball was, attacking to the "
            f"right; W {s0['wins']} D {s0['draws']} L {s0['losses']}"
        )
        write_out(picture, heat_map_png(heat, config.field, title))
    if fmt == "json":
        click.echo(
            json.dumps(
                {
                    **s0,
                    "results": [
                        {
                            "index": r.index,
                            "seed": r.seed,
                            "us_home": r.us_home,
                            "us": r.us,
                            "them": r.them,
                        }
                        for r in summaries[0][2]
                    ],
                    "compared": {label: sm for label, sm, _ in summaries[1:]},
                },
                indent=2,
            )
        )
        return
    click.echo(
        f"formation {name} of {config.root} vs {them.team.name} ({them.root}): "
        f"{plural(games, 'game')}, "
        f"seed {seed}, perception {perception}"
    )
    head = "".join(f"{label[:18]:>20}" for label, _, _ in summaries)
    click.echo(f"{'':<36}{head}")
    click.echo(
        f"{'wins / draws / losses':<36}" + "".join(f"{wdl(sm):>20}" for _, sm, _ in summaries)
    )
    from engine.sim.batch import share_interval

    click.echo("per game: mean +- 95% CI (shares: mean (95% interval))")
    for metric in s0["metrics"]:
        cells = []
        for _, sm, _ in summaries:
            v = sm["metrics"][metric]
            if v["n"] == 0:
                cells.append(f"{'-':>20}")
                continue
            if metric in ("possession", "ball found when in view"):
                lo, hi = share_interval(v["mean"], v["ci95"])
                text = f"{v['mean']:.0%} ({lo:.0%}-{hi:.0%})"
            else:
                text = f"{v['mean']:.2f} +- {v['ci95']:.2f}"
            cells.append(f"{text:>20}")
        click.echo(f"{metric:<36}{''.join(cells)}")


@cli.command()
@click.argument(
    "log_file", metavar="FILE.jsonl", type=click.Path(exists=True, dir_okay=False, path_type=Path)
)
@click.option(
    "--gif",
    "gif_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the game from above as an animated GIF.",
)
@click.option(
    "--every",
    type=FiniteRange(min=0.5),
    default=2.0,
    show_default=True,
    help="GIF: seconds of game time between frames.",
)
@click.option(
    "--camera",
    "robot",
    metavar="TEAM:N",
    help="Write robot N's camera frames (home:3, away:1) with its candidates boxed; "
    "needs a log of --perception vision.",
)
@click.option(
    "--out",
    "out_dir",
    type=click.Path(file_okay=False, path_type=Path),
    help="Folder for the --camera frames.",
)
@click.option("--max-frames", type=click.IntRange(min=1), default=200, show_default=True)
@click.option(
    "--scale",
    type=FiniteRange(4, 200),
    default=24,
    show_default=True,
    help="GIF size: pixels a metre of field, border included.",
)
@click.pass_context
def replay(
    ctx,
    log_file: Path,
    gif_file: Path | None,
    every: float,
    robot: str | None,
    out_dir: Path | None,
    max_frames: int,
    scale: float,
) -> None:
    """Draw a logged game again: from above (--gif), or through one robot's camera (--camera)."""
    from engine.sim.replay import camera_frames, game_gif, read_log

    if gif_file is None and robot is None:
        raise click.UsageError("give --gif OUT.gif and/or --camera TEAM:N --out DIR")
    if robot is not None and out_dir is None:
        raise click.UsageError("--camera needs --out DIR")
    try:
        events = read_log(log_file)
        config = load_config(ctx)
        if gif_file is not None:
            length, width = events[0].get("field", [9.0, 6.0])
            span = max((e["t"] for e in events if e.get("type") == "state"), default=0.0)
            with progress(span / every + 1, "GIF frames") as bar:
                gif = game_gif(
                    events,
                    config.field.model_copy(update={"length": length, "width": width}),
                    every,
                    scale,
                    on_frame=lambda: bar.update(1),
                )
            write_out(gif_file, gif)
        if robot is not None:
            team, _, num = robot.partition(":")
            if team not in ("home", "away") or not num.isdigit():
                raise click.BadParameter("use TEAM:N, e.g. home:3", param_hint="--camera")
            from engine.files import write_atomic

            assert out_dir is not None  # checked with the options above
            looks = sum(
                1
                for e in events
                if e.get("type") == "look" and e.get("team") == team and e.get("robot") == int(num)
            )
            n = 0
            with progress(min(looks, max_frames), "camera frames") as bar:
                for t, png in camera_frames(events, config, team, int(num), limit=max_frames):
                    write_atomic(out_dir / f"{team}{num}_{t:08.2f}.png", png)
                    n += 1
                    bar.update(1)
            click.echo(f"wrote {plural(n, 'camera frame')} of {team}:{num} to {out_dir}")
            if looks > n:
                click.echo(
                    f"stopped at --max-frames {max_frames} of {looks} looks; raise --max-frames "
                    "for the rest"
                )
    except (ValueError, OSError, UnicodeDecodeError) as exc:
        fail(str(exc))
