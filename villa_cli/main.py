"""The `villa` command. Only click and the standard library are imported at start-up; the engine
is imported inside each command so that `villa --help` stays fast."""

from __future__ import annotations

import json
import math
import os
import sys
import warnings
from pathlib import Path
from typing import NoReturn

import click

from engine.files import WriteError  # standard library only: keeps start-up light

GLOBAL_OPTIONS = ("--root", "--profile")


def hoist_global_options(args: list[str], commands) -> list[str]:
    """`villa validate --root DIR` as `villa --root DIR validate`: the global options may follow
    the command too (users type them there), except where the command has an option of that
    name itself (`config show --profile P`)."""
    at = next((i for i, a in enumerate(args) if a in commands), None)
    if at is None:
        return args
    own = {"config": ("--profile",)}.get(args[at], ())
    head, tail, moved = list(args[:at]), [], []
    rest = args[at:]
    i = 0
    while i < len(rest):
        a = rest[i]
        name = a.split("=", 1)[0]
        if name in GLOBAL_OPTIONS and name not in own and "--" not in rest[:i]:
            if "=" in a:
                moved.append(a)
                i += 1
                continue
            if i + 1 < len(rest):
                moved += [a, rest[i + 1]]
                i += 2
                continue
        tail.append(a)
        i += 1
    return head + moved + tail


class VillaGroup(click.Group):
    """Turns any unexpected exception into one line on stderr (no traceback) and exit code 3;
    accepts the global options after the command as well as before it."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if ctx.parent is None:
            args = hoist_global_options(args, self.commands)
        return super().parse_args(ctx, args)

    def invoke(self, ctx: click.Context):
        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.ClickException, click.Abort, SystemExit):
            raise
        except KeyboardInterrupt:
            click.echo("villa: interrupted", err=True)
            sys.exit(130)
        except BrokenPipeError:  # output piped into `head` and the like: stop quietly
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
            sys.exit(141)
        except WriteError as exc:  # a full disk, a parent that is a file: one line, exit 1
            click.echo(f"villa: {exc}", err=True)
            sys.exit(1)
        except Exception as exc:  # noqa: BLE001 - the CLI's last line of defence
            if os.environ.get("VILLA_DEBUG"):
                raise
            click.echo(
                f"villa: internal error: {type(exc).__name__}: {exc} "
                "(set VILLA_DEBUG=1 to see the traceback, and please report it)",
                err=True,
            )
            sys.exit(3)


def plural(count: int, noun: str) -> str:
    """'1 game', '2 games', '1 miss', '3 misses'."""
    if count == 1:
        return f"{count} {noun}"
    return f"{count} {noun}es" if noun.endswith(("s", "sh", "ch", "x")) else f"{count} {noun}s"


def root_of(ctx: click.Context) -> Path | None:
    return ctx.find_root().params.get("root")


def profile_of(ctx: click.Context) -> str | None:
    """The profile to use: --profile / VILLA_PROFILE, else the tree's active profile."""
    from engine.config import ConfigInvalid, default_root
    from engine.config.profiles import BASE, active_profile

    chosen = ctx.find_root().params.get("profile")
    if chosen is None:
        try:
            return active_profile(root_of(ctx) or default_root())
        except ConfigInvalid as exc:
            fail_invalid(exc, "in the profile state")
    return None if chosen == BASE else chosen


def write_out(path: Path, data: bytes | str) -> None:
    """Write a result file atomically and say so."""
    from engine.files import write_atomic
    from engine.pictures.encode import UnsupportedPicture, encoded_for

    try:
        data = encoded_for(path, data)
    except UnsupportedPicture as exc:
        fail(str(exc))
    write_atomic(path, data)
    click.echo(f"wrote {path}")


def fail_invalid(exc, what: str) -> NoReturn:
    """Every problem of a ConfigInvalid on its own line, then one summary line; exit 1."""
    for e in exc.errors:
        click.echo(str(e), err=True)
    fail(f"{len(exc.errors)} problem(s) {what}")


def choose(name: str, table, kind: str, hint: str) -> str:
    """`name` if `table` has it, else a usage error naming the known ones (exit 2)."""
    if name not in table:
        from engine.config.errors import did_you_mean

        raise click.BadParameter(
            f"unknown {kind} '{name}'; {did_you_mean(name, table)}", param_hint=hint
        )
    return name


def _complete_root(ctx: click.Context) -> Path:
    from engine.config import default_root

    return root_of(ctx) or default_root()


def complete_profile(ctx: click.Context, param, incomplete: str):
    """Shell completion: the tree's profile names and 'base'."""
    from engine.config.profiles import BASE, profile_names

    try:
        names = [BASE, *profile_names(_complete_root(ctx))]
    except Exception:  # completion must never print a traceback into the shell
        return []
    return [n for n in names if n.startswith(incomplete)]


def complete_formation(ctx: click.Context, param, incomplete: str):
    """Shell completion: the tree's formation names (its formations/*.yaml)."""
    folder = _complete_root(ctx) / "formations"
    try:
        names = sorted(p.stem for p in folder.glob("*.yaml"))
    except OSError:
        return []
    return [n for n in names if n.startswith(incomplete)]


def load_config(ctx: click.Context):
    """Load the config tree (with its profile) or exit 1 with every problem listed."""
    from engine.config import ConfigInvalid, default_root
    from engine.config.profiles import load

    profile = profile_of(ctx)
    try:
        return load(root_of(ctx) or default_root(), profile)
    except ConfigInvalid as exc:
        check = "villa validate" + (f" --profile {profile}" if profile else "")
        fail_invalid(
            exc,
            f"in the config{f' with profile {profile}' if profile else ''}; fix them and check "
            f"with `{check}`",
        )


@click.group(cls=VillaGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option(
    "--root",
    type=click.Path(file_okay=False, path_type=Path),
    envvar="VILLA_CONFIG_ROOT",
    help="Config tree to use (default: the shipped one; env VILLA_CONFIG_ROOT).",
)
@click.option(
    "--profile",
    envvar="VILLA_PROFILE",
    shell_complete=complete_profile,
    help="Profile to merge over the tree (default: the active one; 'base' for none; "
    "env VILLA_PROFILE).",
)
@click.version_option("0.1.0", prog_name="villa")
def cli(root: Path | None, profile: str | None) -> None:
    """villa: a configuration-driven strategy engine for RoboCup SPL teams."""


def read_json_object(path: Path, what: str) -> dict:
    """A JSON file holding one object of name -> number, or exit 1 with a one-line error."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        fail(f"{path}: cannot read the {what} file ({exc.__class__.__name__}); check the path")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        fail(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}")
    if not isinstance(data, dict):
        fail(f'{path}: expected a JSON object of {what} names to numbers, e.g. {{"HeadYaw": 0.1}}')
    return data


class Folder(click.Path):
    """An existing folder to read (click's Path lets a device such as /dev/null through)."""

    def __init__(self) -> None:
        super().__init__(exists=True, file_okay=False, path_type=Path)

    def convert(self, value, param, ctx):
        path = super().convert(value, param, ctx)
        if not os.path.isdir(path):
            self.fail(f"'{value}' is not a folder", param, ctx)
        return path


# seeds of numpy's and Python's generators: any non-negative integer
SEED = click.IntRange(min=0)


class FiniteRange(click.FloatRange):
    """A click float range that refuses nan and inf (click's own lets them through)."""

    name = "finite float range"

    def convert(self, value, param, ctx):
        rv = super().convert(value, param, ctx)
        if not math.isfinite(rv):
            self.fail(f"{value!r} is not a finite number.", param, ctx)
        return rv


def fail(message: str, code: int = 1) -> NoReturn:
    click.echo(f"villa: {message}", err=True)
    sys.exit(code)


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """Warnings as one line each, `villa: warning: ...`, never Python's two-line form."""
    click.echo(f"villa: warning: {message}", err=True)


warnings.showwarning = _show_warning


def main() -> None:  # pragma: no cover
    cli()


# the commands register themselves on `cli`
from villa_cli import (  # noqa: F401
    calibration_cmds,
    config_cmds,
    detector_cmds,
    kinematics_cmds,
    replay_cmds,
    run_cmds,
    scene_cmds,
    sim_cmds,
    strategy_cmds,
    sweep_cmds,
    vision_cmds,
)
