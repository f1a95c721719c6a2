"""Shadows for the renderer: soft discs of the floor that get less light (a robot's shadow, a
dark corner), and each ball's contact shadow on the carpet under it. Light comes from above, so a
shadow darkens everything seen over its disc, whatever its height."""

from __future__ import annotations

import numpy as np

from ..config.scene import Shadow
from .shapes import MATERIALS, Shape

# the carpet and what is painted on it: where a ball's contact shadow falls
_GROUND = np.array([MATERIALS[m] for m in ("carpet", "line", "floor")], np.uint8)
CONTACT_WIDTH = 1.0  # sd of a contact shadow, in ball radii (assumed: soft light from above)


def light_factor(
    o: np.ndarray,
    d: np.ndarray,
    depth: np.ndarray,
    material: np.ndarray,
    shadows: list[Shadow],
    balls: list[Shape],
    contact: float,
) -> np.ndarray | None:
    """(N,) float32 share of the light each pixel's ray hit gets (1: unshadowed), or None when
    nothing casts a shadow. `o` camera position, `d` (N, 3) rays, `depth` their hit distances
    (inf: the sky), all in the field frame (m)."""
    balls = [b for b in balls if contact > 0 and b.centre[2] <= b.radius * 1.01]
    if not shadows and not balls:
        return None
    hit = np.flatnonzero(np.isfinite(depth))
    xy = o[:2].astype(np.float32) + depth[hit, None] * d[hit, :2]
    light = np.ones(len(d), np.float32)
    lit = np.ones(len(hit), np.float32)
    for s in shadows:
        r = np.hypot(xy[:, 0] - s.position[0], xy[:, 1] - s.position[1])
        half = s.softness / 2
        inside = np.clip((s.radius + half - r) / max(s.softness, 1e-6), 0.0, 1.0)
        lit *= 1.0 - np.float32(s.strength) * inside
    if balls:
        ground = np.isin(material[hit], _GROUND)
        for b in balls:
            r2 = (xy[:, 0] - b.centre[0]) ** 2 + (xy[:, 1] - b.centre[1]) ** 2
            sd2 = (CONTACT_WIDTH * b.radius) ** 2
            lit *= np.where(ground, 1.0 - np.float32(contact) * np.exp(-r2 / (2 * sd2)), 1.0)
    light[hit] = lit
    return light
