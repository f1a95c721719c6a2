"""Support roles: the field area by ball position, role targets from ball-relative offsets, and
the matching of robots to roles (paper Section V-A)."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..config.field import FieldConfig
from ..config.formations import Area, FormationConfig, Keeper, Role, RuleCondition
from .world import GameInfo, PreviousDecision, Side


@dataclass(slots=True)
class Plan:
    """The formation after the score/time rules: areas, role offsets, kick strategy."""

    areas: list[Area]
    roles: dict[str, Role]
    kick_strategy: str
    rules: list[str]


def rule_holds(when: RuleCondition, game: GameInfo) -> bool:
    diff = game.score[0] - game.score[1]
    checks: tuple[tuple[Any, Callable[[Any], bool]], ...] = (
        (when.score_diff_max, lambda v: diff <= v),
        (when.score_diff_min, lambda v: diff >= v),
        (when.seconds_remaining_max, lambda v: game.seconds_remaining <= v),
        (when.seconds_remaining_min, lambda v: game.seconds_remaining >= v),
        (when.half, lambda v: game.half == v),
        (when.state, lambda v: game.state == v),
    )
    return all(test(value) for value, test in checks if value is not None)


def apply_rules(formation: FormationConfig, game: GameInfo) -> Plan:
    """Apply every rule that holds, in order (later rules override earlier ones)."""
    areas, roles, strategy, fired = (
        list(formation.areas),
        dict(formation.roles),
        formation.kick_strategy,
        [],
    )
    for rule in formation.rules:
        if not rule_holds(rule.when, game):
            continue
        fired.append(rule.name)
        eff = rule.then
        if eff.areas is not None:
            areas = list(eff.areas)
        if eff.roles:
            areas = [
                a.model_copy(update={"roles": eff.roles[a.name]}) if a.name in eff.roles else a
                for a in areas
            ]
        for name, offset in (eff.offsets or {}).items():
            roles[name] = roles[name].model_copy(update={"offset": offset})
        if eff.kick_strategy is not None:
            strategy = eff.kick_strategy
    return Plan(areas, roles, strategy, fired)


def pick_area(
    areas: list[Area],
    ball: tuple[float, float],
    previous: str | None = None,
    hysteresis: float = 0.0,
) -> Area:
    """The first area containing the ball; the previous decision's area while the ball is
    within `hysteresis` (m, along x or y) of where that area would be picked."""
    if previous is not None and hysteresis > 0:
        bx, by = ball
        for near in (
            (bx - hysteresis, by),
            (bx + hysteresis, by),
            (bx, by - hysteresis),
            (bx, by + hysteresis),
        ):
            area = pick_area(areas, near)
            if area.name == previous:
                return area
    for area in areas:
        if area.ball_x.contains(ball[0]) and area.ball_y.contains(ball[1]):
            return area
    return areas[-1]  # validation guarantees the last area matches any ball; kept for safety


def role_target(
    role: Role,
    ball: tuple[float, float],
    field: FieldConfig,
    offset: tuple[float, float] | None = None,
    side: Side | None = None,
) -> tuple[float, float]:
    """Where a role stands for a ball position (field frame, m); `offset` replaces the role's
    own offset (an area's); `side` (1 left, -1 right; default the ball's) is the side a
    ball_side role takes."""
    bx, by = ball
    ox, oy = offset or role.offset
    x = bx + ox
    if role.max_upfield is not None:
        x = min(x, bx + role.max_upfield)
    x = role.x_clamp.clamp(x)
    side = side or ball_side(by, None, 0.0)
    y = {
        "ball_side": side * abs(oy),
        "opposite_side": -side * abs(oy),
        "fixed": oy,
        "follow_ball": by + oy,
    }[role.y_rule]
    if role.goal_shadow:
        y = shadow_y(x, ball, field)
    y = role.y_clamp.clamp(y)
    half_l, half_w = field.length / 2, field.width / 2
    return min(max(x, -half_l), half_l), min(max(y, -half_w), half_w)


def ball_side(by: float, previous: Side | None, hysteresis: float) -> Side:
    """The side of the field (1 left, -1 right) for a ball at y = `by` (m): the previous side
    until the ball lies `hysteresis` m beyond the centre line on the other."""
    if previous is not None and by * previous > -hysteresis:
        return previous
    return 1 if by >= 0 else -1


def shadow_y(x: float, ball: tuple[float, float], field: FieldConfig) -> float:
    """y on the line from the ball to the own goal centre, at x: where a defender blocks a shot."""
    gx = -field.length / 2
    bx, by = ball
    if bx - gx < 1e-6:
        return by
    t = min(max((x - gx) / (bx - gx), 0.0), 1.0)
    return t * by


def keeper_target(
    keeper: Keeper, ball: tuple[float, float] | None, field: FieldConfig
) -> tuple[float, float]:
    hx, hy = keeper.home
    if keeper.goal_shadow and ball is not None:
        limit = field.goal_width / 2
        hy = min(max(shadow_y(hx, ball, field), -limit), limit)
    return hx, hy


def assign(
    players: list[tuple[int, float, float]], targets: list[tuple[str, float, float]], method: str
) -> dict[int, str]:
    """Match players (number, x, y) to role targets (role, x, y), one to one.
    dominant_axis: both sorted by x along the field (the paper's method); min_max_walk: the
    assignment whose walks, sorted longest first, are lexicographically smallest."""
    if len(players) != len(targets):
        raise ValueError("assign needs as many players as targets")
    if method == "dominant_axis":
        ps = sorted(players, key=lambda p: (p[1], p[2], p[0]))
        ts = sorted(targets, key=lambda t: (t[1], t[2], t[0]))
        return {p[0]: t[0] for p, t in zip(ps, ts)}
    best_key, best = None, None
    for perm in itertools.permutations(range(len(targets))):
        walks = sorted(
            (math.hypot(p[1] - targets[j][1], p[2] - targets[j][2]) for p, j in zip(players, perm)),
            reverse=True,
        )
        key = [round(w, 9) for w in walks]
        if best_key is None or key < best_key:
            best_key, best = key, perm
    return {p[0]: targets[j][0] for p, j in zip(players, best or ())}


def keep_roles(
    new: dict[int, str],
    prev: PreviousDecision,
    players: list,
    target_of: dict,
    margin: float,
    method: str,
) -> dict[int, str]:
    """The previous assignment as far as it still holds, when its total walk is within `margin`
    of the new one's (role hysteresis): each robot keeps its previous role while that role is
    still wanted; robots without one (the old chaser, one back in the game) take the roles left
    free (the new chaser's, a new area's), matched by the formation's `assignment`. So a chaser
    change is a handover - the old chaser takes the new chaser's place - not a re-shuffle."""
    wanted = set(new.values())
    kept = {n: r for n, r in prev.roles.items() if n in new and r in wanted}
    taken = set(kept.values())
    rest = [p for p in players if p[0] not in kept]
    free = [(r, target_of[r][0], target_of[r][1]) for r in new.values() if r not in taken]
    candidate = {**kept, **assign(rest, free, method)} if rest else kept
    pos = {n: (x, y) for n, x, y in players}

    def walk(mapping: dict[int, str]) -> float:
        return sum(
            math.hypot(pos[n][0] - target_of[r][0], pos[n][1] - target_of[r][1])
            for n, r in mapping.items()
        )

    return candidate if walk(candidate) <= walk(new) + margin else new
