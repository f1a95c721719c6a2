"""`fit-detector`: feature statistics from labelled true detections."""

from __future__ import annotations

import math
from pathlib import Path

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
from ..geometry import box_matches, iou
from .calibrate import fit_features
from .detect import measure_frame
from .images import MAX_PIXELS, FrameError, image_files, load_frame, sequence_order
from .labels import Label
from .run import frame_interval


def fit_detector(
    folder: Path,
    labels: dict[str, Label],
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    obj: str,
    size: tuple[int, int] | None = None,
    max_pixels: int = MAX_PIXELS,
) -> tuple[dict, int, list[str]]:
    """The object's detector section with means and sds fitted to the labelled detections, the
    number of detections used, and errors for unreadable images, labelled names without an
    image and boxes outside theirs. The velocity sample is the movement since the previous
    labelled frame's detection."""
    samples: dict[str, list] = {}
    used, errors = 0, []
    previous = last = None
    files = image_files(folder)
    absent = sorted({n for n, lab in labels.items() if lab.boxes} - {p.name for p in files})
    if absent:
        shown = ", ".join(absent[:5]) + (", ..." if len(absent) > 5 else "")
        errors.append(f"{folder}: no image for {len(absent)} labelled name(s): {shown}; skipped")
    for path in sequence_order(files):
        label = labels.get(path.name)
        if label is None or not label.boxes:
            previous = last = None
            continue
        try:
            frame = load_frame(path, detector.camera, size, max_pixels=max_pixels)
        except FrameError as exc:
            errors.append(str(exc))
            continue
        m = measure_frame(frame, detector, field_cfg, (obj,))
        found = _labelled_candidates(m, obj, label, frame.yuv.shape[:2], path.name, errors)
        if not found:
            previous = last = None
            continue
        dt = frame_interval(last, m, detector.camera.fps)
        for best in found:
            values = dict(best.measured.values)
            pos = best.measured.position
            # velocity only from a single object followed from the previous labelled frame
            if "velocity" in values and pos is not None and previous is not None and dt:
                if len(found) == 1:
                    values["velocity"] = math.hypot(pos[0] - previous[0], pos[1] - previous[1]) / dt
            for name, v in values.items():
                samples.setdefault(name, []).append(v)
            used += 1
        previous = found[0].measured.position if len(found) == 1 else None
        last = m
    return _fitted_section(getattr(detector, obj), samples), used, errors


def _labelled_candidates(m, obj: str, label: Label, hw, name: str, errors: list[str]) -> list:
    """For each labelled box inside the image, the candidate that matches it best (if any)."""
    h, w = hw
    found = []
    for truth in label.boxes:
        if truth[2] > w or truth[3] > h:
            errors.append(f"{name}: labelled box {list(truth)} is outside the {w}x{h} image")
            continue
        hits = [c for c in m.candidates.get(obj, []) if box_matches(c.bbox, truth)]
        if hits:
            found.append(_best_match(hits, truth))
    return found


def _best_match(hits: list, truth: tuple) -> object:
    """The candidate of `hits` overlapping the labelled box most."""
    return max(hits, key=lambda c: iou(c.bbox, truth))


def _fitted_section(od, samples: dict[str, list]) -> dict:
    """The detector section with the fitted features and each feature's sample count."""
    features = fit_features(samples, od.features)
    for f in features:
        f.pop("samples", None)
    section = od.model_dump(exclude_none=True)
    section["features"] = features
    counts = {
        f.name: len([v for v in samples.get(f.name, []) if v is not None]) for f in od.features
    }
    for f in section["features"]:
        f["samples"] = counts.get(f["name"], 0)
    return section
