"""The `villa` command. Only click and the standard library are imported at start-up; the engine
is imported inside each command so that `villa --help` stays fast."""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import click


class VillaGroup(click.Group):
    """Turns any unexpected exception into one line on stderr (no traceback) and exit code 3."""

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
        except Exception as exc:  # noqa: BLE001 - the CLI's last line of defence
            if os.environ.get("VILLA_DEBUG"):
                raise
            click.echo(f"villa: internal error: {type(exc).__name__}: {exc} "
                       "(set VILLA_DEBUG=1 to see the traceback, and please report it)", err=True)
            sys.exit(3)


def root_of(ctx: click.Context) -> Path | None:
    return ctx.find_root().params.get("root")


def load_config(ctx: click.Context):
    """Load the config tree or exit 1 with every problem listed."""
    from engine.config import ConfigInvalid, load_tree
    try:
        return load_tree(root_of(ctx))
    except ConfigInvalid as exc:
        for e in exc.errors:
            click.echo(str(e), err=True)
        click.echo(f"villa: {len(exc.errors)} problem(s) in the config; fix them and run "
                   "`villa validate`", err=True)
        sys.exit(1)


@click.group(cls=VillaGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--root", type=click.Path(file_okay=False, path_type=Path), envvar="VILLA_CONFIG_ROOT",
              help="Config tree to use (default: the shipped one; env VILLA_CONFIG_ROOT).")
@click.version_option("0.1.0", prog_name="villa")
def cli(root: Path | None) -> None:
    """villa: a configuration-driven strategy engine for RoboCup SPL teams."""


@cli.command()
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default="text",
              show_default=True, help="Output format.")
@click.option("--family", type=click.Choice(["detectors", "formations", "set_plays", "kicks",
                                             "field", "team"]),
              help="Family of files outside a config tree.")
@click.pass_context
def validate(ctx: click.Context, paths: tuple[Path, ...], fmt: str, family: str | None) -> None:
    """Check config files (default: the whole tree). Exit 0 valid, 1 invalid, 2 usage error."""
    from engine.config import check_paths, check_tree
    root = root_of(ctx)
    errors = check_paths(paths, root=root, family=family) if paths else check_tree(root)[1]
    checked = [str(p) for p in paths] or [str(root) if root else "the shipped config"]
    if fmt == "json":
        click.echo(json.dumps({"valid": not errors, "checked": checked,
                               "errors": [e.as_dict() for e in errors]}, indent=2))
    else:
        for e in errors:
            click.echo(str(e))
        if errors:
            click.echo(f"{len(errors)} problem(s) found", err=True)
        else:
            click.echo(f"valid: {', '.join(checked)}")
    sys.exit(1 if errors else 0)


@cli.command()
@click.option("--out", type=click.Path(file_okay=False, path_type=Path), required=True,
              help="Folder for the <family>.schema.json files.")
def schema(out: Path) -> None:
    """Write a JSON Schema per config family (for editors and the YAML language server)."""
    from engine.config.schema import schema_texts
    from engine.files import write_atomic
    if out.exists() and not out.is_dir():
        raise click.UsageError(f"{out} exists and is not a folder")
    for name, text in schema_texts().items():
        write_atomic(out / name, text)
        click.echo(f"wrote {out / name}")


@cli.command()
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default="text",
              show_default=True)
@click.pass_context
def summary(ctx: click.Context, fmt: str) -> None:
    """Show what the config tree configures: field, formation, kicks, set plays, detectors."""
    from engine.config.summary import summarize
    s = summarize(load_config(ctx))
    if fmt == "json":
        click.echo(json.dumps(s, indent=2))
        return
    f = s["field"]
    click.echo(f"team {s['team']}  (config {s['root']})")
    click.echo(f"field {f['length_m']} x {f['width_m']} m, ball {f['ball_diameter_m'] * 1000:.0f} mm")
    fm = s["formation"]
    click.echo(f"formation {fm['name']} (of {', '.join(s['formations'])}): "
               f"roles {', '.join(fm['roles'])}")
    for a in fm["areas"]:
        click.echo(f"  area {a['name']:<12} {' > '.join(a['roles'])}")
    click.echo(f"  rules: {', '.join(fm['rules']) or '-'}; kick strategy {fm['kick_strategy']}; "
               f"set plays: {', '.join(fm['set_plays']) or '-'}")
    click.echo("kicks:")
    for n, k in s["kicks"].items():
        click.echo(f"  {n:<24} {k['distance_m']:5.2f} m  {k['time_s']:4.2f} s"
                   f"{'  slow' if k['slow'] else ''}")
    for n, kicks in s["kick_strategies"].items():
        click.echo(f"kick strategy {n}: {', '.join(kicks)}")
    click.echo("set plays: " + ", ".join(f"{n} ({t})" for n, t in s["set_plays"].items()))
    for n, objs in s["detectors"].items():
        mark = " (active)" if n == s["detector"] else ""
        click.echo(f"detector {n}{mark}: " + ", ".join(f"{o} {c} features" for o, c in objs.items()))


def main() -> None:  # pragma: no cover
    cli()


def read_json_object(path: Path, what: str) -> dict:
    """A JSON file holding one object of name -> number, or exit 1 with a one-line error."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        fail(f"{path}: cannot read the {what} file ({exc.__class__.__name__}); check the path")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        fail(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}")
    if not isinstance(data, dict):
        fail(f"{path}: expected a JSON object of {what} names to numbers, "
             f"e.g. {{\"HeadYaw\": 0.1}}")
    return data


def fail(message: str, code: int = 1) -> None:
    click.echo(f"villa: {message}", err=True)
    sys.exit(code)


@cli.command()
@click.option("--joints", "joints_file", type=click.Path(dir_okay=False, path_type=Path),
              required=True, help="JSON object of joint angles in radians; missing joints are 0.")
@click.option("--fsr", "fsr_file", type=click.Path(dir_okay=False, path_type=Path),
              help="JSON object of the eight FSR readings in newtons.")
@click.option("--format", "fmt", type=click.Choice(["table", "json"]), default="table",
              show_default=True)
@click.option("--frame", type=click.Choice(["base", "torso"]), default="base", show_default=True,
              help="Express the parts in the virtual base or the torso frame.")
@click.option("--tie", type=click.Choice(["left", "right"]), default="right", show_default=True,
              help="Stance foot when both feet read the same pressure.")
def kinematics(joints_file: Path, fsr_file: Path | None, fmt: str, frame: str, tie: str) -> None:
    """Nao forward kinematics: every body part, the stance foot and both cameras."""
    from engine.kinematics import body_report
    joints = read_json_object(joints_file, "joint")
    fsr = read_json_object(fsr_file, "FSR") if fsr_file else None
    try:
        report, warnings = body_report(joints, fsr, frame, tie)
    except ValueError as exc:
        fail(f"{fsr_file if fsr_file and 'FSR' in str(exc) else joints_file}: {exc}")
    for w in warnings:
        click.echo(f"villa: warning: {joints_file}: {w}", err=True)
    if fmt == "json":
        click.echo(json.dumps(report, indent=2))
        return
    click.echo(f"stance foot: {report['stance_foot']}    frame: "
               f"{'virtual base' if frame == 'base' else 'torso'}    (metres, radians)")
    click.echo(f"{'part':<16}{'x':>10}{'y':>10}{'z':>10}{'roll':>10}{'pitch':>10}{'yaw':>10}")
    rows = list(report["parts"].items()) + [("VirtualBase*", report["virtual_base_in_torso"]),
                                            ("BaseFootprint", report["base_footprint"])]
    for name, e in rows:
        (x, y, z), (r, p, yw) = e["position"], e["rpy"]
        click.echo(f"{name:<16}{x:>10.5f}{y:>10.5f}{z:>10.5f}{r:>10.4f}{p:>10.4f}{yw:>10.4f}")
    click.echo("* VirtualBase is given in the torso frame.")
