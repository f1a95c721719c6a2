"""Fitting colour classes and detector statistics from labelled data.

`fit_colors`: Gaussian colour models (mean, covariance) from images and masks whose pixel values
name colour classes. `fit_features`: feature means and sds from labelled true detections, with
bounded features given their optimal value as the mean (paper Section III-A).
"""

from __future__ import annotations

import math

import numpy as np

from ..config.detectors import Feature

MIN_PIXELS = 20


def fit_colors(
    pairs: list[tuple[np.ndarray, np.ndarray]], classes: list[str], max_mahalanobis: float = 3.0
) -> tuple[dict[str, dict], dict[str, int]]:
    """Gaussian colour classes from (yuv image, mask) pairs; mask value k (1-based) is
    classes[k-1], 0 is unlabelled. Returns the colour entries for a detector file and the number
    of pixels each was fitted on."""
    samples: dict[str, list[np.ndarray]] = {c: [] for c in classes}
    for yuv, mask in pairs:
        if mask.shape != yuv.shape[:2]:
            raise ValueError(
                f"mask size {mask.shape[::-1]} differs from image size {yuv.shape[1::-1]}"
            )
        for k, name in enumerate(classes, start=1):
            px = yuv[mask == k]
            if len(px):
                samples[name].append(px.reshape(-1, 3).astype(float))
    colors, counts = {}, {}
    for name, parts in samples.items():
        px = np.concatenate(parts) if parts else np.zeros((0, 3))
        counts[name] = len(px)
        if len(px) < MIN_PIXELS:
            continue
        mean = px.mean(0)
        cov = np.cov(px.T) + np.eye(3) * 1.0  # +1 code value^2: quantisation, keeps it invertible
        colors[name] = {
            "model": "gaussian",
            "mean": [round(float(v), 2) for v in mean],
            "covariance": [[round(float(v), 3) for v in row] for row in cov],
            "max_mahalanobis": max_mahalanobis,
        }
    return colors, counts


# features whose range is bounded on one side: the optimal value becomes the mean
BOUNDED = {
    "orange_fraction": (1.0, "above"),
    "below_green_white_fraction": (1.0, "above"),
    "circle_deviation": (0.0, "below"),
    "distance_discrepancy": (0.0, "below"),
    "field_distance": (0.0, "below"),
    "velocity": (0.0, "below"),
    "width_over_height": (1.0, "above"),
    "height_over_width": (1.0, "above"),
    "jersey_fraction": (1.0, "above"),
    "robot_color_fraction": (1.0, "above"),
    "torso_feet_discrepancy": (0.0, "below"),
    "octant_green_fraction": (1.0, "above"),
    "cross_distance": (0.0, "below"),
}


def fit_features(samples: dict[str, list[float]], template: list[Feature]) -> list[dict]:
    """Feature entries from measured values of true detections. The sd is the root mean square
    deviation from the chosen mean (so a bounded feature's sd measures how far real detections
    fall from the optimum); template settings (sd_per_distance, enabled) are kept."""
    out = []
    for f in template:
        vals = [
            v
            for x in samples.get(f.name, [])
            for v in (x if isinstance(x, list) else [x])
            if v is not None and math.isfinite(v)
        ]
        entry = f.model_dump(exclude_none=True)
        if len(vals) >= 2:
            a = np.asarray(vals, dtype=float)
            mean, side = BOUNDED.get(f.name, (float(a.mean()), None))
            sd = float(np.sqrt(np.mean((a - mean) ** 2)))
            entry.update(mean=round(mean, 4), sd=round(max(sd, 1e-3), 4))
            if side:
                entry["one_sided"] = side
        out.append(entry)
    return out
