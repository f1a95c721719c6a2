"""Kick choice (paper Section V-B, spl-facts section 6), vectorised over kicks x directions.

A kick in a direction is *valid* when its four landing points (heading +- heading sd, distance
x (1 +- distance sd)) all land in a valid region: in the field away from the sidelines and the own
goal, or in the opponent goal between the posts less a margin. It is *blocked* when an opponent is
near its path or its landing point. Slow kicks are *refused* when an opponent is near the ball,
except opponents in the ignored angle behind the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config.field import FieldConfig
from ..config.kicks import KickProfile, KickStrategy
from .world import KickPlan

# Candidate ball directions relative to the direction of the opponent goal centre, in order of
# preference: straight at the goal first, then wider and wider.
DIRECTION_OFFSETS = np.radians([0, 15, -15, 30, -30, 45, -45, 60, -60, 90, -90, 135, -135, 180])


def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


@dataclass(frozen=True)
class KickTable:
    """A kick strategy compiled to arrays: one row per kick in the strategy's order, one column
    per candidate direction (DIRECTION_OFFSETS), four landing points each. Directions are stored
    relative to the goal direction and rotated per call, so a decision pays for no trig arrays."""

    names: tuple[str, ...]
    distance: np.ndarray          # (K,) m
    heading: np.ndarray           # (K,) rad, kick direction relative to the robot
    slow: np.ndarray              # (K,) bool
    clearance: np.ndarray         # (K,) m
    land_dist: np.ndarray         # (K, 1, 4) m: distance x (1 -+ sd) for the four points
    land_cos: np.ndarray          # (K, D, 4): cos/sin of offset +- heading sd
    land_sin: np.ndarray
    strategy: KickStrategy
    default: KickProfile

    @classmethod
    def build(cls, strategy: KickStrategy, profiles: dict[str, KickProfile]) -> "KickTable":
        ks = [profiles[n] for n in strategy.kicks]
        dist = np.array([k.distance for k in ks])
        dsd = np.array([k.distance_sd for k in ks])
        hsd = np.array([k.heading_sd for k in ks])
        heading = np.array([k.heading for k in ks])
        dh = np.stack([-hsd, -hsd, hsd, hsd], -1)                      # (K, 4)
        dd = np.stack([1 - dsd, 1 + dsd, 1 - dsd, 1 + dsd], -1)
        phi = DIRECTION_OFFSETS[None, :, None] + dh[:, None, :]
        clear = [strategy.clearance_overrides.get(n, strategy.slow_kick_clearance)
                 for n in strategy.kicks]
        return cls(tuple(strategy.kicks), dist, heading, np.array([k.slow for k in ks]),
                   np.array(clear), (dist[:, None] * dd)[:, None, :], np.cos(phi), np.sin(phi),
                   strategy, profiles[strategy.default_kick])


_OFF_COS, _OFF_SIN = np.cos(DIRECTION_OFFSETS), np.sin(DIRECTION_OFFSETS)


def segment_distance(a: tuple[float, float], bx: np.ndarray, by: np.ndarray,
                      p: np.ndarray) -> np.ndarray:
    """Distance from points p (M, 2) to the segments from a to (bx, by) (shape S); result S+(M,)."""
    abx, aby = (bx - a[0])[..., None], (by - a[1])[..., None]
    apx, apy = p[:, 0] - a[0], p[:, 1] - a[1]
    t = np.clip((apx * abx + apy * aby) / np.maximum(abx * abx + aby * aby, 1e-12), 0.0, 1.0)
    return np.hypot(apx - t * abx, apy - t * aby)


def choose_kick(table: KickTable, field: FieldConfig, ball: tuple[float, float],
                opponents: np.ndarray, kicker: tuple[float, float, float]
                ) -> tuple[KickPlan, list[str]]:
    """The kick for the chaser at pose `kicker` (x, y, theta): first valid unblocked kick in
    order, then the first valid blocked one, then the default kick towards the goal. Returns the
    plan and the reasons each rejected kick was passed over."""
    st = table.strategy
    m = st.margins
    half_l, half_w = field.length / 2, field.width / 2
    bx, by = ball
    goal_dir = math.atan2(-by, half_l - bx)
    cg, sg = math.cos(goal_dir), math.sin(goal_dir)

    # the four landing points of every kick in every direction: (K, D, 4)
    ux = cg * table.land_cos - sg * table.land_sin
    uy = sg * table.land_cos + cg * table.land_sin
    px, py = bx + table.land_dist * ux, by + table.land_dist * uy
    post = field.goal_width / 2 - m.goal_post
    # through the goal: beyond the goal line, crossing it (y = by + (L/2 - bx) uy/ux) between
    # the posts less the margin; written without the division, for ux > 0
    goal = (px >= half_l) & (np.abs(by * ux + (half_l - bx) * uy) < post * ux)
    in_field = ((np.abs(py) <= half_w - m.sideline) & (px < half_l) & (px > -half_l)
                & ((px + half_l) ** 2 + py ** 2 >= m.own_goal ** 2))
    valid = (goal | in_field).all(-1)                                   # (K, D)
    scores = goal.all(-1)

    dir_cos, dir_sin = cg * _OFF_COS - sg * _OFF_SIN, sg * _OFF_COS + cg * _OFF_SIN
    nx = bx + table.distance[:, None] * dir_cos                         # nominal landing (K, D)
    ny = by + table.distance[:, None] * dir_sin
    blocked = np.zeros(valid.shape, bool)
    refused = np.zeros((len(table.names), 1), bool)
    if len(opponents) and valid.any():
        path = segment_distance(ball, nx, ny, opponents)               # (K, D, M)
        land = np.hypot(nx[..., None] - opponents[:, 0], ny[..., None] - opponents[:, 1])
        blocked = ((path < st.path_block_width) | (land < st.landing_block_radius)).any(-1)
        near = np.hypot(opponents[:, 0] - bx, opponents[:, 1] - by)
        if not st.slow_kicks_always and near.min() < table.clearance.max():
            # slow kicks: no opponent near the ball, except those in the ignored angle behind
            # the kicker as it stands now (they cannot walk into the kick in time)
            kx, ky, kth = kicker
            to_opp = np.arctan2(opponents[:, 1] - ky, opponents[:, 0] - kx) - kth
            behind = np.cos(to_opp) < -math.cos(st.ignore_behind / 2)
            crowd = (near[None, :] < table.clearance[:, None]) & ~behind[None, :]   # (K, M)
            refused = (table.slow & crowd.any(-1))[:, None]

    usable = valid & ~refused
    free, crowded = (usable & ~blocked).tolist(), (usable & blocked).tolist()
    notes: list[str] = []
    for rows, fallback in ((free, "none"), (crowded, "blocked")):
        for i, row in enumerate(rows):
            if True in row:
                j = row.index(True)
                heading = wrap(goal_dir + float(DIRECTION_OFFSETS[j]))
                return KickPlan(kick=table.names[i], heading=heading,
                                robot_heading=wrap(heading - float(table.heading[i])),
                                landing=(float(nx[i, j]), float(ny[i, j])),
                                blocked=fallback == "blocked", goal=bool(scores[i, j]),
                                fallback=fallback), notes
            if fallback == "none":
                notes.append(f"kick {table.names[i]}: " + _why(valid[i].tolist(),
                                                                    bool(refused[i, 0])))
    d = table.default
    heading = wrap(goal_dir)
    return KickPlan(kick=st.default_kick, heading=heading, robot_heading=wrap(heading - d.heading),
                    landing=(bx + d.distance * math.cos(heading), by + d.distance * math.sin(heading)),
                    blocked=False, goal=False, fallback="default"), notes


def _why(valid: list[bool], refused: bool) -> str:
    if not any(valid):
        return "no direction lands in a valid region"
    if refused:
        return "slow kick refused: an opponent is close to the ball"
    return "blocked by an opponent in every valid direction"
