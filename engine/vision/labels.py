"""Labels (the truth of an image folder: JSON lines of boxes) and how selections compare with
them: precision and recall per object and method, and why each labelled object was missed."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path, PurePosixPath
from typing import TYPE_CHECKING

from ..files import read_text
from ..geometry import Box, box_matches

if TYPE_CHECKING:
    from .run import Selection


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
            if not isinstance(d["image"], str):
                raise LabelProblem(f'"image" is {d["image"]!r}, not a file name')
            name = PurePosixPath(d["image"].replace("\\", "/")).name
            partial = bool(d.get("partial", False))
            if name in out:
                boxes, partial = out[name].boxes + boxes, out[name].partial or partial
            out[name] = Label(boxes, partial)
        except LabelProblem as exc:
            raise ValueError(f"{path}:{i}: {exc}") from None
        except (KeyError, TypeError, ValueError, AttributeError, OverflowError) as exc:
            raise ValueError(
                f'{path}:{i}: expected {{"image": NAME, "bbox": [x0, y0, x1, y1] or null}} or '
                f'{{"image": NAME, "bboxes": [[x0, y0, x1, y1], ...]}} ({exc.__class__.__name__})'
            ) from None
    return out


class LabelProblem(ValueError):
    """What is wrong with one label line, said plainly."""


def _box(b) -> Box:
    """A pixel box [x0, y0, x1, y1] (x1 and y1 exclusive) from a label."""
    if not isinstance(b, (list, tuple)) or len(b) != 4:
        raise LabelProblem(f"a box is [x0, y0, x1, y1], got {b!r}")
    if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in b):
        raise LabelProblem(f"a box holds four finite pixel numbers, got {b!r}")
    x0, y0, x1, y1 = (int(v) for v in b)
    if not (x1 > x0 and y1 > y0):
        raise LabelProblem(
            f"box {b!r} is empty or reversed: x1 > x0 and y1 > y0 (x1, y1 exclusive)"
        )
    if min(x0, y0) < 0 or max(x1, y1) > 1_000_000:
        raise LabelProblem(f"box {b!r} has negative or implausible pixel coordinates")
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
