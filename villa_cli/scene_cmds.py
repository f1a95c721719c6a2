"""`villa render` and `villa experiment table1`."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from villa_cli.main import SEED, cli, fail, fail_invalid, load_config
from villa_cli.vision_cmds import parse_size, pick_detector


@cli.command("render")
@click.argument(
    "scene_file", metavar="SCENE.yaml", type=click.Path(exists=True, dir_okay=False, path_type=Path)
)
@click.option("--frames", type=click.IntRange(1, 100000), default=1, show_default=True)
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True)
@click.option("--seed", type=SEED, default=0, show_default=True)
@click.option("--size", help="Image size WxH (default: the scene's).")
@click.pass_context
def render_cmd(ctx, scene_file: Path, frames: int, out: Path, seed: int, size: str | None) -> None:
    """Render camera frames of a scene: PNGs, sidecars and labels.jsonl for score-detections
    and fit-detector."""
    from engine.config import ConfigInvalid
    from engine.scene.io import load_scene, write_sequence

    config = load_config(ctx)
    try:
        scene = load_scene(scene_file, config.field)
    except ConfigInvalid as exc:
        fail_invalid(exc, f"in the scene {scene_file}")
    with click.progressbar(
        length=frames, label="rendering", file=sys.stderr, hidden=not sys.stderr.isatty()
    ) as bar:
        labels = write_sequence(
            scene, config.field, frames, out, seed, parse_size(size), lambda i: bar.update(1)
        )
    click.echo(f"wrote {frames} frame(s) and {labels}")


@cli.group()
def experiment() -> None:
    """Reproduce the paper's evaluation."""


@experiment.command("table1")
@click.option("--frames", type=click.IntRange(2, 100000), default=500, show_default=True)
@click.option("--seed", type=SEED, default=0, show_default=True)
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("out/table1"),
    show_default=True,
    help="Folder for table1.csv and table1.png.",
)
@click.option("--detector", help="Detector config (default: the team's).")
@click.option("--size", help="Image size WxH (default 320x240).")
@click.pass_context
def table1(ctx, frames: int, seed: int, out: Path, detector: str | None, size: str | None) -> None:
    """The paper's Table 1: the Gaussian method against sequential checks on two balls."""
    from engine.files import write_atomic
    from engine.scene.table1 import (
        EXPERIMENTS,
        PAPER,
        calibrate_for_renders,
        csv_text,
        plot_png,
        run_experiment,
    )

    config = load_config(ctx)
    name, det = pick_detector(config, detector)
    if det.ball is None:
        fail(f"detector '{name}' has no ball section")
    wh = parse_size(size)
    det = calibrate_for_renders(det, config.field, seed)
    rows = []
    with click.progressbar(
        length=frames * len(EXPERIMENTS),
        label="table 1",
        file=sys.stderr,
        hidden=not sys.stderr.isatty(),
    ) as bar:
        for i, e in enumerate(EXPERIMENTS):
            rows.append(run_experiment(e, det, config.field, frames, seed + i, wh, bar.update))
    write_atomic(out / "table1.csv", csv_text(rows))
    assert det.ball is not None  # Table 1 is about the ball: its detector was checked above
    write_atomic(out / "table1.png", plot_png(rows, det.ball.threshold))
    click.echo(f"Table 1 ({frames} frames per experiment, detector {name}, seed {seed})")
    click.echo(
        f"{'experiment':<10} {'mu,sd (left)':>14} {'mu,sd (right)':>14} {'P_G':>8} "
        f"{'left sel.':>9} {'P_S':>6}   | paper: {'left':>9} {'right':>9} {'P_G':>7} "
        f"{'P_S':>5}"
    )
    for r in rows:
        ml, sl, mr, sr = r.stats
        p = PAPER[r.experiment]
        click.echo(
            f"{r.experiment:<10} {ml:>8.2f},{sl:.2f} {mr:>8.2f},{sr:.2f} {r.p_g:>8.4f} "
            f"{r.left_selected:>9.2f} {r.p_s:>6.2f}   |        {p[0]:.2f},{p[1]:.2f} "
            f"{p[2]:.2f},{p[3]:.2f} {p[4]:>7.4f} {p[5]:>5.2f}"
        )
    click.echo(f"wrote {out / 'table1.csv'} and {out / 'table1.png'}")
