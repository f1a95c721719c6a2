"""Kick profiles and kick strategies (`kicks/`), paper Section V-B and spl-facts section 6."""

from __future__ import annotations

from typing import Annotated, Literal, cast

from pydantic import Field

from .base import ConfigModel
from .quantities import Angle, Duration, Length, Number, described
from .references import Ref


class KickProfile(ConfigModel):
    """How one kick moves the ball: nominal distance and heading with their spreads."""

    distance: Length = described("Nominal distance the ball travels", "m", gt=0)
    distance_sd: Number = described(
        "Standard deviation of the distance as a fraction of it",
        "fraction of distance",
        default=0.225,
        ge=0,
        le=1,
    )
    heading: Angle = described(
        "Kick direction relative to the robot's heading, +left",
        "rad",
        default=0.0,
        ge=-3.1416,
        le=3.1416,
    )
    heading_sd: Angle = described(
        "Standard deviation of the kick direction", "rad", default=0.1745, ge=0, le=1.5708
    )
    time: Duration = described("Execution time from start to ball contact", "s", gt=0)
    slow: bool = Field(
        default=False,
        description="True when the robot stands still for the kick "
        "(kick engine); slow kicks need clearance",
    )
    foot: Literal["left", "right", "either"] = Field(
        default="either", description="Foot that kicks; 'either' lets the behaviour choose"
    )


class FieldMargins(ConfigModel):
    """Where a kick may land (spl-facts section 6)."""

    sideline: Length = described(
        "Landing points closer than this to a sideline are invalid", "m", default=0.7, ge=0
    )
    own_goal: Length = described(
        "Landing points closer than this to the own goal centre are invalid", "m", default=1.5, ge=0
    )
    goal_post: Length = described(
        "A goal counts only between the posts less this margin", "m", default=0.22, ge=0
    )


class Passing(ConfigModel):
    """Passes in open play: kicks aimed at a teammate ahead of the ball, or ahead of it."""

    kicks: list[Annotated[str, Ref("kick_profiles", "kick")]] = Field(
        default_factory=list,
        description="Kick names that may be used for a pass (empty: any kick of the strategy)",
    )
    min_gain: Length = described(
        "A receiver must stand at least this far upfield of the ball", "m", default=0.5
    )
    lead: Length = described(
        "Also aim this far ahead of the receiver, towards the opponent goal "
        "(0: only at the receiver)",
        "m",
        default=0.75,
        ge=0,
    )
    receive_radius: Length = described(
        "The nominal landing point must lie within this distance of the aim point",
        "m",
        default=0.6,
        gt=0,
    )
    open_margin: Length = described(
        "The receiver must be nearer the landing point than any opponent by this", "m", default=0.5
    )


class KickStrategy(ConfigModel):
    """An ordered list of usable kicks and the rules for choosing among them."""

    kicks: list[Annotated[str, Ref("kick_profiles", "kick")]] = Field(
        min_length=1, description="Kick profile names in order of preference"
    )
    default_kick: Annotated[str, Ref("kick_profiles", "kick")] = Field(
        description="Kick taken when no kick in the list is valid"
    )
    margins: FieldMargins = Field(default_factory=FieldMargins, description="Valid landing region")
    slow_kick_clearance: Length = described(
        "No slow kick when an opponent is within this distance of the ball", "m", default=0.25, ge=0
    )
    clearance_overrides: dict[Annotated[str, Ref("kick_profiles", "kick")], Length] = Field(
        default_factory=dict,
        description="Per-kick clearance in metres replacing slow_kick_clearance (kick name -> m)",
    )
    ignore_behind: Angle = described(
        "Opponents within this full angle behind the robot are ignored for the clearance",
        "rad",
        default=1.0472,
        ge=0,
        le=6.2832,
    )
    landing_block_radius: Length = described(
        "An opponent within this distance of a landing point blocks the kick",
        "m",
        default=0.65,
        ge=0,
    )
    path_block_width: Length = described(
        "An opponent within this distance of the kick's path blocks it: where its body meets "
        "the ball (the simulator's Nao footprint radius, 0.12 m, assumed, and the ball's radius, "
        "0.0325 m)",
        "m",
        default=0.15,
        ge=0,
    )
    order: list[Literal["shot", "pass", "kick"]] = Field(
        default_factory=lambda: cast(list[Literal["shot", "pass", "kick"]], ["kick"]),
        min_length=1,
        description="What is taken first among unblocked options: 'shot' a kick whose four "
        "landing points all score, 'pass' a pass to an open teammate ahead (the one "
        "gaining most ground), 'kick' the first valid kick in the listed order "
        "(the 2013 rule); then a valid blocked kick; then the default kick",
    )
    search: Literal["kick", "direction"] = Field(
        default="kick",
        description="How the first valid kick is found: 'kick' tries each kick in the listed "
        "order in every direction, nearest the goal direction first (the 2013 rule as "
        "published; a long kick backwards then beats a walk kick forwards); "
        "'direction' tries each direction, nearest the goal direction first, with "
        "every kick in the listed order",
    )
    twins: Literal["order", "turn"] = Field(
        default="order",
        description="Between two listed kicks that send the ball alike (the same distance, "
        "spread, time, slowness and clearance; e.g. the left and right angled walk kicks): 'order' "
        "takes the one listed first (as published), 'turn' the one the kicker needs to turn "
        "less for",
    )
    passing: Passing = Field(
        default_factory=Passing, description="Passes in open play (used when `order` has 'pass')"
    )
    slow_kicks_always: bool = Field(
        default=False, description="Allow slow kicks whatever the opponents (desperation)"
    )
    block: Literal["all", "slow"] = Field(
        default="all",
        description="Which kicks an opponent on the path or near the landing blocks: all, or "
        "only slow kicks (an opponent can walk into their path while they execute)",
    )


class KicksFile(ConfigModel):
    """One file under `kicks/`: named kick profiles and named kick strategies."""

    profiles: dict[str, KickProfile] = Field(
        default_factory=dict, description="Kick profiles by name"
    )
    strategies: dict[str, KickStrategy] = Field(
        default_factory=dict, description="Kick strategies by name"
    )
