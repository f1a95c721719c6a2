"""Gaussian fitness, paper eq. (1): P(x) = G(x, mu, Sigma) / G(mu, mu, Sigma) with diagonal Sigma,
i.e. prod_i exp(-z_i^2 / 2), z_i = (x_i - mu_i) / sd_i. One-sided features are not penalised
beyond the mean on their free side; sds may grow with distance (sd = max(sd, k x distance)).
Unavailable features are left out; a value that is not a number makes the fitness 0."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config.detectors import Feature


@dataclass(frozen=True)
class FeatureScore:
    """One feature of one candidate: its value, the sd used, z-score and factor. `value`, `z`
    and `factor` are None when the feature is unavailable."""

    name: str
    value: float | list[float] | None
    sd: float
    z: float | list[float] | None
    factor: float | None


def _z(x: float, f: Feature, sd: float) -> float:
    z = (x - f.mean) / sd
    if (f.one_sided == "above" and z > 0) or (f.one_sided == "below" and z < 0):
        return 0.0
    return z


def score_features(
    values: dict,
    distance: float | None,
    features: list[Feature],
    extra_sd: dict[str, float] | None = None,
    sd_floor: dict[str, float] | None = None,
) -> tuple[float, list[FeatureScore]]:
    """Fitness in [0, 1] and the per-feature breakdown; `extra_sd` adds to a feature's sd (the
    velocity's position uncertainty over the frame interval), `sd_floor` raises it to at least
    that (what the measurement's own error makes of a feature)."""
    fitness = 1.0
    out = []
    for f in features:
        if not f.enabled:
            continue
        sd = f.sd
        if f.sd_per_distance is not None and distance is not None and math.isfinite(distance):
            sd = max(sd, f.sd_per_distance * distance)
        if sd_floor:
            sd = max(sd, sd_floor.get(f.name, 0.0))
        if extra_sd:
            sd += extra_sd.get(f.name, 0.0)
        x = values.get(f.name)
        if x is None:
            out.append(FeatureScore(f.name, None, sd, None, None))
            continue
        xs = x if isinstance(x, list) else [x]
        zs = [_z(xi, f, sd) if math.isfinite(xi) else math.nan for xi in xs]
        factor = 1.0
        for z in zs:
            factor *= math.exp(-0.5 * z * z) if math.isfinite(z) else 0.0
        fitness *= factor
        out.append(FeatureScore(f.name, x, sd, zs if isinstance(x, list) else zs[0], factor))
    return fitness, out


def passes_sequential(scores: list[FeatureScore], k: float) -> tuple[bool, str | None]:
    """The paper's earlier method: each available feature must lie within k sd of its mean (on
    its penalised side). Returns (passed, first failing feature)."""
    for s in scores:
        if s.z is None:
            continue
        zs = s.z if isinstance(s.z, list) else [s.z]
        if any(not math.isfinite(z) or abs(z) > k for z in zs):
            return False, s.name
    return True, None


def passes_checks(values: dict, checks) -> tuple[bool, str | None]:
    """The 2012 sequential method: each check in order; a measured value outside its [min, max]
    fails the candidate (not a number fails too; unavailable passes). Returns (passed, the first
    failing feature)."""
    for chk in checks:
        x = values.get(chk.feature)
        if x is None:
            continue
        for v in x if isinstance(x, list) else [x]:
            if (
                not math.isfinite(v)
                or (chk.min is not None and v < chk.min)
                or (chk.max is not None and v > chk.max)
            ):
                return False, chk.feature
    return True, None
