"""Scoring a directory of frames: measure in parallel, then select in frame order (the velocity
feature compares with the previous frame's selection), compare with labels, annotate."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
from ..parallel import ordered_map
from .detect import OBJECTS, Candidate, FrameMeasurement, measure_frame, select, unscored
from .images import FrameError, image_files, load_frame, sequence_order


@dataclass
class Selection:
    """One image, object and method: the candidates and the selected one (or None)."""

    image: str
    object: str
    method: str
    pose: str
    selected: Candidate | None
    candidates: list[Candidate]

    def as_dict(self) -> dict:
        return {
            "image": self.image,
            "object": self.object,
            "method": self.method,
            "pose": self.pose,
            "selected": None
            if self.selected is None
            else {"bbox": list(self.selected.bbox), "fitness": round(self.selected.fitness, 6)},
            "candidates": [candidate_dict(c) for c in self.candidates],
        }


def candidate_dict(c: Candidate) -> dict:
    m = c.measured
    return {
        "bbox": list(c.bbox),
        "pixels": c.pixels,
        "fitness": round(c.fitness, 6),
        "accepted": c.accepted,
        "selected": c.selected,
        "failed": c.failed,
        "distance": None if m.distance is None else round(m.distance, 4),
        "position": None if m.position is None else [round(v, 4) for v in m.position],
        "features": {
            s.name: {
                "value": _r(s.value),
                "sd": round(s.sd, 6),
                "z": _r(s.z),
                "factor": _r(s.factor),
            }
            for s in c.scores
        },
    }


def _r(x):
    if x is None:
        return None
    if isinstance(x, list):
        return [_r(v) for v in x]
    return round(x, 6) if math.isfinite(x) else None


# -- parallel measuring ---------------------------------------------------------------------

_WORKER: dict = {}


def _init(
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    objects: tuple[str, ...],
    size: tuple[int, int] | None,
) -> None:
    _WORKER.update(detector=detector, field=field_cfg, objects=objects, size=size)


def _measure(path: Path) -> FrameMeasurement | str:
    w = _WORKER
    try:
        frame = load_frame(path, w["detector"].camera, w["size"])
    except FrameError as exc:
        return str(exc)
    return measure_frame(frame, w["detector"], w["field"], w["objects"])


def measure_all(
    paths: list[Path],
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    objects: tuple[str, ...],
    size: tuple[int, int] | None,
    jobs: int,
) -> Iterator[FrameMeasurement | str]:
    """Measurements (or one-line error strings) in the order of `paths`."""
    yield from ordered_map(
        _measure, paths, jobs, _init, (detector, field_cfg, objects, size), chunksize=8
    )


@dataclass
class DirectoryResult:
    selections: list[Selection] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    images: int = 0


def score_directory(
    folder: Path,
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    objects: tuple[str, ...] = OBJECTS,
    methods: tuple[str, ...] = ("gaussian",),
    jobs: int = 1,
    size: tuple[int, int] | None = None,
    strict: bool = False,
    on_progress: Callable[[int], None] | None = None,
) -> DirectoryResult:
    """Score every image of a folder, in sequence order."""
    objects = tuple(o for o in objects if getattr(detector, o) is not None)
    paths = sequence_order(image_files(folder))
    result = DirectoryResult(images=len(paths))
    previous: dict[tuple[str, str], tuple[float, float]] = {}
    last: FrameMeasurement | None = None
    for m in measure_all(paths, detector, field_cfg, objects, size, jobs):
        if on_progress:
            on_progress(1)
        if isinstance(m, str):
            result.errors.append(m)
            last = None
            if strict:
                break
            continue
        dt = frame_interval(last, m, detector.camera.fps)
        for obj in objects:
            od = getattr(detector, obj)
            for method in methods:
                cands = m.candidates.get(obj, [])
                if method != methods[0]:  # each method gets its own copy of the scores
                    cands = unscored(cands)
                best = select(cands, od, method, previous.get((obj, method)), dt)
                if best is not None and best.measured.position is not None:
                    previous[(obj, method)] = best.measured.position
                else:
                    previous.pop((obj, method), None)
                result.selections.append(Selection(m.name, obj, method, m.pose_source, best, cands))
        last = m
    return result


def frame_interval(last: FrameMeasurement | None, m: FrameMeasurement, fps: float) -> float | None:
    """Seconds between two frames: from time stamps, else frame numbers at `fps`, else one
    frame; None when there is no previous frame."""
    if last is None:
        return None
    if last.time is not None and m.time is not None and m.time > last.time:
        return m.time - last.time
    if last.frame is not None and m.frame is not None and m.frame > last.frame:
        return (m.frame - last.frame) / fps
    return 1.0 / fps


# -- labels -----------------------------------------------------------------------------------


def read_labels(path: Path) -> dict[str, tuple[int, int, int, int] | None]:
    """Image name -> ground-truth bbox (or None: no object in the frame) from JSON lines."""
    out = {}
    for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            d = json.loads(line)
            box = d["bbox"]
            out[str(d["image"])] = None if box is None else tuple(int(v) for v in box)
        except (json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
            raise ValueError(
                f'{path}:{i}: expected {{"image": NAME, "bbox": [x0, y0, x1, y1] '
                f"or null}} ({exc.__class__.__name__})"
            ) from None
    return out


def iou(a, b) -> float:
    ix = max(0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0, min(a[3], b[3]) - max(a[1], b[1]))
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def matches(selected, truth) -> bool:
    """A detection matches the truth when they overlap by IoU >= 0.3 or the detection's centre
    lies in the true box (a ball split by a line gives half a box)."""
    if iou(selected, truth) >= 0.3:
        return True
    cx, cy = (selected[0] + selected[2]) / 2, (selected[1] + selected[3]) / 2
    return truth[0] <= cx < truth[2] and truth[1] <= cy < truth[3]


@dataclass
class Evaluation:
    tp: int = 0
    fp: int = 0
    fn: int = 0
    tn: int = 0
    unlabelled: int = 0

    @property
    def precision(self) -> float:
        return self.tp / (self.tp + self.fp) if self.tp + self.fp else 1.0

    @property
    def recall(self) -> float:
        return self.tp / (self.tp + self.fn) if self.tp + self.fn else 1.0


def evaluate(selections: list[Selection], labels: dict, obj: str, method: str) -> Evaluation:
    ev = Evaluation()
    for s in selections:
        if s.object != obj or s.method != method:
            continue
        if s.image not in labels:
            ev.unlabelled += 1
            continue
        truth = labels[s.image]
        got = s.selected.bbox if s.selected else None
        if truth is None:
            ev.fp += got is not None
            ev.tn += got is None
        elif got is not None and matches(got, truth):
            ev.tp += 1
        else:
            ev.fn += 1
            ev.fp += got is not None
    return ev


# -- annotation -------------------------------------------------------------------------------


def annotate(frame_rgb, selections: list[Selection]):
    """The frame with every candidate boxed and labelled with its fitness: selected green,
    accepted yellow, rejected red (a PIL image)."""
    from PIL import Image, ImageDraw, ImageFont

    img = Image.fromarray(frame_rgb)
    d = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    for s in selections:
        for c in s.candidates:
            colour = (40, 220, 40) if c.selected else (240, 220, 0) if c.accepted else (230, 40, 40)
            x0, y0, x1, y1 = c.bbox
            d.rectangle([x0, y0, x1 - 1, y1 - 1], outline=colour, width=2 if c.selected else 1)
            tag = (
                f"{s.object[0]} {c.fitness:.2f}"
                if s.method == "gaussian"
                else f"{s.object[0]} {'ok' if c.accepted else c.failed}"
            )
            d.text((x0, max(0, y0 - 11)), tag, fill=colour, font=font)
    return img
