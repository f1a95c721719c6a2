"""Where robots may stand: legal kickoff places and a minimum separation between the targets of
one decision (field frame, metres)."""

from __future__ import annotations

import math

from ..config.field import FieldConfig
from ..config.formations import KickoffPlacement

# directions tried when a target must step aside (every 15 deg)
_RING = [(math.cos(math.radians(a)), math.sin(math.radians(a))) for a in range(0, 360, 15)]


def kickoff_position(
    x: float, y: float, own_kickoff: bool, field: FieldConfig, ko: KickoffPlacement
) -> tuple[float, float]:
    """A legal place to wait for a kickoff: in the own half and, when the opponent kicks off,
    outside the centre circle (simplified SPL rules)."""
    x = min(x, -ko.own_half_margin)
    r = field.center_circle_diameter / 2 + ko.circle_margin
    if not own_kickoff and math.hypot(x, y) < r:
        scale = r / max(math.hypot(x, y), 1e-9)
        x, y = x * scale, y * scale
    return x, y


def separate(
    points: list[tuple[float, float]],
    min_separation: float,
    field: FieldConfig,
    opponent_kickoff: bool = False,
    kickoff: KickoffPlacement | None = None,
) -> list[tuple[float, float]]:
    """The points in order of importance, each later one moved as little as it takes to stand at
    least `min_separation` from every earlier one, inside the field and, while waiting for a
    kickoff, in a legal kickoff place. The first point never moves."""
    half_l, half_w = field.length / 2, field.width / 2
    gap = min_separation * (1 + 1e-6)

    def legal(x: float, y: float) -> tuple[float, float]:
        if kickoff is not None:
            x, y = kickoff_position(x, y, not opponent_kickoff, field, kickoff)
        return min(max(x, -half_l), half_l), min(max(y, -half_w), half_w)

    def fits(c: tuple[float, float]) -> bool:
        for q in out:
            if (c[0] - q[0]) ** 2 + (c[1] - q[1]) ** 2 < min2:
                return False
        return True

    min2 = min_separation * min_separation
    out: list[tuple[float, float]] = []
    for i, p in enumerate(points):
        p = (p[0], p[1])
        if i == 0 or fits(p):
            out.append(p)
            continue
        # usually stepping straight away from the one robot in the way is enough
        near = min(out, key=lambda q: (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2)
        d = math.dist(p, near)
        if d > 1e-9:
            step = legal(near[0] + gap * (p[0] - near[0]) / d, near[1] + gap * (p[1] - near[1]) / d)
            if fits(step):
                out.append(step)
                continue
        candidates = [
            legal(q[0] + r * c, q[1] + r * s_)
            for q in out
            for c, s_ in _RING
            for r in (gap, 2 * gap)
        ]
        good = [c for c in candidates if fits(c)]
        out.append(min(good, key=lambda c: math.dist(c, p)) if good else p)
    return out
