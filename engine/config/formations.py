"""Formations (`formations/`): roles, field areas by ball position, score/time rules, chaser bids.

Paper Section V-A; the shipped values are the 2013 team's (spl-facts section 6).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field

from .base import ConfigModel, Range
from .quantities import Angle, Duration, Length, Number, described
from .references import Ref

GameState = Literal["initial", "ready", "set", "playing", "finished"]


class Role(ConfigModel):
    """A supporting role: a target relative to the ball, kept inside clamps."""

    offset: tuple[Length, Length] = described(
        "Target offset from the ball (x, y), field frame", "m"
    )
    x_clamp: Range = Field(default_factory=Range, description="Allowed target x [m]")
    y_clamp: Range = Field(default_factory=Range, description="Allowed target y [m]")
    max_upfield: Length | None = described(
        "Target x is at most this far beyond the ball towards the opponent goal",
        "m",
        default=None,
        ge=0,
    )
    y_rule: Literal["ball_side", "opposite_side", "fixed", "follow_ball"] = Field(
        default="ball_side",
        description="How offset.y is applied: ball_side puts |y| on the ball's side of the field, "
        "opposite_side on the other, fixed uses offset.y as an absolute y, follow_ball "
        "adds offset.y to ball.y",
    )
    goal_shadow: bool = Field(
        default=False,
        description="Place the target on the line from the ball to the own goal "
        "centre, at the target's x, to block open shots",
    )


class Area(ConfigModel):
    """A field area chosen by the ball's position; lists roles in order of importance."""

    name: str = Field(description="Area name, shown in `villa decide` output")
    ball_x: Range = Field(default_factory=Range, description="Ball x interval for this area [m]")
    ball_y: Range = Field(default_factory=Range, description="Ball y interval for this area [m]")
    roles: list[Annotated[str, Ref("roles", "role", local=True)]] = Field(
        min_length=1, description="Role names, most important first"
    )
    offsets: dict[Annotated[str, Ref("roles", "role", local=True)], tuple[Length, Length]] = Field(
        default_factory=dict,
        description="Role offsets from the ball used in this area instead of the role's own "
        "(role -> (x, y) m): the paper's role locations adjusted by the ball's region",
    )


class RuleCondition(ConfigModel):
    """When a rule applies; every given condition must hold."""

    score_diff_max: int | None = Field(default=None, description="Own minus opponent goals at most")
    score_diff_min: int | None = Field(
        default=None, description="Own minus opponent goals at least"
    )
    seconds_remaining_max: Duration | None = described(
        "Time left in the half at most", "s", default=None, ge=0
    )
    seconds_remaining_min: Duration | None = described(
        "Time left in the half at least", "s", default=None, ge=0
    )
    half: Literal[1, 2] | None = Field(default=None, description="Only in this half")
    state: GameState | None = Field(default=None, description="Only in this game state")


class RuleEffect(ConfigModel):
    """What a rule changes."""

    areas: list[Area] | None = Field(default=None, description="Replace the field areas")
    roles: dict[str, list[Annotated[str, Ref("roles", "role", local=True)]]] | None = Field(
        default=None, description="Replace the role list of named areas (area name -> roles)"
    )
    offsets: (
        dict[Annotated[str, Ref("roles", "role", local=True)], tuple[Length, Length]] | None
    ) = Field(default=None, description="Replace the ball offset of named roles (role -> (x, y) m)")
    kick_strategy: Annotated[str, Ref("kick_strategies", "kick strategy")] | None = Field(
        default=None, description="Use this kick strategy"
    )


class Rule(ConfigModel):
    """A score/time rule, e.g. desperation when behind with under 30 s left."""

    name: str = Field(description="Rule name, shown in `villa decide` output")
    when: RuleCondition = Field(description="Conditions, all of which must hold")
    then: RuleEffect = Field(description="Changes applied while the rule holds")


class ChaserBid(ConfigModel):
    """Chaser bid weights; the bid is a cost in metres, lower wins (spl-facts section 6)."""

    distance_weight: Number = described(
        "Weight of the distance to the ball", "m per m", default=1.0, ge=0
    )
    bearing_dead_zone: Angle = described(
        "Bearing to the ball that costs nothing", "rad", default=0.5236, ge=0
    )
    bearing_weight: Number = described(
        "Cost per radian of bearing beyond the dead zone", "m/rad", default=0.54 / math.pi, ge=0
    )
    downfield_max: Length = described(
        "Cost of being downfield of the ball: own x - ball x, clamped to [0, this]",
        "m",
        default=0.8,
        ge=0,
    )
    incumbent_downfield: bool = Field(
        default=True,
        description="The current chaser pays the downfield cost too (the published rule); "
        "false: a chaser that circles the ball to line up its kick is not charged for "
        "standing downfield of it",
    )
    incumbent_obstacle: bool = Field(
        default=True,
        description="The current chaser pays the obstacle penalty too (the published rule); "
        "false: a chaser whose sonar sees the opponent it is duelling with keeps its bid, so "
        "the ball is not handed to a teammate who walks into the same duel",
    )
    obstacle_penalty: Length = described(
        "Cost when an obstacle was seen recently", "m", default=0.5, ge=0
    )
    obstacle_memory: Duration = described(
        "How recent the obstacle must be", "s", default=0.25, ge=0
    )
    keeper_multiplier: Number = described(
        "The keeper's bid is multiplied by this", "factor", default=1.5, gt=0
    )
    no_bid: Length = described(
        "Bid shown for a robot that may not chase (fallen, penalised, "
        "unheard, ball lost); such a robot is never elected",
        "m",
        default=6.0,
        gt=0,
    )
    ball_lost_after: Duration = described(
        "No bid when the ball was last seen longer ago", "s", default=3.0, gt=0
    )
    not_heard_after: Duration = described(
        "No bid when the robot was last heard longer ago", "s", default=5.0, gt=0
    )
    hysteresis: Length = described(
        "The current chaser keeps the job unless beaten by this", "m", default=0.15, ge=0
    )
    keep_at_ball: Length = described(
        "A chaser this near the ball keeps the job while it may chase, whatever the bids "
        "(0: off, the published rule)",
        "m",
        default=0.0,
        ge=0,
    )
    min_tenure: Duration = described(
        "A new chaser keeps the job this long (game clock) while it may chase, whatever the "
        "bids (0: off, the published rule)",
        "s",
        default=0.0,
        ge=0,
    )


class Keeper(ConfigModel):
    """The goalkeeper: a fixed player number that guards the goal."""

    number: int = Field(default=1, ge=1, le=11, description="Player number of the keeper")
    home: tuple[Length, Length] = described("Keeper position (x, y)", "m", default=(-4.2, 0.0))
    goal_shadow: bool = Field(default=True, description="Stand on the ball-to-goal line")
    may_chase: bool = Field(default=True, description="The keeper bids for the ball (x multiplier)")


class KickoffPlacement(ConfigModel):
    """Where robots wait for a kickoff (ready and set states; simplified SPL rules)."""

    own_half_margin: Length = described(
        "Robots other than the kicker wait at least this far inside the own half",
        "m",
        default=0.25,
        ge=0,
    )
    behind_ball: Length = described(
        "At the own kickoff the kicker waits this far behind the ball", "m", default=0.15, ge=0
    )
    circle_margin: Length = described(
        "At the opponent kickoff robots wait this far outside the centre circle",
        "m",
        default=0.1,
        ge=0,
    )


class FormationConfig(ConfigModel):
    """One file under `formations/`: a complete team formation."""

    description: str = Field(default="", description="Free text for the coach")
    kick_strategy: Annotated[str, Ref("kick_strategies", "kick strategy")] = Field(
        default="default", description="Kick strategy name from `kicks/`"
    )
    decision_rate: Number = described("Role decisions per second", "Hz", default=6.0, gt=0, le=100)
    kick_planning_range: Length = described(
        "The chaser chooses its kick within this distance of the ball; farther away it "
        "approaches facing the opponent goal",
        "m",
        default=0.6,
        ge=0,
    )
    team_ball_window: Duration = described(
        "The team's ball: of the sightings at most this much older than the freshest, the one "
        "seen from nearest (its error grows with distance; assumed, a team ball model's choice). "
        "0: the freshest, ties to the nearest observer",
        "s",
        default=0.5,
        ge=0,
    )
    assignment: Literal["dominant_axis", "min_max_walk"] = Field(
        default="dominant_axis",
        description="dominant_axis: roles sorted by target x matched to robots sorted by x "
        "(paper); min_max_walk: minimise the longest walk, then the next longest",
    )
    role_hysteresis: Length = described(
        "Keep the previous decision's roles as far as they still hold (robots without one, such "
        "as the old chaser, take the roles left free) unless a fresh assignment shortens the "
        "robots' total walk by more than this (0: re-assign every decision, as the 2013 team did)",
        "m",
        default=0.0,
        ge=0,
    )
    area_hysteresis: Length = described(
        "The ball must leave the previous decision's field area by this much before the area "
        "changes (0: the area follows the ball exactly, as the 2013 team's did)",
        "m",
        default=0.0,
        ge=0,
    )
    side_hysteresis: Length = described(
        "The team ball's y must lie this far beyond the centre line y = 0 before the ball_side "
        "and opposite_side roles change to the other side of the field (0: the side of the "
        "ball's y, as the 2013 team's did)",
        "m",
        default=0.0,
        ge=0,
    )
    min_separation: Length = described(
        "No two robots' targets of one decision lie closer than this; later roles in order of "
        "importance step aside (a Nao is about 0.3 m wide)",
        "m",
        default=0.3,
        ge=0.3,
    )
    kickoff: KickoffPlacement = Field(
        default_factory=KickoffPlacement, description="Where robots wait for a kickoff"
    )
    chaser: ChaserBid = Field(default_factory=ChaserBid, description="Chaser bid weights")
    keeper: Keeper = Field(default_factory=Keeper, description="Goalkeeper")
    roles: dict[str, Role] = Field(min_length=1, description="Supporting roles by name")
    areas: list[Area] = Field(
        min_length=1,
        description="Field areas, first match wins; the last must match any ball position",
    )
    kickoff_roles: list[Annotated[str, Ref("roles", "role", local=True)]] = Field(
        default_factory=list, description="Roles in order of importance for the own kickoff"
    )
    rules: list[Rule] = Field(default_factory=list, description="Score and time rules, in order")
    set_plays: list[Annotated[str, Ref("set_plays", "set play")]] = Field(
        default_factory=list, description="Set play names from `set_plays/`"
    )
