"""Measurements of blob candidates (paper Section III-A; definitions after spl-facts section 5).

Each function returns a dict of feature name -> value, where None means *unavailable* for this
image (no camera pose, the region lies off the image): such a feature is left out of the fitness
product, never set to its mean. Values are fractions, ratios or metres as the feature's name says.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ..config.field import FieldConfig
from ..kinematics import CameraModel, Intrinsics
from .blobs import Blob
from .colors import ColorTable
from .field_boundary import (
    FieldBoundary,
    carpet_top,
    field_boundary,
    frame_carpet,
    sample_grid,
    share_above,
    takes_grey,
)

# assumed: a carpet class that takes less of the carpet it shows is lit unlike its masks
DENSE_CARPET = 0.6
# assumed: a cut ball's fitted centre this many radii inside the image (more than 240 deg of
# its outline in view) gives its size
CENTRE_IN_VIEW = 0.5
# assumed: the band below a ball measures once this share of it is in the image; of less, the
# first rows are mostly the ball's own rim, blurred into the carpet by motion and JPEG
BAND_IN_VIEW = 0.5


@dataclass
class Scene:
    """What a feature may look at: the classified image and the camera."""

    class_map: np.ndarray
    colors: ColorTable
    intrinsics: Intrinsics
    camera: CameraModel | None
    field: FieldConfig
    robot_pose: tuple[float, float, float] | None
    yuv: np.ndarray | None = None  # the image, for chroma tests
    chroma_tolerance: float = 0.0  # > 0: a pixel of a class's chroma counts for it (any brightness)
    own_feet: float = 0.0  # m ahead of the robot's origin where its own toes end
    cells: np.ndarray | None = None  # the colour table's cell of each pixel (`ColorTable.cells`)
    camera_height: float = 0.0  # m, the camera's highest stand (no pose: bounds a ball's distance)

    def near(
        self, x0: int, y0: int, x1: int, y1: int, class_id: int | tuple[int, ...], limit: float
    ) -> np.ndarray:
        """`ColorTable.chroma_near` over a window of the image (pixels x0..x1, y0..y1)."""
        assert self.yuv is not None
        cells = None if self.cells is None else self.cells[y0:y1, x0:x1]
        return self.colors.chroma_near(self.yuv[y0:y1, x0:x1], class_id, limit, cells)

    @property
    def size(self) -> tuple[int, int]:
        return self.class_map.shape[1], self.class_map.shape[0]

    def fraction(
        self,
        x0: float,
        y0: float,
        x1: float,
        y1: float,
        ids: tuple[int, ...],
        min_visible: float = 0.0,
        v_max: float = math.inf,
        shade: bool = False,
    ) -> float | None:
        """Fraction of the pixels of a box (clipped to the image and to rows above v_max) whose
        class is in `ids`; None when less than `min_visible` of the box remains (or none)."""
        w, h = self.size
        a, b = max(0, int(math.floor(x0))), max(0, int(math.floor(y0)))
        c, d = min(w, int(math.ceil(x1))), min(h, int(math.ceil(min(y1, v_max))))
        if c <= a or d <= b:
            return None
        if (c - a) * (d - b) < min_visible * max(x1 - x0, 1) * max(y1 - y0, 1):
            return None
        win = self.class_map[b:d, a:c]
        hit = class_members(ids).take(win) if len(ids) > 1 else win == ids[0]
        if shade and self.yuv is not None and self.chroma_tolerance > 0:
            hit |= self.near(a, b, c, d, ids, self.chroma_tolerance)  # their shaded pixels too
        return float(hit.mean())

    @functools.cached_property
    def own_feet_v(self) -> float:
        """Image row (px) of the robot's own toes (`own_feet` m ahead of the robot's origin);
        inf without a camera pose or when they are out of view."""
        if self.camera is None:
            return math.inf
        toe = self.camera.project(np.array([self.own_feet, 0.0, 0.0]))
        return float(toe[1]) if np.isfinite(toe[1]) else math.inf

    @functools.cached_property
    def boundary(self) -> FieldBoundary | None:
        """The field boundary in the image (`field_boundary`): the carpet by its class or,
        where that takes under DENSE_CARPET of the carpet it shows (a hall lit unlike its
        masks) and the detector has a chroma tolerance, also by its chroma at any brightness;
        where the class takes grey, only its pixels of the frame's own carpet colour
        (`frame_carpet`); None without a green class or when too little carpet is in view."""
        green = self.ids("green")
        if not green:
            return None
        cols, rows = sample_grid(*self.size)
        sub = self.class_map[rows, cols]
        pixels = _field_lookup(green, self.ids("white")).take(sub, axis=0)
        if self.yuv is not None and takes_grey(self.colors, green[0]):
            pixels[..., 0] &= frame_carpet(self.yuv[rows, cols], sub == green[0])
        found = field_boundary(pixels, cols, self.size[1])
        if (found is not None and found.density >= DENSE_CARPET) or (
            self.yuv is None or self.chroma_tolerance <= 0
        ):
            return found
        cells = None if self.cells is None else self.cells[rows, cols]
        tol = self.chroma_tolerance
        near = self.colors.chroma_near(self.yuv[rows, cols], green, tol, cells)
        pixels |= near.view(np.uint8)[..., None]  # carpet and field; half a masked write's time
        return field_boundary(pixels, cols, self.size[1])

    def ids(self, *names: str) -> tuple[int, ...]:
        return tuple(self.colors.id(n) for n in names if n in self.colors.names)

    def to_field(self, p: np.ndarray) -> tuple[float, float] | None:
        if self.robot_pose is None:
            return None
        x, y, th = self.robot_pose
        c, s = math.cos(th), math.sin(th)
        return x + c * p[0] - s * p[1], y + s * p[0] + c * p[1]


@dataclass
class Measured:
    """A candidate's measurements: values, the distance used to scale sds (m, None if unknown),
    and its ground position in the robot frame (m, None without a pose)."""

    values: dict[str, float | list[float] | None]
    distance: float | None
    position: tuple[float, float] | None
    field_position: tuple[float, float] | None = None  # with the robot's pose, field frame
    partial: bool = False  # cut by the image border
    # a ball's world height (m) and distance discrepancy per pixel of error in its image radius
    per_px: dict[str, float] = field(default_factory=dict)
    # m on the ground between where the camera pose and where the ball's width put it: what
    # the position itself says of its uncertainty (a logged pose that lags the image)
    spread: float = 0.0


@functools.cache
def class_members(ids: tuple[int, ...]) -> np.ndarray:
    """(256,) bool: which class ids are in `ids` (a lookup is faster than np.isin)."""
    out = np.zeros(256, bool)
    out[list(ids)] = True
    return out


@functools.cache
def _field_lookup(carpet: tuple[int, ...], lines: tuple[int, ...]) -> np.ndarray:
    """(256, 2) uint8: for each class id, 1 if it is the carpet's, and 1 if it is a field
    colour (the carpet's or the lines')."""
    out = np.zeros((256, 2), np.uint8)
    out[list(carpet)] = 1
    out[list(lines), 1] = 1
    return out


def fit_circle(points: np.ndarray) -> tuple[float, float, float, float] | None:
    """Least-squares circle (Kasa) through (N, 2) points: centre, radius and the sd of the point
    distances over the radius. None for fewer than 5 points or a degenerate fit."""
    if len(points) < 5:
        return None
    # centred on the points' mean the normal equations of the Kasa fit decouple: the centre
    # from a 2 x 2 system, the constant from the mean of x^2 + y^2
    m = points.mean(0)
    x, y = (points - m).T
    z = x * x + y * y
    sxx, syy, sxy = float(x @ x), float(y @ y), float(x @ y)
    sxz, syz = float(x @ z), float(y @ z)
    det = sxx * syy - sxy * sxy
    if not det > 1e-9 * max(sxx * syy, 1e-300):  # collinear points: no circle
        return None
    cx, cy = (sxz * syy - syz * sxy) / det / 2, (syz * sxx - sxz * sxy) / det / 2
    r2 = float(z.mean()) + cx * cx + cy * cy
    if not r2 > 0:
        return None
    r = math.sqrt(r2)
    dev = float(np.std(np.hypot(x - cx, y - cy)) / r)
    return float(cx + m[0]), float(cy + m[1]), r, dev


def specks(blobs: list[Blob], scene: Scene, radius: float, min_ratio: float) -> list[bool]:
    """For each blob, whether it is far smaller than a ball of `radius` (m) would look where it
    lies: under `min_ratio` of the ball's projected diameter (px) in its larger side, or, cut by
    one border, in its extent along that border (a cut ball shows at least the chord its visible
    height implies). False where that cannot be said: no camera pose, cut by two borders, at or
    above the horizon. The ground points of all blobs in one vectorised call."""
    cam, (w, h) = scene.camera, scene.size
    if min_ratio <= 0 or cam is None or not blobs:
        return [False] * len(blobs)
    centres = np.array([((b.bbox[0] + b.bbox[2]) / 2, (b.bbox[1] + b.bbox[3]) / 2) for b in blobs])
    hits = cam.ground_point(centres, height=radius)
    f = (scene.intrinsics.fx + scene.intrinsics.fy) / 2
    with np.errstate(invalid="ignore"):
        diameters = (2 * f * radius / np.linalg.norm(hits - cam.position, axis=1)).tolist()
    out = []
    for blob, diameter in zip(blobs, diameters):
        x0, y0, x1, y1 = blob.bbox
        cut_x, cut_y = x0 <= 0 or x1 >= w, y0 <= 0 or y1 >= h
        if (cut_x and cut_y) or not math.isfinite(diameter):
            out.append(False)
        elif not (cut_x or cut_y):
            out.append(max(blob.width, blob.height) < min_ratio * diameter)
        else:
            along, across = (blob.height, blob.width) if cut_x else (blob.width, blob.height)
            seen = min(float(across), diameter / 2)  # the visible height of the cut ball
            out.append(along < min_ratio * 2 * math.sqrt(seen * (diameter - seen)))
    return out


def is_speck(blob: Blob, scene: Scene, radius: float, min_ratio: float) -> bool:
    """`specks` for one blob."""
    return specks([blob], scene, radius, min_ratio)[0]


SHADOW_CARPET = 0.8  # assumed: carpet under 80% of its class's brightness is in shadow


def lies_in_shadow(blob: Blob, scene: Scene, carpet: str = "green") -> bool:
    """Whether the carpet around the blob (a ring one blob size wide) is in shadow: its median
    brightness under SHADOW_CARPET of the carpet class's. A ball seen only in its shaded colour
    must lie in a shadow; a dark orange-ish thing on lit carpet is something else. False when
    too little carpet is in view to say."""
    if carpet not in scene.colors.names or scene.yuv is None:
        return False
    k = scene.colors.id(carpet)
    (w, h), (x0, y0, x1, y1) = scene.size, blob.bbox
    m = max(blob.width, blob.height)
    a, b, c, d = max(0, x0 - m), max(0, y0 - m), min(w, x1 + m), min(h, y1 + m)
    win = scene.yuv[b:d, a:c]
    ring = scene.near(a, b, c, d, k, max(scene.chroma_tolerance, 3.0))
    ring[y0 - b : y1 - b, x0 - a : x1 - a] = False
    if ring.sum() < 2 * m:
        return False
    return float(np.median(win[..., 0][ring])) < SHADOW_CARPET * scene.colors.brightness(k)


def outside_carpet(p: tuple[float, float], field: FieldConfig) -> float:
    """Distance (m) of a field point outside the carpet; 0 inside."""
    dx = max(0.0, abs(p[0]) - (field.length / 2 + field.border_strip))
    dy = max(0.0, abs(p[1]) - (field.width / 2 + field.border_strip))
    return math.hypot(dx, dy)


def ball_features(
    blob: Blob, scene: Scene, color: str, radius: float, grown: bool = False
) -> Measured:
    """Orange fraction, green/white below (the band 2 radii tall under the ball, stopping at the
    robot's own feet; unavailable when under half of it is in the image or, without a pose,
    when the image's bottom edge cuts it), circle deviation, the share of the ball's height
    above the field boundary (unavailable when no boundary is in view; with the robot's field
    pose the distance outside the carpet judges as well), world height, distance discrepancy,
    distance outside the field; without a pose, how far its width puts it beyond the reach its
    row allows (`width_distance_excess`). Velocity (m/s) needs the previous frame and is filled
    in at selection. A ball cut by the image border is partial: its width cannot be trusted, so
    the width-based features are unavailable (but the reach bound, where the fitted centre is in
    view) and its distance comes from the camera ray to the ground. A grown blob's own pixels
    give the orange fraction (its dark side is not in the colour class)."""
    size = scene.size
    bx0, by0, bx1, by1 = blob.bbox
    partial = bx0 <= 0 or by0 <= 0 or bx1 >= size[0] or by1 >= size[1]
    fit = fit_circle(blob.edge_points(size))
    if fit is None:
        x0, y0, x1, y1 = blob.bbox
        cx, cy, r, dev = (x0 + x1) / 2, (y0 + y1) / 2, max(blob.width, blob.height) / 2, None
    else:
        cx, cy, r, dev = fit
        r += 0.5  # contour pixel centres lie half a pixel inside the blob's edge
    side = r * math.sqrt(2.0)
    square = (cx - side / 2, cy - side / 2, cx + side / 2, cy + side / 2)
    # the band starts below the ball's own pixels as well as below its fitted circle
    top = max(cy + r, by1)
    v: dict[str, float | list[float] | None] = {
        "orange_fraction": _mask_fraction(blob, size, *square)
        if grown
        else scene.fraction(*square, scene.ids(color)),
        "below_green_white_fraction": None
        # without a pose nothing places the robot's own feet, which enter the image from its
        # bottom edge: a band that edge cuts may show them, so it measures nothing
        if scene.camera is None and top + 2 * r > size[1]
        else scene.fraction(
            cx - r,
            top,
            cx + r,
            top + 2 * r,
            scene.ids("green", "white"),
            BAND_IN_VIEW,
            scene.own_feet_v,
            shade=True,
        ),
        "circle_deviation": dev,
        "above_field_boundary": share_above(
            scene.boundary, cx, cy, r, (bx0, bx1) if partial else None
        ),
        "velocity": None,
    }
    # a cut ball whose fitted centre is in view shows more than half its outline: its fit (on
    # the real edge only) gives its size
    sized = not partial or (fit is not None and centre_in_view(cx, cy, r, size))
    return _ball_geometry(v, scene, (cx, cy, r), radius, partial, sized)


def centre_in_view(cx: float, cy: float, r: float, size: tuple[int, int]) -> bool:
    """The circle's centre (px) lies at least CENTRE_IN_VIEW radii r inside the image."""
    m = CENTRE_IN_VIEW * r
    return m <= cx <= size[0] - m and m <= cy <= size[1] - m


def _ball_geometry(
    v: dict, scene: Scene, circle, radius: float, partial: bool, sized: bool
) -> Measured:
    """World height, distance discrepancy and field distance of the ball circle (cx, cy, r, px)
    added to `v`, with the ball's distance and position from the camera (m); `sized`: r is
    the ball's own radius in the image (not partial, or cut with its centre in view)."""
    cx, cy, r = circle
    f = (scene.intrinsics.fx + scene.intrinsics.fy) / 2
    d_width = radius / math.sin(math.atan(r / f))  # camera to ball centre, from size
    cam = scene.camera
    if cam is None:
        v.update(world_height=None, distance_discrepancy=None, field_distance=None)
        v["width_distance_excess"] = (
            width_distance_excess(scene, cx, cy, r, radius, d_width) if sized else None
        )
        return Measured(v, None if partial else d_width, None, partial=partial)
    v["width_distance_excess"] = None
    # one ray for both distances (what pixel_to_ray and ground_point each compute)
    o, d = cam.position, cam.pixel_to_camera_ray(np.array([cx, cy])) @ cam.rotation.T
    by_width = o + d / np.linalg.norm(d) * d_width
    t = (radius - o[2]) / d[2] if d[2] != 0 else math.nan
    hit = o + d * t if t > 0 else np.full(3, math.nan)
    d_kin = float(np.linalg.norm(hit - o)) if np.isfinite(hit[0]) else math.inf
    if partial:
        v["world_height"] = v["distance_discrepancy"] = None
    else:
        v["world_height"] = float(by_width[2] - radius)
        v["distance_discrepancy"] = (
            1.0 if math.isinf(d_kin) else abs(d_kin - d_width) / (d_kin + d_width)
        )
    ground = hit if np.isfinite(hit[0]) else (None if partial else by_width)
    if ground is None:  # cut by the border and above the horizon: nowhere on the ground
        v["field_distance"] = None
        return Measured(v, None, None, partial=True)
    position = (float(ground[0]), float(ground[1]))
    on_field = scene.to_field(np.array(position))
    v["field_distance"] = outside_carpet(on_field, scene.field) if on_field else None
    per_px, spread = {}, 0.0
    if math.isfinite(d_kin) and not partial:
        # d = radius f / r: a pixel of r moves d by d^2 / (radius f), the centre's height by that
        # times (camera height over the ball) / d, the discrepancy by half of it over d
        k = d_kin / (radius * f)
        per_px = {"world_height": k * max(o[2] - radius, 0.0), "distance_discrepancy": k / 2}
        spread = math.hypot(hit[0] - by_width[0], hit[1] - by_width[1])
    return Measured(v, math.hypot(*position), position, on_field, partial, per_px, spread)


def width_distance_excess(
    scene: Scene, cx: float, cy: float, r: float, radius: float, d_width: float
) -> float | None:
    """Without a camera pose: how far the ball's width-based distance d_width (m) exceeds the
    farthest a ball on the ground can be at its image row, (d_width - d_max) / (d_width + d_max)
    or 0. The carpet lies below the horizon, so the ray through the ball's centre (cx, cy, px)
    dips below the horizon by at least its angle a below the carpet's top in its columns,
    whatever the head's pitch; a centre `radius` m above the ground, seen from a camera at most
    `scene.camera_height` m up, is then at most (height - radius) / sin(a) away. None where no
    carpet is seen above the ball or no camera height is set."""
    green = scene.ids("green")
    if scene.camera_height <= radius or not green:
        return None
    edge = carpet_top(scene.class_map, class_members(green), cx, cy - r, r)
    fy, v0 = scene.intrinsics.fy, scene.intrinsics.cy
    dip = math.atan((cy - v0) / fy) - math.atan((edge - v0) / fy) if edge is not None else 0.0
    if dip <= 0.0:
        return None
    d_max = (scene.camera_height - radius) / math.sin(dip)
    return max(0.0, d_width - d_max) / (d_width + d_max)


def _mask_fraction(
    blob: Blob, size: tuple[int, int], x0: float, y0: float, x1: float, y1: float
) -> float | None:
    """Share of a box (clipped to the image) covered by the blob's own pixels."""
    a, b = max(0, int(math.floor(x0))), max(0, int(math.floor(y0)))
    c, d = min(size[0], int(math.ceil(x1))), min(size[1], int(math.ceil(y1)))
    if c <= a or d <= b:
        return None
    bx0, by0, bx1, by1 = blob.bbox
    ia, ib, ic, id_ = max(a, bx0), max(b, by0), min(c, bx1), min(d, by1)
    inside = (
        0
        if ic <= ia or id_ <= ib
        else int(blob.mask[ib - by0 : id_ - by0, ia - bx0 : ic - bx0].sum())
    )
    return inside / ((c - a) * (d - b))
