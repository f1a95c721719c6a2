"""Kick choice (paper Section V-B, spl-facts section 6), vectorised over kicks x directions.

A kick in a direction is *valid* when its four landing points (heading +- heading sd, distance
x (1 +- distance sd)) all land in a valid region: in the field away from the sidelines and the own
goal, or in the opponent goal between the posts less a margin. It is *blocked* when an opponent is
ahead on its path or near its landing point (the strategy's `block: slow`: only a slow kick, whose
path an opponent can walk into while it executes). Slow kicks are *refused* when an opponent is
near the ball, except opponents in the ignored angle behind the robot.

Candidates are the directions relative to the goal (`DIRECTION_OFFSETS`) and, when the strategy
passes, the directions to each teammate ahead of the ball and to a point ahead of it. The
strategy's `order` ranks what is taken first: `shot` (a kick whose four points all score),
`pass` (a pass that reaches an open teammate, the one gaining most ground) and `kick` (the first
valid unblocked kick; `search` says whether kicks (the 2013 rule: the first kick in the listed
order, straight at the goal first) or directions (the direction nearest the goal first, then the
first kick in order) come first); then the first valid blocked kick; then the default kick.
Of two *twin* kicks (listed kicks that send the ball alike, such as the left and right angled
walk kicks), the strategy's `twins` takes the one listed first or the one needing less turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config.field import FieldConfig
from ..config.kicks import KickStrategy
from ..geometry import wrap
from .kick_table import KickTable
from .world import KickPlan

# Candidate ball directions relative to the direction of the opponent goal centre, in order of
# preference: straight at the goal first, then wider and wider.
DIRECTION_OFFSETS = np.radians([0, 15, -15, 30, -30, 45, -45, 60, -60, 90, -90, 135, -135, 180])
# Shots also aim at these points across the goal mouth, as fractions of the half-width between
# the posts less the margin (the centre is DIRECTION_OFFSETS[0])
SHOT_AIMS = np.array([0.5, -0.5, 0.9, -0.9])
_D0, _DS = len(DIRECTION_OFFSETS), len(DIRECTION_OFFSETS) + len(SHOT_AIMS)
_RANK = {"shot": 0, "pass": 1, "kick": 2}


@dataclass(slots=True)
class _Options:
    """Every kick in every candidate direction: (K, D) arrays, D = goal directions + passes."""

    heading: np.ndarray  # (D,) ball direction, field frame
    receiver: np.ndarray  # (D,) receiving player number, 0 for none
    nx: np.ndarray  # (K, D) nominal landing point
    ny: np.ndarray
    valid: np.ndarray
    goal: np.ndarray
    blocked: np.ndarray
    usable: np.ndarray  # valid and not refused
    reaches: np.ndarray  # a pass that lands near an open receiver (False elsewhere)


def _pass_directions(
    st: KickStrategy, ball: tuple[float, float], teammates: list[tuple[int, float, float]]
) -> list[tuple[float, int, float, float]]:
    """(direction, receiver, aim x, aim y) for each teammate ahead of the ball: at the teammate
    and `lead` ahead of it."""
    p = st.passing
    bx, by = ball
    out = []
    for n, tx, ty in teammates:
        if tx < bx + p.min_gain:
            continue
        for ax in (tx, tx + p.lead) if p.lead > 0 else (tx,):
            out.append((math.atan2(ty - by, ax - bx), n, ax, ty))
    return out


def _options(
    table: KickTable,
    field: FieldConfig,
    ball: tuple[float, float],
    opponents: np.ndarray,
    kicker: tuple[float, float, float],
    teammates: list[tuple[int, float, float]],
) -> _Options:
    st = table.strategy
    m = st.margins
    half_l, half_w = field.length / 2, field.width / 2
    bx, by = ball
    goal_dir = math.atan2(-by, half_l - bx)
    # shots also aim across the goal mouth, not only at its centre (where the keeper stands)
    post = field.goal_width / 2 - m.goal_post
    aims = _pass_directions(st, ball, teammates) if "pass" in st.order else []
    heading = np.empty(_DS + len(aims))
    np.add(DIRECTION_OFFSETS, goal_dir, out=heading[:_D0])
    np.arctan2(SHOT_AIMS * post - by, half_l - bx, out=heading[_D0:_DS])
    receiver = np.zeros(len(heading), int)
    if aims:
        heading[_DS:] = [x[0] for x in aims]
        receiver[_DS:] = [x[1] for x in aims]
    dcos, dsin = np.cos(heading), np.sin(heading)

    # the four landing points of every kick in every direction: (4, K, D)
    ux = dcos * table.spread_cos - dsin * table.spread_sin
    uy = dsin * table.spread_cos + dcos * table.spread_sin
    px, py = bx + table.land_dist * ux, by + table.land_dist * uy
    in_field = np.abs(py) <= half_w - m.sideline
    # the tests below that cannot fail from where the ball lies are left out (the same result:
    # every landing point lies within the longest kick's reach of the ball)
    reach = table.reach
    if bx + reach >= half_l:
        # through the goal: beyond the goal line, crossing it (y = by + (L/2 - bx) uy/ux)
        # between the posts less the margin; written without the division, for ux > 0
        goal = (px >= half_l) & (np.abs(by * ux + (half_l - bx) * uy) < post * ux)
        in_field &= px < half_l
    else:
        goal = np.zeros(px.shape, bool)
    if bx - reach <= -half_l + m.own_goal:
        in_field &= (px > -half_l) & ((px + half_l) ** 2 + py**2 >= m.own_goal**2)
    valid = np.logical_and.reduce(goal | in_field, 0)  # (K, D); .all(0) costs a wrapper more
    nx = bx + table.distance[:, None] * dcos  # nominal landing (K, D)
    ny = by + table.distance[:, None] * dsin
    blocked, usable = np.zeros(valid.shape, bool), valid
    if len(opponents) and np.count_nonzero(valid):
        blocked = _blocked(table, ball, dcos, dsin, opponents)
        if st.block == "slow":
            blocked &= table.slow[:, None]
        refused = _refused(table, ball, opponents, kicker)
        if refused is not None:
            usable = valid & ~refused
    reaches = np.zeros(valid.shape, bool)
    if aims:
        reaches[:, _DS:] = _reaches(table, ball, aims, nx, ny, opponents)
    scores = np.logical_and.reduce(goal, 0)
    return _Options(heading, receiver, nx, ny, valid, scores, blocked, usable, reaches)


def _blocked(
    table: KickTable,
    ball: tuple[float, float],
    dcos: np.ndarray,
    dsin: np.ndarray,
    opponents: np.ndarray,
) -> np.ndarray:
    """(K, D): an opponent ahead on the kick's path (nearer to it than the path block width)
    or near its nominal landing point. Every kick in a direction runs along the same ray, so
    each opponent's distance along and across the ray is taken once per direction (M, 1, D);
    the kicks differ only in how far along it they land."""
    st = table.strategy
    w, r = st.path_block_width, st.landing_block_radius
    ox, oy = opponents[:, 0, None, None] - ball[0], opponents[:, 1, None, None] - ball[1]
    along = dcos * ox + dsin * oy  # (M, 1, D) m
    across2 = (dsin * ox - dcos * oy) ** 2
    beside = (along > 0.0) & (across2 < w * w)  # ahead of the ball, within the path's width
    beyond = along - table.distance[:, None]  # (M, K, D): past the landing point
    land2 = beyond * beyond + across2  # squared distance to the landing point
    hit = (beside & (beyond <= 0.0)) | (land2 < r * r)
    if w > r:  # past the landing point the path ends in a disc of its width
        hit |= (along > 0.0) & (land2 < w * w)
    out: np.ndarray = np.logical_or.reduce(hit, 0)
    return out


def _refused(
    table: KickTable, ball: tuple[float, float], opponents: np.ndarray, kicker: tuple
) -> np.ndarray | None:
    """(K, 1): slow kicks refused for an opponent near the ball, except those in the ignored
    angle behind the kicker as it stands now (they cannot walk into the kick in time); None
    when none is."""
    st = table.strategy
    if st.slow_kicks_always:
        return None
    bx, by = ball
    kx, ky, kth = kicker
    behind = -math.cos(st.ignore_behind / 2)
    # plain floats: a handful of opponents, most often none near
    nearest = min(
        (
            d
            for x, y in opponents.tolist()
            if (d := math.hypot(x - bx, y - by)) < table.clearance_max
            and math.cos(math.atan2(y - ky, x - kx) - kth) >= behind
        ),
        default=math.inf,
    )
    if nearest == math.inf:
        return None
    refused: np.ndarray = (table.slow & (nearest < table.clearance))[:, None]
    return refused


def _reaches(
    table: KickTable,
    ball: tuple[float, float],
    aims: list,
    nx: np.ndarray,
    ny: np.ndarray,
    opponents: np.ndarray,
) -> np.ndarray:
    """(K, P): the pass kick lands within reach of its aim point, the receiver nearer to the
    landing than any opponent by the open margin."""
    p = table.strategy.passing
    ax = np.array([a[2] for a in aims])
    ay = np.array([a[3] for a in aims])
    lx, ly = nx[:, _DS:], ny[:, _DS:]
    off = np.hypot(lx - ax, ly - ay)  # landing to aim point
    reach = off <= p.receive_radius
    if len(opponents):
        ox, oy = opponents[:, 0, None, None], opponents[:, 1, None, None]
        opp = np.hypot(lx - ox, ly - oy).min(0)  # (M, K, P): the nearest opponent to each
        reach &= opp - off >= p.open_margin
    out: np.ndarray = reach & table.passes[:, None]
    return out


def choose_kick(
    table: KickTable,
    field: FieldConfig,
    ball: tuple[float, float],
    opponents: np.ndarray,
    kicker: tuple[float, float, float],
    keep: KickPlan | None = None,
    teammates: list[tuple[int, float, float]] | None = None,
    explain: bool = True,
) -> tuple[KickPlan, list[str]]:
    """The kick for the chaser at pose `kicker` (x, y, theta), ranked by the strategy's `order`
    (module docstring), passes aimed at `teammates` (number, x, y). Returns the plan and the
    reasons each rejected kick was passed over (`explain` False: no reasons, the same plan).

    `keep` is the chaser's kick from the previous decision: while that kick in that direction is
    still usable and unblocked, and nothing of a better rank (shot before pass before kick) is,
    the chaser stays committed to it rather than turning to line up for a marginally better kick
    every decision."""
    o = _options(table, field, ball, opponents, kicker, teammates or [])
    st = table.strategy
    free = o.usable & ~o.blocked
    shot, kick = free & o.goal, free.copy()
    shot[:, _DS:] = False  # a pass that would score is still a pass
    kick[:, _D0:] = False  # plain kicks go in the goal-relative directions
    kinds = {"shot": shot, "pass": free & o.reaches, "kick": kick}

    best = None
    for kind in st.order:
        mask = kinds[kind]
        if np.count_nonzero(mask):  # cheaper than .any() on small arrays
            i, j = _pick(mask, o.nx) if kind == "pass" else _first(mask, st.search)
            if st.twins == "turn":
                i = _less_turn(table, o, mask, i, j, kicker[2])
            best = (kind, (i, j))
            break
    kept = _kept(table, o, kinds, free, keep, best[0] if best is not None else None)
    if kept is not None and keep is not None:
        note = f"kick {keep.kick} kept from the previous decision"
        return _plan(table, o, *kept, "none"), [note]
    upto = best[1][0] if best is not None else len(table.names)
    notes = [
        f"kick {name}: " + _why(o.valid[i, :_D0].tolist(), bool((o.valid[i] & ~o.usable[i]).any()))
        for i, name in enumerate(table.names[:upto] if explain else ())
        if not kinds["kick"][i].any()
    ]
    if best is not None:
        return _plan(table, o, *best[1], "none"), notes
    crowded = o.usable[:, :_D0] & o.blocked[:, :_D0]
    if crowded.any():
        return _plan(table, o, *_first(crowded, st.search), "blocked"), notes
    return _default_kick(table, field, ball), notes


def _plan(table: KickTable, o: _Options, i: int, j: int, fallback: str) -> KickPlan:
    """Kick i in direction j of the options as a plan."""
    heading = wrap(float(o.heading[j]))
    return KickPlan(
        kick=table.names[i],
        heading=heading,
        robot_heading=wrap(heading - float(table.heading[i])),
        landing=(float(o.nx[i, j]), float(o.ny[i, j])),
        blocked=fallback == "blocked",
        goal=bool(o.goal[i, j]),
        fallback=fallback,  # type: ignore[arg-type]
        receiver=int(o.receiver[j]) or None,
    )


def _kept(
    table: KickTable,
    o: _Options,
    kinds: dict,
    free: np.ndarray,
    keep: KickPlan | None,
    best: str | None,
) -> tuple[int, int] | None:
    """(kick, direction) of the previous decision's kick while it is still usable, unblocked and
    of a rank (shot, pass, kick) no worse than the best now; a kept kick may keep a shot's aim
    after it stopped scoring."""
    if keep is None or keep.kick not in table.names or keep.fallback != "none":
        return None
    i = table.names.index(keep.kick)
    # the direction of the same receiver (0: none) nearest the kept heading
    turn = np.abs((o.heading - keep.heading + math.pi) % (2 * math.pi) - math.pi)
    turn[o.receiver != (keep.receiver or 0)] = math.inf
    j = int(turn.argmin())
    if turn[j] == math.inf:
        return None
    now = {"shot": kinds["shot"][i, j], "pass": kinds["pass"][i, j], "kick": free[i, j] and j < _DS}
    kind = next((k for k in table.strategy.order if now[k]), None)
    if kind is not None and (best is None or _RANK[kind] <= _RANK[best]):
        return i, j
    return None


def _default_kick(table: KickTable, field: FieldConfig, ball: tuple[float, float]) -> KickPlan:
    """The strategy's default kick (a dribble), straight at the goal's centre."""
    d = table.default
    bx, by = ball
    heading = math.atan2(-by, field.length / 2 - bx)
    return KickPlan(
        kick=table.strategy.default_kick,
        heading=heading,
        robot_heading=wrap(heading - d.heading),
        landing=(bx + d.distance * math.cos(heading), by + d.distance * math.sin(heading)),
        blocked=False,
        goal=False,
        fallback="default",
    )


def _first(mask: np.ndarray, search: str) -> tuple[int, int]:
    """Where mask holds: the first kick in order, then its first direction in order (search
    'kick'); or the first direction in order, then its first kick (search 'direction')."""
    # the first True in row-major order is the first kick's first direction; in column-major
    # order the first direction's first kick
    k, d = mask.shape
    if search == "direction":
        j, i = divmod(int(mask.T.argmax()), k)
        return i, j
    i, j = divmod(int(mask.argmax()), d)
    return i, j


def _less_turn(table: KickTable, o: _Options, mask: np.ndarray, i: int, j: int, th: float) -> int:
    """Kick i in direction j, or its twin (the same ball, another foot or angle) when that is
    allowed too and needs less turning from the kicker's heading th (rad)."""
    t = int(table.twin[i])
    if t < 0 or not mask[t, j]:
        return i
    turn = [abs(wrap(float(o.heading[j] - table.heading[k]) - th)) for k in (i, t)]
    return t if turn[1] < turn[0] else i


def _pick(mask: np.ndarray, nx: np.ndarray) -> tuple[int, int]:
    """The pass gaining most ground (largest landing x); ties to the earlier kick."""
    gain = np.where(mask, nx, -np.inf)
    i, j = np.unravel_index(int(np.argmax(gain)), gain.shape)
    return int(i), int(j)


def _why(valid: list[bool], refused: bool) -> str:
    if not any(valid):
        return "no direction lands in a valid region"
    if refused:
        return "slow kick refused: an opponent is close to the ball"
    return "blocked by an opponent in every valid direction"
