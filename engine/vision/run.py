"""Scoring a directory of frames: measure in parallel, then select in frame order (the velocity
feature compares with the previous frame's selection), compare with labels, annotate."""

from __future__ import annotations

import contextlib
import json
import math
import re
from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
from ..files import read_text
from ..geometry import Box, box_matches
from ..parallel import ordered_map
from .detect import (
    OBJECTS,
    Candidate,
    FrameMeasurement,
    SelectionHistory,
    measure_frame,
    select,
    unscored,
)
from .images import MAX_PIXELS, FrameError, image_files, load_frame, sequence_order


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
    pose: str = "sidecar",
    max_pixels: int = MAX_PIXELS,
) -> None:
    _WORKER.update(
        detector=detector,
        field=field_cfg,
        objects=objects,
        size=size,
        pose=pose,
        max_pixels=max_pixels,
    )


def _measure(path: Path) -> FrameMeasurement | str:
    w = _WORKER
    try:
        frame = load_frame(path, w["detector"].camera, w["size"], w["pose"], w["max_pixels"])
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
    pose: str = "sidecar",
    max_pixels: int = MAX_PIXELS,
) -> Generator[FrameMeasurement | str, None, None]:
    """Measurements (or one-line error strings) in the order of `paths`."""
    args = (detector, field_cfg, objects, size, pose, max_pixels)
    yield from ordered_map(_measure, paths, jobs, _init, args, chunksize=8)


@dataclass
class DirectoryResult:
    selections: list[Selection] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    images: int = 0

    def poses(self) -> dict[str, int]:
        """How many images got their camera pose from where ('sidecar', 'joints', 'default',
        'none'), counted once per image."""
        seen: dict[str, str] = {}
        for s in self.selections:
            seen.setdefault(s.image, s.pose)
        out: dict[str, int] = {}
        for source in seen.values():
            out[source] = out.get(source, 0) + 1
        return out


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
    pose: str = "sidecar",
    max_pixels: int = MAX_PIXELS,
) -> DirectoryResult:
    """Score every image of a folder, in sequence order (`pose`: see `images.camera_for`)."""
    objects = tuple(o for o in objects if getattr(detector, o) is not None)
    paths = sequence_order(image_files(folder))
    result = DirectoryResult(images=len(paths))
    history: dict[tuple[str, str], SelectionHistory] = {}
    last: FrameMeasurement | None = None
    frames = measure_all(paths, detector, field_cfg, objects, size, jobs, pose, max_pixels)
    with contextlib.closing(frames):  # an interruption ends the workers now, not at exit
        for m in frames:
            if on_progress:
                on_progress(1)
            if isinstance(m, str):
                result.errors.append(m)
                last = None
                if strict:
                    break
                continue
            t = frame_time(m, detector.camera.fps)
            if t is None or last is None or not same_sequence(last, m, detector.camera.fps):
                history.clear()
            for obj in objects:
                od = getattr(detector, obj)
                for method in methods:
                    cands = m.candidates.get(obj, [])
                    if method != methods[0]:  # each method gets its own copy of the scores
                        cands = unscored(cands)
                    h = history.setdefault((obj, method), SelectionHistory())
                    ref, dt = h.reference(t, od.velocity) if t is not None else (None, None)
                    best = select(cands, od, method, ref, dt)
                    if best is not None and best.measured.position is not None and t is not None:
                        h.push(t, best.measured)
                    result.selections.append(
                        Selection(m.name, obj, method, m.pose_source, best, cands)
                    )
            last = m
    return result


def sequence_of(name: str) -> str:
    """The sequence a frame belongs to: its file name without the trailing frame number."""
    return re.sub(r"\d+$", "", Path(name).stem)


def frame_time(m: FrameMeasurement, fps: float) -> float | None:
    """A frame's time (s): its time stamp, else its frame number at `fps`, else None."""
    if m.time is not None:
        return m.time
    return None if m.frame is None else m.frame / fps


def same_sequence(last: FrameMeasurement, m: FrameMeasurement, fps: float) -> bool:
    """Two frames follow each other in one sequence: the same name prefix, camera poses from the
    same source (positions from a guessed default camera and from a logged pose do not compare)
    and, by frame number or time, the later one next (a gap, a jump back or another log starts a
    new sequence)."""
    if sequence_of(last.name) != sequence_of(m.name) or last.pose_source != m.pose_source:
        return False
    if last.frame is not None and m.frame is not None:
        return m.frame == last.frame + 1
    return last.time is not None and m.time is not None and m.time > last.time


def frame_interval(last: FrameMeasurement | None, m: FrameMeasurement, fps: float) -> float | None:
    """Seconds since the previous frame of the same sequence (None: not one sequence)."""
    if last is None or not same_sequence(last, m, fps):
        return None
    t0, t1 = frame_time(last, fps), frame_time(m, fps)
    return None if t0 is None or t1 is None else t1 - t0


# -- labels -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Label:
    """The truth for one image: the objects' boxes (none: no object) and whether the object is
    cut by the image border."""

    boxes: tuple[Box, ...]
    partial: bool = False

    def matched_by(self, box: Box | None) -> bool:
        """A detection with this box is correct: it matches any of the objects' boxes."""
        return box is not None and any(box_matches(box, b) for b in self.boxes)


LABEL_OBJECTS = ("ball", "robot", "penalty_cross")


def read_labels(path: Path, obj: str = "ball") -> dict[str, Label]:
    """Image name -> Label of one object kind from JSON lines: {"image": NAME, "bbox": [x0, y0,
    x1, y1] or null} or {"image": NAME, "bboxes": [[...], ...]} (several objects), optional
    "partial": bool and "object": "ball" (the default), "robot" or "penalty_cross"; lines of
    other objects are left out. NAME may carry a folder (only the file name counts: villa reads
    one folder); several lines of one image and object add up (one line per ball)."""
    out: dict[str, Label] = {}
    text = read_text(path, 'labels, JSON lines of {"image": NAME, "bbox": [x0, y0, x1, y1]}')
    for i, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            continue
        try:
            d = json.loads(line)
            kind = d.get("object", "ball")
        except (json.JSONDecodeError, AttributeError):
            d, kind = None, "ball"
        if kind not in LABEL_OBJECTS:
            raise ValueError(
                f'{path}:{i}: "object": {kind!r} is none of {", ".join(LABEL_OBJECTS)}'
            )
        if kind != obj:
            continue
        try:
            if d is None:
                raise ValueError("not JSON")
            if "bboxes" in d:
                raw = d["bboxes"] or []
            else:
                raw = [] if d["bbox"] is None else [d["bbox"]]
            boxes = tuple(_box(b) for b in raw)
            name = PurePosixPath(str(d["image"]).replace("\\", "/")).name
            partial = bool(d.get("partial", False))
            if name in out:
                boxes, partial = out[name].boxes + boxes, out[name].partial or partial
            out[name] = Label(boxes, partial)
        except (KeyError, TypeError, ValueError, AttributeError) as exc:
            raise ValueError(
                f'{path}:{i}: expected {{"image": NAME, "bbox": [x0, y0, x1, y1] or null}} or '
                f'{{"image": NAME, "bboxes": [[x0, y0, x1, y1], ...]}} ({exc.__class__.__name__})'
            ) from None
    return out


def _box(b) -> Box:
    x0, y0, x1, y1 = (int(v) for v in b)
    if not (x1 > x0 and y1 > y0) or min(x0, y0) < 0 or max(x1, y1) > 1_000_000:
        raise ValueError("not a box")
    return x0, y0, x1, y1


@dataclass
class Evaluation:
    """Counts over labelled images; precision and recall are None (n/a) without any case."""

    tp: int = 0
    fp: int = 0
    fn: int = 0
    tn: int = 0
    labelled: int = 0  # images compared with a label
    unlabelled: int = 0  # images without a line in the labels
    partial: int = 0  # images whose object is cut by the border, left out (full_only)

    @property
    def precision(self) -> float | None:
        return self.tp / (self.tp + self.fp) if self.tp + self.fp else None

    @property
    def recall(self) -> float | None:
        return self.tp / (self.tp + self.fn) if self.tp + self.fn else None

    @property
    def f1(self) -> float | None:
        p, r = self.precision, self.recall
        return None if p is None or r is None or p + r == 0 else 2 * p * r / (p + r)


def evaluate(
    selections: list[Selection],
    labels: dict[str, Label],
    obj: str,
    method: str,
    full_only: bool = False,
) -> Evaluation:
    """Compare one object's and method's selections with the labels; a selection matching any
    of an image's boxes is correct. `full_only` leaves out images whose object is partial."""
    ev = Evaluation()
    for s in selections:
        if s.object != obj or s.method != method:
            continue
        label = labels.get(s.image)
        if label is None:
            ev.unlabelled += 1
            continue
        if full_only and label.partial:
            ev.partial += 1
            continue
        ev.labelled += 1
        got = s.selected.bbox if s.selected else None
        if not label.boxes:
            ev.fp += got is not None
            ev.tn += got is None
        elif label.matched_by(got):
            ev.tp += 1
        else:
            ev.fn += 1
            ev.fp += got is not None
    return ev


@dataclass(frozen=True)
class Miss:
    """Why a labelled object was missed: no candidate overlapped it, or the one that did was
    pulled under the threshold by `feature` (its value and factor), or another candidate won."""

    image: str
    truth: Box
    candidate: Box | None
    fitness: float | None
    feature: str | None
    value: float | list[float] | None
    factor: float | None
    selected_instead: Box | None


def explain_misses(
    selections: list[Selection],
    labels: dict[str, Label],
    obj: str,
    method: str,
    full_only: bool = False,
) -> list[Miss]:
    """Every labelled object the method missed, with the reason."""
    out = []
    for s in selections:
        label = labels.get(s.image)
        if s.object != obj or s.method != method or label is None or not label.boxes:
            continue
        if full_only and label.partial:
            continue
        got = s.selected.bbox if s.selected else None
        if label.matched_by(got):
            continue
        truth = label.boxes[0]
        hits = [c for c in s.candidates if label.matched_by(c.bbox)]
        if not hits:
            out.append(Miss(s.image, truth, None, None, None, None, None, got))
            continue
        best = max(hits, key=lambda c: c.fitness)
        scored = [f for f in best.scores if f.factor is not None]
        worst = min(scored, key=lambda f: f.factor or 0.0, default=None)
        out.append(
            Miss(
                s.image,
                truth,
                best.bbox,
                best.fitness,
                worst.name if worst else None,
                worst.value if worst else None,
                worst.factor if worst else None,
                got,
            )
        )
    return out
