"""The field: SPL 2013 dimensions (spl-facts section 4), and the names expressions may use."""

from __future__ import annotations

from pydantic import model_validator

from .base import ConfigModel
from .quantities import Length, described


class FieldConfig(ConfigModel):
    """Field geometry in metres. Lines are measured between line centres."""

    length: Length = described("Field length between the goal-line centres", "m", default=9.0, gt=0)
    width: Length = described("Field width between the sideline centres", "m", default=6.0, gt=0)
    line_width: Length = described("Width of the white lines", "m", default=0.05, gt=0)
    border_strip: Length = described(
        "Carpet beyond the lines on every side", "m", default=0.7, ge=0
    )
    penalty_area_depth: Length = described(
        "Penalty area depth from the goal line", "m", default=0.6, gt=0
    )
    penalty_area_width: Length = described("Penalty area width", "m", default=2.2, gt=0)
    penalty_cross_distance: Length = described(
        "Penalty cross distance from the goal line", "m", default=1.8, gt=0
    )
    penalty_cross_size: Length = described("Penalty cross arm length", "m", default=0.1, gt=0)
    center_circle_diameter: Length = described("Centre circle diameter", "m", default=1.5, gt=0)
    goal_width: Length = described("Distance between the goal-post centres", "m", default=1.6, gt=0)
    goal_post_diameter: Length = described("Goal post diameter", "m", default=0.1, gt=0)
    goal_height: Length = described("Crossbar height", "m", default=0.8, gt=0)
    goal_depth: Length = described(
        "Depth of the goal net behind the goal line", "m", default=0.5, gt=0
    )
    ball_diameter: Length = described("Ball diameter", "m", default=0.065, gt=0)
    ball_mass: float = described("Ball mass", "kg", default=0.055, gt=0)

    @model_validator(mode="after")
    def _consistent(self) -> FieldConfig:
        if self.penalty_area_width >= self.width:
            raise ValueError("penalty_area_width must be smaller than the field width")
        if self.goal_width >= self.width:
            raise ValueError("goal_width must be smaller than the field width")
        if self.penalty_cross_distance >= self.length / 2:
            raise ValueError("penalty_cross_distance must be less than half the field length")
        return self

    def names(self) -> dict[str, float]:
        """Names usable in length expressions elsewhere in the config (metres)."""
        return field_names(self)


def field_names(f: FieldConfig) -> dict[str, float]:
    names = {k: float(v) for k, v in f.model_dump().items()}
    names.update(
        half_length=f.length / 2,
        half_width=f.width / 2,
        goal_half_width=f.goal_width / 2,
        penalty_cross_x=f.length / 2 - f.penalty_cross_distance,
        penalty_area_x=f.length / 2 - f.penalty_area_depth,
        center_circle_radius=f.center_circle_diameter / 2,
        ball_radius=f.ball_diameter / 2,
    )
    return names
