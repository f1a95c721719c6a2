"""Algorithm 1 on one frame: classify colours, find blobs of the object's colour, measure them,
score them, and select the best candidate above the threshold (or, with the sequential method,
the first that passes every cut-off).

Measuring (`measure_frame`) and selecting (`select`) are separate so that a directory can be
measured in parallel and then selected in sequence: the velocity feature needs the previous
frame's selection.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config.detectors import DetectorConfig, ObjectDetector
from ..config.field import FieldConfig
from .blobs import find_blobs
from .colors import compile_colors
from .features import Measured, Scene, ball_features, cross_features, robot_features
from .fitness import FeatureScore, passes_sequential, score_features
from .images import Frame

OBJECTS = ("ball", "robot", "penalty_cross")


@dataclass
class Candidate:
    """A blob measured as a possible object. bbox in pixels (x0, y0, x1, y1), x1 and y1
    exclusive; distance and position in metres (robot frame), None when unknown."""

    bbox: tuple[int, int, int, int]
    pixels: int
    measured: Measured
    scores: list[FeatureScore] = field(default_factory=list)
    fitness: float = 0.0
    accepted: bool = False
    selected: bool = False
    failed: str | None = None  # sequential method: first failing feature


@dataclass
class FrameMeasurement:
    name: str
    frame: int | None
    time: float | None
    pose_source: str
    size: tuple[int, int]
    candidates: dict[str, list[Candidate]]


def measure_frame(
    frame: Frame,
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    objects: tuple[str, ...] = OBJECTS,
) -> FrameMeasurement:
    """Every candidate of every requested object, measured (no velocity yet)."""
    colors = compile_colors(detector.colors)
    scene = Scene(
        colors.classify(frame.yuv),
        colors,
        frame.intrinsics,
        frame.camera,
        field_cfg,
        frame.robot_pose,
    )
    radius = (detector.ball_diameter or field_cfg.ball_diameter) / 2
    out: dict[str, list[Candidate]] = {}
    for obj in objects:
        od: ObjectDetector | None = getattr(detector, obj)
        if od is None:
            continue
        pre = od.prefilter
        cands = []
        for blob in find_blobs(scene.class_map, colors.id(od.color), pre.min_width, pre.min_height):
            if blob.count / (blob.width * blob.height) < pre.min_color_fraction:
                continue
            if obj == "ball":
                m = ball_features(blob, scene, od.color, radius, detector.own_feet)
            elif obj == "robot":
                chest = next((f.mean for f in od.features if f.name == "chest_height"), 0.38)
                m = robot_features(blob, scene, od.color, chest)
            else:
                m = cross_features(blob, scene)
            cands.append(Candidate(blob.bbox, blob.count, m))
        out[obj] = cands
    return FrameMeasurement(frame.name, frame.frame, frame.time, frame.pose_source, frame.size, out)


def unscored(cands: list[Candidate]) -> list[Candidate]:
    """Fresh candidates over the same measurements, for scoring by another method."""
    return [Candidate(c.bbox, c.pixels, c.measured) for c in cands]


def select(
    cands: list[Candidate],
    od: ObjectDetector,
    method: str,
    previous: tuple[float, float] | None = None,
    dt: float | None = None,
) -> Candidate | None:
    """Score candidates and pick one: gaussian - the best fitness above the threshold;
    sequential - the first candidate in blob order whose features all lie within k sd. The
    velocity feature (m/s) is the movement from `previous`, the last frame's selected position
    (robot frame, m), over `dt` seconds."""
    best = None
    for c in cands:
        values = c.measured.values
        if (
            "velocity" in values
            and c.measured.position is not None
            and previous is not None
            and dt is not None
            and dt > 0
        ):
            p = c.measured.position
            values = {**values, "velocity": math.hypot(p[0] - previous[0], p[1] - previous[1]) / dt}
        c.fitness, c.scores = score_features(values, c.measured.distance, od.features)
        if method == "gaussian":
            c.accepted = c.fitness > od.threshold
            c.failed = None
            if c.accepted and (best is None or c.fitness > best.fitness):
                best = c
        else:
            c.accepted, c.failed = passes_sequential(c.scores, od.sequential_k)
            if c.accepted and best is None:
                best = c
        c.selected = False
    if best is not None:
        best.selected = True
    return best
