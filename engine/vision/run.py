"""Scoring a directory of frames: measure in parallel, then select in frame order (the velocity
feature compares with the previous frame's selection). Labels and precision and recall against
them are in `labels.py`."""

from __future__ import annotations

import contextlib
import math
import re
from collections.abc import Callable, Generator
from dataclasses import dataclass, field
from pathlib import Path

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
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
    names: set[str] = field(default_factory=set)  # every image file's name found, readable or not

    @property
    def images(self) -> int:
        """How many image files the folder holds (one folder: their names are distinct)."""
        return len(self.names)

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
    result = DirectoryResult(names={p.name for p in paths})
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
