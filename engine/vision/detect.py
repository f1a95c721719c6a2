"""Algorithm 1 on one frame: classify colours, find blobs of the object's colour, measure them,
score them, and select the best candidate above the threshold (or, with the sequential method,
the first that passes every cut-off).

Measuring (`measure_frame`) and selecting (`select`) are separate so that a directory can be
measured in parallel and then selected in sequence: the velocity feature needs the previous
frame's selection.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ..config.detectors import DetectorConfig, ObjectDetector, VelocityGate
from ..config.field import FieldConfig
from .blobs import Blob, coarse_blobs, drop_fragments, find_blobs, grow_blob, merge_blobs
from .colors import estimate_gain, lit_table
from .features import (
    Measured,
    Scene,
    ball_features,
    is_speck,
    lies_in_shadow,
    specks,
)
from .fitness import FeatureScore, passes_checks, passes_sequential, score_features
from .images import Frame
from .lens import flatten
from .robot_cross_features import cross_features, robot_features

OBJECTS = ("ball", "robot", "penalty_cross")
METHODS = ("gaussian", "sequential", "naive")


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


def frame_scene(frame: Frame, detector: DetectorConfig, field_cfg: FieldConfig) -> Scene:
    """The frame classified by the detector's colour table (its lens shading taken out first,
    lit by the frame's estimated gain when the detector has `auto_gain`), with its camera and
    what the features need."""
    yuv = frame.yuv
    if detector.lens_shading is not None:
        yuv = flatten(yuv, detector.lens_shading.corner_light)
    gain = 1.0
    if detector.auto_gain is not None and detector.auto_gain.reference in detector.colors:
        ref = detector.colors[detector.auto_gain.reference]
        gain = estimate_gain(yuv, ref, detector.auto_gain)
    ball = detector.ball
    # a ball that grows over its dark side is also looked for in shadow (its colour's shade)
    shade = (
        ball.color
        if ball is not None and ball.chroma_tolerance > 0 and ball.shadow_search
        else None
    )
    colors = lit_table(detector.colors, gain, shade)
    cells = colors.cells(yuv)
    return Scene(
        colors.classify(yuv, cells),
        colors,
        frame.intrinsics,
        frame.camera,
        field_cfg,
        frame.robot_pose,
        yuv,
        ball.chroma_tolerance if ball is not None else 0.0,
        detector.own_feet,
        cells,
        detector.camera.height,
    )


def measure_frame(
    frame: Frame,
    detector: DetectorConfig,
    field_cfg: FieldConfig,
    objects: tuple[str, ...] = OBJECTS,
) -> FrameMeasurement:
    """Every candidate of every requested object, measured (no velocity yet)."""
    scene = frame_scene(frame, detector, field_cfg)
    colors = scene.colors
    radius = (detector.ball_diameter or field_cfg.ball_diameter) / 2
    out: dict[str, list[Candidate]] = {}
    for obj in objects:
        od: ObjectDetector | None = getattr(detector, obj)
        if od is None:
            continue
        pre = od.prefilter
        cands = []
        cid = colors.id(od.color)
        if obj == "ball":
            blobs = ball_blobs(scene, od, radius)
        else:
            blobs = [
                b
                for b in find_blobs(scene.class_map, cid, pre.min_width, pre.min_height)
                if b.count / (b.width * b.height) >= pre.min_color_fraction
            ]
        for blob in blobs:
            if obj == "ball":
                m = ball_features(blob, scene, od.color, radius, od.chroma_tolerance > 0)
            elif obj == "robot":
                chest = next((f.mean for f in od.features if f.name == "chest_height"), 0.38)
                m = robot_features(blob, scene, od.color, chest)
            else:
                m = cross_features(blob, scene)
            cands.append(Candidate(blob.bbox, blob.count, m))
        out[obj] = cands
    return FrameMeasurement(frame.name, frame.frame, frame.time, frame.pose_source, frame.size, out)


def ball_blobs(scene: Scene, od: ObjectDetector, radius: float) -> list[Blob]:
    """The ball's blobs to measure: those of its colour past the prefilter, grown over the
    ball's darker pixels; where the table has the colour's shade, each joined by the shaded
    pixels it touches (a ball half in shadow), and blobs seen only in the shade that are no
    specks and lie in a shadow (a ball in shadow); less the fragments inside a bigger one."""
    pre, colors = od.prefilter, scene.colors
    cid = colors.id(od.color)

    def grown(blob: Blob) -> Blob:
        if od.chroma_tolerance <= 0 or scene.yuv is None:
            return blob
        g = od.chroma_tolerance
        return grow_blob(
            blob,
            lambda a, b, c, d: scene.near(a, b, c, d, cid, g),
            scene.size,
            max(2, max(blob.width, blob.height) // 2),
        )

    def prefiltered(blob: Blob) -> bool:
        """The prefilter's size and colour fraction, for every blob however it was found."""
        return (
            blob.width >= pre.min_width
            and blob.height >= pre.min_height
            and blob.count / (blob.width * blob.height) >= pre.min_color_fraction
        )

    blobs = [
        b for b in find_blobs(scene.class_map, cid, pre.min_width, pre.min_height) if prefiltered(b)
    ]
    flags = specks(blobs, scene, radius, pre.min_size_ratio)
    lit = [b for b, speck in zip(blobs, flags) if not speck]
    shade = colors.shade_id(od.color)
    shaded = None if shade is None else scene.class_map == shade
    if shaded is None or np.count_nonzero(shaded) < 4 * pre.min_width:
        return drop_fragments([grown(b) for b in lit])
    in_shadow = []
    for blob in coarse_blobs(shaded, 2 * pre.min_width, max_blobs=16):
        near = next((i for i, b in enumerate(lit) if _touch(blob.bbox, b.bbox)), None)
        if near is not None:  # a lit ball's shaded part: one blob with it
            lit[near] = merge_blobs(lit[near], blob)
        elif not is_speck(blob, scene, radius, pre.min_size_ratio) and lies_in_shadow(blob, scene):
            # a dim ball's pixels are noisy: its prefilter counts once it has grown
            blob = grown(blob)
            if prefiltered(blob):
                in_shadow.append(blob)
    return drop_fragments([grown(b) for b in lit] + in_shadow)


def _touch(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> bool:
    """Whether two pixel boxes overlap or touch."""
    return a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]


def unscored(cands: list[Candidate]) -> list[Candidate]:
    """Fresh candidates over the same measurements, for scoring by another method."""
    return [Candidate(c.bbox, c.pixels, c.measured) for c in cands]


def select(
    cands: list[Candidate],
    od: ObjectDetector,
    method: str,
    previous: Measured | tuple[float, float] | None = None,
    dt: float | None = None,
) -> Candidate | None:
    """Score candidates and pick one: gaussian - the best fitness above the threshold;
    sequential - the first candidate in blob order whose features all lie within k sd; naive -
    the largest blob of the object's colour, whatever its features (the baseline). The
    velocity feature (m/s) is the movement from `previous`, the last frame's selection, over
    `dt` seconds (see `velocity`)."""
    best = None
    for c in cands:
        values = c.measured.values
        extra = None
        if "velocity" in values:
            speed, extra_sd = velocity(c.measured, previous, dt, od.velocity)
            values = {**values, "velocity": speed}
            extra = {"velocity": extra_sd}
        floor = (
            {k: od.radius_error * v for k, v in c.measured.per_px.items()}
            if od.radius_error
            else None
        )
        c.fitness, c.scores = score_features(values, c.measured.distance, od.features, extra, floor)
        if method == "naive":
            c.accepted, c.failed = True, None
            if best is None or c.pixels > best.pixels:
                best = c
        elif method == "gaussian":
            c.accepted = c.fitness > od.threshold
            c.failed = None
        else:
            c.accepted, c.failed = (
                passes_checks(c.measured.values, od.checks)
                if od.checks
                else passes_sequential(c.scores, od.sequential_k)
            )
            if c.accepted and best is None:
                best = c
        c.selected = False
    if method == "gaussian":
        best = _best_ranked(cands)
    if best is not None:
        best.selected = True
    return best


# E[exp(-z^2 / 2)] for z ~ N(0, 1) (or its half on a one-sided feature's penalised side): the
# factor a true ball's feature has on average under the model
EXPECTED_FACTOR = 1 / math.sqrt(2)


def _best_ranked(cands: list[Candidate]) -> Candidate | None:
    """The accepted candidate of the best fitness, a feature that this candidate lacks but
    another candidate of the frame has (a blob cut by the image border) counted at its
    expected factor rather than left out: a product of fewer factors is not a better ball.
    Features no candidate has (no camera pose) change no ranking."""
    accepted = [c for c in cands if c.accepted]
    seen = {s.name for c in accepted for s in c.scores if s.factor is not None}

    def rank(c: Candidate) -> float:
        lacks = sum(1 for s in c.scores if s.factor is None and s.name in seen)
        return c.fitness * EXPECTED_FACTOR**lacks

    return max(accepted, key=rank, default=None)  # the first of equals, as before


def velocity(
    m: Measured,
    previous: Measured | tuple[float, float] | None,
    dt: float | None,
    gate: VelocityGate,
) -> tuple[float | None, float]:
    """Speed (m/s) from the previous selection (or its position in the current robot frame) and
    the sd (m/s) its position uncertainty adds: max(position_sd, position_sd_per_m x distance,
    the two positions' spreads added) over dt, so the displacement allowed grows with dt and with
    the uncertainty (a spread: how far apart the camera pose and the ball's width put the ball
    on the ground, so a pose that lags its image is not read as the ball's speed). None
    (unavailable) without a previous selection, outside the gate's interval or without
    positions. Field positions are used when both frames have the robot's pose (the robot's own
    motion then does not count)."""
    if previous is None or dt is None or not gate.min_dt <= dt <= gate.max_dt or dt <= 0:
        return None, 0.0
    a: tuple[float, float] | None
    b: tuple[float, float] | None
    spread = m.spread  # a bare previous position has no spread of its own
    if isinstance(previous, tuple):
        a, b = m.position, previous
    else:
        a, b = m.field_position, previous.field_position
        if a is None or b is None:
            a, b = m.position, previous.position
        spread += previous.spread
    if a is None or b is None:
        return None, 0.0
    sd = max(gate.position_sd, gate.position_sd_per_m * (m.distance or 0.0), spread)
    return math.hypot(a[0] - b[0], a[1] - b[1]) / dt, sd / dt


class SelectionHistory:
    """Recent selections of one object by one method, with their times (s): the velocity's
    reference is the latest selection at least the gate's min_dt old (frames closer together
    than that would turn position noise into speed)."""

    def __init__(self) -> None:
        self.items: deque[tuple[float, Measured]] = deque(maxlen=64)

    def push(self, t: float, measured: Measured) -> None:
        self.items.append((t, measured))

    def reference(self, t: float, gate: VelocityGate) -> tuple[Measured | None, float | None]:
        for ti, mi in reversed(self.items):
            if t - ti >= gate.min_dt - 1e-9:  # frame times are sums of float intervals
                return (mi, t - ti) if t - ti <= gate.max_dt else (None, None)
        return None, None
