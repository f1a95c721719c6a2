"""Lens shading (vignetting) measured from labelled frames: how much light a camera's image
corners keep of its centre's, from one class's masked pixels (the carpet, which covers the
image from side to side)."""

from __future__ import annotations

import numpy as np

STEP = 7  # every 7th labelled pixel
MIN_PIXELS = 500
# assumed, between two measured cameras: the 2009 camera's corners keep 68% of the centre's
# light and its corner balls are found; at 40% (the 2009 rehearsal's `--look vignette`) the
# colour classes of masks without a corner ball miss the corner balls (recall 0.844)
DARK_CORNERS = 0.6


def corner_light(pairs: list[tuple[np.ndarray, np.ndarray]], k: int) -> float | None:
    """The share of the centre's light an image corner keeps, from the pixels labelled k in
    the (yuv image, index mask) pairs: log Y against r^2 (r the distance from the image centre,
    1 at the middle of each edge, so a corner lies at r^2 = 2) with one intercept per row of
    each frame (the carpet's light changes with its distance, which the row gives), so the
    slope comes from the light across each row; exp(2 x slope), None for too few pixels."""
    row_ids, r2s, logs = [], [], []
    for i, (yuv, mask) in enumerate(pairs):
        h, w = mask.shape
        rows, cols = np.nonzero(mask == k)
        rows, cols = rows[::STEP], cols[::STEP]
        if not len(rows):
            continue
        r2s.append(((cols + 0.5 - w / 2) / (w / 2)) ** 2 + ((rows + 0.5 - h / 2) / (h / 2)) ** 2)
        row_ids.append(rows + h * i)  # each frame's rows apart
        logs.append(np.log(np.maximum(yuv[rows, cols, 0].astype(float), 1.0)))
    if sum(len(b) for b in row_ids) < MIN_PIXELS:
        return None
    row_id, r2, y = np.concatenate(row_ids), np.concatenate(r2s), np.concatenate(logs)
    # the slope within the rows: each row's mean taken out of r^2 and log Y alike
    _, inv = np.unique(row_id, return_inverse=True)
    counts = np.bincount(inv)
    dr = r2 - (np.bincount(inv, r2) / counts)[inv]
    dy = y - (np.bincount(inv, y) / counts)[inv]
    spread = float(dr @ dr)
    if spread <= 1e-9:
        return None
    return float(np.exp(2.0 * (dr @ dy) / spread))
