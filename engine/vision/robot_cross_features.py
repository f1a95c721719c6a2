"""Measurements of robot (jersey band) and penalty-cross candidates (paper Section III-A;
definitions after spl-facts section 5), on the same `Scene` as the ball's (`features`): a dict of
feature name -> value, None where unavailable (no camera pose, the region off the image)."""

from __future__ import annotations

import math

import numpy as np

from .blobs import Blob
from .features import Measured, Scene, class_members

JERSEY_SIZE = 0.16  # m, the jersey band is 160 x 160 mm (spl-facts section 5)


def robot_features(blob: Blob, scene: Scene, color: str, chest_height: float) -> Measured:
    """Jersey-band candidate: aspect ratios (capped at 1), kinematic over width- and height-based
    distance, jersey fraction, green/white below, torso/feet discrepancy, white fraction, robot
    colour fraction along the whole robot, and chest height (m)."""
    x0, y0, x1, y1 = blob.bbox
    w, h = blob.width, blob.height
    jersey, white, green = scene.ids(color), scene.ids("white"), scene.ids("green")
    v: dict[str, float | list[float] | None] = {
        "width_over_height": min(w / h, 1.0),
        "height_over_width": min(h / w, 1.0),
        "jersey_fraction": blob.count / (w * h),
        "below_green_white_fraction": scene.fraction(x0, y1, x1, y1 + 2 * h, green + white),
    }
    f = scene.intrinsics
    d_w, d_h = f.fx * JERSEY_SIZE / w, f.fy * JERSEY_SIZE / h
    cam = scene.camera
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    feet_v: float = y1 + 4 * h  # without a pose: about where the feet of an upright robot appear
    distance, position = d_w, None
    if cam is None:
        v.update(
            kinematic_over_width_distance=None,
            kinematic_over_height_distance=None,
            chest_height=None,
            torso_feet_discrepancy=None,
        )
    else:
        hit = cam.ground_point(np.array([cx, cy]), height=chest_height)
        d_k = float(np.linalg.norm(hit - cam.position)) if np.isfinite(hit[0]) else math.inf
        v["kinematic_over_width_distance"] = d_k / d_w
        v["kinematic_over_height_distance"] = d_k / d_h
        ray = cam.pixel_to_ray(np.array([cx, cy]))
        chest = cam.position + ray * d_w
        v["chest_height"] = float(chest[2])
        feet = cam.project(np.array([chest[0], chest[1], 0.0]))
        if np.isfinite(feet[1]):
            feet_v = float(feet[1])
        position = (float(chest[0]), float(chest[1]))
        distance = math.hypot(*position)
        v["torso_feet_discrepancy"] = _feet_discrepancy(blob, scene, white, position)
    v["robot_color_fraction"] = scene.fraction(
        x0 - w / 4, y0 - h, x1 + w / 4, feet_v, jersey + white + green
    )
    v["white_fraction"] = scene.fraction(x0 - w / 4, y0 - h, x1 + w / 4, feet_v, white)
    return Measured(v, distance, position)


def _feet_discrepancy(
    blob: Blob, scene: Scene, white: tuple[int, ...], chest: tuple[float, float]
) -> float | None:
    """|torso distance - feet distance| / their sum, the feet being the lowest white row below
    the jersey (on the ground)."""
    x0, _, x1, y1 = blob.bbox
    col = scene.class_map[y1:, x0:x1]
    if col.size == 0 or not white:
        return None
    rows = np.flatnonzero(class_members(white).take(col).any(axis=1))
    if rows.size == 0:
        return None
    assert scene.camera is not None  # called only with a camera model
    foot = scene.camera.ground_point(np.array([(x0 + x1) / 2, y1 + rows[-1] + 1.0]))
    if not np.isfinite(foot[0]):
        return None
    d_t, d_f = math.hypot(*chest), math.hypot(foot[0], foot[1])
    return abs(d_t - d_f) / (d_t + d_f)


def cross_features(blob: Blob, scene: Scene) -> Measured:
    """Penalty-cross candidate: green fraction in each of the 8 windows around the blob (0 for a
    window holding white), distance to the nearest expected cross (m), world width and height
    of the blob (m)."""
    x0, y0, x1, y1 = blob.bbox
    w, h = blob.width, blob.height
    white, green = scene.ids("white"), scene.ids("green")
    octants: list[float] = []
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dx == 0 and dy == 0:
                continue
            box = (x0 + dx * w, y0 + dy * h, x1 + dx * w, y1 + dy * h)
            has_white = scene.fraction(*box, white)
            if has_white is None:
                continue
            octants.append(0.0 if has_white > 0 else scene.fraction(*box, green) or 0.0)
    v: dict[str, float | list[float] | None] = {"octant_green_fraction": octants or None}
    cam = scene.camera
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    if cam is None:
        v.update(cross_distance=None, world_width=None, world_height=None)
        return Measured(v, None, None)
    pts = cam.ground_point(np.array([[x0, cy], [x1, cy], [cx, y0], [cx, y1], [cx, cy]], float))
    ok = np.isfinite(pts[:, 0])
    v["world_width"] = float(np.linalg.norm(pts[0] - pts[1])) if ok[0] and ok[1] else None
    v["world_height"] = float(np.linalg.norm(pts[2] - pts[3])) if ok[2] and ok[3] else None
    position = (float(pts[4, 0]), float(pts[4, 1])) if ok[4] else None
    on_field = scene.to_field(np.array(position)) if position else None
    if on_field is not None:
        cross_x = scene.field.length / 2 - scene.field.penalty_cross_distance
        v["cross_distance"] = min(
            math.hypot(on_field[0] - sx * cross_x, on_field[1]) for sx in (-1, 1)
        )
    else:
        v["cross_distance"] = None
    return Measured(v, math.hypot(*position) if position else None, position)
