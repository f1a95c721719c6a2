"""One simulated match between two team configs (paper Section V; the 2013 team tested its
formations and set plays this way).

Each team's strategy runs in its own field frame (it attacks +x). Robots look just before each
team decision; their states reach teammates one decision later (or not at all without wireless);
the team decision is `engine.strategy` on what the team believes, never on the truth. Physics is
pymunk at a fixed step; walking control and the referee run at the control rate.

Simplified rules (documented in the README): kickoff placement is immediate (no walking in the
ready state); a ball over a sideline goes back 1 m towards the goal of the team that touched it
last, 0.3 m inside the line; over an end line by the attackers it goes to the defenders' penalty
cross, by the defenders to the nearer corner of the penalty area's line; penalised robots return
at the sideline of their own half after `penalty_time`.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from typing import Callable, Iterator

import numpy as np

from ..config import TeamConfig
from ..config.sim import SimConfig
from ..strategy import GameInfo, RobotState, Strategy, WorldSnapshot
from ..geometry import wrap
from ..strategy.world import Decision, RobotDecision
from .physics import Physics

STATE_EVERY = 0.5   # s between logged states (replays, GIFs)
PASS_TIMEOUT = 8.0  # s: a pass nobody else has touched by then counts neither way


def fuse(points: list, radius: float = 0.4) -> list:
    """One estimate per cluster of sightings (the first sighting of each cluster wins; pass the
    newest first): several robots seeing the same opponent give one obstacle."""
    out: list = []
    r2 = radius * radius
    for p in points:
        if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 > r2 for q in out):
            out.append(p)
    return out


def config_hash(config: TeamConfig) -> str:
    """A content hash of a whole config tree (hex, 16 characters)."""
    parts = {"team": config.team.model_dump(), "field": config.field.model_dump()}
    for fam in ("detectors", "formations", "set_plays", "sims"):
        parts[fam] = {k: v.model_dump() for k, v in sorted(getattr(config, fam).items())}
    parts["kicks"] = {k: v.model_dump() for k, v in sorted(config.kick_profiles.items())}
    parts["kick_strategies"] = {k: v.model_dump() for k, v in sorted(config.kick_strategies.items())}
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:16]


@dataclass
class Robot:
    """One simulated robot and what it believes."""

    team: str
    number: int
    out_until: float = -1.0            # penalised or failed until then
    out_kind: str | None = None        # 'penalty' or 'failure'
    fallen_until: float = -1.0
    kick: dict | None = None           # a kick under way
    decision: RobotDecision | None = None
    ball_seen_at: float = -1e9
    ball_estimate: tuple[float, float] | None = None    # team frame
    obstacle_seen_at: float | None = None
    seen_opponents: dict = field(default_factory=dict)  # robot key -> (time, (x, y)) team frame
    pose_estimate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    velocity: tuple[float, float] = (0.0, 0.0)          # commanded, world frame
    ball_false: bool = False          # the ball estimate came from a false detection (vision)
    last_selection: tuple[float, float] | None = None   # world frame, vision velocity
    last_look: float | None = None

    def forget_sightings(self, t: float, memory: float) -> None:
        """Drop opponent sightings older than `memory` seconds."""
        if self.seen_opponents:
            self.seen_opponents = {k: v for k, v in self.seen_opponents.items()
                                   if t - v[0] <= memory}


@dataclass
class TeamStats:
    goals: int = 0
    shots: int = 0
    passes: int = 0
    passes_completed: int = 0
    passes_intercepted: int = 0
    kicks: int = 0
    possession_time: float = 0.0
    role_switches: int = 0
    refill_times: list[float] = field(default_factory=list)
    penalties: int = 0
    failures: int = 0
    falls: int = 0


class Team:
    def __init__(self, name: str, config: TeamConfig, formation: str | None, players: int):
        self.name = name
        self.config = config
        self.strategy = Strategy(config, formation)
        self.formation = self.strategy.formation
        self.robots = {n: Robot(name, n) for n in range(1, players + 1)}
        self.side = 1.0                 # +1: attacks +x in the world frame
        self.previous: Decision | None = None
        self.inbox: dict[int, RobotState] = {}      # last message received from each robot
        self.heard_at: dict[int, float] = {}
        self.outbox: dict[int, RobotState] = {}     # sent this decision, received next
        self.stats = TeamStats()
        self.waiting_refill: list[float] = []       # times a robot left, critical role unfilled
        self.kickoff: str | None = None
        self.set_play: str | None = None
        self.last_world: WorldSnapshot | None = None

    # team frame <-> world frame
    def to_team(self, x: float, y: float) -> tuple[float, float]:
        return self.side * x, self.side * y

    def to_world(self, x: float, y: float) -> tuple[float, float]:
        return self.side * x, self.side * y

    def heading_to_team(self, th: float) -> float:
        return th if self.side > 0 else wrap(th + math.pi)

    heading_to_world = heading_to_team


class Game:
    """A match; `run()` plays it and returns the result with its event log."""

    def __init__(self, home: TeamConfig, away: TeamConfig, seed: int = 0,
                 minutes: float | None = None, home_formation: str | None = None,
                 away_formation: str | None = None, log: bool = True,
                 perception: str = "abstract", venue: str | None = None,
                 detectors: dict | None = None, match: TeamConfig | None = None):
        # the match's settings (sim, venues, field, fallback detector) come from one tree: the
        # home team's unless `match` says otherwise (a batch passes the tested team's)
        match = match or home
        self.sim: SimConfig = match.sim
        self.field = match.field
        g = self.sim.game
        self.half_seconds = 60.0 * (minutes if minutes is not None else g.half_minutes)
        self.rng = np.random.default_rng(seed)
        self.seed = seed
        self.teams = {"home": Team("home", home, home_formation, g.players),
                      "away": Team("away", away, away_formation, g.players)}
        self.physics = Physics(self.field, self.sim, g.players)
        self.profiles = {"home": home.sim.robot, "away": away.sim.robot}
        self.t = 0.0            # game time, s
        self._poses_t, self._poses_cache = -1.0, {}
        if perception not in ("abstract", "vision"):
            raise ValueError("perception must be 'abstract' or 'vision'")
        self.vision = None
        if perception == "vision":
            self.vision = self._vision(home, away, match, venue, detectors or {})
        self.half = 1
        self.pass_in_flight: tuple[str, int, int, float] | None = None  # team, passer, touches, t
        self.events: list[dict] = []
        self.log_enabled = log
        self._log({"type": "header", "version": 1, "seed": seed,
                   "home": {"root": str(home.root), "hash": config_hash(home),
                            "formation": self.teams["home"].strategy.name},
                   "away": {"root": str(away.root), "hash": config_hash(away),
                            "formation": self.teams["away"].strategy.name},
                   "half_seconds": self.half_seconds, "players": g.players,
                   "field": [self.field.length, self.field.width],
                   "perception": perception,
                   "venue": getattr(self, "venue_name", None)})

    def _vision(self, home: TeamConfig, away: TeamConfig, match: TeamConfig, venue: str | None,
                detectors: dict):
        from ..config.scene import VenueFile
        from .vision import VisionPerception
        vs = self.sim.vision
        name = venue or vs.venue
        if name not in match.venues and name != "clean":
            raise KeyError(f"unknown venue '{name}'; known: {', '.join(sorted(match.venues))}")
        venue_file = match.venues.get(name, VenueFile())
        fallback = match.detector if match.team.detector else None
        dets = {}
        for side, cfg in (("home", home), ("away", away)):
            det = detectors.get(side)
            if det is None:
                det = cfg.detector if cfg.team.detector else fallback
            if det is None or det.ball is None:
                raise KeyError(f"the {side} team has no detector with a ball section for "
                               "--perception vision")
            dets[side] = det
        self.venue_name = name
        return VisionPerception(self.field, vs, venue_file, dets)

    # -- logging ----------------------------------------------------------------------------

    def _log(self, event: dict) -> None:
        if self.log_enabled or event["type"] in ("goal", "header"):
            self.events.append(event)

    def _event(self, kind: str, **data) -> None:
        self._log({"t": round(self.t, 3), "type": kind, **data})

    def _state(self) -> None:
        bx, by = self.physics.ball_xy()
        out = {"t": round(self.t, 2), "type": "state", "ball": [round(bx, 3), round(by, 3)]}
        for name, team in self.teams.items():
            rows = []
            for n, r in team.robots.items():
                x, y, th = self.physics.pose((name, n))
                role = "out" if r.out_until > self.t else (r.decision.role if r.decision else "")
                rows.append([round(x, 3), round(y, 3), round(th, 3), role,
                             int(r.fallen_until > self.t)])
            out[name] = rows
        self._log(out)

    # -- game flow --------------------------------------------------------------------------

    def run(self, on_progress: Callable[[float], None] | None = None) -> dict:
        """Play the whole game; returns the result (the event log is in `events`)."""
        for _ in self.play(on_progress):
            pass
        return self.result()

    def play(self, on_progress: Callable[[float], None] | None = None
             ) -> Iterator[tuple[str, WorldSnapshot]]:
        """Play the game, yielding (team, world snapshot) after each team decision made on a
        shared snapshot (a source of realistic worlds for `villa run --sim`)."""
        g = self.sim.game
        dt = 1.0 / g.physics_rate
        control_every = max(1, round(g.physics_rate / g.control_rate))
        decide_every = {n: max(1, round(g.physics_rate / t.formation.decision_rate))
                        for n, t in self.teams.items()}
        look_every = (max(1, round(g.control_rate / self.sim.vision.rate))
                      if self.vision is not None else 0)
        control_ticks = 0
        state_every = max(1, round(g.physics_rate * STATE_EVERY))
        steps = round(self.half_seconds * g.physics_rate)
        for half in (1, 2):
            self.half = half
            self.teams["home"].side = 1.0 if half == 1 else -1.0
            self.teams["away"].side = -self.teams["home"].side
            self._event("half", half=half)
            self._kickoff("home" if half == 1 else "away")
            for k in range(steps):
                self.t = (half - 1) * self.half_seconds + k * dt
                due = [t for name, t in self.teams.items() if k % decide_every[name] == 0]
                if due:   # all robots of the deciding teams look at once, then each team decides
                    self._look_all([r for t in due for r in t.robots.values()
                                    if r.out_until <= self.t], self._poses(),
                                   self.physics.ball_xy(), objects=self.vision is None)
                    for team in due:
                        self._decide(team, look=False)
                        if team.last_world is not None:
                            yield team.name, team.last_world
                if k % control_every == 0:
                    cdt = control_every * dt
                    if look_every:
                        self._vision_looks(control_ticks, look_every)
                    control_ticks += 1
                    self.physics.roll(cdt)
                    self._control(cdt)
                    self._faults(cdt)
                    self._referee()
                    self._possession(cdt)
                if k % state_every == 0:
                    self._state()
                    if on_progress is not None:
                        on_progress(self.t)
                self.physics.step(dt)
                self._poses_t = -1.0
        self.t = 2 * self.half_seconds
        self._state()

    def _kickoff(self, kicking: str) -> None:
        """Place both teams for a kickoff and the ball on the centre spot."""
        self.physics.place_ball(0.0, 0.0)
        self.physics.touches_at_kickoff = self.physics.touches
        self.pass_in_flight = None
        self.kickoff_at = self.t
        for name, team in self.teams.items():
            own = name == kicking
            team.kickoff = "own" if own else "opponent"
            for r in team.robots.values():
                r.kick = None
                if r.out_until <= self.t:
                    x, y = self._home_spot(team, r.number)
                    wx, wy = team.to_world(x, y)
                    self.physics.place_robot((name, r.number), wx, wy,
                                             team.heading_to_world(0.0))
            # settle on the set-state targets (two decisions), then stand there
            for _ in range(2):
                self._decide(team, state="set", messages=False)
                for r in team.robots.values():
                    if r.out_until > self.t or r.decision is None:
                        continue
                    tx, ty, tth = r.decision.target
                    wx, wy = team.to_world(tx, ty)
                    self.physics.place_robot((name, r.number), wx, wy, team.heading_to_world(tth))
            team.set_play = "own_kickoff" if own else None
            team.outbox = {}   # messages in flight before the kickoff are stale
        self._event("kickoff", team=kicking)

    def _home_spot(self, team: Team, n: int) -> tuple[float, float]:
        """A spread-out starting place in the own half (team frame)."""
        if n == team.formation.keeper.number:
            return team.formation.keeper.home
        spots = [(-0.5, 0.0), (-1.5, 1.2), (-1.5, -1.2), (-2.8, 0.6), (-2.8, -0.6), (-3.5, 1.5),
                 (-3.5, -1.5)]
        return spots[(n - 2) % len(spots)]

    # -- perception and messages ------------------------------------------------------------

    def _look_all(self, robots: list[Robot], poses: dict, ball: tuple[float, float],
                  objects: bool = True) -> None:
        """These robots look once, vectorised over observers and observed robots: their own
        pose, and (the abstract model; `objects` False in vision mode) the ball and robots in
        view (obstacles, opponent sightings), in team frames."""
        if not robots:
            return
        p, rng, t = self.sim.perception, self.rng, self.t
        n = len(robots)
        me = np.array([poses[(r.team, r.number)] for r in robots])          # (n, 3)
        side = np.array([self.teams[r.team].side for r in robots])
        est = me + rng.normal(0.0, 1.0, (n, 3)) * (p.pose_noise, p.pose_noise, p.heading_noise)
        if not objects:
            for i, r in enumerate(robots):
                sg = side[i]
                r.pose_estimate = (sg * est[i, 0], sg * est[i, 1],
                                   est[i, 2] if sg > 0 else est[i, 2] + math.pi)
            return
        half_fov = p.field_of_view / 2
        dx, dy = ball[0] - me[:, 0], ball[1] - me[:, 1]
        d = np.hypot(dx, dy)
        bearing = (np.arctan2(dy, dx) - me[:, 2] + math.pi) % (2 * math.pi) - math.pi
        seen_ball = ((d <= p.ball_range) & (np.abs(bearing) <= half_fov)
                     & (rng.random(n) >= p.miss_rate)).tolist()
        sd = p.ball_noise + p.ball_noise_per_m * d
        bxy = (side[:, None] * (np.array(ball) + rng.normal(0.0, 1.0, (n, 2)) * sd[:, None])
               ).tolist()
        others = [(k, v) for k, v in poses.items() if self.teams[k[0]].robots[k[1]].out_until <= t]
        okeys = [k for k, _ in others]
        opos = np.array([v[:2] for _, v in others]).reshape(-1, 2)
        rx, ry = opos[None, :, 0] - me[:, None, 0], opos[None, :, 1] - me[:, None, 1]
        od = np.hypot(rx, ry)
        ob = np.abs((np.arctan2(ry, rx) - me[:, None, 2] + math.pi) % (2 * math.pi) - math.pi)
        visible = (od <= p.robot_range) & (ob <= half_fov) & (od > 1e-6)
        near = (visible & (od < 0.5) & (ob < math.pi / 4)).any(axis=1).tolist()
        opponent = np.array([[k[0] != r.team for k in okeys] for r in robots], bool)
        sd_o = 0.05 + 0.05 * od
        ox = (side[:, None] * (opos[None, :, 0] + rng.normal(0.0, 1.0, od.shape) * sd_o)).tolist()
        oy = (side[:, None] * (opos[None, :, 1] + rng.normal(0.0, 1.0, od.shape) * sd_o)).tolist()
        pairs = np.argwhere(visible & opponent).tolist()
        est_l, side_l = est.tolist(), side.tolist()
        for i, r in enumerate(robots):
            ex, ey, eth = est_l[i]
            sg = side_l[i]
            r.pose_estimate = (sg * ex, sg * ey, eth if sg > 0 else eth + math.pi)
            if seen_ball[i]:
                r.ball_estimate = (bxy[i][0], bxy[i][1])
                r.ball_seen_at = t
            if near[i]:
                r.obstacle_seen_at = t
        for i, j in pairs:
            robots[i].seen_opponents[okeys[j]] = (t, (ox[i][j], oy[i][j]))
        for r in robots:
            r.forget_sightings(t, p.opponent_memory)

    def _vision_looks(self, tick: int, every: int) -> None:
        """Robots whose turn it is look through their cameras (staggered over ticks)."""
        poses, ball = self._poses(), self.physics.ball_xy()
        field_robots = {k: v for k, v in poses.items()
                        if self.teams[k[0]].robots[k[1]].out_until <= self.t}
        for name, team in self.teams.items():
            for r in team.robots.values():
                key = (name, r.number)
                if key not in field_robots or (tick + r.number) % every:
                    continue
                pose = poses[key]
                prev, dt = None, None
                if r.last_selection is not None and r.last_look is not None:
                    c, s_ = math.cos(pose[2]), math.sin(pose[2])
                    dx, dy = r.last_selection[0] - pose[0], r.last_selection[1] - pose[1]
                    prev, dt = (c * dx + s_ * dy, -s_ * dx + c * dy), self.t - r.last_look
                look = self.vision.look(name, key, pose, self.t, ball, field_robots, self.rng,
                                        prev, dt)
                r.last_look = self.t
                r.last_selection = look.ball
                if look.ball is not None:
                    r.ball_estimate = team.to_team(*look.ball)
                    r.ball_seen_at = self.t
                    r.ball_false = look.false
                for i, q in enumerate(look.opponents):
                    r.seen_opponents[("vision", i)] = (self.t, team.to_team(*q))
                    if math.hypot(q[0] - pose[0], q[1] - pose[1]) < 0.5:
                        r.obstacle_seen_at = self.t
                r.forget_sightings(self.t, self.sim.perception.opponent_memory)
                if self.log_enabled:
                    self._event("look", team=name, robot=r.number, camera=look.camera,
                                head=list(look.head), pose=[round(v, 3) for v in pose],
                                ball=[round(ball[0], 3), round(ball[1], 3)],
                                robots=[[k[0], k[1], round(v[0], 3), round(v[1], 3),
                                         round(v[2], 3)] for k, v in sorted(field_robots.items())
                                        if k != key],
                                cands=look.candidates, found=look.correct, false=look.false)

    def _sightings(self, robots: list[Robot]) -> list:
        """Opponent sightings of these robots, newest first, fused into one per cluster."""
        pts = sorted((v for r in robots for v in r.seen_opponents.values()), key=lambda v: -v[0])
        return fuse([q for _, q in pts])

    def _robot_state(self, team: Team, r: Robot) -> RobotState:
        return RobotState(
            number=r.number, pose=r.pose_estimate, fallen=r.fallen_until > self.t,
            penalised=r.out_until > self.t and r.out_kind == "penalty",
            ball=r.ball_estimate, ball_age=max(0.0, self.t - r.ball_seen_at),
            last_heard=0.0,
            obstacle_age=None if r.obstacle_seen_at is None else self.t - r.obstacle_seen_at)

    def _game_info(self, team: Team, state: str) -> GameInfo:
        other = self.teams["away" if team.name == "home" else "home"]
        remaining = max(0.0, self.half * self.half_seconds - self.t)
        set_play = team.set_play
        if set_play == "own_kickoff" and (
                self.physics.touches > self.physics.touches_at_kickoff
                or self.t - self.kickoff_at > self.sim.game.kickoff_set_play_time):
            set_play = team.set_play = None
        return GameInfo(state=state, half=self.half, seconds_remaining=remaining,
                        score=(team.stats.goals, other.stats.goals),
                        kickoff=team.kickoff if state != "playing" else None, set_play=set_play)

    def _decide(self, team: Team, state: str = "playing", messages: bool = True,
                look: bool = True) -> None:
        """Look, exchange messages, decide: one team decision on what the team believes."""
        live = [r for r in team.robots.values() if r.out_until <= self.t
                or r.out_kind == "penalty"]
        if look:
            self._look_all([r for r in live if r.out_until <= self.t], self._poses(),
                           self.physics.ball_xy())
        game = self._game_info(team, state)
        seed = int(self.rng.integers(2 ** 31))
        w = self.sim.wireless
        team.last_world = None
        if messages and not w.enabled:
            for r in team.robots.values():
                if r.out_until > self.t:
                    continue
                own = self._robot_state(team, r)
                world = WorldSnapshot(robots=[own], opponents=self._sightings([r]),
                                      ball=own.ball if own.ball_age <= 3.0 else None, game=game)
                d = team.strategy.decide(world, None, seed)
                r.decision = d.robot(r.number)
            return
        fresh = {}
        for r in team.robots.values():
            failed = r.out_until > self.t and r.out_kind == "failure"
            if not failed:
                fresh[r.number] = self._robot_state(team, r)
        if messages:
            # what was sent at the last decision arrives now; some messages are lost
            kept = (self.rng.random(len(team.outbox)) >= w.drop_rate).tolist()
            for keep, (n, msg) in zip(kept, team.outbox.items()):
                if keep:
                    team.inbox[n] = msg
                    team.heard_at[n] = self.t
            team.outbox = fresh
        else:
            team.inbox.update(fresh)
            team.heard_at.update({n: self.t for n in fresh})
        robots = []
        for n in sorted(team.inbox):
            s = team.inbox[n]
            heard = self.t - team.heard_at.get(n, self.t)
            penalised = team.robots[n].out_until > self.t and team.robots[n].out_kind == "penalty"
            robots.append(RobotState(number=n, pose=s.pose, fallen=s.fallen, penalised=penalised,
                                     ball=s.ball, ball_age=s.ball_age + heard, last_heard=heard,
                                     obstacle_age=s.obstacle_age))
        seen = self._sightings(live)
        balls = [s for s in robots if s.ball is not None and not s.penalised]
        ball = min(balls, key=lambda s: s.ball_age).ball if balls else None
        world = WorldSnapshot(robots=robots, opponents=seen, ball=ball, game=game)
        team.last_world = world
        d = team.strategy.decide(world, team.previous, seed)
        if team.previous is not None and state == "playing":
            before = {x.number: x.role for x in team.previous.robots}
            team.stats.role_switches += sum(1 for x in d.robots if x.number in before
                                            and x.role != before[x.number]
                                            and "unavailable" not in (x.role, before[x.number]))
            self._refill(team, d)
        team.previous = d
        decided = {x.number: x for x in d.robots}
        for n, r in team.robots.items():   # a robot the team has not heard from yet waits
            r.decision = decided.get(n)

    def _refill(self, team: Team, d: Decision) -> None:
        """Time from a robot leaving until the area's most important role is filled again."""
        if not team.waiting_refill:
            return
        area = next((a for a in team.formation.areas if a.name == d.area), None)
        wanted = (team.formation.kickoff_roles or [None])[0] if d.area == "kickoff" else (
            area.roles[0] if area else None)
        filled = any(x.role == wanted for x in d.robots
                     if team.robots[x.number].out_until <= self.t)
        if wanted is None or filled:
            team.stats.refill_times += [self.t - t0 for t0 in team.waiting_refill]
            team.waiting_refill.clear()

    # -- walking and kicking ----------------------------------------------------------------

    def _poses(self) -> dict:
        """Every robot's pose, read once per physics step."""
        if self._poses_t != self.t:
            self._poses_cache, self._poses_t = self.physics.poses(), self.t
        return self._poses_cache

    def _control(self, cdt: float) -> None:
        poses, ball = self._poses(), self.physics.ball_xy()
        for name, team in self.teams.items():
            prof = self.profiles[name]
            for r in team.robots.values():
                key = (name, r.number)
                if r.out_until > self.t:
                    continue
                if r.fallen_until > self.t or r.decision is None:
                    self.physics.drive(key, 0.0, 0.0, poses[key][2])
                    r.velocity = (0.0, 0.0)
                    continue
                if r.kick is not None:
                    self._continue_kick(team, r, key, poses[key], ball)
                    continue
                if self.vision is not None and r.ball_false and r.decision.role == "chaser":
                    self.vision.stats[name].chasing_not_ball += cdt
                self._walk(team, r, key, prof, cdt, poses[key], ball)

    def _walk(self, team: Team, r: Robot, key, prof, cdt: float, pose, ball) -> None:
        x, y, th = pose
        d = r.decision
        tx, ty = team.to_world(d.target[0], d.target[1])
        tth = team.heading_to_world(d.target[2])
        reach = prof.radius + self.field.ball_diameter / 2 + 0.02
        dist_ball = math.hypot(ball[0] - x, ball[1] - y)
        if d.role == "chaser":
            bx, by = ball                         # the robot walks to what it sees: the ball
            ex, ey = team.to_world(*(r.ball_estimate or d.target[:2]))
            if math.hypot(ex - bx, ey - by) > 0.5:
                bx, by = ex, ey
            ux, uy = math.cos(tth), math.sin(tth)
            ax, ay = bx - reach * ux, by - reach * uy             # stand behind the ball
            # in front of the ball: walk around it first
            if (x - bx) * ux + (y - by) * uy > -0.05 and math.hypot(x - bx, y - by) < 0.6:
                side = 1.0 if (x - bx) * -uy + (y - by) * ux > 0 else -1.0
                ax, ay = bx - 0.3 * ux - side * 0.35 * uy, by - 0.3 * uy + side * 0.35 * ux
            tx, ty = ax, ay
            err = wrap(tth - th)
            if d.kick is not None and dist_ball <= reach + prof.kick_reach and \
                    abs(err) <= prof.kick_alignment and math.hypot(ax - x, ay - y) < 0.08:
                self._start_kick(team, r, d)
        dx, dy = tx - x, ty - y
        dist = math.hypot(dx, dy)
        avoid = self.sim.robot.avoid_distance
        if avoid > 0 and dist > 0.05 and not (d.role == "chaser" and dist_ball < 2 * avoid):
            dx, dy = self._steer_around(key, x, y, dx, dy, dist, avoid)
        face = tth if dist < 0.4 else math.atan2(dy, dx)
        err = wrap(face - th)
        turn = max(-prof.turn_rate * cdt, min(prof.turn_rate * cdt, err))
        nth = th + turn
        # desired velocity in the robot frame, limited to the walk's speed ellipse
        c, s = math.cos(th), math.sin(th)
        speed = min(prof.forward_speed, 1.5 * dist)
        vfx, vfy = (c * dx + s * dy) / max(dist, 1e-9) * speed, (-s * dx + c * dy) / max(
            dist, 1e-9) * speed
        fmax = prof.forward_speed if vfx >= 0 else prof.backward_speed
        scale = math.hypot(vfx / fmax, vfy / prof.side_speed)
        if scale > 1.0:
            vfx, vfy = vfx / scale, vfy / scale
        wx, wy = c * vfx - s * vfy, s * vfx + c * vfy
        ox, oy = r.velocity
        dv = math.hypot(wx - ox, wy - oy)
        lim = prof.acceleration * cdt
        if dv > lim:
            wx, wy = ox + (wx - ox) * lim / dv, oy + (wy - oy) * lim / dv
        r.velocity = (wx, wy)
        self.physics.drive(key, wx, wy, nth)

    def _steer_around(self, key, x: float, y: float, dx: float, dy: float, dist: float,
                      avoid: float) -> tuple[float, float]:
        """The walk direction bent sideways around robots ahead within `avoid` m (the sonar
        obstacle avoidance of a Nao's walking behaviour)."""
        ux, uy = dx / dist, dy / dist
        sx = sy = 0.0
        for k, (ox, oy, _) in self._poses().items():
            if k == key:
                continue
            rx, ry = ox - x, oy - y
            ahead = rx * ux + ry * uy
            if ahead <= 0 or ahead > min(avoid, dist) + 0.3:
                continue
            side = -rx * uy + ry * ux        # > 0: the robot is to the left of the path
            if abs(side) > 0.35:
                continue
            w = 1.0 - ahead / (avoid + 0.3)
            sgn = -1.0 if side >= 0 else 1.0
            sx, sy = sx + sgn * w * -uy, sy + sgn * w * ux
        if sx == 0.0 and sy == 0.0:
            return dx, dy
        return (ux + sx) * dist, (uy + sy) * dist

    def _start_kick(self, team: Team, r: Robot, d: RobotDecision) -> None:
        prof = team.config.kick_profiles[d.kick.kick]
        r.kick = {"name": d.kick.kick, "contact": self.t + prof.time, "slow": prof.slow,
                  "goal": d.kick.goal, "pass": d.kick.receiver is not None}

    def _continue_kick(self, team: Team, r: Robot, key, pose, ball) -> None:
        x, y, th = pose
        if r.kick["slow"]:
            self.physics.drive(key, 0.0, 0.0, th)
            r.velocity = (0.0, 0.0)
        if self.t < r.kick["contact"]:
            return
        kick, r.kick = r.kick, None
        prof = team.config.kick_profiles[kick["name"]]
        rp = self.profiles[team.name]
        bx, by = ball
        fx, fy = x + rp.radius * math.cos(th), y + rp.radius * math.sin(th)
        if math.hypot(bx - fx, by - fy) > rp.kick_reach + self.field.ball_diameter:
            self._event("kick_missed", team=team.name, robot=r.number, kick=kick["name"])
            return
        dist = max(0.05, prof.distance * (1.0 + self.rng.normal(0, prof.distance_sd)))
        heading = th + prof.heading + self.rng.normal(0, prof.heading_sd)
        v0 = self.physics.kick_speed(dist, 1.0 / self.sim.game.control_rate)
        self.physics.ball.velocity = (v0 * math.cos(heading), v0 * math.sin(heading))
        self.physics.last_touch = (team.name, r.number)
        st = team.stats
        st.kicks += 1
        st.shots += kick["goal"]
        st.passes += kick["pass"]
        self.pass_in_flight = (team.name, r.number, self.physics.touches, self.t) \
            if kick["pass"] else None
        self._event("kick", team=team.name, robot=r.number, kick=kick["name"],
                    heading=round(wrap(heading), 3), distance=round(dist, 3), shot=kick["goal"],
                    pass_=kick["pass"])

    # -- referee and faults -----------------------------------------------------------------

    def _referee(self) -> None:
        f = self.field
        bx, by = self.physics.ball_xy()
        hl, hw, r = f.length / 2, f.width / 2, f.ball_diameter / 2
        if abs(bx) > hl + r and abs(by) < f.goal_width / 2:
            scorer = next(n for n, t in self.teams.items() if t.side * bx > 0)
            self.teams[scorer].stats.goals += 1
            self._event("goal", team=scorer, score=[self.teams["home"].stats.goals,
                                                    self.teams["away"].stats.goals])
            self._kickoff("away" if scorer == "home" else "home")
            return
        if abs(by) <= hw + r and abs(bx) <= hl + r:
            return
        last = self.physics.last_touch[0] if self.physics.last_touch else "home"
        offender = self.teams[last]
        if abs(by) > hw + r:   # sideline: 1 m back towards the offender's own goal
            nx = max(-hl + 0.3, min(hl - 0.3, bx - offender.side * 1.0))
            ny = math.copysign(hw - 0.3, by)
        else:                  # end line
            attackers = offender.side * bx > 0
            cross = hl - f.penalty_cross_distance
            if attackers:
                nx, ny = math.copysign(cross, bx), 0.0
            else:
                nx, ny = math.copysign(hl - f.penalty_area_depth, bx), math.copysign(
                    f.penalty_area_width / 2, by)
        self._event("ball_out", at=[round(bx, 3), round(by, 3)], to=[round(nx, 3), round(ny, 3)],
                    last_touch=last)
        self.physics.place_ball(nx, ny)

    def _faults(self, cdt: float) -> None:
        fl = self.sim.faults
        draws = iter(self.rng.random(sum(len(t.robots) for t in self.teams.values())).tolist())
        for name, team in self.teams.items():
            for r in team.robots.values():
                u = next(draws)
                key = (name, r.number)
                if r.out_until > self.t:
                    continue
                if r.out_kind is not None:          # back in the game
                    r.out_kind = None
                    x, y = -self.field.length / 4, self.field.width / 2
                    wx, wy = team.to_world(x, y if r.number % 2 else -y)
                    self.physics.place_robot(key, wx, wy, team.heading_to_world(
                        -math.pi / 2 if r.number % 2 else math.pi / 2))
                    self._event("returns", team=name, robot=r.number)
                    continue
                if u < fl.penalty_rate / 60.0 * cdt:
                    self._take_out(team, r, "penalty", fl.penalty_time)
                elif u < (fl.penalty_rate + fl.failure_rate) / 60.0 * cdt:
                    self._take_out(team, r, "failure", fl.failure_time)
        for (a, b) in list(self.physics.touching):
            for key in (a, b):
                r = self.teams[key[0]].robots[key[1]]
                if r.fallen_until <= self.t and r.out_until <= self.t and \
                        self.rng.random() < fl.fall_rate * cdt:
                    r.fallen_until = self.t + self.profiles[key[0]].getup_time
                    r.kick = None
                    self.teams[key[0]].stats.falls += 1
                    self._event("fall", team=key[0], robot=key[1])

    def _take_out(self, team: Team, r: Robot, kind: str, duration: float) -> None:
        r.out_until, r.out_kind, r.kick = self.t + duration, kind, None
        r.decision = None
        self.physics.remove_robot((team.name, r.number))
        if kind == "penalty":
            team.stats.penalties += 1
        else:
            team.stats.failures += 1
        team.waiting_refill.append(self.t)
        self._event(kind, team=team.name, robot=r.number, until=round(r.out_until, 2))

    def _possession(self, cdt: float) -> None:
        touch = self.physics.last_touch
        if touch is not None:
            self.teams[touch[0]].stats.possession_time += cdt
        flight = self.pass_in_flight
        if flight is None:
            return
        team, passer, touches, t0 = flight
        if self.physics.touches > touches and touch is not None and touch != (team, passer):
            st = self.teams[team].stats
            if touch[0] == team:
                st.passes_completed += 1
            else:
                st.passes_intercepted += 1
            self._event("pass_end", team=team, passer=passer, by=list(touch),
                        completed=touch[0] == team)
            self.pass_in_flight = None
        elif self.t - t0 > PASS_TIMEOUT:
            self.pass_in_flight = None

    # -- result -----------------------------------------------------------------------------

    def result(self) -> dict:
        minutes = 2 * self.half_seconds / 60.0
        total_poss = sum(t.stats.possession_time for t in self.teams.values()) or 1.0
        out = {"seed": self.seed, "minutes": minutes}
        for name, t in self.teams.items():
            s = t.stats
            out[name] = {"goals": s.goals, "shots": s.shots, "passes": s.passes,
                         "passes_completed": s.passes_completed,
                         "passes_intercepted": s.passes_intercepted, "kicks": s.kicks,
                         "possession": s.possession_time / total_poss,
                         "role_switches_per_min": s.role_switches / minutes,
                         "refill_s": (sum(s.refill_times) / len(s.refill_times)
                                      if s.refill_times else None),
                         "penalties": s.penalties, "failures": s.failures, "falls": s.falls}
            if self.vision is not None:
                v = self.vision.stats[name]
                out[name]["vision"] = {
                    "looks": v.looks, "ball_in_view": v.in_view,
                    "recall": v.found / v.in_view if v.in_view else None,
                    "false_per_min": v.false / minutes,
                    "chasing_not_ball_s": round(v.chasing_not_ball, 2)}
        return out

    def log_text(self) -> str:
        return "".join(json.dumps(e, separators=(",", ":")) + "\n" for e in self.events)
