"""The referee in the simulator: kickoffs, goals, balls out of play, the game state each team is
told, possession and pass outcomes (simplified SPL rules, documented in the README).
Parameters: `sim.game`, `sim.referee` and the field."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, cast

from ..strategy import GameInfo
from .teams import Team

if TYPE_CHECKING:
    from .game import Game

PASS_TIMEOUT = 8.0  # s: a pass nobody else has touched by then counts neither way (a metric)


def kickoff(game: Game, kicking: str) -> None:
    """Place both teams for a kickoff and the ball on the centre spot."""
    game.physics.place_ball(0.0, 0.0)
    game.physics.touches_at_kickoff = game.physics.touches
    game.pass_in_flight = None
    game.kickoff_at = game.t
    for name, team in game.teams.items():
        own = name == kicking
        team.kickoff = "own" if own else "opponent"
        for r in team.robots.values():
            r.kick = None
            if r.out_until <= game.t:
                x, y = home_spot(game, team, r.number)
                wx, wy = team.to_world(x, y)
                game.physics.place_robot((name, r.number), wx, wy, team.heading_to_world(0.0))
        # settle on the set-state targets (two decisions), then stand there
        for _ in range(2):
            game.decide(team, state="set", messages=False)
            for r in team.robots.values():
                if r.out_until > game.t or r.decision is None:
                    continue
                tx, ty, tth = r.decision.target
                wx, wy = team.to_world(tx, ty)
                game.physics.place_robot((name, r.number), wx, wy, team.heading_to_world(tth))
        team.set_play = "own_kickoff" if own else None
        team.outbox = {}  # messages in flight before the kickoff are stale
    game.event("kickoff", team=kicking)


def home_spot(game: Game, team: Team, n: int) -> tuple[float, float]:
    """A spread-out starting place in the own half (team frame)."""
    if n == team.formation.keeper.number:
        return team.formation.keeper.home
    spots = [
        (-0.5, 0.0),
        (-1.5, 1.2),
        (-1.5, -1.2),
        (-2.8, 0.6),
        (-2.8, -0.6),
        (-3.5, 1.5),
        (-3.5, -1.5),
    ]
    return spots[(n - 2) % len(spots)]


def referee(game: Game) -> None:
    f = game.field
    bx, by = game.physics.ball_xy()
    hl, hw, r = f.length / 2, f.width / 2, f.ball_diameter / 2
    if abs(bx) > hl + r and abs(by) < f.goal_width / 2:
        scorer = next(n for n, t in game.teams.items() if t.side * bx > 0)
        game.teams[scorer].stats.goals += 1
        game.event(
            "goal",
            team=scorer,
            score=[game.teams["home"].stats.goals, game.teams["away"].stats.goals],
        )
        kickoff(game, "away" if scorer == "home" else "home")
        return
    if abs(by) <= hw + r and abs(bx) <= hl + r:
        return
    last = game.physics.last_touch[0] if game.physics.last_touch else "home"
    offender = game.teams[last]
    if abs(by) > hw + r:  # sideline: 1 m back towards the offender's own goal
        rf = game.sim.referee
        nx = max(-hl + rf.out_inside, min(hl - rf.out_inside, bx - offender.side * rf.out_back))
        ny = math.copysign(hw - rf.out_inside, by)
    else:  # end line
        attackers = offender.side * bx > 0
        cross = hl - f.penalty_cross_distance
        if attackers:
            nx, ny = math.copysign(cross, bx), 0.0
        else:
            nx, ny = (
                math.copysign(hl - f.penalty_area_depth, bx),
                math.copysign(f.penalty_area_width / 2, by),
            )
    game.event(
        "ball_out",
        at=[round(bx, 3), round(by, 3)],
        to=[round(nx, 3), round(ny, 3)],
        last_touch=last,
    )
    game.physics.place_ball(nx, ny)


def kickoff_pending(game: Game) -> bool:
    """The last kickoff has not yet put the ball in play: nobody has touched it and its
    `kickoff_set_play_time` (10 s) has not passed. Until then the defending team keeps out of
    the centre circle and in its half (SPL rules)."""
    return (
        game.physics.touches == game.physics.touches_at_kickoff
        and game.t - game.kickoff_at <= game.sim.game.kickoff_set_play_time
    )


def game_info(game: Game, team: Team, state: str) -> GameInfo:
    other = game.teams["away" if team.name == "home" else "home"]
    remaining = max(0.0, game.half * game.half_seconds - game.t)
    set_play = team.set_play
    pending = kickoff_pending(game)
    if set_play == "own_kickoff" and not pending:
        set_play = team.set_play = None
    kickoff = team.kickoff if state != "playing" else None
    if state == "playing" and team.kickoff == "opponent" and pending:
        kickoff = "opponent"
    return GameInfo(
        state=cast(Any, state),  # the simulator's states and names are GameInfo's own
        half=cast(Any, game.half),
        seconds_remaining=remaining,
        score=(team.stats.goals, other.stats.goals),
        kickoff=cast(Any, kickoff),
        set_play=cast(Any, set_play),
    )


def possession(game: Game, cdt: float) -> None:
    touch = game.physics.last_touch
    if touch is not None:
        game.teams[touch[0]].stats.possession_time += cdt
    flight = game.pass_in_flight
    if flight is None:
        return
    team, passer, touches, t0 = flight
    if game.physics.touches > touches and touch is not None and touch != (team, passer):
        st = game.teams[team].stats
        if touch[0] == team:
            st.passes_completed += 1
        else:
            st.passes_intercepted += 1
        game.event("pass_end", team=team, passer=passer, by=list(touch), completed=touch[0] == team)
        game.pass_in_flight = None
    elif game.t - t0 > PASS_TIMEOUT:
        game.pass_in_flight = None
