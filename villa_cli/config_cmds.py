"""`villa validate`, `villa schema`, `villa summary`."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import click

from villa_cli.main import (
    cli,
    complete_profile,
    fail,
    fail_invalid,
    load_config,
    plural,
    profile_of,
    root_of,
)


@cli.command()
@click.argument("paths", nargs=-1, type=click.Path(path_type=Path))
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["text", "json"]),
    default="text",
    show_default=True,
    help="Output format.",
)
@click.option(
    "--family",
    type=click.Choice(
        [
            "detectors",
            "formations",
            "set_plays",
            "kicks",
            "sim",
            "venues",
            "field",
            "team",
            "scene",
            "world",
            "sweep",
            "tune",
        ]
    ),
    help="Family of files outside a config tree, or a kind of document (scene, world, sweep, "
    "tune; guessed from scenes/ and names like world_*.yaml).",
)
@click.pass_context
def validate(ctx: click.Context, paths: tuple[Path, ...], fmt: str, family: str | None) -> None:
    """Check config files (default: the whole tree). Exit 0 valid, 1 invalid, 2 usage error."""
    from engine.config import check_paths, check_tree, default_root
    from engine.config.profiles import BASE, profile_names, resolve

    root = root_of(ctx)
    errors = check_paths(paths, root=root, family=family) if paths else check_tree(root)[1]
    chosen = ctx.find_root().params.get("profile")
    if not paths and not errors:  # the whole tree: every profile, resolved, must be valid too
        names = set(profile_names(root or default_root()))
        if chosen is not None and chosen != BASE:
            names.add(chosen)  # a profile asked for by name must exist
        for name in sorted(names):
            errors = sorted(set(errors) | set(resolve(root or default_root(), name)[1]))
    checked = [str(p) for p in paths] or [str(root) if root else "the shipped config"]
    if not paths and chosen is not None and chosen != BASE:
        checked[0] += f" with profile {chosen}"
    if fmt == "json":
        click.echo(
            json.dumps(
                {"valid": not errors, "checked": checked, "errors": [e.as_dict() for e in errors]},
                indent=2,
            )
        )
    else:
        for e in errors:
            click.echo(str(e))
        if errors:
            click.echo(f"{len(errors)} problem(s) found", err=True)
        else:
            click.echo(f"valid: {', '.join(checked)}")
    sys.exit(1 if errors else 0)


@cli.command()
@click.option(
    "--out",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Folder for the <family>.schema.json files.",
)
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
@click.option(
    "--format", "fmt", type=click.Choice(["text", "json"]), default="text", show_default=True
)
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
    click.echo(
        f"field {f['length_m']} x {f['width_m']} m, ball {f['ball_diameter_m'] * 1000:.0f} mm"
    )
    fm = s["formation"]
    click.echo(
        f"formation {fm['name']} (formations: {', '.join(s['formations'])}): roles "
        f"{', '.join(fm['roles'])}"
    )
    for a in fm["areas"]:
        click.echo(f"  area {a['name']:<12} {' > '.join(a['roles'])}")
    click.echo(
        f"  rules: {', '.join(fm['rules']) or '-'}; kick strategy {fm['kick_strategy']}; "
        f"set plays: {', '.join(fm['set_plays']) or '-'}"
    )
    click.echo("kicks:")
    for n, k in s["kicks"].items():
        click.echo(
            f"  {n:<24} {k['distance_m']:5.2f} m  {k['time_s']:4.2f} s"
            f"{'  slow' if k['slow'] else ''}"
        )
    for n, kicks in s["kick_strategies"].items():
        click.echo(f"kick strategy {n}: {', '.join(kicks)}")
    click.echo("set plays: " + ", ".join(f"{n} ({t})" for n, t in s["set_plays"].items()))
    for n, objs in s["detectors"].items():
        mark = " (active)" if n == s["detector"] else ""
        click.echo(
            f"detector {n}{mark}: " + ", ".join(f"{o} {c} features" for o, c in objs.items())
        )


@cli.group("config")
def config_group() -> None:
    """Profiles: show, explain, diff, switch, roll back, bundle (tournament-time swaps)."""


def _root(ctx: click.Context) -> Path:
    from engine.config import default_root

    return root_of(ctx) or default_root()


def _profile_arg(name: str | None) -> str | None:
    from engine.config.profiles import BASE

    return None if name in (None, BASE) else name


@config_group.command("list")
@click.pass_context
def config_list(ctx: click.Context) -> None:
    """List the profiles and show which is active."""
    from engine.config import ConfigInvalid
    from engine.config.profiles import profile_names, read_state

    root = _root(ctx)
    try:
        st = read_state(root)
    except ConfigInvalid as exc:
        fail_invalid(exc, "in the profile state")
    click.echo(f"{'*' if st.active is None else ' '} base")
    for name in profile_names(root):
        click.echo(f"{'*' if st.active == name else ' '} {name}")
    if st.previous is not None or st.changed_at is not None:
        click.echo(f"previous: {st.previous or 'base'}")


@config_group.command("show")
@click.option(
    "--profile",
    "profile",
    shell_complete=complete_profile,
    help="Profile to resolve (default: --profile or the active one; 'base' for none).",
)
@click.option(
    "--explain",
    "key",
    help="Where a value comes from: FILE:dotted.key or dotted.key, "
    "e.g. kicks/default.yaml:profiles.long_straight.distance.",
)
@click.option(
    "--format", "fmt", type=click.Choice(["yaml", "json"]), default="yaml", show_default=True
)
@click.pass_context
def config_show(ctx: click.Context, profile: str | None, key: str | None, fmt: str) -> None:
    """Print the resolved config (every file, profile merged), or explain one value."""
    import yaml

    from engine.config import ConfigInvalid
    from engine.config.explain import explain, key_hint
    from engine.config.profiles import resolved_files

    root = _root(ctx)
    name = _profile_arg(profile) if profile is not None else profile_of(ctx)
    try:
        if key:
            found = explain(root, name, key)
            if not found:
                fail(f"no value at '{key}' in the resolved config; {key_hint(root, name, key)}")
            for f in found:
                click.echo(f"{f['file']}: {f['key']} = {json.dumps(f['value'])}")
                click.echo(f"  set by {f['set_by']}:{f['line']}")
                if f["overrides"] is not None:
                    o = f["overrides"]
                    click.echo(f"  over {o['file']}:{o['line']} = {json.dumps(o['value'])}")
            return
        files, _ = resolved_files(root, name)
    except ConfigInvalid as exc:
        fail_invalid(exc, "found")
    if fmt == "json":
        click.echo(json.dumps({"profile": name or "base", "files": files}, indent=2))
        return
    click.echo(f"# resolved config: {root}, profile {name or 'base'}")
    for rel, data in files.items():
        click.echo(f"--- # {rel}")
        click.echo(yaml.safe_dump(data, sort_keys=False).rstrip())


@config_group.command("diff")
@click.argument("a", shell_complete=complete_profile)
@click.argument("b", shell_complete=complete_profile)
@click.pass_context
def config_diff(ctx: click.Context, a: str, b: str) -> None:
    """What differs between two profiles ('base' is the tree without a profile)."""
    from engine.config import ConfigInvalid
    from engine.config.explain import diff

    try:
        rows = diff(_root(ctx), _profile_arg(a), _profile_arg(b))
    except ConfigInvalid as exc:
        fail_invalid(exc, "found")
    for rel, key, va, vb in rows:
        click.echo(f"{rel}: {key}: {json.dumps(va)} -> {json.dumps(vb)}")
    click.echo(f"{len(rows)} difference(s) between {a} and {b}", err=True)


@config_group.command("use")
@click.argument("profile", shell_complete=complete_profile)
@click.pass_context
def config_use(ctx: click.Context, profile: str) -> None:
    """Make PROFILE active (validated first; 'base' for none). Running `villa run` loops switch at
    their next tick."""
    from engine.config import ConfigInvalid
    from engine.config.profiles import use

    try:
        st = use(_root(ctx), profile)
    except ConfigInvalid as exc:
        fail_invalid(exc, "found; nothing was changed")
    click.echo(f"active profile: {st.active or 'base'} (previous: {st.previous or 'base'})")


@config_group.command("rollback")
@click.pass_context
def config_rollback(ctx: click.Context) -> None:
    """Switch back to the profile that was active before the last swap."""
    from engine.config import ConfigInvalid
    from engine.config.profiles import rollback

    try:
        st = rollback(_root(ctx))
    except ConfigInvalid as exc:
        fail_invalid(exc, "found; nothing was changed")
    click.echo(f"active profile: {st.active or 'base'} (previous: {st.previous or 'base'})")


@config_group.command("bundle")
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), required=True)
@click.option(
    "--profile", "profile", help="Profile to bundle (default: --profile or the active one)."
)
@click.pass_context
def config_bundle(ctx: click.Context, out: Path, profile: str | None) -> None:
    """Write the resolved config as one YAML file with a content hash, for copying to robots."""
    from engine.config import ConfigInvalid
    from engine.config.bundles import bundle_text
    from engine.files import write_atomic

    name = _profile_arg(profile) if profile is not None else profile_of(ctx)
    try:
        text = bundle_text(_root(ctx), name)
    except ConfigInvalid as exc:
        fail_invalid(exc, "found")
    write_atomic(out, text)
    click.echo(f"wrote {out} (profile {name or 'base'})")


@config_group.command("verify")
@click.argument("bundle", type=click.Path(dir_okay=False, path_type=Path))
def config_verify(bundle: Path) -> None:
    """Check a bundle: its content hash, and its config as a tree (exit 1 if either fails)."""
    import tempfile

    from engine.config import ConfigInvalid
    from engine.config.bundles import load_bundle, read_bundle

    try:
        doc, _ = read_bundle(bundle)
        with tempfile.TemporaryDirectory() as work:
            config = load_bundle(bundle, Path(work))
            files = len(doc["files"])
            hash_ = config.content_hash()
    except ConfigInvalid as exc:
        fail_invalid(exc, f"in the bundle {bundle}")
    click.echo(
        f"bundle {bundle}: profile {doc['profile']}, {files} files, sha256 {doc['sha256'][:16]} "
        f"matches; the config is valid (config hash {hash_})"
    )


@config_group.command("unbundle")
@click.argument("bundle", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--into",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Folder to unpack the tree into (new or empty, or with --force).",
)
@click.option("--force", is_flag=True, help="Unpack into a folder that already has files.")
def config_unbundle(bundle: Path, into: Path, force: bool) -> None:
    """Unpack a bundle (hash checked) into a config tree, with the team's comments."""
    import tempfile

    from engine.config import ConfigInvalid
    from engine.config.bundles import load_bundle, read_bundle

    if into.exists() and any(into.iterdir()) and not force:
        fail(
            f"{into} is not empty; give a new folder, or --force to write the bundle's files there"
        )
    try:
        doc, _ = read_bundle(bundle)
        with tempfile.TemporaryDirectory() as work:  # checked whole before a file is written
            load_bundle(bundle, Path(work))
        load_bundle(bundle, into)
    except ConfigInvalid as exc:
        fail_invalid(exc, f"in the bundle {bundle}; nothing was written")
    click.echo(
        f"unpacked {plural(len(doc['files']), 'file')} of profile {doc['profile']} into {into}; "
        f"`villa --root {into} validate` checks it"
    )
