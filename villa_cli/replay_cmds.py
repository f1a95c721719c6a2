"""`villa replay`: a logged game drawn again, from above or through one robot's camera."""

from __future__ import annotations

from pathlib import Path

import click

from villa_cli.main import FiniteRange, cli, fail, load_config, plural, write_out
from villa_cli.sim_cmds import progress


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
        notes: list[str] = []
        events = read_log(log_file, notes)
        for note in notes:
            click.echo(f"villa: warning: {note}", err=True)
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
