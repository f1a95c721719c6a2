"""Faults in the simulator: penalties and hardware failures take robots out for a while, contact
between robots makes them fall. Parameters: `sim.faults` and the robot profile's get-up time."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .teams import Robot, Team

if TYPE_CHECKING:
    from .game import Game


def faults(game: Game, cdt: float) -> None:
    fl, t = game.sim.faults, game.t
    draws = iter(game.rng.random(sum(len(tm.robots) for tm in game.teams.values())).tolist())
    penalty = fl.penalty_rate / 60.0 * cdt  # chance of a penalty this tick
    out = (fl.penalty_rate + fl.failure_rate) / 60.0 * cdt  # of a penalty or a failure
    for name, team in game.teams.items():
        for r in team.robots.values():
            u = next(draws)
            if r.out_until > t:
                continue
            if r.out_kind is not None:  # back in the game
                key = (name, r.number)
                r.out_kind = None
                x, y = -game.field.length / 4, game.field.width / 2
                wx, wy = team.to_world(x, y if r.number % 2 else -y)
                game.physics.place_robot(
                    key,
                    wx,
                    wy,
                    team.heading_to_world(-math.pi / 2 if r.number % 2 else math.pi / 2),
                )
                game.event("returns", team=name, robot=r.number)
                continue
            if u >= out:
                continue
            if u < penalty:
                take_out(game, team, r, "penalty", fl.penalty_time)
            else:
                take_out(game, team, r, "failure", fl.failure_time)
    for a, b in list(game.physics.touching):
        for key in (a, b):
            r = game.teams[key[0]].robots[key[1]]
            if (
                r.fallen_until <= game.t
                and r.out_until <= game.t
                and game.rng.random() < fl.fall_rate * cdt
            ):
                r.fallen_until = game.t + game.profiles[key[0]].getup_time
                r.kick = None
                game.teams[key[0]].stats.falls += 1
                game.event("fall", team=key[0], robot=key[1])


def take_out(game: Game, team: Team, r: Robot, kind: str, duration: float) -> None:
    r.out_until, r.out_kind, r.kick = game.t + duration, kind, None
    r.decision = None
    game.physics.remove_robot((team.name, r.number))
    if kind == "penalty":
        team.stats.penalties += 1
    else:
        team.stats.failures += 1
    team.waiting_refill.append(game.t)
    game.event(kind, team=team.name, robot=r.number, until=round(r.out_until, 2))
