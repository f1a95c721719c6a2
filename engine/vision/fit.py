"""`fit-detector`: feature statistics from labelled true detections."""

from __future__ import annotations

import math
from pathlib import Path

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
from .calibrate import fit_features
from .detect import measure_frame
from .images import FrameError, image_files, load_frame, sequence_order
from .run import frame_interval, iou, matches


def fit_detector(
    folder: Path,
    labels: dict,
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    obj: str,
    size: tuple[int, int] | None = None,
) -> tuple[dict, int, list[str]]:
    """The object's detector section with means and sds fitted to the labelled detections, the
    number of detections used, and errors for unreadable images. The velocity sample is the
    movement since the previous labelled frame's detection."""
    od = getattr(detector, obj)
    samples: dict[str, list] = {}
    used, errors = 0, []
    previous = last = None
    for path in sequence_order(image_files(folder)):
        truth = labels.get(path.name)
        if truth is None:
            previous = last = None
            continue
        try:
            frame = load_frame(path, detector.camera, size)
        except FrameError as exc:
            errors.append(str(exc))
            continue
        m = measure_frame(frame, detector, field_cfg, (obj,))
        hits = [c for c in m.candidates.get(obj, []) if matches(c.bbox, truth)]
        if not hits:
            previous = last = None
            continue
        best = max(hits, key=lambda c: iou(c.bbox, truth))
        values = dict(best.measured.values)
        pos = best.measured.position
        dt = frame_interval(last, m, detector.camera.fps)
        if "velocity" in values and pos is not None and previous is not None and dt:
            values["velocity"] = math.hypot(pos[0] - previous[0], pos[1] - previous[1]) / dt
        previous, last = pos, m
        for name, v in values.items():
            samples.setdefault(name, []).append(v)
        used += 1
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
    return section, used, errors
