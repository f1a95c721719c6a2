"""Colour classes compiled into a YUV lookup table (64 x 64 x 64 cells of 4 code values).

Class ids are 1..n in the config's order; 0 is unclassified. Where classes overlap, a cell goes to
the class it is most central in (Mahalanobis distance over the cut-off, or the box half-widths).
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..config.detectors import BoxColor, GaussianColor, MixtureColor

BITS = 6  # bits per channel in the table
SHIFT = 8 - BITS


@dataclass(frozen=True)
class ColorTable:
    names: tuple[str, ...]
    lut: np.ndarray  # (2**(3*BITS),) uint8 class ids
    chroma: tuple = ()  # per class: (U, V) mean and inverse covariance, or (lo, hi) box bounds

    def id(self, name: str) -> int:
        return self.names.index(name) + 1

    def chroma_near(self, yuv: np.ndarray, class_id: int, limit: float) -> np.ndarray:
        """(H, W) bool: pixels whose chroma (U, V) lies within `limit` Mahalanobis units of the
        class (within the box's U and V ranges widened by limit/3 of their half-width), whatever
        their brightness; by a 256 x 256 lookup table of (U, V) (chroma classes are narrow: no
        coarser cells)."""
        table = _chroma_table(self.chroma[class_id - 1], float(limit))
        idx = np.left_shift(yuv[..., 1], 8, dtype=np.uint16)
        idx |= yuv[..., 2]
        return table.take(idx)

    def classify(self, yuv: np.ndarray) -> np.ndarray:
        """(H, W, 3) uint8 YUV -> (H, W) uint8 class ids."""
        q = np.right_shift(yuv, SHIFT)
        idx = np.empty(q.shape[:2], np.uint32)  # built in place: 4x fewer temporaries
        np.left_shift(q[..., 0], 2 * BITS, out=idx, dtype=np.uint32)
        idx |= np.left_shift(q[..., 1], BITS, dtype=np.uint32)
        idx |= q[..., 2]
        return self.lut.take(idx)


def _centres() -> np.ndarray:
    c = (np.arange(2**BITS) << SHIFT) + (2**SHIFT - 1) / 2
    g = np.stack(np.meshgrid(c, c, c, indexing="ij"), -1)
    return g.reshape(-1, 3)


def _scores(model, pts: np.ndarray) -> np.ndarray:
    """Normalised distance of each point (<= 1 inside the class)."""
    if isinstance(model, MixtureColor):
        return np.min([_scores(c, pts) for c in model.components], axis=0)
    if isinstance(model, GaussianColor):
        inv = np.linalg.inv(np.asarray(model.covariance, dtype=float))
        d = pts - np.asarray(model.mean, dtype=float)
        return np.sqrt(np.einsum("ni,ij,nj->n", d, inv, d)) / model.max_mahalanobis
    lo = np.array([model.y[0], model.u[0], model.v[0]], dtype=float)
    hi = np.array([model.y[1], model.u[1], model.v[1]], dtype=float)
    half = np.maximum((hi - lo) / 2, 1e-9)
    # inside: within [lo, hi] on every axis (cell centres within a code value count)
    out = np.abs(pts - (lo + hi) / 2) / (half + 2**SHIFT / 2)
    return out.max(-1)


def compile_colors(colors: dict[str, GaussianColor | MixtureColor | BoxColor]) -> ColorTable:
    """The lookup table for a detector config's colour classes (cached by content)."""
    key = json.dumps([[n, c.model_dump()] for n, c in colors.items()])
    return _compile(key)


@functools.lru_cache(maxsize=64)
def _compile(key: str) -> ColorTable:
    kinds: dict[str, Any] = {"gaussian": GaussianColor, "mixture": MixtureColor, "box": BoxColor}
    models = {n: kinds[c["model"]].model_validate(c) for n, c in json.loads(key)}
    pts = _centres()
    best = np.full(len(pts), np.inf)
    lut = np.zeros(len(pts), np.uint8)
    for i, model in enumerate(models.values(), start=1):
        s = _scores(model, pts)
        take = (s <= 1.0) & (s < best)
        lut[take] = i
        best[take] = s[take]
    return ColorTable(tuple(models), lut, tuple(_chroma(m) for m in models.values()))


_CHROMA_TABLES: dict = {}


def _chroma_table(chroma: tuple, limit: float) -> np.ndarray:
    """(256 * 256,) bool over (U, V): inside the class's chroma within `limit`."""
    key = (id(chroma), limit)
    hit = _CHROMA_TABLES.get(key)
    if hit is not None and hit[0] is chroma:
        return hit[1]
    c = np.arange(256, dtype=float)
    uv = np.stack(np.meshgrid(c, c, indexing="ij"), -1).reshape(-1, 2)
    inside = _chroma_inside(chroma, uv, limit)
    if len(_CHROMA_TABLES) > 64:
        _CHROMA_TABLES.clear()
    _CHROMA_TABLES[key] = (chroma, inside)
    return inside


def _chroma_inside(chroma: tuple, uv: np.ndarray, limit: float) -> np.ndarray:
    kind, a, b = chroma
    if kind == "mixture":
        return np.any([_chroma_inside(part, uv, limit) for part in a], axis=0)
    if kind == "gaussian":
        d = uv - a
        return np.einsum("ni,ij,nj->n", d, b, d) <= limit * limit
    half = (b - a) / 2 * (1 + limit / 3)
    return (np.abs(uv - (a + b) / 2) <= half).all(-1)


def _chroma(model) -> tuple:
    if isinstance(model, MixtureColor):
        return "mixture", [_chroma(c) for c in model.components], None
    if isinstance(model, GaussianColor):
        cov = np.asarray(model.covariance, dtype=float)[1:, 1:]
        return "gaussian", np.asarray(model.mean[1:], np.float32), np.linalg.inv(cov)
    return (
        "box",
        np.array([model.u[0], model.v[0]], float),
        np.array([model.u[1], model.v[1]], float),
    )


def scaled_colors(colors: dict, gain: float) -> dict:
    """The colour classes as seen under a lighting gain: Y and the chroma offsets (U - 128,
    V - 128) of every mean (box: every bound) scale by the gain, covariances by its square."""
    if gain == 1.0:
        return colors

    def one(c):
        if isinstance(c, MixtureColor):
            return c.model_copy(update={"components": [one(x) for x in c.components]})
        if isinstance(c, GaussianColor):
            y, u, v = c.mean
            cov = tuple(tuple(gain * gain * x for x in row) for row in c.covariance)
            mean = (gain * y, 128 + gain * (u - 128), 128 + gain * (v - 128))
            return c.model_copy(update={"mean": mean, "covariance": cov})
        return c.model_copy(
            update={
                "y": tuple(min(255.0, gain * b) for b in c.y),
                "u": tuple(128 + gain * (b - 128) for b in c.u),
                "v": tuple(128 + gain * (b - 128) for b in c.v),
            }
        )

    return {n: one(c) for n, c in colors.items()}


def estimate_gain(yuv: np.ndarray, reference, auto) -> float:
    """The frame's lighting gain relative to the reference class (Gaussian or mixture: its first
    component), from every 4th pixel: for pixel brightness Y the gain Y / mean Y predicts its
    chroma; pixels whose chroma matches the prediction within 3 sd (scaled) vote; the median
    vote, rounded to the step and clamped. 1.0 when under 2% of the pixels vote."""
    ref = reference.components[0] if isinstance(reference, MixtureColor) else reference
    if not isinstance(ref, GaussianColor):
        return 1.0
    px = yuv[::4, ::4].reshape(-1, 3).astype(np.float32)
    my, mu, mv = ref.mean[0], ref.mean[1] - 128, ref.mean[2] - 128
    g = px[:, 0] / max(my, 1.0)
    du, dv = px[:, 1] - 128 - g * mu, px[:, 2] - 128 - g * mv
    su, sv = math.sqrt(ref.covariance[1][1]), math.sqrt(ref.covariance[2][2])
    gy = np.maximum(g, 0.2)
    vote = (np.abs(du) <= 3 * su * gy) & (np.abs(dv) <= 3 * sv * gy)
    vote &= (g >= auto.min) & (g <= auto.max)
    if vote.sum() < 0.02 * len(px):
        return 1.0
    gain = float(np.median(g[vote]))
    return min(auto.max, max(auto.min, round(gain / auto.step) * auto.step))
