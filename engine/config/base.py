"""The base of every config model: unknown keys rejected, non-finite numbers rejected, immutable."""

from collections.abc import Sequence

from pydantic import BaseModel, ConfigDict, model_validator

from .quantities import Length, described


def det3(m: Sequence[Sequence[float]]) -> float:
    """Determinant of a 3x3 matrix (rows), in plain floats: validation needs no numpy."""
    return float(
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    )


class ConfigModel(BaseModel):
    model_config = ConfigDict(
        extra="forbid", allow_inf_nan=False, frozen=True, validate_default=True
    )


class Range(ConfigModel):
    """A closed interval; either end may be left open."""

    min: Length | None = described("Lower end (open if missing)", "m", default=None)
    max: Length | None = described("Upper end (open if missing)", "m", default=None)

    @model_validator(mode="after")
    def _ordered(self) -> "Range":
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min {self.min} is greater than max {self.max}")
        return self

    def contains(self, value: float) -> bool:
        return (self.min is None or value >= self.min) and (self.max is None or value <= self.max)

    def clamp(self, value: float) -> float:
        if self.min is not None:
            value = max(value, self.min)
        if self.max is not None:
            value = min(value, self.max)
        return value
