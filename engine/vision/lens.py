"""Lens shading (vignetting) measured from labelled frames: how much light a camera's image
corners keep of its centre's, from one class's masked pixels (the carpet, which covers the
image from side to side)."""

from __future__ import annotations

import functools

import numpy as np

STEP = 7  # every 7th labelled pixel
MIN_PIXELS = 500
# assumed, between two measured cameras: the 2009 camera's corners keep 68% of the centre's
# light and its corner balls are found; at 40% (the 2009 rehearsal's `--look vignette`) the
# colour classes of masks without a corner ball miss the corner balls (recall 0.844)
DARK_CORNERS = 0.6
# assumed: a camera whose corners keep less than this of the centre's light has its frames
# brightened towards the corners (`flatten`); the shading of the 2009 camera, 68%, with it
LENS_CORRECT = 0.9
# assumed: darker corners than this are more likely the masks' carpet lit unevenly (a spotlight
# on the middle of the field) than a lens; "auto" leaves them in and says so
LENS_IMPLAUSIBLE = 0.25


def to_correct(measured: float | None, requested: str | float) -> float | None:
    """The corner light to take out of the frames: `requested` itself when a share, none for
    "off", and for "auto" the measured share when the corners are dark enough to matter
    (under LENS_CORRECT) and not so dark that a lens is unlikely (LENS_IMPLAUSIBLE)."""
    if requested == "off":
        return None
    if requested == "auto":
        plausible = measured is not None and LENS_IMPLAUSIBLE <= measured < LENS_CORRECT
        return measured if plausible else None
    return float(requested)


def _r2(rows: np.ndarray, cols: np.ndarray, h: int, w: int) -> np.ndarray:
    """Squared distance of these pixels' centres from the centre of an (h, w) image, 1 at the
    middle of each edge and 2 at a corner."""
    return ((cols + 0.5 - w / 2) / (w / 2)) ** 2 + ((rows + 0.5 - h / 2) / (h / 2)) ** 2


@functools.lru_cache(maxsize=8)
def _maps(h: int, w: int, corner: float) -> tuple[np.ndarray, np.ndarray]:
    yy, xx = np.mgrid[0:h, 0:w]
    gain = corner ** (-_r2(yy, xx, h, w) / 2)  # the inverse of light falling as corner^(r^2 / 2)
    return gain.astype(np.float32), (128.0 * (1.0 - gain)).astype(np.float32)


def flatten(yuv: np.ndarray, corner: float) -> np.ndarray:
    """(H, W, 3) uint8 YUV with the lens shading taken out: each pixel brightened by
    corner^(-r^2 / 2) (the model `corner_light` measures), Y and the chroma offsets U - 128,
    V - 128 alike, as more light would; clipped to 0..255. The identity at corner 1. Plane by
    plane, in the planar layout frames are decoded to (each channel's plane contiguous)."""
    if corner >= 1.0:
        return yuv
    from .blobs import cv2_one_thread

    cv2 = cv2_one_thread()
    h, w = yuv.shape[:2]
    gain, offset = _maps(h, w, float(corner))
    planes = np.empty((3, h, w), np.uint8)
    cv2.multiply(np.ascontiguousarray(yuv[..., 0]), gain, dst=planes[0], dtype=cv2.CV_8U)
    for c in (1, 2):
        scaled = cv2.multiply(np.ascontiguousarray(yuv[..., c]), gain, dtype=cv2.CV_32F)
        cv2.add(scaled, offset, dst=planes[c], dtype=cv2.CV_8U)
    return planes.transpose(1, 2, 0)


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
        r2s.append(_r2(rows, cols, h, w))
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
