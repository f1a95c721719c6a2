"""Detector configs (`detectors/`): colour classes and the Gaussian fitness features, paper III."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from .base import ConfigModel, det3
from .quantities import Angle, Duration, FieldOfView, Length, Number, described
from .references import Ref

# The measurements the vision engine computes, per object type (paper Section III-A; the robot list
# adds the 2013 code's torso/feet discrepancy and white fraction, spl-facts section 5).
FEATURES: dict[str, tuple[str, ...]] = {
    "ball": (
        "orange_fraction",
        "below_green_white_fraction",
        "circle_deviation",
        "above_field_boundary",
        "world_height",
        "distance_discrepancy",
        "field_distance",
        "velocity",
        "width_distance_excess",
    ),
    "robot": (
        "width_over_height",
        "height_over_width",
        "kinematic_over_width_distance",
        "kinematic_over_height_distance",
        "torso_feet_discrepancy",
        "jersey_fraction",
        "below_green_white_fraction",
        "white_fraction",
        "robot_color_fraction",
        "chest_height",
    ),
    "penalty_cross": ("octant_green_fraction", "cross_distance", "world_width", "world_height"),
}


class Feature(ConfigModel):
    """One measurement scored by a 1-D Gaussian; the product over features is the fitness."""

    name: str = Field(description="Measurement name (see FEATURES for each object type)")
    mean: Number = described("Expected value, in the measurement's own unit", "feature unit")
    sd: Number = described(
        "Standard deviation, in the measurement's own unit", "feature unit", gt=0
    )
    one_sided: Literal["above", "below"] | None = Field(
        default=None,
        description="Values on this side of the mean are not penalised (bounded "
        "measurements such as percentages, paper III-A)",
    )
    sd_per_distance: Number | None = described(
        "If set, sd = max(sd, sd_per_distance x distance to the object in metres)",
        "feature unit per metre",
        default=None,
        gt=0,
    )
    enabled: bool = Field(default=True, description="False leaves the feature out of the product")


class PreFilter(ConfigModel):
    """Hard rejects applied before scoring."""

    min_width: int = Field(default=2, ge=1, description="Minimum blob width [pixels]")
    min_height: int = Field(default=2, ge=1, description="Minimum blob height [pixels]")
    min_color_fraction: Number = described(
        "Minimum fraction of the blob's box in its colour",
        "fraction 0..1",
        default=0.25,
        ge=0,
        le=1,
    )
    min_size_ratio: Number = described(
        "Ball only: a blob whose larger side is under this share of the ball's diameter as the "
        "camera would see it there (the ray through the blob's centre down to the ball's centre "
        "height) is a speck, dropped before it is measured. Not applied without a camera pose, "
        "above the horizon or at the image border; 0 turns it off. Assumed: 0.2, five times "
        "smaller than a ball, far outside any pose error the distance features tolerate",
        "fraction",
        default=0.2,
        ge=0,
        le=1,
    )


class VelocityGate(ConfigModel):
    """The velocity feature is measured only between consecutive frames of one sequence (same
    name prefix, consecutive frame numbers, time stamps) this far apart; otherwise it is
    unavailable."""

    min_dt: Duration = described("Shortest interval", "s", default=0.1, ge=0)
    max_dt: Duration = described("Longest interval", "s", default=0.5, gt=0)
    position_sd: Length = described(
        "Position uncertainty of a selection: max(this, position_sd_per_m x distance); over the "
        "interval dt it adds uncertainty / dt to the velocity's sd (after spl-facts 5: the "
        "2013 per-frame tolerance max(0.1 m, 0.1 x distance))",
        "m",
        default=0.1,
        ge=0,
    )
    position_sd_per_m: Number = described(
        "Growth of the position uncertainty with distance", "m per m", default=0.1, ge=0
    )

    @model_validator(mode="after")
    def _ordered(self) -> VelocityGate:
        if self.min_dt > self.max_dt:
            raise ValueError(
                f"min_dt {self.min_dt:g} s is above max_dt {self.max_dt:g} s: no interval passes"
            )
        return self


class Check(ConfigModel):
    """One binary sanity check of the 2012 sequential detector: the measurement must lie within
    [min, max] (either end open); an unavailable measurement passes."""

    feature: str = Field(description="Feature name (as in `features`)")
    min: Number | None = described("Lowest value that passes", "feature unit", default=None)
    max: Number | None = described("Highest value that passes", "feature unit", default=None)
    source: str = Field(default="assumed", description="Where the cut-off comes from")


class ObjectDetector(ConfigModel):
    """Fitness scoring for one object type."""

    color: Annotated[str, Ref("colors", "colour class", local=True)] = Field(
        description="Colour class whose blobs are the candidates"
    )
    threshold: Number = described(
        "A candidate is accepted when its fitness exceeds this",
        "fitness 0..1",
        default=0.3,
        gt=0,
        le=1,
    )
    sequential_k: Number = described(
        "Sequential baseline: a feature fails beyond k sd from its mean", "sd", default=1.5, gt=0
    )
    checks: list[Check] = Field(
        default_factory=list,
        description="The 2012 sequential method: binary checks in order, the first candidate in "
        "blob order passing all of them wins (empty: each feature within sequential_k sd)",
    )
    prefilter: PreFilter = Field(
        default_factory=PreFilter, description="Hard rejects before scoring"
    )
    features: list[Feature] = Field(min_length=1, description="Measurements in order")
    chroma_tolerance: Number = described(
        "Ball: pixels whose chroma (U, V) lies within this Mahalanobis distance of a colour "
        "class count for it whatever their brightness, and so do pixels of the class under "
        "less light (Y and the chroma offsets from 128 scaled down alike, to a quarter): each "
        "blob grows over the ball's dark side and blurred rim, and shaded carpet below the ball "
        "counts as green (0: off)",
        "sd",
        default=0.0,
        ge=0,
    )
    shadow_search: bool = Field(
        default=True,
        description="Ball, with chroma_tolerance: also look for balls seen only in their "
        "colour's shade, where the carpet around them is in shadow (under 80% of the carpet "
        "class's brightness). Off for a camera whose image darkens towards its corners "
        "(vignetting), where dim carpet does not mean a shadow",
    )
    velocity: VelocityGate = Field(
        default_factory=VelocityGate,
        description="When the velocity feature is measured between two frames",
    )
    radius_error: Number = described(
        "Ball: how far its image radius may be off (blur, the colour class's edge, chroma "
        "shared by pixel pairs); the world-height and distance-discrepancy sds grow to what "
        "that error makes of them at the ball's distance, a far ball's being larger (0: off)",
        "px",
        default=0.0,
        ge=0,
    )


def check_code_values(values: tuple, info: ValidationInfo) -> tuple:
    """Y, U and V are 8-bit code values, except in a class scaled by a lighting gain (the
    colour tables' own copies, validated with context {"scaled": True})."""
    if not (info.context or {}).get("scaled") and not all(0 <= x <= 255 for x in values):
        raise ValueError(f"{list(values)}: Y, U and V are code values from 0 to 255")
    return values


class GaussianColor(ConfigModel):
    """A colour class as a Gaussian in YUV with a Mahalanobis cut-off."""

    model: Literal["gaussian"] = Field(description="Colour model kind")
    mean: tuple[Number, Number, Number] = described("Mean (Y, U, V)", "0..255 code values")
    covariance: tuple[
        tuple[Number, Number, Number], tuple[Number, Number, Number], tuple[Number, Number, Number]
    ] = described("3x3 covariance of (Y, U, V)", "code values squared")
    max_mahalanobis: Number = described(
        "Pixels within this Mahalanobis distance belong to the class", "sd", default=3.0, gt=0
    )

    _code_values = field_validator("mean")(lambda v, info: check_code_values(v, info))

    @model_validator(mode="after")
    def _positive_definite(self) -> GaussianColor:
        c = self.covariance
        if any(
            abs(c[i][j] - c[j][i]) > 1e-9 * max(1.0, abs(c[i][j]))
            for i in range(3)
            for j in range(i)
        ):
            raise ValueError("covariance must be symmetric")
        # Sylvester's criterion: a symmetric matrix is positive definite iff its leading
        # principal minors are positive (plain Python: validation needs no numpy)
        m2 = c[0][0] * c[1][1] - c[0][1] * c[1][0]
        if not (c[0][0] > 0 and m2 > 0 and det3(c) > 0):
            raise ValueError("covariance must be positive definite (all eigenvalues > 0)")
        return self


class MixtureColor(ConfigModel):
    """A colour class as several Gaussians in YUV (e.g. lit and shaded carpet, the ball's lit and
    dark side): a pixel belongs to the class when it lies within the cut-off of any of them."""

    model: Literal["mixture"] = Field(description="Colour model kind")
    components: list[GaussianColor] = Field(
        min_length=1, max_length=4, description="The Gaussians (each with model: gaussian)"
    )


class BoxColor(ConfigModel):
    """A colour class as a box in YUV."""

    model: Literal["box"] = Field(description="Colour model kind")
    y: tuple[Number, Number] = described("Y range, inclusive", "0..255 code values")
    u: tuple[Number, Number] = described("U range, inclusive", "0..255 code values")
    v: tuple[Number, Number] = described("V range, inclusive", "0..255 code values")

    _code_values = field_validator("y", "u", "v")(lambda v, info: check_code_values(v, info))

    @model_validator(mode="after")
    def _ordered(self) -> BoxColor:
        for axis in ("y", "u", "v"):
            lo, hi = getattr(self, axis)
            if lo > hi:
                raise ValueError(f"{axis} range is reversed: {lo} > {hi}")
        return self


ColorClass = Annotated[GaussianColor | MixtureColor | BoxColor, Field(discriminator="model")]


class AutoGain(ConfigModel):
    """Follow the hall's brightness frame by frame: the frame's lighting gain is estimated from
    the pixels of the reference class's colour scaled by a gain (a gain scales Y and the chroma
    offsets U - 128, V - 128 alike), and every colour class is scaled by it before classifying."""

    reference: Annotated[str, Ref("colors", "colour class", local=True)] = Field(
        default="green", description="Colour class the gain is measured on"
    )
    min: Number = described("Lowest gain followed", "factor", default=0.5, gt=0)
    max: Number = described("Highest gain followed", "factor", default=1.8, gt=0)
    step: Number = described(
        "Gains are rounded to this (each gain compiles a table once)", "factor", default=0.05, gt=0
    )


class LensShading(ConfigModel):
    """The camera's lens shading (vignetting), taken out of every frame before classifying:
    light falls from the image centre as corner_light^(r^2 / 2), r the distance from the
    centre (r^2 is 1 at the middle of each edge, 2 at a corner), so each pixel is brightened by
    the inverse, Y and the chroma offsets U - 128, V - 128 alike. `villa calibrate-colors`
    measures it from the carpet's masks and fits the colours to the flattened frames."""

    corner_light: Number = described(
        "Share of the image centre's light an image corner keeps (1: no shading)",
        "share",
        gt=0.05,
        le=1,
    )


class CameraDefaults(ConfigModel):
    """Camera used for images without a sidecar."""

    name: Literal["top", "bottom"] = Field(default="top", description="Which Nao camera")
    fov: tuple[FieldOfView, FieldOfView] = described(
        "Horizontal and vertical field of view", "rad", default=(1.0641, 0.8315)
    )
    height: Length = described(
        "Camera height above the ground when standing; without a pose also the highest it is "
        "taken to stand, which bounds how far a ball at an image row can be",
        "m",
        default=0.523,
        gt=0,
    )
    pitch: Angle = described("Camera pitch down from horizontal", "rad", default=0.0209)
    fps: Number = described(
        "Frame rate, for velocities between frames without time stamps", "Hz", default=30.0, gt=0
    )
    known: bool = Field(
        default=True,
        description="False: the standing camera's pose is unknown, so an image without a pose "
        "in its sidecar gets no camera (pose features unavailable) instead of this one",
    )


FIELD_CLASSES = ("green", "white")  # the carpet and line classes every object's features read


class DetectorConfig(ConfigModel):
    """One file under `detectors/`: colour classes and the per-object fitness features."""

    ball_diameter: Length | None = described(
        "Ball diameter if it differs from the field's (e.g. 0.086 for the 2009 ball)",
        "m",
        default=None,
        gt=0,
    )
    camera: CameraDefaults = Field(
        default_factory=CameraDefaults, description="Default camera for images without a sidecar"
    )
    own_feet: Length = described(
        "Ground points closer than this in front of the robot are its own feet, not field: the "
        "band below a ball stops there (the toe is about 0.10 m ahead of the ankle, plus up to "
        "a 0.06 m step)",
        "m",
        default=0.16,
        ge=0,
    )
    colors: dict[str, ColorClass] = Field(min_length=1, description="Colour classes by name")
    auto_gain: AutoGain | None = Field(
        default=None, description="Follow the hall's brightness per frame (null: off)"
    )
    lens_shading: LensShading | None = Field(
        default=None,
        description="The camera's lens shading, taken out of each frame (null: none); the "
        "colours must be fitted to frames flattened the same way",
    )
    ball: ObjectDetector | None = Field(default=None, description="Ball detector")
    robot: ObjectDetector | None = Field(default=None, description="Robot (jersey) detector")
    penalty_cross: ObjectDetector | None = Field(default=None, description="Penalty cross detector")

    @model_validator(mode="after")
    def _field_classes(self) -> DetectorConfig:
        # the features measure the carpet and its lines by these names (below the ball, around a
        # cross, along a robot): without them every ball would fail silently
        objects = [o for o in ("ball", "robot", "penalty_cross") if getattr(self, o) is not None]
        missing = [repr(n) for n in FIELD_CLASSES if n not in self.colors]
        if objects and missing:
            raise ValueError(
                f"no colour class {' or '.join(missing)}: the {', '.join(objects)} features "
                f"measure the carpet as 'green' and its lines as 'white'; name your classes so "
                "(villa calibrate-colors --classes orange,green,white)"
            )
        return self
