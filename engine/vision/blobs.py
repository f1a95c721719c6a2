"""Blobs: 8-connected components of one colour class (OpenCV; 2.8x faster than scipy.ndimage
here, see docs/performance.md)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry import box_overlap

_ONE_THREAD: list[bool] = []


def components(mask: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """8-connected components of a uint8 mask: count (with the background), labels, stats,
    centroids, as cv2.connectedComponentsWithStats. By Grana's block-based algorithm on one
    thread: the same labels as OpenCV's default, in a third of its CPU time on one thread, and
    OpenCV's worker threads only spin on images this small (villa parallelises by processes)."""
    cv2 = cv2_one_thread()
    return cv2.connectedComponentsWithStatsWithAlgorithm(mask, 8, cv2.CV_32S, cv2.CCL_GRANA)


def cv2_one_thread():
    """OpenCV, its worker threads off: they only spin on images this small (villa
    parallelises by processes)."""
    import cv2

    if not _ONE_THREAD:
        cv2.setNumThreads(1)
        _ONE_THREAD.append(True)
    return cv2


@dataclass(frozen=True)
class Blob:
    """A connected component: pixel bbox (x0, y0, x1, y1), x1 and y1 exclusive."""

    bbox: tuple[int, int, int, int]
    count: int
    centroid: tuple[float, float]
    mask: np.ndarray  # (y1 - y0, x1 - x0) bool, this blob's pixels within its bbox

    @property
    def width(self) -> int:
        return self.bbox[2] - self.bbox[0]

    @property
    def height(self) -> int:
        return self.bbox[3] - self.bbox[1]

    def edge_points(self, image_size: tuple[int, int]) -> np.ndarray:
        """(N, 2) pixel centres (u, v) on the blob's outer contour (holes inside the blob do
        not count), leaving out the image border, where a cut-off object has no real edge."""
        import cv2

        contours, _ = cv2.findContours(
            self.mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE
        )
        if not contours:
            return np.zeros((0, 2))
        pts = np.concatenate(contours).reshape(-1, 2) + np.array(self.bbox[:2])
        w, h = image_size
        u, v = pts[:, 0], pts[:, 1]
        keep = (u > 0) & (v > 0) & (u < w - 1) & (v < h - 1)
        return pts[keep] + 0.5


def grow_blob(blob: Blob, near, size: tuple[int, int], margin: int) -> Blob:
    """The blob with the pixels that `near(x0, y0, x1, y1)` (a bool window) marks and that are
    connected to it within `margin` pixels of its box added: the same object's darker or blurred
    pixels. `size` is the image's (W, H)."""
    w, h = size
    x0, y0, x1, y1 = blob.bbox
    a, b, c, d = max(0, x0 - margin), max(0, y0 - margin), min(w, x1 + margin), min(h, y1 + margin)
    win = near(a, b, c, d).copy()
    win[y0 - b : y1 - b, x0 - a : x1 - a] |= blob.mask
    n, labels, stats, cents = components(win.view(np.uint8))
    seed = labels[y0 - b : y1 - b, x0 - a : x1 - a][blob.mask]
    member = np.zeros(n, bool)
    member[seed] = True
    member[0] = False
    ids = np.flatnonzero(member)
    if len(ids) == 0:
        return blob
    # the union of the seed's components, from their stats (no pass over the window)
    s = stats[ids]
    bx0, by0 = int(s[:, 0].min()), int(s[:, 1].min())
    bx1, by1 = int((s[:, 0] + s[:, 2]).max()), int((s[:, 1] + s[:, 3]).max())
    area = s[:, 4].astype(float)
    cx, cy = (cents[ids] * area[:, None]).sum(0) / area.sum()
    mask = member.take(labels[by0:by1, bx0:bx1])
    return Blob(
        (bx0 + a, by0 + b, bx1 + a, by1 + b), int(area.sum()), (float(cx + a), float(cy + b)), mask
    )


def find_blobs(
    class_map: np.ndarray,
    class_id: int,
    min_width: int = 1,
    min_height: int = 1,
    max_blobs: int = 64,
) -> list[Blob]:
    """Components of `class_id`, largest first, at most `max_blobs`, smaller than the minimum
    size dropped."""
    import cv2

    mask = np.equal(class_map, class_id).view(np.uint8)
    # the components of the rows and columns that hold the class only: the same components
    # (raster order is kept), for the cost of what the class covers rather than of the image
    rows = np.flatnonzero(mask.any(1))
    if not rows.size:
        return []
    cols = np.flatnonzero(mask.any(0))
    r0, c0 = int(rows[0]), int(cols[0])
    crop = np.ascontiguousarray(mask[r0 : int(rows[-1]) + 1, c0 : int(cols[-1]) + 1])
    n, labels, stats, cents = components(crop)
    blobs = []
    order = np.argsort(-stats[1:, cv2.CC_STAT_AREA]) + 1
    for i in order[:max_blobs]:
        x, y, w, h, area = (int(v) for v in stats[i])
        if w < min_width or h < min_height:
            continue
        # the centroid as OpenCV gives it for the whole image: the sums of the pixels'
        # coordinates (integers, exact in a double) over the area
        cx = (round(float(cents[i][0]) * area) + c0 * area) / area
        cy = (round(float(cents[i][1]) * area) + r0 * area) / area
        blobs.append(
            Blob(
                (x + c0, y + r0, x + c0 + w, y + r0 + h),
                area,
                (cx + 0.5, cy + 0.5),
                labels[y : y + h, x : x + w] == i,
            )
        )
    return blobs


def merge_blobs(a: Blob, b: Blob) -> Blob:
    """One blob of both blobs' pixels."""
    x0, y0 = min(a.bbox[0], b.bbox[0]), min(a.bbox[1], b.bbox[1])
    x1, y1 = max(a.bbox[2], b.bbox[2]), max(a.bbox[3], b.bbox[3])
    mask = np.zeros((y1 - y0, x1 - x0), bool)
    for blob in (a, b):
        bx0, by0, bx1, by1 = blob.bbox
        mask[by0 - y0 : by1 - y0, bx0 - x0 : bx1 - x0] |= blob.mask
    ys, xs = np.nonzero(mask)
    return Blob(
        (x0, y0, x1, y1), len(xs), (float(xs.mean() + x0 + 0.5), float(ys.mean() + y0 + 0.5)), mask
    )


def drop_fragments(blobs: list[Blob], share: float = 0.5) -> list[Blob]:
    """The blobs, in their order, less those lying mostly (`share` of their box's area or more)
    within the box of a blob with more pixels and within their own size (larger side, px) of
    its pixels: one object is not seen inside another, and such a blob is a fragment of the
    bigger one (a compressed image's chroma at the ball's edge, its shadow, a highlight) that
    would be scored as a small, far ball of its own. A blob merely inside a wide blob's box
    (a ball on the carpet below a floor of the ball's hue) is no fragment."""
    out = []
    for i, b in enumerate(blobs):
        area, reach = b.width * b.height, max(b.width, b.height)
        inside = any(
            (o.count, -j) > (b.count, -i)
            and box_overlap(b.bbox, o.bbox) >= share * area
            and _pixels_near(o, b.bbox, reach)
            for j, o in enumerate(blobs)
        )
        if not inside:
            out.append(b)
    return out


def _pixels_near(blob: Blob, box: tuple[int, int, int, int], reach: int) -> bool:
    """Whether any of the blob's pixels lie within `reach` px of the box (either axis)."""
    x0, y0, x1, y1 = box
    bx0, by0 = blob.bbox[:2]
    a, c = max(x0 - reach - bx0, 0), min(x1 + reach - bx0, blob.width)
    b, d = max(y0 - reach - by0, 0), min(y1 + reach - by0, blob.height)
    return c > a and d > b and bool(blob.mask[b:d, a:c].any())


def coarse_blobs(mask: np.ndarray, min_size: int, max_blobs: int = 16) -> list[Blob]:
    """Regions of a bool mask found at half resolution (a quarter of the components' cost),
    pixels up to 4 apart joined (a dim object's noisy pixels are scattered), largest first, at
    least `min_size` pixels wide or tall at full resolution: each a Blob of the mask's pixels
    within its box (a sparse search, for rare classes)."""
    import cv2

    small = cv2.dilate(np.ascontiguousarray(mask[::2, ::2]).view(np.uint8), np.ones((3, 3)))
    n, _, stats, _ = components(small)
    h, w = mask.shape
    out = []
    for i in np.argsort(-stats[1:, 4])[:max_blobs] + 1:
        x, y, bw, bh = (int(v) for v in stats[i, :4])
        if max(bw, bh) * 2 < min_size:
            continue
        x0, y0 = max(0, 2 * x - 1), max(0, 2 * y - 1)
        x1, y1 = min(w, 2 * (x + bw) + 1), min(h, 2 * (y + bh) + 1)
        pix = mask[y0:y1, x0:x1]
        ys, xs = np.nonzero(pix)
        if len(xs) == 0:
            continue
        a, b, c, d = xs.min(), ys.min(), xs.max() + 1, ys.max() + 1
        out.append(
            Blob(
                (int(x0 + a), int(y0 + b), int(x0 + c), int(y0 + d)),
                len(xs),
                (float(xs.mean() + x0 + 0.5), float(ys.mean() + y0 + 0.5)),
                pix[b:d, a:c],
            )
        )
    return out
