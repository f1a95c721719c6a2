"""Set plays (paper Section V-A): each candidate is scored from where teammates and opponents
stand; the best valid one runs, and teammates follow the chaser's announced choice."""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..config.kicks import KickProfile
from ..config.set_plays import SetPlayConfig
from ..geometry import path_distance
from .world import GameInfo, WorldSnapshot


def current_trigger(game: GameInfo) -> str | None:
    """The set-play trigger in force: a set play from the game controller, or our kickoff
    during ready/set."""
    if game.set_play is not None:
        return game.set_play
    if game.kickoff == "own" and game.state in ("ready", "set"):
        return "own_kickoff"
    return None


@dataclass(frozen=True)
class PlannedPlay:
    """A set play instantiated for the current positions."""

    name: str
    score: float
    kicker_kick: str
    heading: float  # ball direction, field frame (rad)
    landing: tuple[float, float]
    receiver: int | None
    moves: dict[int, tuple[float, float]]


def plan_set_play(
    name: str,
    play: SetPlayConfig,
    world: WorldSnapshot,
    ball: tuple[float, float],
    role_of_robot: dict[int, str],
    chaser: int,
    profiles: dict[str, KickProfile],
    rng: random.Random,
    repeat: bool,
) -> tuple[PlannedPlay | None, str]:
    """Instantiate and score one set play; (None, why) when it is not valid now."""
    positions = {r.number: (r.pose[0], r.pose[1]) for r in world.robots if not r.penalised}
    mates = [p for n, p in positions.items() if n != chaser]
    for i, pre in enumerate(play.preconditions):
        pts = mates if pre.who == "teammate" else world.opponents
        count = sum(1 for p in pts if pre.region.contains(p[0], p[1]))
        if count < pre.min_count or (pre.max_count is not None and count > pre.max_count):
            return None, f"set play {name}: precondition {i + 1} ({pre.who}s in region) not met"
    robot_of_role = {role: n for n, role in role_of_robot.items()}
    robot_of_role["chaser"] = chaser
    sc = play.scoring
    score = sc.base + (rng.gauss(0.0, sc.random_sd) if sc.random_sd > 0 else 0.0)
    kick = heading = landing = receiver = None
    moves: dict[int, tuple[float, float]] = {}
    for part in play.participants:
        who = robot_of_role.get(part.role)
        if who is None:
            return None, f"set play {name}: role {part.role} is not filled"
        act = part.action
        if act.move_to is not None:
            moves[who] = act.move_to
            continue
        if act.pass_to is not None:
            receiver = robot_of_role.get(act.pass_to)
            if receiver is None:
                return None, f"set play {name}: no {act.pass_to} to receive the pass"
        heading = _kick_heading(act, ball, positions, receiver)
        kick = act.kick
        if kick is None:  # pragma: no cover - the set play model requires a kick here
            return None, f"set play {name}: the chaser has no kick"
        d = profiles[kick].distance
        landing = (ball[0] + d * math.cos(heading), ball[1] + d * math.sin(heading))
        score -= _blocked_penalty(sc, world.opponents, ball, landing, receiver is not None)
    if kick is None or heading is None or landing is None:
        return None, f"set play {name}: the chaser has no kick"
    if repeat:
        score = score * sc.repeat_preference if score > 0 else score / sc.repeat_preference
    return PlannedPlay(name, score, kick, heading, landing, receiver, moves), ""


def _kick_heading(
    act: Any, ball: tuple[float, float], positions: dict, receiver: int | None
) -> float:
    """The set play kick's direction (rad): at its target, at its heading (mirrored towards the
    receiver's side), or at the receiver."""
    if act.target is not None:
        return math.atan2(act.target[1] - ball[1], act.target[0] - ball[0])
    if act.heading is not None:
        h = float(act.heading)
        if receiver is not None and (positions[receiver][1] - ball[1]) * h < 0:
            return -h  # mirror towards the receiver's side
        return h
    rx, ry = positions[receiver]
    return math.atan2(ry - ball[1], rx - ball[0])


def _blocked_penalty(
    sc: Any,
    opponents: list,
    ball: tuple[float, float],
    landing: tuple[float, float],
    has_receiver: bool,
) -> float:
    """The score lost to opponents on the kick's path or at the receiver's landing point."""
    if not opponents:
        return 0.0
    penalty = 0.0
    opp = np.asarray(opponents, float)
    path = path_distance(ball, np.array(landing[0]), np.array(landing[1]), opp)
    if path.min() < sc.block_radius:
        penalty += sc.blocked_kick_penalty
    if has_receiver and any(
        math.hypot(o[0] - landing[0], o[1] - landing[1]) < sc.block_radius for o in opponents
    ):
        penalty += sc.blocked_receiver_penalty
    return penalty


def choose_set_play(
    names: list[str],
    plays: dict[str, SetPlayConfig],
    trigger: str,
    world: WorldSnapshot,
    ball: tuple[float, float],
    role_of_robot: dict[int, str],
    chaser: int,
    profiles: dict[str, KickProfile],
    previous: str | None,
    rng: random.Random,
) -> tuple[PlannedPlay | None, dict[str, float], list[str]]:
    """The best valid set play for the trigger (or the chaser's announced one), all scores, and
    notes on the invalid ones."""
    planned: dict[str, PlannedPlay] = {}
    notes: list[str] = []
    for name in names:
        play = plays[name]
        if play.trigger != trigger:
            continue
        p, why = plan_set_play(
            name, play, world, ball, role_of_robot, chaser, profiles, rng, repeat=name == previous
        )
        if p is None:
            notes.append(why)
        else:
            planned[name] = p
    scores = {n: p.score for n, p in planned.items()}
    if not planned:
        return None, scores, notes
    announced = world.announced_set_play
    if announced in planned:
        notes.append(f"following the chaser's announced set play {announced}")
        return planned[announced], scores, notes
    best = max(planned.values(), key=lambda p: (p.score, p.name))
    return best, scores, notes
