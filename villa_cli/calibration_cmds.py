"""`villa calibrate-colors` and `villa fit-detector`: colour classes and feature statistics from
labelled frames of a team's own robot and hall."""

from __future__ import annotations

import re
from pathlib import Path

import click

from engine.files import write_atomic  # standard library only: keeps start-up light
from villa_cli.main import FiniteRange, Folder, cli, fail, load_config, plural, write_out
from villa_cli.vision_cmds import (
    MAX_PIXELS_OPTION,
    OBJECT_CHOICES,
    parse_size,
    pick_detector,
    read_truth,
)

CLASS_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*$")


def class_names(value: str) -> list[str]:
    """The comma-separated class names of mask values 1, 2, 3 ...: each a name a detector file
    can use, none twice, none left out (an empty entry would shift every later value)."""
    names = [c.strip() for c in value.split(",")]
    for i, name in enumerate(names, 1):
        if not CLASS_NAME.match(name):
            what = "has no name" if not name else f"is named '{name}'"
            raise click.BadParameter(
                f"mask value {i} {what}; give names of letters, digits and _, e.g. "
                "orange,green,white"
            )
    from engine.config.errors import repeated

    twice = repeated(names)
    if twice:
        raise click.BadParameter(f"'{twice[0]}' names two mask values; give each class once")
    return names


@cli.command("calibrate-colors")
@click.argument("images", type=Folder())
@click.argument("masks", type=Folder())
@click.option(
    "--classes",
    "names",
    default="orange,green,white",
    show_default=True,
    callback=lambda ctx, param, value: class_names(value),
    help="Colour class names for mask values 1, 2, 3 ... (0 is unlabelled).",
)
@click.option(
    "--cutouts",
    is_flag=True,
    help="MASKS holds cut-outs: MASKS/CLASS/NAME.png or MASKS/NAME_CLASS.png, whose pixels that "
    "are neither white nor transparent are that class.",
)
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), required=True)
@click.option(
    "--max-mahalanobis", type=FiniteRange(min=0, min_open=True), default=3.0, show_default=True
)
@click.option(
    "--max-components",
    type=click.IntRange(1, 4),
    default=2,
    show_default=True,
    help="Gaussians a class may take where one does not cover its objects (lit and shaded).",
)
@click.option(
    "--edge",
    type=click.IntRange(min=0),
    default=None,
    help="At most this many px are left out at a labelled region's edge where its colour blends "
    "with what lies beyond it (default: 4 per 320 px of image width; 0 keeps every pixel, for "
    "exact masks such as rendered ones).",
)
@click.option(
    "--lens-shading",
    "lens",
    metavar="auto|off|SHARE",
    default="auto",
    show_default=True,
    callback=lambda ctx, param, value: lens_choice(value),
    help="Take the lens shading out of the frames before fitting and write it with the colours: "
    "auto (measured from the carpet masks, taken out when the corners keep under 90% of the "
    "centre's light), off, or the share of the centre's light the corners keep, e.g. 0.6.",
)
@MAX_PIXELS_OPTION
def calibrate_colors(
    images: Path,
    masks: Path,
    names: list[str],
    cutouts: bool,
    out: Path,
    max_mahalanobis: float,
    max_components: int,
    edge: int | None,
    lens: str | float,
    max_pixels: int,
) -> None:
    """Fit colour classes from images and masks of the same names (a mask pixel's value names
    its colour class) or cut-outs; each labelled region weighs the same. Writes a detector file
    holding the colours and reports how each class covers its objects."""
    import yaml

    from engine.vision.calibrate import edge_width, fit_colors
    from engine.vision.images import FrameError, image_files, load_pixels, no_images_hint

    if not image_files(images):
        fail(no_images_hint(images))
    frames = []
    for img in sorted(image_files(images)):
        try:
            frames.append((img, load_pixels(img, None, None, max_pixels)))
        except (FrameError, OSError, ValueError) as exc:
            click.echo(f"villa: warning: {exc}; skipped", err=True)
    pairs = (_cutout_pairs if cutouts else _index_pairs)(frames, masks, names, max_pixels)
    if not pairs:
        fail(f"no image in {images} has a mask in {masks}")
    corner = _lens(pairs, names, lens)
    if corner is not None:
        from engine.vision.lens import flatten

        pairs = [(flatten(yuv, corner), mask) for yuv, mask in pairs]
    colors, fits = fit_colors(pairs, names, max_mahalanobis, max_components, edge)
    _coverage_table(fits)
    most = [edge_width(m.shape[1], edge) for _, m in pairs]
    span = f"{min(most)}" if min(most) == max(most) else f"{min(most)}-{max(most)}"
    click.echo(
        "edge: every labelled pixel kept (--edge 0)"
        if edge == 0
        else "edge: px left out at an object's edge (median), where its colour blends with what "
        f"lies beyond it; at most {span} px (--edge)"
    )
    if not colors:
        fail("no colour class had enough labelled pixels")
    data: dict = {"colors": colors}
    if corner is not None:
        data["lens_shading"] = {"corner_light": round(corner, 3)}
    text = (
        "# Colour classes fitted by `villa calibrate-colors` from "
        f"{len(pairs)} image(s) in {images}\n" + yaml.safe_dump(data, sort_keys=False)
    )
    write_out(out, text)


def lens_choice(value: str) -> str | float:
    """--lens-shading: auto, off, or a share of the centre's light in the bounds of the
    detector file's `lens_shading.corner_light` (checked by its model)."""
    if value in ("auto", "off"):
        return value
    from pydantic import ValidationError

    from engine.config.detectors import LensShading

    try:
        return float(LensShading(corner_light=float(value)).corner_light)
    except (ValueError, ValidationError):
        raise click.BadParameter(
            f"'{value}' is none of auto, off or a share of the centre's light over 0.05 and at "
            "most 1 (e.g. 0.6)"
        ) from None


def _lens(pairs: list, names: list[str], lens: str | float) -> float | None:
    """The corner light to take out of the frames (None: none), after a line on how much
    light the image corners keep, measured from the carpet (`green`) masks, and a note when
    it is so little, and left in, that a corner ball may fall outside the classes."""
    from engine.vision.lens import DARK_CORNERS, LENS_IMPLAUSIBLE, corner_light, to_correct

    share = corner_light(pairs, names.index("green") + 1) if "green" in names else None
    corner = to_correct(share, lens)
    if share is not None:
        click.echo(
            f"lens shading: the image corners keep {share:.0%} of the centre's light (green)"
        )
    if corner is not None:
        click.echo(
            f"lens shading: taken out of the frames before fitting (corners at {corner:.0%}; "
            "written as lens_shading with the colours)"
        )
    elif lens == "auto" and share is not None and share < LENS_IMPLAUSIBLE:
        click.echo(
            f"villa: note: the image corners keep {share:.0%} of the centre's light by the "
            "carpet masks, darker than a lens makes them: more likely the carpet is lit "
            "unevenly; left in (give the share with --lens-shading S if it is the lens)",
            err=True,
        )
    elif share is not None and share < DARK_CORNERS:
        click.echo(
            f"villa: note: the image corners keep {share:.0%} of the centre's light: a ball in "
            "a corner is darker than the masked ones and may fall outside the colour classes; "
            "take the shading out (--lens-shading auto) or mask a frame with a ball in a corner",
            err=True,
        )
    return corner


def _coverage_table(fits) -> None:
    """Per class: objects, pixels, model, how much of its objects it covers, what it takes."""
    from engine.vision.calibrate import FEW_OBJECTS

    click.echo(
        f"{'class':<10}{'objects':>8}{'pixels':>10}  {'model':<14}{'covers':>7}{'worst':>7}"
        f"{'edge':>5}  takes of the other classes (and of the unlabelled pixels)"
    )
    for f in fits:
        if f.coverage is None:
            click.echo(f"{f.name:<10}{f.objects:>8}{f.pixels:>10}  too few pixels, left out")
            continue
        takes = ", ".join(f"{o} {v:.0%}" for o, v in f.takes.items()) or "-"
        click.echo(
            f"{f.name:<10}{f.objects:>8}{f.pixels:>10}  {f.model:<14}{f.coverage:>7.0%}"
            f"{f.worst:>7.0%}{'-' if f.edge is None else f.edge:>5}  {takes}"
        )
    for f in fits:
        if f.few:
            click.echo(
                f"villa: note: {f.name} is fitted from {plural(f.objects, 'object')}: how its "
                "colour varies from one object to the next (light, distance, blur) rests on so "
                "few that another's may fall outside the class; mask frames that hold "
                f"{FEW_OBJECTS} or more",
                err=True,
            )
        if f.only_near and f.across is not None:
            click.echo(
                f"villa: note: every {f.name} object in the masks is {f.across[0]} px across or "
                f"more ({f.across[0] / f.image_width:.0%} of the image width): a far one, smaller "
                "and blurred, may fall outside the class; mask a frame with a far one too",
                err=True,
            )


def _index_pairs(frames: list, masks: Path, names: list[str], max_pixels: int) -> list:
    """(yuv, index mask) of the frames that have a mask of their name."""
    from engine.vision.images import FrameError
    from engine.vision.masks import index_mask, unknown_values

    pairs = []
    for img, yuv in frames:
        try:
            mask = index_mask(img, masks, yuv.shape, max_pixels)
        except (FrameError, OSError, ValueError) as exc:
            click.echo(f"villa: warning: {exc}; skipped", err=True)
            continue
        if mask is None:
            click.echo(f"villa: warning: {img.name}: no mask in {masks}; skipped", err=True)
            continue
        stray = unknown_values(mask, len(names))
        if stray:
            click.echo(
                f"villa: warning: {img.name}: mask values {stray} name no class (--classes names "
                f"1-{len(names)}); their pixels are left out",
                err=True,
            )
        pairs.append((yuv, mask))
    return pairs


def _cutout_pairs(frames: list, masks: Path, names: list[str], max_pixels: int) -> list:
    """(yuv, index mask) of the frames that have cut-outs, matched by name or by pixels."""
    from engine.vision.masks import cutout_mask, match_cutouts

    found = match_cutouts(frames, masks, names, max_pixels)
    for e in found.errors:
        click.echo(f"villa: warning: {e}; skipped", err=True)
    for path in found.unmatched:
        click.echo(f"villa: warning: {path}: matches no frame by name or pixels; skipped", err=True)
    if found.by_pixels:
        click.echo(f"{plural(found.by_pixels, 'cut-out')} matched to frames by their pixels")
    pairs = []
    for (img, yuv), cuts in zip(frames, found.by_frame):
        if not cuts:
            click.echo(f"villa: warning: {img.name}: no cut-out in {masks}; skipped", err=True)
            continue
        pairs.append((yuv, cutout_mask(cuts, yuv.shape[:2])))
    return pairs


@cli.command("fit-detector")
@click.argument("labels", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "--images",
    "folder",
    type=Folder(),
    required=True,
)
@click.option(
    "--object",
    "obj",
    type=click.Choice(["ball", "robot", "cross"]),
    default="ball",
    show_default=True,
)
@click.option("--detector", help="Detector whose colours and features serve as the template.")
@click.option("--out", type=click.Path(dir_okay=False, path_type=Path), required=True)
@click.option("--size", help="Size of raw YUYV frames, WxH.")
@MAX_PIXELS_OPTION
@click.pass_context
def fit_detector(
    ctx,
    labels: Path,
    folder: Path,
    obj: str,
    detector: str | None,
    out: Path,
    size: str | None,
    max_pixels: int,
) -> None:
    """Measure the features of labelled true detections and write their means and sds."""
    import yaml

    from engine.vision.fit import fit_detector as fit

    config = load_config(ctx)
    det_name, det = pick_detector(config, detector)
    target = OBJECT_CHOICES[obj][0]
    if getattr(det, target) is None:
        fail(f"detector '{det_name}' has no {target} section to use as a template")
    truth = read_truth(labels, (target,))[target]
    fitted, used, errors = fit(
        folder, truth, det, config.field, target, parse_size(size), max_pixels
    )
    for e in errors:
        click.echo(f"villa: {e}", err=True)
    if used == 0:
        fail("no labelled detection could be measured")
    counts = {f["name"]: f.pop("samples") for f in fitted["features"]}
    doc = {"colors": {n: c.model_dump() for n, c in det.colors.items()}, target: fitted}
    if det.ball_diameter is not None:
        doc = {"ball_diameter": det.ball_diameter, **doc}
    write_atomic(
        out,
        f"# Fitted by `villa fit-detector` from {used} labelled detections in "
        f"{folder}\n" + yaml.safe_dump(doc, sort_keys=False),
    )
    for f in fitted["features"]:
        click.echo(
            f"{f['name']:<32} mean {f['mean']:>8.4f}  sd {f['sd']:>8.4f}  "
            f"({counts[f['name']]} samples)"
        )
    click.echo(f"wrote {out} ({used} detections)")
