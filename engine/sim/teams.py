"""The simulator's bookkeeping of each team: its robots (what each believes and is doing), its
messages and its game statistics."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..config import TeamConfig
from ..geometry import wrap
from ..strategy import RobotState, Strategy, WorldSnapshot
from ..strategy.world import Decision, RobotDecision


@dataclass(slots=True)
class Robot:
    """One simulated robot and what it believes."""

    team: str
    number: int
    out_until: float = -1.0  # penalised or failed until then
    out_kind: str | None = None  # 'penalty' or 'failure'
    fallen_until: float = -1.0
    kick: dict | None = None  # a kick under way
    decision: RobotDecision | None = None
    ball_seen_at: float = -1e9
    ball_estimate: tuple[float, float] | None = None  # team frame
    obstacle_seen_at: float | None = None
    seen_opponents: dict = field(default_factory=dict)  # key -> (time s, (x, y) team frame, sd m)
    pose_estimate: tuple[float, float, float] = (0.0, 0.0, 0.0)
    velocity: tuple[float, float] = (0.0, 0.0)  # commanded, world frame
    pose_bias: tuple[float, float] = (0.0, 0.0)  # drifting localisation error, m
    bias_at: float = -1e9
    ball_error: tuple[float, float] = (0.0, 0.0)  # filtered ball error, in sds of the noise
    ball_error_at: float = -1e9
    ball_false: bool = False  # the ball estimate came from a false detection (vision)
    last_selection: tuple[float, float] | None = None  # world frame, vision velocity
    last_look: float | None = None
    oldest_sighting: float = -math.inf  # s, at most the time of the oldest opponent sighting

    def forget_sightings(self, t: float, memory: float) -> None:
        """Drop opponent sightings older than `memory` seconds."""
        seen = self.seen_opponents
        # sightings are only added or refreshed, so the oldest time at the last clean-up is a
        # lower bound of every time held now: nothing can be stale while it is recent enough
        if not seen or t - self.oldest_sighting <= memory:
            return
        self.seen_opponents = seen = {k: v for k, v in seen.items() if t - v[0] <= memory}
        self.oldest_sighting = min((v[0] for v in seen.values()), default=-math.inf)


@dataclass(slots=True)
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
    closest_targets: float = math.inf  # m: the least gap between two targets of a decision


class Team:
    def __init__(self, name: str, config: TeamConfig, formation: str | None, players: int):
        self.name = name
        self.config = config
        self.strategy = Strategy(config, formation, explain=False)
        self.formation = self.strategy.formation
        self.robots = {n: Robot(name, n) for n in range(1, players + 1)}
        self.side = 1.0  # +1: attacks +x in the world frame
        self.previous: Decision | None = None
        self.inbox: dict[int, RobotState] = {}  # last message received from each robot
        self.heard_at: dict[int, float] = {}
        self.outbox: dict[int, RobotState] = {}  # sent this decision, received next
        self.stats = TeamStats()
        self.waiting_refill: list[float] = []  # times a robot left, critical role unfilled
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
