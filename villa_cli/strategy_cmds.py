"""`villa decide` and `villa simulate formation --static`."""

from __future__ import annotations

import json
import math
from pathlib import Path

import click

from villa_cli.main import SEED, choose, cli, complete_formation, fail_invalid, load_config


def load_world_or_exit(path: Path, config):
    from engine.config import ConfigInvalid
    from engine.strategy.io import load_world

    try:
        return load_world(path, config)
    except ConfigInvalid as exc:
        fail_invalid(exc, f"in the world file {path}")


def check_formation(config, name: str | None) -> str:
    return choose(name or config.team.formation, config.formations, "formation", "formation")


@cli.command()
@click.argument("world_file", metavar="WORLD.yaml", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--formation", shell_complete=complete_formation, help="Formation to use (default: the team's)."
)
@click.option(
    "--format", "fmt", type=click.Choice(["table", "json"]), default="table", show_default=True
)
@click.option(
    "--seed",
    type=SEED,
    default=0,
    show_default=True,
    help="Seed of the set plays' random preference.",
)
@click.pass_context
def decide(
    ctx: click.Context, world_file: Path, formation: str | None, fmt: str, seed: int
) -> None:
    """One team decision for a world snapshot: roles, targets, the kick, the bids, and why."""
    from engine.strategy import decide as team_decide
    from engine.strategy.world import DECISION_ADAPTER

    config = load_config(ctx)
    name = check_formation(config, formation)
    world = load_world_or_exit(world_file, config)
    d = team_decide(config, world, None, seed, name)
    if fmt == "json":
        click.echo(json.dumps(DECISION_ADAPTER.dump_python(d, mode="json"), indent=2))
        return
    click.echo(
        f"formation {name}   area {d.area}   kick strategy {d.kick_strategy}   rules "
        f"{', '.join(d.rules) or '-'}   set play {d.set_play or '-'}"
    )
    click.echo(
        "bids (m, lower wins): "
        + "  ".join(
            f"{n}: {b:.2f}{' *' if n == d.chaser else ''}" for n, b in sorted(d.bids.items())
        )
    )
    click.echo(f"{'robot':<6}{'role':<19}{'x':>7}{'y':>7}{'theta':>8}  kick")
    for r in d.robots:
        k = r.kick
        kick = (
            f"{k.kick} towards {math.degrees(k.heading):.0f} deg, lands "
            f"({k.landing[0]:.2f}, {k.landing[1]:.2f}){' GOAL' if k.goal else ''}"
            f"{' (blocked)' if k.blocked else ''}{' (default)' if k.fallback == 'default' else ''}"
            if k
            else ""
        )
        click.echo(
            f"{r.number:<6}{r.role:<19}{r.target[0]:>7.2f}{r.target[1]:>7.2f}"
            f"{math.degrees(r.target[2]):>7.0f}°  {kick}"
        )
    if d.pass_intention:
        p = d.pass_intention
        click.echo(f"pass: {p.passer} -> {p.receiver} at ({p.target[0]:.2f}, {p.target[1]:.2f})")
    if d.set_play_scores:
        click.echo(
            "set play scores: " + ", ".join(f"{n} {s:.3f}" for n, s in d.set_play_scores.items())
        )
    for note in d.notes:
        click.echo(f"  why: {note}")
