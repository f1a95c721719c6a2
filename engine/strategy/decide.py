"""`decide(config, world, previous, seed) -> Decision`: one whole team decision, a pure function.

Bids pick the chaser; the rules for score and time adjust the formation; the ball's area picks the
support roles in order of importance, cut to the players there are; robots are matched to role
targets; the chaser's kick is chosen; at a set play the best candidate play runs.
"""

from __future__ import annotations

import math
import random
from typing import Any

import numpy as np

from ..config import TeamConfig
from .bids import elect_chaser
from .kicking import KickTable, choose_kick, wrap
from .roles import apply_rules, assign, keeper_target, pick_area, role_target
from .set_plays import choose_set_play, current_trigger
from .world import Decision, KickPlan, PassIntention, RobotDecision, WorldSnapshot


class Strategy:
    """A formation compiled for fast decisions. Immutable after construction."""

    def __init__(self, config: TeamConfig, formation: str | None = None):
        name = formation or config.team.formation
        if name not in config.formations:
            raise KeyError(f"unknown formation '{name}'; known: {', '.join(sorted(config.formations))}")
        self.config = config
        self.name = name
        self.formation = config.formations[name]
        self.field = config.field
        self.kick_tables = {n: KickTable.build(s, config.kick_profiles)
                            for n, s in config.kick_strategies.items()}

    def decide(self, world: WorldSnapshot, previous: Decision | None = None,
               seed: int = 0) -> Decision:
        f, field = self.formation, self.field
        rng = random.Random(seed)
        notes: list[str] = []
        plan = apply_rules(f, world.game)
        ball = world.ball or _freshest_ball(world)
        if ball is None:
            notes.append("ball unknown: roles placed for a ball at the centre")
        b = ball or (0.0, 0.0)

        prev_chaser = previous.chaser if previous is not None else None
        chaser, bids, note = elect_chaser(world, f.chaser, f.keeper, prev_chaser)
        if note:
            notes.append(note)

        bid = f.chaser
        available = [r for r in world.robots
                     if not r.penalised and r.last_heard <= bid.not_heard_after]
        keeper = next((r for r in available if r.number == f.keeper.number and
                       r.number != chaser), None)
        support = [r for r in available if r.number != chaser and r is not keeper]

        trigger = current_trigger(world.game)
        kickoff_hold = world.game.state in ("ready", "set")
        if trigger == "own_kickoff" and f.kickoff_roles:
            area_name, role_list = "kickoff", list(f.kickoff_roles)
        else:
            area = pick_area(plan.areas, b)
            area_name, role_list = area.name, list(area.roles)
        spare = [r for r in plan.roles if r not in role_list]
        wanted = (role_list + spare)[:len(support)]
        targets = [(name, *role_target(plan.roles[name], b, field)) for name in wanted]
        players = [(r.number, r.pose[0], r.pose[1]) for r in support[:len(targets)]]
        role_of = assign(players, targets, f.assignment)
        target_of = {name: (x, y) for name, x, y in targets}
        if f.role_hysteresis > 0 and previous is not None:
            role_of = _keep_roles(role_of, previous, players, target_of, f.role_hysteresis)

        decided: dict[int, Any] = {}
        kick_plan = None
        approach = None   # a chaser far from the ball heads for it facing the goal
        if chaser is not None:
            kicker = next(r.pose for r in world.robots if r.number == chaser)
            if math.hypot(b[0] - kicker[0], b[1] - kicker[1]) <= f.kick_planning_range:
                opponents = np.array(world.opponents, dtype=float).reshape(-1, 2)
                kick_plan, kick_notes = choose_kick(self.kick_tables[plan.kick_strategy], field,
                                                    b, opponents, kicker)
                notes += kick_notes
            else:
                approach = math.atan2(-b[1], field.length / 2 - b[0])
                notes.append(f"chaser {chaser} is {math.hypot(b[0] - kicker[0], b[1] - kicker[1]):.2f}"
                             f" m from the ball: kick chosen within {f.kick_planning_range:.2f} m")

        set_play = None
        scores: dict[str, float] = {}
        pass_intention = None
        if trigger is not None and chaser is not None:
            prev_play = previous.set_play if previous is not None else None
            play, scores, play_notes = choose_set_play(
                f.set_plays, self.config.set_plays, trigger, world, b, role_of, chaser,
                self.config.kick_profiles, prev_play, rng)
            notes += play_notes
            if play is not None:
                set_play = play.name
                prof = self.config.kick_profiles[play.kicker_kick]
                kick_plan = KickPlan(
                    kick=play.kicker_kick, heading=wrap(play.heading),
                    robot_heading=wrap(play.heading - prof.heading), landing=play.landing,
                    blocked=False, goal=False, fallback="none")
                for n, point in play.moves.items():
                    decided[n] = point
                if play.receiver is not None:
                    pass_intention = PassIntention(
                        passer=chaser, receiver=play.receiver, target=play.landing)
                    decided[play.receiver] = play.landing

        robots = []
        for r in world.robots:
            x, y, theta = r.pose
            if r.penalised or r.last_heard > bid.not_heard_after:
                robots.append(RobotDecision(number=r.number, role="unavailable",
                                            target=(x, y, theta), kick=None))
                continue
            if r.number == chaser:
                facing = kick_plan.robot_heading if kick_plan is not None else approach
                cx, cy = b
                if kickoff_hold:  # wait for the whistle behind the ball, or outside the circle
                    back = 0.15 if world.game.kickoff == "own" else field.center_circle_diameter / 2 + 0.1
                    cx -= back * math.cos(facing)
                    cy -= back * math.sin(facing)
                robots.append(RobotDecision(number=r.number, role="chaser",
                                            target=(cx, cy, facing), kick=kick_plan))
                continue
            if r is keeper:
                role, (tx, ty) = "keeper", keeper_target(f.keeper, ball, field)
            elif r.number in role_of:
                role = role_of[r.number]
                tx, ty = target_of[role]
            else:
                role, tx, ty = "unassigned", x, y
            if r.number in decided:
                tx, ty = decided[r.number]
            if kickoff_hold:
                tx, ty = kickoff_position(tx, ty, world.game.kickoff == "own", field)
            robots.append(RobotDecision(
                number=r.number, role=role, target=(tx, ty, math.atan2(b[1] - ty, b[0] - tx)),
                kick=None))
        return Decision(
            robots=robots, chaser=chaser, bids=bids, area=area_name, rules=plan.rules,
            kick_strategy=plan.kick_strategy, set_play=set_play, set_play_scores=scores,
            pass_intention=pass_intention, notes=notes)


def _keep_roles(new: dict[int, str], previous: Decision, players: list, target_of: dict,
                margin: float) -> dict[int, str]:
    """The previous assignment when it covers the same robots and roles and its total walk is
    within `margin` of the new one's (role hysteresis)."""
    before = {r.number: r.role for r in previous.robots if r.number in new}
    if sorted(before) != sorted(new) or sorted(before.values()) != sorted(new.values()):
        return new
    pos = {n: (x, y) for n, x, y in players}

    def walk(mapping: dict[int, str]) -> float:
        return sum(math.hypot(pos[n][0] - target_of[r][0], pos[n][1] - target_of[r][1])
                   for n, r in mapping.items())

    return before if walk(before) <= walk(new) + margin else new


def kickoff_position(x: float, y: float, own_kickoff: bool, field) -> tuple[float, float]:
    """A legal place to wait for a kickoff: in the own half and, when the opponent kicks off,
    outside the centre circle (simplified SPL rules)."""
    x = min(x, -0.25)
    r = field.center_circle_diameter / 2 + 0.1
    if not own_kickoff and math.hypot(x, y) < r:
        scale = r / max(math.hypot(x, y), 1e-9)
        x, y = x * scale, y * scale
    return x, y


def _freshest_ball(world: WorldSnapshot) -> tuple[float, float] | None:
    seen = [r for r in world.robots if r.ball is not None and not r.penalised]
    if not seen:
        return None
    return min(seen, key=lambda r: r.ball_age).ball


_CACHE: dict[tuple[int, str | None], tuple[TeamConfig, Strategy]] = {}


def decide(config: TeamConfig, world: WorldSnapshot, previous: Decision | None = None,
           seed: int = 0, formation: str | None = None) -> Decision:
    """One team decision: a pure function of its arguments (the compiled formation is cached)."""
    key = (id(config), formation)
    hit = _CACHE.get(key)
    if hit is None or hit[0] is not config:
        if len(_CACHE) > 32:
            _CACHE.clear()
        hit = _CACHE[key] = (config, Strategy(config, formation))
    return hit[1].decide(world, previous, seed)
