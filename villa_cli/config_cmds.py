"""`villa validate`, `villa schema`, `villa summary`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from villa_cli.main import cli, load_config, root_of


@cli.command()
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default="text",
              show_default=True, help="Output format.")
@click.option("--family", type=click.Choice(["detectors", "formations", "set_plays", "kicks",
                                             "sim", "field", "team"]),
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
