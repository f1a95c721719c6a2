"""Fitting colour classes and detector statistics from labelled data.

`fit_colors`: Gaussian colour models (mean, covariance; or a mixture of two) from images and masks
whose pixel values name colour classes, weighted per labelled object and trimmed of outliers.
`fit_features`: feature means and sds from labelled true detections, with bounded features given
their optimal value as the mean (paper Section III-A).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..config.detectors import Feature
from .blobs import components
from .colors import beyond_grey

MIN_PIXELS = 20
TRIM_D2 = 11.34  # chi-square, 3 degrees of freedom, 99%: pixels beyond are seams and highlights


@dataclass
class ClassFit:
    """How a fitted colour class covers its labelled objects."""

    name: str
    objects: int
    pixels: int
    model: str  # 'gaussian', 'mixture of 2', or 'too few pixels'
    coverage: float | None  # mean over objects of the share of its pixels inside the class
    worst: float | None  # the least covered object's share
    takes: dict[str, float] = field(default_factory=dict)  # other class -> share taken
    # px: the smallest and largest object's extent (its box's longer side; pooled specks left
    # out), and the widest image's width
    across: tuple[int, int] | None = None
    image_width: int = 0
    edge: int | None = None  # px peeled off an object's edge as a blend (median over objects)

    @property
    def few(self) -> bool:
        """Fitted from fewer than FEW_OBJECTS objects, none spanning half the image width (as a
        carpet does, its light changing across it): how the colour varies from one object to
        the next (light, distance, blur) rests on too few of them to cover another's."""
        wide = self.across is not None and self.across[1] >= 0.5 * self.image_width
        return self.coverage is not None and self.objects < FEW_OBJECTS and not wide

    @property
    def only_near(self) -> bool:
        """The class labels objects (none spans half the image width, as a carpet would), and
        every one spans FAR_OBJECT of the image width or more: the masks hold no far (small)
        one, whose blurred, less saturated colour the class may then not cover."""
        if self.across is None:
            return False
        w = self.image_width
        return self.across[0] >= FAR_OBJECT * w and self.across[1] < 0.5 * w


# the unlabelled pixels (walls, floor, people, unmasked field) a class takes, every 7th of them:
# a carpet class that takes the walls leaves the field boundary nothing to find
UNLABELLED, UNLABELLED_STEP = "unlabelled", 7
MIN_OBJECT = 20  # px: smaller regions (specks of a painted or thresholded mask) are pooled
# assumed: an object spanning under a tenth of the image width is a far one (a ball 2-3 m away)
FAR_OBJECT = 0.1
# assumed: a class needs this many objects for its spread between objects; the 2009 rehearsal's
# five masked frames hold three whole balls, whose orange class (V sd 2.5) leaves out two balls
# of the log with V 6-11 above its mean, which ten masked frames (seven balls) cover
FEW_OBJECTS = 5
# A labelled region's edge may blend with what lies beyond it (a soft or JPEG-shared chroma
# edge, a mask painted past the object): across the 2009 frames' balls the chroma takes 4-8 px
# from 90% to 10% of its step (V along six balls' centre rows, 320 px wide), half of it inside
# the ball's box. Left in, a painted ball's blend stretched the orange class towards the carpet
# (V variance x 10; precision 0.79-0.96 on the 2009 rehearsal). Rings are peeled from the
# outside while their mean chroma lies more than BLEND_SHARE of the way from the rest of the
# region's to its surroundings' (AROUND px beyond it), up to EDGE_PER_320 px per 320 px of
# image width (half the widest edge measured).
EDGE_PER_320 = 4
BLEND_SHARE = 0.4  # assumed: a ring mostly beyond the object (README: 0.25 and 0.4 compared)
MIN_CHROMA_STEP = 4.0  # code values: surroundings nearer in chroma show no blend (assumed)
AROUND = 2


def edge_width(image_width: int, edge: int | None = None) -> int:
    """The most px peeled off a labelled region's edge: `edge` if given, by default
    EDGE_PER_320 per 320 px of image width, at least 1."""
    return max(1, round(EDGE_PER_320 * image_width / 320)) if edge is None else edge


def _core(yuv: np.ndarray, region: np.ndarray, box, edge: int) -> tuple[np.ndarray, int]:
    """The region (bool image) less the rings of its edge that blend with its surroundings
    (module constants), at most `edge` px and never below MIN_OBJECT px; and the px peeled.
    The image's border is no edge: the object goes on beyond it."""
    import cv2

    x, y, w, h = box
    pad = edge + AROUND
    y0, y1, x0, x1 = max(y - pad, 0), y + h + pad, max(x - pad, 0), x + w + pad
    cur: np.ndarray = region[y0:y1, x0:x1].astype(np.uint8)
    uv = yuv[y0:y1, x0:x1, 1:].astype(float)
    k = np.ones((3, 3), np.uint8)
    around = (cv2.dilate(cur, k, iterations=AROUND) > 0) & (cur == 0)
    if not around.any():
        return region, 0
    outside = uv[around].mean(0)
    peeled = 0
    while peeled < edge:
        # erode's default border value counts outside the image as inside the region
        inner = cv2.erode(cur, k)
        if np.count_nonzero(inner) < MIN_OBJECT:
            break
        rest = uv[inner > 0].mean(0)
        step = outside - rest
        if step @ step < MIN_CHROMA_STEP**2:
            break
        ring = uv[(cur > 0) & (inner == 0)].mean(0)
        if (ring - rest) @ step <= BLEND_SHARE * (step @ step):
            break
        cur, peeled = inner, peeled + 1
    if not peeled:
        return region, 0
    out = np.zeros_like(region)
    out[y0:y1, x0:x1] = cur > 0
    return out, peeled


def _objects(
    mask: np.ndarray, k: int, yuv: np.ndarray, edge: int = 0
) -> tuple[list[np.ndarray], list[int], list[int]]:
    """The pixel masks of each connected region labelled k (8-connected), each less the blend
    at its edge (`_core`, at most `edge` px), regions under MIN_OBJECT pixels pooled into one;
    and each unpooled region's extent (its box's longer side, px) and px peeled."""
    import cv2

    n, labels, stats, _ = components((mask == k).astype(np.uint8))
    big = [i for i in range(1, n) if stats[i, cv2.CC_STAT_AREA] >= MIN_OBJECT]
    cores = [
        _core(yuv, labels == i, tuple(int(v) for v in stats[i, :4]), edge)
        if edge
        else (labels == i, 0)
        for i in big
    ]
    out = [c for c, _ in cores]
    specks = (labels > 0) & ~np.isin(labels, big)
    if specks.any():
        out.append(specks)
    extents = [int(max(stats[i, cv2.CC_STAT_WIDTH], stats[i, cv2.CC_STAT_HEIGHT])) for i in big]
    return out, extents, [e for _, e in cores]


def _weighted_gaussian(px: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Weighted mean and covariance, trimmed of outliers (three rounds): robust to seams."""
    keep = np.ones(len(px), bool)
    for _ in range(3):
        ww = w * keep
        mean = (px * ww[:, None]).sum(0) / ww.sum()
        d = px - mean
        cov = (d * ww[:, None]).T @ d / ww.sum() + np.eye(3)  # +1: quantisation, invertible
        d2 = np.einsum("ni,ij,nj->n", d, np.linalg.inv(cov), d)
        new = d2 <= TRIM_D2
        if new.sum() < MIN_PIXELS or (new == keep).all():
            break
        keep = new
    return mean, cov


def _inside(px: np.ndarray, parts: list, limit: float) -> np.ndarray:
    """Which of the (N, 3) YUV pixels the class's Gaussians take, as its colour table does."""
    out = np.zeros(len(px), bool)
    for mean, cov in parts:
        d = px - mean
        inside = np.einsum("ni,ij,nj->n", d, np.linalg.inv(cov), d) <= limit * limit
        far = beyond_grey(mean[1:], px[:, 1:].T)
        out |= inside if far is None else inside & ~far
    return out


def _two_gaussians(px: np.ndarray, w: np.ndarray) -> list:
    """Two Gaussians by a weighted 2-means in YUV started from a brightness split (the lit and
    the shaded part of a surface)."""
    lab = px[:, 0] > np.median(px[:, 0])
    for _ in range(8):
        if lab.all() or not lab.any():
            break
        c = [np.average(px[lab == j], 0, w[lab == j]) for j in (False, True)]
        new = ((px - c[1]) ** 2).sum(1) < ((px - c[0]) ** 2).sum(1)
        if (new == lab).all():
            break
        lab = new
    parts = []
    for j in (False, True):
        sel = lab == j
        if sel.sum() >= MIN_PIXELS:
            parts.append(_weighted_gaussian(px[sel], w[sel]))
    return parts


def _samples(pairs: list[tuple[np.ndarray, np.ndarray]], classes: list[str], edge: int | None):
    """Per class: each labelled object's (N, 3) YUV pixels less the blend at its edge (at most
    `edge` px, None: `edge_width`), their weights (1/N: each object weighs the same), the
    object's index, and the objects' extents and px peeled."""
    samples: dict[str, list[np.ndarray]] = {c: [] for c in classes}
    weights: dict[str, list[np.ndarray]] = {c: [] for c in classes}
    owners: dict[str, list[np.ndarray]] = {c: [] for c in classes}
    extents: dict[str, list[int]] = {c: [] for c in classes}
    peeled: dict[str, list[int]] = {c: [] for c in classes}
    count = 0
    for yuv, mask in pairs:
        if mask.shape != yuv.shape[:2]:
            raise ValueError(
                f"mask size {mask.shape[::-1]} differs from image size {yuv.shape[1::-1]}"
            )
        for k, name in enumerate(classes, start=1):
            regions, ext, off = _objects(mask, k, yuv, edge_width(mask.shape[1], edge))
            extents[name] += ext
            peeled[name] += off
            for obj in regions:
                px = yuv[obj].reshape(-1, 3).astype(float)
                samples[name].append(px)
                weights[name].append(np.full(len(px), 1.0 / len(px)))
                owners[name].append(np.full(len(px), count))
                count += 1
    return samples, weights, owners, extents, peeled


def _note_takes(fits: list, models: dict, samples: dict, pairs: list, max_mahalanobis: float):
    """Each fitted class's share of the other classes' pixels and of the unlabelled ones (every
    UNLABELLED_STEP-th, picked before any is copied), into its ClassFit's `takes`."""
    rest = np.concatenate(
        [np.zeros((0, 3), np.uint8)]
        + [
            yuv.reshape(-1, 3)[np.flatnonzero(mask.ravel() == 0)[::UNLABELLED_STEP]]
            for yuv, mask in pairs
        ]
    )
    for f in fits:
        if f.name not in models:
            continue
        for other, opx in samples.items():
            if other != f.name and opx:
                inside = _inside(np.concatenate(opx), models[f.name], max_mahalanobis)
                f.takes[other] = float(inside.mean())
        if len(rest) and UNLABELLED not in samples:
            f.takes[UNLABELLED] = float(
                _inside(rest.astype(float), models[f.name], max_mahalanobis).mean()
            )


def fit_colors(
    pairs: list[tuple[np.ndarray, np.ndarray]],
    classes: list[str],
    max_mahalanobis: float = 3.0,
    max_components: int = 2,
    edge: int | None = None,
) -> tuple[dict[str, dict], list[ClassFit]]:
    """Colour classes from (yuv image, mask) pairs; mask value k (1-based) is classes[k-1], 0 is
    unlabelled. Each labelled region (object) weighs the same, however many pixels it has, so
    far and small objects shape the class as much as near ones; the rings of its edge whose
    colour blends with its surroundings are left out (`_core`: at most `edge` px, None:
    `edge_width` of the image); outliers are trimmed; a class
    gets two Gaussians where one does not fit (two cover clearly more, or as much in under half
    the colour space). Returns the colour entries for a detector file and how each class covers
    its objects and takes the other classes' pixels and the unlabelled ones."""
    samples, weights, owners, extents, peeled = _samples(pairs, classes, edge)
    colors, fits, models = {}, [], {}
    for name in classes:
        px = np.concatenate(samples[name]) if samples[name] else np.zeros((0, 3))
        n_obj = len(samples[name])
        if len(px) < MIN_PIXELS:
            fits.append(ClassFit(name, n_obj, len(px), "too few pixels", None, None))
            continue
        w, own = np.concatenate(weights[name]), np.concatenate(owners[name])
        parts, cover = _class_model(px, w, own, max_mahalanobis, max_components)
        models[name] = parts
        colors[name] = _entry(parts, max_mahalanobis)
        fits.append(
            ClassFit(
                name,
                n_obj,
                len(px),
                "gaussian" if len(parts) == 1 else f"mixture of {len(parts)}",
                *cover,
            )
        )
    _note_takes(fits, models, samples, pairs, max_mahalanobis)
    width = max((m.shape[1] for _, m in pairs), default=0)
    for f in fits:
        ext = extents[f.name]
        f.across, f.image_width = ((min(ext), max(ext)) if ext else None), width
        f.edge = int(np.median(peeled[f.name])) if peeled[f.name] else None
    return colors, fits


def _class_model(px, w, own, max_mahalanobis: float, max_components: int):
    """One Gaussian, or two where one does not fit: one covers clearly less, or as much only
    by being far wider than two (a bimodal class: lit and shaded). A chromatic class is fitted
    to its pixels on its own side of grey (`own_side`). Returns the parts and their coverage of
    the class's objects (all their pixels)."""
    fit = own_side(px, w)
    parts = [_weighted_gaussian(px[fit], w[fit])]
    cover = _coverage(px, own, parts, max_mahalanobis)
    if max_components > 1:
        two = _two_gaussians(px[fit], w[fit])
        if len(two) == 2:
            cover2 = _coverage(px, own, two, max_mahalanobis)
            if cover2[0] > cover[0] + 0.05 or (
                cover2[0] >= cover[0] - 0.02 and _volume(two) < 0.5 * _volume(parts)
            ):
                return two, cover2
    return parts, cover


def own_side(px: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(N,) bool: the (N, 3) YUV pixels to fit a class on - for a chromatic class (its weighted
    chroma mean far from grey, `beyond_grey`) those on its own side of grey, for others all. A
    labelled pixel beyond grey is not the class in any light but a blend with what surrounds it
    (a far ball's chroma, which JPEG shares with the carpet): left in, such pixels stretch the
    class towards the carpet's colour."""
    mean = (px * w[:, None]).sum(0) / w.sum()
    far = beyond_grey(mean[1:], px[:, 1:].T)
    if far is None or int((~far).sum()) < MIN_PIXELS:
        return np.ones(len(px), bool)
    return ~far


def _volume(parts: list) -> float:
    """The colour space a model's Gaussians take (sum of sqrt det covariance)."""
    return float(sum(math.sqrt(max(np.linalg.det(c), 0.0)) for _, c in parts))


def _coverage(px, own, parts, limit) -> tuple[float, float]:
    inside = _inside(px, parts, limit)
    shares = [float(inside[own == o].mean()) for o in np.unique(own)]
    return float(np.mean(shares)), float(np.min(shares))


def _entry(parts: list, limit: float) -> dict:
    def one(mean, cov) -> dict:
        return {
            "model": "gaussian",
            "mean": [round(float(v), 2) for v in mean],
            "covariance": [[round(float(v), 3) for v in row] for row in cov],
            "max_mahalanobis": limit,
        }

    if len(parts) == 1:
        return one(*parts[0])
    return {"model": "mixture", "components": [one(m, c) for m, c in parts]}


# features whose range is bounded on one side: the optimal value becomes the mean
BOUNDED = {
    "orange_fraction": (1.0, "above"),
    "below_green_white_fraction": (1.0, "above"),
    "circle_deviation": (0.0, "below"),
    "above_field_boundary": (0.0, "below"),
    "distance_discrepancy": (0.0, "below"),
    "width_distance_excess": (0.0, "below"),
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


# features whose true value is its bound but for the errors of what they rest on (the field
# boundary, a blob's width): true detections say nothing of how far from it a decoy lies, so
# the template's sd is kept
NOT_FITTED = {"above_field_boundary", "width_distance_excess"}


def fit_features(samples: dict[str, list[float]], template: list[Feature]) -> list[dict]:
    """Feature entries from measured values of true detections. The sd is the root mean square
    deviation from the chosen mean (so a bounded feature's sd measures how far real detections
    fall from the optimum); template settings (sd_per_distance, enabled) are kept, and so is
    the whole entry of a feature in NOT_FITTED."""
    out = []
    for f in template:
        if f.name in NOT_FITTED:
            out.append(f.model_dump(exclude_none=True))
            continue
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
