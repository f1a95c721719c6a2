"""Synthetic camera scenes (`villa render`): where the robot stands, what it looks at, the venue
and the per-frame variation. Field frame, metres and radians; colours are sRGB 0..255."""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from .base import ConfigModel, det3
from .quantities import Angle, FieldOfView, Length, Number, described

_Channel = Annotated[int, Field(ge=0, le=255)]
RGB = tuple[_Channel, _Channel, _Channel]  # sRGB, 0..255 a channel
MAX_FRAME_PIXELS = 16_000_000  # px: frames villa renders, and images it reads by default
_Side = Annotated[int, Field(ge=2, description="px")]


class SceneCamera(ConfigModel):
    robot_pose: tuple[Length, Length, Angle] = described(
        "Robot (virtual base) pose on the field (x, y, heading)", "m, m, rad", default=(0, 0, 0)
    )
    camera: Literal["top", "bottom"] = Field(default="top", description="Which Nao camera")
    joints: dict[str, float] = Field(
        default_factory=dict, description="Joint angles for the camera pose [rad]"
    )
    camera_pose: list[list[float]] | None = Field(
        default=None, description="4x4 camera pose in the robot frame instead of joints [m]"
    )
    fov: tuple[FieldOfView, FieldOfView] = described(
        "Horizontal and vertical field of view", "rad", default=(1.0641, 0.8315)
    )
    size: tuple[_Side, _Side] = Field(default=(640, 480), description="Image size (W, H) [px]")
    fps: Number = described(
        "Frame rate (time stamps of the rendered sequence)", "Hz", default=30.0, gt=0
    )

    @field_validator("camera_pose")
    @classmethod
    def _rigid(cls, m: list[list[float]] | None) -> list[list[float]] | None:
        """A rigid 4x4 transform, checked in plain floats (validation needs no numpy)."""
        if m is None:
            return m
        if len(m) != 4 or any(len(row) != 4 for row in m):
            raise ValueError("camera_pose must be a 4x4 matrix: 4 rows of 4 numbers")
        if not all(math.isfinite(v) for row in m for v in row) or m[3] != [0, 0, 0, 1]:
            raise ValueError("camera_pose must be finite, its last row 0 0 0 1")
        r = [row[:3] for row in m[:3]]
        gram = [[sum(a * b for a, b in zip(r[i], r[j])) for j in range(3)] for i in range(3)]
        off = any(abs(gram[i][j] - (i == j)) > 1e-6 for i in range(3) for j in range(3))
        if off or det3(r) < 0:
            raise ValueError("camera_pose's rotation must be orthonormal and right-handed")
        return m

    @model_validator(mode="after")
    def _camera_sized(self) -> SceneCamera:
        w, h = self.size
        if w * h > MAX_FRAME_PIXELS:
            raise ValueError(
                f"size {w} x {h} is {w * h / 1e6:.0f} MP, more than a camera frame villa renders "
                f"({MAX_FRAME_PIXELS / 1e6:.0f} MP)"
            )
        return self


class Variation(ConfigModel):
    """Per-frame changes, all drawn from the seed."""

    gain: Number = described(
        "Mean lighting gain (1: the hall the colours were fitted in; 0.6 a dim hall, 1.4 a "
        "bright one)",
        "factor",
        default=1.0,
        gt=0,
        le=3,
    )
    gain_sd: Number = described(
        "Sd of the lighting gain around its mean", "fraction", default=0.03, ge=0
    )
    noise_sd: Number = described(
        "Sd of the sensor noise per pixel and channel", "0..255", default=3.0, ge=0
    )
    position_jitter: Length = described(
        "Sd of the camera position jitter", "m", default=0.003, ge=0
    )
    angle_jitter: Angle = described(
        "Sd of the camera roll/pitch/yaw jitter", "rad", default=0.004, ge=0
    )
    contact_shadow: Number = described(
        "Share of the light a ball on the ground takes from the carpet right under it (a soft "
        "shadow about a ball's radius wide, darkest at the contact point); 0: none. Assumed: "
        "0.3-0.5 in halls lit from above",
        "fraction 0..1",
        default=0.0,
        ge=0,
        le=1,
    )


class Shadow(ConfigModel):
    """A region of the field in shadow (a robot's or a person's, a dark corner of the hall):
    everything seen above this disc of the floor gets less light."""

    position: tuple[Length, Length] = described("Centre on the floor (x, y)", "m")
    radius: Length = described("Radius of the full shadow", "m", gt=0)
    strength: Number = described(
        "Share of the light blocked inside (0.5: half as bright)", "fraction 0..1", gt=0, le=1
    )
    softness: Length = described(
        "Width of the penumbra, where the shadow fades to nothing", "m", default=0.1, ge=0
    )


class Venue(ConfigModel):
    carpet: RGB = Field(default=(40, 140, 40), description="Carpet colour")
    lines: RGB = Field(default=(250, 250, 250), description="Line colour")
    floor: RGB = Field(default=(120, 110, 100), description="Hall floor beyond the carpet")
    wall: RGB = Field(default=(200, 200, 195), description="Wall colour")
    goal: RGB = Field(default=(230, 200, 40), description="Goal colour (yellow in 2013)")
    wall_distance: Length = described(
        "Walls stand this far beyond the carpet edge", "m", default=3.0, gt=0
    )
    wall_height: Length = described("Wall height", "m", default=3.0, gt=0)


class BallObject(ConfigModel):
    kind: Literal["ball"] = Field(default="ball", description="Object kind")
    name: str = Field(default="ball", description="Name in the labels")
    position: tuple[Length, Length] = described("Ball position on the field (x, y)", "m")
    radius: Length | None = described("Radius (default: the field's ball)", "m", default=None, gt=0)
    lift: Length = described("Height of the ball's bottom above the carpet", "m", default=0.0, ge=0)
    colour: RGB = Field(default=(255, 110, 0), description="Colour")
    velocity: tuple[Number, Number] = described(
        "Rolling velocity (vx, vy)", "m/s", default=(0.0, 0.0)
    )
    label: bool = Field(default=False, description="This ball is the labelled target")


class SoccerBallObject(BallObject):
    """A larger ball with black patches (the paper's size decoy)."""

    kind: Literal["soccer_ball"] = Field(
        default="soccer_ball",  # type: ignore[assignment]
        description="Object kind",
    )
    radius: Length | None = described("Radius", "m", default=0.11, gt=0)
    patches: RGB = Field(default=(20, 20, 20), description="Patch colour")


class BoxObject(ConfigModel):
    """A box standing on the floor: clutter beyond the border, a plinth under a ball."""

    kind: Literal["box"] = Field(default="box", description="Object kind")
    name: str = Field(default="box", description="Name in the labels")
    position: tuple[Length, Length] = described("Centre on the floor (x, y)", "m")
    size: tuple[Length, Length, Length] = described("Size (x, y, z)", "m")
    yaw: Angle = described("Rotation about z", "rad", default=0.0)
    colour: RGB = Field(description="Colour")


class RobotObject(ConfigModel):
    kind: Literal["robot"] = Field(default="robot", description="Object kind")
    name: str = Field(default="robot", description="Name in the labels")
    position: tuple[Length, Length] = described("Position (x, y)", "m")
    heading: Angle = described("Heading", "rad", default=0.0)
    jersey: RGB = Field(default=(0, 60, 200), description="Jersey band colour")


SceneObject = Annotated[
    BallObject | SoccerBallObject | BoxObject | RobotObject, Field(discriminator="kind")
]


class SceneConfig(ConfigModel):
    """A `villa render` scene file."""

    description: str = Field(default="", description="Free text")
    camera: SceneCamera = Field(default_factory=SceneCamera, description="The viewing robot")
    variation: Variation = Field(default_factory=Variation, description="Per-frame variation")
    venue: Venue = Field(default_factory=Venue, description="Colours and walls")
    objects: list[SceneObject] = Field(default_factory=list, description="What is in view")
    shadows: list[Shadow] = Field(default_factory=list, description="Shadowed regions of the floor")


class VenueFile(ConfigModel):
    """One file under `venues/`: a hall's colours and what stands around the field."""

    description: str = Field(default="", description="Free text")
    venue: Venue = Field(default_factory=Venue, description="Colours and walls")
    objects: list[SceneObject] = Field(
        default_factory=list, description="Clutter: balls, boxes, robots off the field"
    )
