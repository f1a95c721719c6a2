"""Set plays (`set_plays/`): kickoff plays chosen from where everyone stands (paper Section V-A)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .base import ConfigModel, Range
from .quantities import Angle, Length, Number, described
from .references import Ref

Trigger = Literal[
    "own_kickoff", "goal_kick", "corner_kick", "kick_in", "pushing_free_kick", "penalty_kick"
]


class Region(ConfigModel):
    """A disc (center and radius) or a box (x and/or y ranges) on the field."""

    center: tuple[Length, Length] | None = described(
        "Disc centre (x, y), field frame", "m", default=None
    )
    radius: Length | None = described("Disc radius", "m", default=None, gt=0)
    x: Range = Field(default_factory=Range, description="Box x range [m]")
    y: Range = Field(default_factory=Range, description="Box y range [m]")

    @model_validator(mode="after")
    def _shape(self) -> Region:
        if (self.center is None) != (self.radius is None):
            raise ValueError("a disc region needs both 'center' and 'radius'")
        return self

    def contains(self, x: float, y: float) -> bool:
        if self.center is not None and self.radius is not None:
            if (x - self.center[0]) ** 2 + (y - self.center[1]) ** 2 > self.radius**2:
                return False
        return self.x.contains(x) and self.y.contains(y)


class Precondition(ConfigModel):
    """At least `min_count` (at most `max_count`) robots of a side inside a region. Teammates
    are counted without the kicker."""

    who: Literal["teammate", "opponent"] = Field(description="Which robots are counted")
    region: Region = Field(description="Where they are counted")
    min_count: int = Field(default=1, ge=0, description="At least this many")
    max_count: int | None = Field(default=None, ge=0, description="At most this many")


class Action(ConfigModel):
    """What one participant does: a kick (aimed by heading, target or pass_to) or a walk."""

    kick: Annotated[str, Ref("kick_profiles", "kick")] | None = Field(
        default=None, description="Kick profile name to take"
    )
    heading: Angle | None = described(
        "Ball direction in the field frame; with pass_to, mirrored to the receiver's side",
        "rad",
        default=None,
    )
    target: tuple[Length, Length] | None = described("Kick towards this point", "m", default=None)
    pass_to: str | None = Field(
        default=None,
        description="Role that receives the pass and walks "
        "to where it will land; alone, the kick "
        "aims at the receiver",
    )
    move_to: tuple[Length, Length] | None = described("Walk to this point", "m", default=None)

    @model_validator(mode="after")
    def _one(self) -> Action:
        if self.kick is None and self.move_to is None:
            raise ValueError(
                "an action needs 'kick' (with heading, target or pass_to) or 'move_to'"
            )
        if self.kick is not None and self.move_to is not None:
            raise ValueError("an action has either 'kick' or 'move_to', not both")
        if self.kick is None and (self.heading, self.target, self.pass_to) != (None, None, None):
            raise ValueError("'heading', 'target' and 'pass_to' go with 'kick'")
        if self.kick is not None and (self.heading, self.target, self.pass_to) == (
            None,
            None,
            None,
        ):
            raise ValueError("a kick needs 'heading', 'target' or 'pass_to' to aim it")
        if self.heading is not None and self.target is not None:
            raise ValueError("give 'heading' or 'target', not both")
        return self


class Participant(ConfigModel):
    role: str = Field(description="'chaser' or a role name of the formation")
    action: Action = Field(description="What this participant does")


class Scoring(ConfigModel):
    """How candidate set plays are scored; the highest score runs (paper V-A, spl-facts 6)."""

    base: Number = described("Score before penalties", "score", default=1.0)
    random_sd: Number = described("Sd of the seeded random preference", "score", default=0.05, ge=0)
    blocked_kick_penalty: Number = described(
        "Subtracted when an opponent blocks the kick", "score", default=0.5, ge=0
    )
    blocked_receiver_penalty: Number = described(
        "Subtracted when an opponent is near the receiver", "score", default=0.5, ge=0
    )
    block_radius: Length = described(
        "An opponent this close to the path or receiver blocks", "m", default=0.5, gt=0
    )
    repeat_preference: Number = described(
        "Multiplier for the play chosen last time", "factor", default=1.1, gt=0
    )


class SetPlayConfig(ConfigModel):
    """One file under `set_plays/`: one set play."""

    description: str = Field(default="", description="Free text for the coach")
    trigger: Trigger = Field(description="When the play may run")
    preconditions: list[Precondition] = Field(
        default_factory=list, description="All must hold for the play to be valid"
    )
    participants: list[Participant] = Field(min_length=1, description="Who does what")
    scoring: Scoring = Field(default_factory=Scoring, description="Scoring weights")
