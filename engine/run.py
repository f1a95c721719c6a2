"""`villa run`: the decision loop a robot (or a viewer) consumes. Each tick it takes the newest
GameController state, the newest world snapshot, notices a swap of the active profile (switching
between two decisions, keeping its state; refusing and logging an invalid one while the old
config keeps running), decides, and returns one JSON-ready record."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any, cast

from .config import ConfigInvalid, TeamConfig
from .config import profiles as prof
from .config.tree import config_hash
from .gamecontroller import GameState, Receiver, ReturnSender
from .strategy import GameInfo, Strategy, WorldSnapshot
from .strategy.io import load_world
from .strategy.world import DECISION_ADAPTER, Decision


class FileWorld:
    """A world file re-read whenever it changes; a broken edit keeps the last good world."""

    def __init__(self, path: Path, config: TeamConfig):
        self.path, self.config = Path(path), config
        self.mtime: int | None = None
        self.world: WorldSnapshot | None = None
        self.error: str | None = None

    def read(self) -> WorldSnapshot | None:
        try:
            mtime = self.path.stat().st_mtime_ns
        except OSError as exc:
            self.error = f"{self.path}: cannot read ({exc.strerror})"
            return self.world
        if mtime == self.mtime:
            return self.world
        self.mtime = mtime
        try:
            world = load_world(self.path, self.config)
        except ConfigInvalid as exc:
            self.error = "; ".join(str(e) for e in exc.errors[:3])
            return self.world
        self.world, self.error = world, None
        return world


class SimWorld:
    """World snapshots of one team in a simulated game (the loop's own decisions are not fed
    back into the game)."""

    def __init__(
        self, config: TeamConfig, opponent: TeamConfig, seed: int = 0, minutes: float | None = None
    ):
        from .sim.game import Game

        self.game = Game(config, opponent, seed=seed, minutes=minutes, log=False)
        self.worlds: Iterator = self.game.play()
        self.world: WorldSnapshot | None = None
        self.error: str | None = None

    def read(self) -> WorldSnapshot | None:
        for team, world in self.worlds:
            if team == "home":
                self.world = world
                break
        else:
            self.error = "the simulated game is over"
        return self.world


def gc_set_play(world: WorldSnapshot, gc: GameState, team_number: int) -> str | None:
    """The set play in force: the GameController's (goal kick, corner, kick-in, pushing free kick,
    penalty kick) when it is ours; none while it is the opponent's; otherwise the world's own
    kickoff set play (villa's, which the GameController does not name)."""
    if gc.set_play != "none":
        return gc.set_play if gc.kicking_team == team_number else None
    return world.game.set_play if world.game.set_play == "own_kickoff" else None


def apply_gc(world: WorldSnapshot, gc: GameState, team_number: int) -> WorldSnapshot:
    """The world with the GameController's state, half, time, score, kickoff and penalties (in
    playing, the world's own word that the opponent's kickoff has not yet put the ball in play,
    which the GameController does not say)."""
    us, them = gc.team(team_number), gc.opponent(team_number)
    kickoff = None
    if gc.state in ("ready", "set"):
        kickoff = (
            "drop_ball"
            if gc.kicking_team is None
            else "own"
            if gc.kicking_team == team_number
            else "opponent"
        )
    elif gc.state == "playing" and world.game.kickoff == "opponent":
        kickoff = "opponent"  # the world's own: the opponent's kickoff ball not yet in play
    state = gc.state if gc.state != "standby" else "initial"
    game = GameInfo(
        state=cast(Any, state),  # the GameController's names are GameInfo's own
        half=cast(Any, gc.half),
        seconds_remaining=max(0, gc.secs_remaining),
        score=(us.score if us else 0, them.score if them else 0),
        kickoff=cast(Any, kickoff),
        set_play=cast(Any, gc_set_play(world, gc, team_number)),
    )
    robots = [
        dataclasses.replace(r, penalised=bool(us and us.penalised(r.number))) for r in world.robots
    ]
    return dataclasses.replace(world, robots=robots, game=game)


class RunLoop:
    def __init__(
        self,
        root: Path,
        profile: str | None = None,
        follow_active: bool = True,
        formation: str | None = None,
        team_number: int | None = None,
    ):
        self.root = Path(root)
        self.follow_active = follow_active
        self.profile = profile if not follow_active else prof.active_profile(self.root)
        self.config = prof.load(self.root, self.profile)
        self.formation = formation
        self.strategy = Strategy(self.config, formation)
        self.team_number = team_number if team_number is not None else self.config.team.number
        self.hash = config_hash(self.config)
        self.state_stamp = prof.state_mtime(self.root)
        self.previous: Decision | None = None
        self.tick_count = 0
        self.gc: GameState | None = None
        self.events: list[dict] = []

    def check_swap(self) -> None:
        """Switch to a newly activated profile, or refuse it and keep running the old one."""
        if not self.follow_active:
            return
        stamp = prof.state_mtime(self.root)
        if stamp == self.state_stamp:
            return
        self.state_stamp = stamp
        try:
            wanted = prof.active_profile(self.root)
        except ConfigInvalid as exc:  # a damaged state: keep playing what runs, and say so
            self.events.append(
                {
                    "type": "swap_refused",
                    "profile": None,
                    "running": self.profile or prof.BASE,
                    "errors": [str(e) for e in exc.errors][:10],
                }
            )
            return
        if wanted == self.profile:
            return
        try:
            config = prof.load(self.root, wanted)
            strategy = Strategy(config, self.formation)
        except (ConfigInvalid, KeyError) as exc:
            errors = [str(e) for e in exc.errors] if isinstance(exc, ConfigInvalid) else [str(exc)]
            self.events.append(
                {
                    "type": "swap_refused",
                    "profile": wanted or prof.BASE,
                    "running": self.profile or prof.BASE,
                    "errors": errors[:10],
                }
            )
            return
        self.events.append(
            {
                "type": "swap",
                "from": self.profile or prof.BASE,
                "to": wanted or prof.BASE,
                "tick": self.tick_count,
            }
        )
        self.profile, self.config, self.strategy = wanted, config, strategy
        self.hash = config_hash(config)

    def tick(
        self, world: WorldSnapshot | None, gc: GameState | None = None, t: float | None = None
    ) -> list[dict]:
        """One decision; returns the records to write (swap events first, then the decision)."""
        self.check_swap()
        if gc is not None:
            self.gc = gc
        out = self.events
        self.events = []
        if world is None:
            out.append({"type": "waiting", "tick": self.tick_count, "reason": "no world yet"})
            self.tick_count += 1
            return out
        if self.gc is not None:
            world = apply_gc(world, self.gc, self.team_number)
        d = self.strategy.decide(world, self.previous, seed=self.tick_count)
        self.previous = d
        out.append(
            {
                "type": "decision",
                "tick": self.tick_count,
                "t": round(time.time() if t is None else t, 3),
                "profile": self.profile or prof.BASE,
                "config": self.hash,
                "game": dataclasses.asdict(world.game),
                "decision": DECISION_ADAPTER.dump_python(d, mode="json"),
            }
        )
        self.tick_count += 1
        return out


def run(
    loop: RunLoop,
    source,
    receiver: Receiver | None,
    rate: float,
    ticks: int | None,
    emit,
    returns: ReturnSender | None = None,
) -> None:
    """Tick at `rate` Hz until `ticks` ticks (or forever), emitting every record; with `returns`,
    each robot's return packet goes to the GameController about once a second."""
    period = 1.0 / rate
    next_at = time.monotonic()
    last_error = None
    while ticks is None or loop.tick_count < ticks:
        gc = receiver.poll() if receiver is not None else None
        world = source.read()
        if returns is not None and receiver is not None:
            returns.maybe_send(time.monotonic(), receiver.source, loop.team_number, world)
        if source.error != last_error and source.error is not None:
            emit({"type": "world_error", "tick": loop.tick_count, "error": source.error})
        last_error = source.error
        for record in loop.tick(world, gc):
            emit(record)
        next_at += period
        delay = next_at - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        elif delay < -period:
            next_at = time.monotonic()
