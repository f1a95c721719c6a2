"""Plane geometry shared by the strategy, the simulator and vision scoring (metres, radians)."""

from __future__ import annotations

import math

import numpy as np


def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


def path_distance(
    a: tuple[float, float], bx: np.ndarray, by: np.ndarray, p: np.ndarray
) -> np.ndarray:
    """Distance from points p (M, 2) to the paths from a to (bx, by) (shape S); result S+(M,).

    Only what lies ahead along a path is near it: a point whose projection falls behind the
    start `a` (an opponent behind the ball, for a kick) is infinitely far from that path."""
    abx, aby = (bx - a[0])[..., None], (by - a[1])[..., None]
    apx, apy = p[:, 0] - a[0], p[:, 1] - a[1]
    along = (apx * abx + apy * aby) / np.maximum(abx * abx + aby * aby, 1e-12)
    t = np.clip(along, 0.0, 1.0)
    d = np.hypot(apx - t * abx, apy - t * aby)
    return np.where(along > 0.0, d, np.inf)
