"""`villa detector new`: a detector file for a new robot and hall."""

from __future__ import annotations

import math
import re
import tempfile
from pathlib import Path
from typing import Any

import click

from villa_cli.main import FiniteRange, cli, fail, fail_invalid, load_config, root_of, write_out
from villa_cli.vision_cmds import pick_detector


@cli.group("detector")
def detector() -> None:
    """Detector files for a new robot and hall."""


def _fov(value: str | None) -> tuple[float, float] | None:
    if value is None:
        return None
    try:
        h, v = (float(x) for x in value.split(","))
        if not (0 < h < 180 and 0 < v < 180):
            raise ValueError
    except ValueError:
        raise click.BadParameter(f"'{value}' is not H,V in degrees, e.g. 60.97,47.64") from None
    return math.radians(h), math.radians(v)


@detector.command("new")
@click.argument("name")
@click.option(
    "--colors",
    "colors_file",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    required=True,
    help="A file with a `colors:` section, e.g. written by `villa calibrate-colors`.",
)
@click.option(
    "--from",
    "template",
    help="Detector (name or path) whose objects and feature statistics are used (default: the "
    "team's).",
)
@click.option(
    "--ball-diameter",
    type=FiniteRange(0.03, 0.3),
    help="Ball diameter, m (default: the template's, else the field's).",
)
@click.option(
    "--camera",
    type=click.Choice(["top", "bottom", "unknown"]),
    default="top",
    show_default=True,
    help="The camera the frames come from; unknown: frames need their poses in sidecars "
    "(--fov and --camera-height still apply to frames without one).",
)
@click.option("--fov", help="Field of view H,V in degrees (default: the template's).")
@click.option(
    "--camera-height",
    type=FiniteRange(0.05, 2.0),
    help="Standing camera height, m; without a pose the highest the camera is taken to stand "
    "(default: the template's).",
)
@click.option("--camera-pitch", type=FiniteRange(-90, 90), help="Camera pitch down, deg.")
@click.option(
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write here instead of detectors/NAME.yaml in the tree.",
)
@click.option(
    "--auto-gain",
    is_flag=True,
    help="Follow each frame's lighting by the carpet (`auto_gain: {reference: green}`). Off by "
    "default: it assumes a carpet of one brightness, which a camera that darkens towards its "
    "corners defeats; compare the scores with and without it.",
)
@click.option("--force", is_flag=True, help="Replace an existing file.")
@click.pass_context
def new(
    ctx,
    name: str,
    colors_file: Path,
    template: str | None,
    ball_diameter: float | None,
    camera: str,
    fov: str | None,
    camera_height: float | None,
    camera_pitch: float | None,
    out: Path | None,
    auto_gain: bool,
    force: bool,
) -> None:
    """Write a detector file NAME from a colours file, the ball's size, the camera and the
    statistics of an existing detector, then validate it."""
    import yaml
    from pydantic import ValidationError

    from engine.config import default_root
    from engine.config.detectors import DetectorConfig
    from engine.vision.builder import describe_camera, new_detector

    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", name):
        raise click.BadParameter("use letters, digits, '_', '-' and '.'", param_hint="NAME")
    config = load_config(ctx)
    _, tmpl = pick_detector(config, template)
    colors, lens = _read_colors(colors_file)
    cam: dict[str, Any] = {"fov": _fov(fov), "height": camera_height, "known": camera != "unknown"}
    if camera != "unknown":
        cam.update(name=camera, pitch=None if camera_pitch is None else math.radians(camera_pitch))
    diameter = ball_diameter if ball_diameter is not None else tmpl.ball_diameter
    if auto_gain and "green" not in colors:
        fail(f"{colors_file}: --auto-gain follows the carpet class 'green', which it lacks")
    data = new_detector(colors, tmpl, diameter, cam, auto_gain, lens)
    try:
        det = DetectorConfig.model_validate(data)
    except ValidationError as exc:
        e = exc.errors(include_url=False)[0]
        fail(f"{colors_file}: {'.'.join(map(str, e['loc']))}: {e['msg']}")
    missing = [o for o in ("ball", "robot", "penalty_cross") if getattr(tmpl, o) and o not in data]
    target = out or (root_of(ctx) or default_root()) / "detectors" / f"{name}.yaml"
    if target.exists() and not force:
        fail(f"{target} exists; pass --force to replace it")
    head = (
        f"# Written by `villa detector new {name}`: colours from {colors_file}, statistics "
        f"from the template detector; {describe_camera(cam)}; velocity measured 0.1-0.5 s "
        "apart (the default gate: set ball.velocity for your logs' timing).\n"
    )
    text = head + yaml.safe_dump(data, sort_keys=False)
    _write_validated(target, text)
    for o in missing:
        click.echo(f"left out {o}: its colour class is not in {colors_file}")
    if camera == "unknown" and "ball" in data:
        hint = "" if camera_height is not None else "; give --camera-height for a taller robot"
        click.echo(
            f"note: frames without a pose are taken from a camera at most "
            f"{det.camera.height:.3f} m above the ground, which bounds how far a ball at an image "
            f"row can be (width_distance_excess){hint}"
        )
    if auto_gain:
        _note_grey_carpet(colors_file, det.colors["green"])
    click.echo(f"valid: {target}")


def _read_colors(colors_file: Path) -> tuple[dict, Any]:
    """The colours file's `colors:` and `lens_shading:` sections (the colours were fitted to
    frames flattened by it), through the loader every config file goes through (size, alias
    and file-kind limits), or a one-line failure."""
    from engine.config.yaml_loader import YamlProblem, load_document

    try:
        data = load_document(colors_file).data
    except YamlProblem as exc:
        fail(str(exc.error))
    colors = data.get("colors") if isinstance(data, dict) else None
    if not isinstance(colors, dict) or not colors:
        fail(f"{colors_file}: no colors: section; write one with `villa calibrate-colors`")
    return colors, data.get("lens_shading")


def _write_validated(target: Path, text: str) -> None:
    """Write the detector file atomically once a draft of it loads as the tree loads its own."""
    from engine.config import ConfigInvalid
    from engine.config.references import load_detector_file

    with tempfile.TemporaryDirectory() as tmp:
        draft = Path(tmp) / target.name
        draft.write_text(text, encoding="utf-8")
        try:
            load_detector_file(draft)
        except ConfigInvalid as exc:
            fail_invalid(exc, f"in the detector written for {target}; nothing was written")
    write_out(target, text)


def _note_grey_carpet(colors_file: Path, green) -> None:
    """A note when the carpet class is too near grey for its chroma to tell a lighting gain."""
    from engine.vision.colors import CHROMATIC_OFFSET, gain_reference

    _, why = gain_reference(green)
    if why is None:
        return
    click.echo(
        f"note: the carpet class 'green' of {colors_file} {why} (a lighting gain needs "
        f"{CHROMATIC_OFFSET:g} or more): auto_gain keeps the gain at 1.0 in every frame, so "
        "this detector scores as one without it"
    )
