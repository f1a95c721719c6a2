"""The field boundary in the image: where the carpet's far edge runs, found from the colour
classes alone (no camera pose needed). A ball on the field lies below it; clutter beyond the
carpet (chairs, bags, people: the paper's motivation) stands above it. Best teams look for balls
below it only (B-Human's and HULKs' field-boundary modules); villa scores how much of a ball
candidate lies above it (`above_field_boundary`).

Each sampled column (a band of BAND adjacent ones) is scanned from the top for the first window
of rows as green as the frame's carpet is: at least half the mean green share of the windows
that show any green, and half their share of field colour (green or white; a white wall alone is
not the carpet); the edge is where that window is half full. The boundary is the convex hull
over those points from above. The carpet is a convex polygon on the ground, so its image's upper
edge is convex: robots and balls standing in front of the edge make dips that the hull bridges,
and the hull never lies lower than any column's own finding. A class that takes all the carpet
gives its edge to within a pixel, one that takes a third of it to within 3 px
(tests/test_field_boundary.py); the scene adds the carpet's chroma where the class takes little
of it, and where the class takes grey (a dull carpet) keeps only the colour the frame's own
carpet shows (`frame_carpet`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import cv2
import numpy as np

if TYPE_CHECKING:
    from .colors import ColorTable

COLUMNS = 32  # columns sampled across the image (assumed: every 10 px at 320, 20 px at 640)
ROW_STEP = 2  # px between sampled rows: the edge to within 2 px is enough for a ball's share
BAND = 3  # adjacent columns summed at each sampled column: a sparse class's edge, three times
# the evidence
WINDOW = 1 / 80  # assumed: of the image height, at least 3 rows, what a scan calls the field
ANY_GREEN = 0.05  # assumed: a window with more green than this shows carpet
GREEN_SHARE = 0.5  # assumed: of the carpet windows' mean green share
FIELD_SHARE = 0.5  # assumed: of their mean share of field colour (green or white)
CARPET_SHARE = 0.05  # assumed: of the image height, a gap in the carpet above a ball that ends
# the carpet's top there, unless as many carpet rows go on above it (`carpet_top`)
FRAME_CARPET = 3.0  # assumed: robust sds of a frame's own carpet colour (`frame_carpet`)


@dataclass(frozen=True)
class FieldBoundary:
    """The boundary as hull vertices: columns xs (px, rising) and rows ys (px, image rows
    growing downward); the sampled columns that saw the field at all (`seen`, px; None: every
    column between the ends), and those where the carpet goes on above the image's top
    (`above`, px: its edge out of view there, in the hull at the top row, so that an edge the
    image does not show lifts no column beside it)."""

    xs: np.ndarray
    ys: np.ndarray
    step: float  # px between sampled columns
    density: float  # the carpet class's mean share of the windows that show carpet
    above: np.ndarray = field(default_factory=lambda: np.empty(0))
    seen: np.ndarray | None = None

    def highest(self, x0: float, x1: float) -> float | None:
        """The boundary's highest row (px, smallest) over columns x0..x1: where a candidate
        hides the edge behind it, the columns beside it tell; -inf where a column within half
        a step of the range sees the carpet go on above the image. None when no sampled column
        that saw the field lies within a column step of the range (the edge is not known
        there: a hull vertex beyond a gap of columns that saw no field tells nothing)."""
        half = self.step / 2
        if np.any((self.above >= x0 - half) & (self.above <= x1 + half)):
            return -math.inf
        a, b = max(x0, self.xs[0]), min(x1, self.xs[-1])
        if self.seen is not None:
            if not np.any((self.seen >= x0 - self.step) & (self.seen <= x1 + self.step)):
                return None
        elif x0 > self.xs[-1] + self.step or x1 < self.xs[0] - self.step:
            return None
        if a > b:  # beyond the ends: the nearest end
            return float(self.ys[-1] if x0 > self.xs[-1] else self.ys[0])
        inner = self.ys[(self.xs >= a) & (self.xs <= b)]
        ends = np.interp([a, b], self.xs, self.ys)
        return float(min(ends.min(), inner.min(initial=np.inf)))


def takes_grey(colors: ColorTable, k: int) -> bool:
    """Whether colour class k of a table (`colors.ColorTable`) takes grey at its own brightness:
    a dull carpet, which a camera shows nearly grey, so that grey walls, stands and robots are
    carpet to it too."""
    y = min(255, max(0, round(colors.brightness(k))))
    return bool(colors.classify(np.array([[[y, 128, 128]]], np.uint8))[0, 0] == k)


def frame_carpet(yuv: np.ndarray, carpet: np.ndarray) -> np.ndarray:
    """Of the pixels (uint8 yuv, any shape by 3) a carpet class takes (`carpet`), those of the
    colour this frame's carpet shows: within FRAME_CARPET robust sds (1.4826 x the median
    absolute deviation, at least one code value) of their median Y, U and V. Most of what the
    class takes in a frame is carpet, so the median is the carpet's; a wall, a stand or a robot
    it also takes is brighter, darker or greyer than the carpet beside it. By histograms and
    per-channel tables: code values are bytes."""
    n = int(np.count_nonzero(carpet))
    if n < 16:
        return carpet
    at = np.flatnonzero(carpet)
    px = yuv.reshape(-1, 3).take(at, axis=0)
    codes = np.arange(256)
    z2 = np.zeros(n, np.float32)  # each taken pixel's squared robust z, summed over channels
    for c in range(3):
        counts = np.bincount(px[:, c], minlength=256)
        mid = _median_code(counts, n)
        spread = _median_code(np.bincount(np.abs(codes - mid), counts, minlength=256), n)
        table = (((codes - mid) / max(1.4826 * spread, 1.0)) ** 2).astype(np.float32)
        z2 += table.take(px[:, c])
    out = np.zeros(carpet.shape, bool)
    out.flat[at[z2 <= FRAME_CARPET * FRAME_CARPET]] = True
    return out


def _median_code(counts: np.ndarray, n: int) -> int:
    """The median of n code values from their counts per value (the lower middle for even n)."""
    return int(np.searchsorted(np.cumsum(counts), (n + 1) // 2))


@functools.cache
def sample_grid(width: int, height: int) -> tuple[np.ndarray, slice]:
    """The image columns (px) the boundary is looked for in, BAND adjacent ones around each
    sampled column (band by band), and the rows (every ROW_STEP-th)."""
    step = max(BAND, width // COLUMNS)
    centres = np.arange(step // 2, width - BAND // 2, step)
    band = np.arange(BAND) - BAND // 2
    return (centres[:, None] + band).ravel(), slice(0, height, ROW_STEP)


def field_boundary(pixels: np.ndarray, cols: np.ndarray, height: int) -> FieldBoundary | None:
    """The boundary from the sampled grid (`sample_grid` of an image `height` px tall) as an
    (H', C x BAND, 2) uint8 image of 0 or 1: carpet pixels, and every field colour's (carpet
    and lines). None when fewer than two columns show the field."""
    h = pixels.shape[0]
    rows = max(3, round(height * WINDOW / ROW_STEP))  # of the grid, a window's
    centres = cols[BAND // 2 :: BAND]
    if h < rows or len(centres) < 2:
        return None
    counts = cv2.boxFilter(
        pixels,
        cv2.CV_16U,
        (BAND, rows),
        anchor=(0, 0),
        normalize=False,
        borderType=cv2.BORDER_CONSTANT,
    )
    # each window of `rows` rows down each band of BAND columns, for every window inside
    wg, wf = (np.ascontiguousarray(counts[: h - rows + 1, ::BAND, k]) for k in (0, 1))
    n = rows * BAND  # pixels in a window
    carpet = wg > ANY_GREEN * n
    count = np.count_nonzero(carpet)
    if not count:
        return None
    # at least the shares of the carpet windows' mean (in pixel counts, as integers)
    green = int(wg[carpet].sum())
    need_g = math.ceil(GREEN_SHARE * green / count)
    need_f = math.ceil(FIELD_SHARE * int(wf[carpet].sum()) / count)
    ok = wg >= need_g
    ok &= wf >= need_f
    seen = ok.any(0)
    if np.count_nonzero(seen) < 2:
        return None
    # the row where the first such window is about half full: the edge
    first = ok.argmax(0)[seen]
    ys = np.maximum((first + rows // 2 - 1) * ROW_STEP, 0).astype(float)
    # carpet in most of a band's top row: it goes on above the image, its edge out of view
    top = pixels[0, :, 0].reshape(-1, BAND).sum(1)[seen] * 2 > BAND
    above = (first == 0) & top
    ys[above] = 0.0
    xs = centres[seen].astype(float)
    step = float(centres[1] - centres[0])
    return FieldBoundary(*_upper_hull(xs, ys), step, green / (count * n), xs[above], xs)


def _upper_hull(xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The hull of points (x rising) from above in the image (smallest rows): the convex
    chain that no point lies above."""
    hx: list[float] = []
    hy: list[float] = []
    for x, y in zip(xs.tolist(), ys.tolist()):
        # drop the last vertex while it lies on or below the chord from the one before to here
        while (
            len(hx) >= 2
            and (hx[-1] - hx[-2]) * (y - hy[-2]) - (hy[-1] - hy[-2]) * (x - hx[-2]) <= 0
        ):
            hx.pop()
            hy.pop()
        hx.append(x)
        hy.append(y)
    return np.array(hx), np.array(hy)


def share_above(
    boundary: FieldBoundary | None,
    cx: float,
    cy: float,
    r: float,
    visible: tuple[float, float] | None = None,
) -> float | None:
    """Share (0..1) of a circle's height (centre cx, cy and radius r, px) above the boundary's
    highest row within a diameter either side of its centre, or (`visible`: the columns x0, x1
    a cut blob shows) within its visible width either side of those columns where that is
    narrower (a cut blob's circle may be far wider than anything it shows); None where no
    boundary is seen."""
    a, b = cx - 2 * r, cx + 2 * r
    if visible is not None:
        x0, x1 = visible
        a, b = max(a, 2 * x0 - x1), min(b, 2 * x1 - x0)
    row = None if boundary is None or r <= 0 else boundary.highest(a, b)
    if row is None:
        return None
    return float(min(1.0, max(0.0, (row - (cy - r)) / (2 * r))))


def carpet_top(
    class_map: np.ndarray, carpet: np.ndarray, cx: float, top: float, r: float
) -> float | None:
    """The highest image row (px) up to which the carpet goes on above row `top` in the columns
    of a circle (centre column cx, radius r; `carpet`: (256,) bool, which class ids are carpet):
    rows are followed upwards while no more than two radii (at least CARPET_SHARE of the
    image's height) lack the carpet, so that lines and a ball's own shadow are crossed; a wider
    gap only where carpet rows go on above it for CARPET_SHARE of the height, so that whatever
    stands in front of the carpet (a robot, the robot's own arm) is crossed to the carpet behind
    it, and a white wall at the carpet's far edge, or a green speck beyond it, is not. None
    without carpet above the circle."""
    h, w = class_map.shape
    a, b = max(0, int(cx - r / 2)), min(w, int(cx + r / 2) + 1)
    t = min(h, max(0, int(top)))
    if t == 0 or b <= a:
        return None
    rows = np.flatnonzero(carpet.take(class_map[:t, a:b]).any(1))
    if not len(rows):
        return None
    # rows from each carpet row to the next one below it (the last: to the circle's top); the
    # walk up from the circle crosses a wide gap when the run of carpet rows above it (up to the
    # next wide gap) is long enough, and ends at the first one it cannot cross
    wide = np.flatnonzero(np.diff(rows, append=t) > max(2.0 * r, CARPET_SHARE * h)).tolist()
    k = wide[-1] + 1 if wide else 0
    for n in range(len(wide) - 1, -1, -1):
        start = wide[n - 1] + 1 if n else 0
        if wide[n] + 1 - start < CARPET_SHARE * h:
            break
        k = start
    return float(rows[k]) if k < len(rows) else None
