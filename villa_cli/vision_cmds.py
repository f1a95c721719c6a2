"""`villa score-detections`: candidates scored on image folders; labels, reports, annotations."""

from __future__ import annotations

import csv
import io
import json
import sys
from pathlib import Path

import click

from engine.files import write_atomic  # standard library only: keeps start-up light
from villa_cli.main import (
    Folder,
    choose,
    cli,
    fail,
    fail_invalid,
    load_config,
    plural,
)

OBJECT_CHOICES = {
    "ball": ("ball",),
    "robot": ("robot",),
    "cross": ("penalty_cross",),
    "all": ("ball", "robot", "penalty_cross"),
}


def parse_size(value: str | None) -> tuple[int, int] | None:
    """`--size WxH`: positive, and no more pixels than a frame may have (`MAX_PIXELS`)."""
    from engine.vision.images import MAX_PIXELS

    if value is None:
        return None
    try:
        w, h = (int(v) for v in value.lower().split("x"))
        if w <= 0 or h <= 0:
            raise ValueError
    except ValueError:
        raise click.BadParameter(
            f"'{value}' is not WxH, e.g. 640x480", param_hint="--size"
        ) from None
    if w * h > MAX_PIXELS:
        raise click.BadParameter(
            f"'{value}' is {w * h / 1e6:.0f} MP, more than a camera frame villa handles "
            f"({MAX_PIXELS / 1e6:.0f} MP)",
            param_hint="--size",
        )
    return w, h


def pick_detector(config, name: str | None, what: str = "--detector"):
    """(name, config) of the named detector, of a detector file given by its path (validated
    as the tree validates its own), or of the team's."""
    if name and (name.endswith((".yaml", ".yml")) or "/" in name):
        from engine.config import ConfigInvalid
        from engine.config.references import load_detector_file

        path = Path(name)
        if not path.is_file():
            fail(f"{name}: no such detector file")
        try:
            det = load_detector_file(path)
        except ConfigInvalid as exc:
            fail_invalid(exc, f"in {name}")
        return path.stem, det
    name = choose(name or config.team.detector or "", config.detectors, "detector", what)
    return name, config.detectors[name]


MAX_PIXELS_OPTION = click.option(
    "--max-pixels",
    type=click.IntRange(min=1),
    default=16_000_000,
    show_default=True,
    help="Refuse an image (or mask) whose header claims more pixels, before decoding it.",
)


@cli.command("score-detections")
@click.argument("folder", type=Folder())
@click.option(
    "--object", "obj", type=click.Choice(list(OBJECT_CHOICES)), default="ball", show_default=True
)
@click.option(
    "--method",
    type=click.Choice(["gaussian", "sequential", "naive", "both", "all"]),
    default="gaussian",
    show_default=True,
    help="Gaussian fitness, the sequential cut-offs, the naive largest blob of the object's "
    "colour (a baseline), both (gaussian and sequential) or all three.",
)
@click.option(
    "--detector", help="Detector config name, or a detector file's path (default: the team's)."
)
@click.option(
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write results: .jsonl (a line per image and method) or .csv (a row per candidate).",
)
@click.option(
    "--pose",
    type=click.Choice(["sidecar", "default", "none"]),
    default="sidecar",
    show_default=True,
    help="Camera pose: the sidecar's (else the detector's default camera, reported), always the "
    "detector's default camera, or none (every pose feature unavailable).",
)
@MAX_PIXELS_OPTION
@click.option(
    "--annotate",
    "annotate_dir",
    type=click.Path(file_okay=False, path_type=Path),
    help="Write each frame with its candidates boxed here (accepted ones labelled).",
)
@click.option(
    "--label-all",
    is_flag=True,
    help="With --annotate: label rejected candidates too.",
)
@click.option(
    "--labels",
    type=click.Path(exists=True, dir_okay=False, path_type=Path),
    help="Ground truth JSON lines: report precision and recall.",
)
@click.option(
    "--full-only",
    is_flag=True,
    help="With --labels: leave out images whose object is cut by the border (labels' partial).",
)
@click.option(
    "--explain-misses",
    is_flag=True,
    help="With --labels: for each labelled object missed, whether a candidate overlapped it and "
    "which feature pulled it under the threshold.",
)
@click.option("--jobs", type=click.IntRange(1, 64), default=1, show_default=True)
@click.option("--size", help="Size of raw YUYV frames without a sidecar size, WxH.")
@click.option("--strict", is_flag=True, help="Stop at the first unreadable image.")
@click.pass_context
def score_detections(
    ctx,
    folder: Path,
    obj: str,
    method: str,
    detector: str | None,
    out: Path | None,
    pose: str,
    max_pixels: int,
    annotate_dir: Path | None,
    label_all: bool,
    labels: Path | None,
    full_only: bool,
    explain_misses: bool,
    jobs: int,
    size: str | None,
    strict: bool,
) -> None:
    """Score blob candidates in a directory of camera frames and select the best per image."""
    from engine.vision.run import score_directory

    config = load_config(ctx)
    det_name, det = pick_detector(config, detector)
    wh = parse_size(size)
    if out is not None and out.suffix.lower() not in (".jsonl", ".csv"):
        raise click.BadParameter("use a .jsonl or .csv file", param_hint="--out")
    objects = OBJECT_CHOICES[obj]
    truth = None if labels is None else read_truth(labels, objects)
    methods = {"both": ("gaussian", "sequential"), "all": ("gaussian", "sequential", "naive")}.get(
        method, (method,)
    )
    if (full_only or explain_misses) and truth is None:
        raise click.UsageError("--full-only and --explain-misses need --labels")
    missing = [o for o in objects if getattr(det, o) is None]
    if missing and len(missing) == len(objects):
        fail(f"detector '{det_name}' has no {', '.join(missing)} section")
    from engine.vision.images import image_files, no_images_hint

    total = len(image_files(folder))
    if total == 0:
        fail(no_images_hint(folder))
    show = sys.stderr.isatty()
    with click.progressbar(length=total, label="scoring", file=sys.stderr, hidden=not show) as bar:
        result = score_directory(
            folder,
            det,
            config.field,
            objects,
            methods,
            jobs,
            wh,
            strict,
            bar.update,
            pose,
            max_pixels,
        )
    for e in result.errors:
        click.echo(f"villa: {e}", err=True)
    if out is not None:
        text = _jsonl if out.suffix.lower() == ".jsonl" else _csv
        write_atomic(out, text(result.selections))
    if annotate_dir is not None:
        _annotate(folder, annotate_dir, result.selections, det, wh, label_all)
    _summary(result, objects, methods, truth, det_name, full_only, det.lens_shading)
    if explain_misses:
        _explain(result, objects, methods, truth, full_only)
    if result.errors:
        sys.exit(1)


def read_truth(labels: Path, objects) -> dict:
    """The labels file's boxes per object (a labels line is of one object, the ball by
    default), or a one-line failure naming the file and line."""
    from engine.vision.labels import read_labels

    try:
        return {o: read_labels(labels, o) for o in objects}
    except (ValueError, OSError, UnicodeDecodeError) as exc:
        fail(str(exc))


def _jsonl(selections) -> str:
    return "".join(json.dumps(s.as_dict()) + "\n" for s in selections)


def _csv(selections) -> str:
    names: list[str] = []
    for s in selections:
        for c in s.candidates:
            for f in c.scores:
                if f.name not in names:
                    names.append(f.name)
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow(
        [
            "image",
            "object",
            "method",
            "x0",
            "y0",
            "x1",
            "y1",
            "fitness",
            "accepted",
            "selected",
            "distance",
        ]
        + names
    )
    for s in selections:
        for c in s.candidates:
            vals = {f.name: f.value for f in c.scores}
            row = [
                s.image,
                s.object,
                s.method,
                *c.bbox,
                _num(c.fitness, 6),
                int(c.accepted),
                int(c.selected),
                "" if c.measured.distance is None else _num(c.measured.distance, 4),
            ]
            row += [
                ""
                if vals.get(n) is None
                else (
                    ";".join(_num(v, 4) for v in vals[n])
                    if isinstance(vals[n], list)
                    else _num(vals[n], 6)
                )
                for n in names
            ]
            w.writerow(row)
    return buf.getvalue()


def _num(v: float, digits: int) -> str:
    """A number with `digits` decimals and no signed zero ('-0.0000' reads as a sign error)."""
    return f"{round(float(v), digits) + 0.0:.{digits}f}"


def _annotate(folder: Path, outdir: Path, selections, det, wh, label_all: bool) -> None:
    from engine.vision.annotate import annotate
    from engine.vision.images import load_frame

    by_image: dict[tuple[str, str], list] = {}
    for s in selections:
        by_image.setdefault((s.image, s.method), []).append(s)
    for (image, method), sels in by_image.items():
        frame = load_frame(folder / image, det.camera, wh)
        buf = io.BytesIO()
        annotate(frame.rgb(), sels, label_all).save(buf, format="PNG")
        write_atomic(outdir / f"{Path(image).stem}_{method}.png", buf.getvalue())


def _summary(result, objects, methods, truth, det_name, full_only, lens) -> None:
    from engine.vision.labels import evaluate

    click.echo(
        f"detector {det_name}: {plural(result.images, 'image')}, {len(result.errors)} unreadable"
    )
    if lens is not None:
        click.echo(
            f"lens shading taken out of every frame (its corners at {lens.corner_light:.0%} of "
            "the centre's light)"
        )
    poses = result.poses()
    measured = sum(poses.values())
    if poses.get("default"):
        click.echo(
            f"{poses['default']} of {plural(measured, 'image')} had no camera pose in a sidecar: "
            "the detector's default camera was used"
        )
    if poses.get("none"):
        click.echo(
            f"{poses['none']} of {plural(measured, 'image')}: no camera pose (pose features "
            "unavailable)"
        )
    if truth is not None:
        _label_coverage(result, objects, truth)
    if not result.selections:
        click.echo("no image could be scored: nothing to report")
        return
    head = f"{'object':<14}{'method':<12}{'images':>7}{'selected':>9}{'cands/img':>10}"
    if truth is not None:
        head += f"{'TP':>5}{'FP':>5}{'FN':>5}{'TN':>5}{'precision':>10}{'recall':>8}{'F1':>7}"
    click.echo(head)
    for obj in objects:
        for method in methods:
            sel = [s for s in result.selections if s.object == obj and s.method == method]
            if not sel:
                continue
            line = (
                f"{obj:<14}{method:<12}{len(sel):>7}{sum(s.selected is not None for s in sel):>9}"
                f"{sum(len(s.candidates) for s in sel) / len(sel):>10.1f}"
            )
            if truth is not None:
                ev = evaluate(result.selections, truth[obj], obj, method, full_only)
                line += (
                    f"{ev.tp:>5}{ev.fp:>5}{ev.fn:>5}{ev.tn:>5}{_rate(ev.precision):>10}"
                    f"{_rate(ev.recall):>8}{_rate(ev.f1):>7}"
                )
            click.echo(line)
    if truth is not None and full_only:
        ev = evaluate(result.selections, truth[objects[0]], objects[0], methods[0], True)
        click.echo(f"left out: {plural(ev.partial, 'image')} whose object is cut by the border")


def _label_coverage(result, objects, truth) -> None:
    """How many scored images have labels per object, labelled images missing from the folder,
    and a warning where no label matches (precision and recall n/a, never 1.000)."""
    names = {s.image for s in result.selections}
    for obj in objects:
        matched = sum(1 for n in names if n in truth[obj])
        if matched == 0 and obj != objects[0]:
            click.echo(f"labels: no {obj} labels: its precision and recall are n/a")
            continue
        verb = "has" if len(names) == 1 else "have"
        click.echo(f"labels: {matched} of {plural(len(names), 'image')} {verb} a {obj} label")
        absent = sorted(n for n in truth[obj] if n not in result.names)
        if absent:
            click.echo(
                f"labels: {plural(len(absent), 'labelled image')} not in the folder "
                f"({', '.join(absent[:3])}{', ...' if len(absent) > 3 else ''}): "
                "not scored; check the labels' image names"
            )
        if matched == 0:
            click.echo(
                f"villa: warning: no {obj} label matches an image name: precision and "
                "recall are n/a",
                err=True,
            )


def _rate(v: float | None) -> str:
    return "n/a" if v is None else f"{v:.3f}"


def _explain(result, objects, methods, truth, full_only) -> None:
    from engine.vision.labels import explain_misses

    for obj in objects:
        for method in methods:
            misses = explain_misses(result.selections, truth[obj], obj, method, full_only)
            click.echo(f"{obj} {method}: {plural(len(misses), 'miss')}")
            for m in misses:
                box = ",".join(map(str, m.truth))
                if m.candidate is None:
                    why = "no candidate overlapped it"
                elif (
                    m.fitness is not None
                    and m.feature is not None
                    and m.factor is not None
                    and m.factor < 1.0
                ):
                    value = m.value if not isinstance(m.value, float) else round(m.value, 3)
                    why = (
                        f"candidate fitness {m.fitness:.3f}: {m.feature} = {value} "
                        f"(factor {m.factor:.3f})"
                    )
                else:
                    why = f"candidate fitness {m.fitness:.3f}"
                if m.selected_instead is not None:
                    why += f"; selected instead {','.join(map(str, m.selected_instead))}"
                click.echo(f"  {m.image} [{box}]: {why}")
