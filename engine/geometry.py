"""Plane geometry shared by the strategy, the simulator and vision scoring (metres, radians)."""

from __future__ import annotations

import math

import numpy as np


def wrap(a: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


def to_robot_frame(
    pose: tuple[float, float, float], point: tuple[float, float]
) -> tuple[float, float]:
    """A point of the frame `pose` is given in, seen from the robot at `pose` (x forward, y
    left; m)."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    dx, dy = point[0] - pose[0], point[1] - pose[1]
    return c * dx + s * dy, -s * dx + c * dy


def from_robot_frame(
    pose: tuple[float, float, float], point: tuple[float, float]
) -> tuple[float, float]:
    """A point seen from the robot at `pose` (x forward, y left; m) in the frame `pose` is given
    in; the inverse of `to_robot_frame`."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return pose[0] + c * point[0] - s * point[1], pose[1] + s * point[0] + c * point[1]


def path_distance(
    a: tuple[float, float], bx: np.ndarray, by: np.ndarray, p: np.ndarray
) -> np.ndarray:
    """Distance from points p (M, 2) to the paths from a to (bx, by) (shape S); result S+(M,).

    Only what lies ahead along a path is near it: a point whose projection falls behind the
    start `a` (an opponent behind the ball, for a kick) is infinitely far from that path."""
    abx, aby = (bx - a[0])[..., None], (by - a[1])[..., None]
    apx, apy = p[:, 0] - a[0], p[:, 1] - a[1]
    along = (apx * abx + apy * aby) / np.maximum(abx * abx + aby * aby, 1e-12)
    t = np.minimum(np.maximum(along, 0.0), 1.0)  # np.clip's overhead is 4x on small arrays
    d = np.hypot(apx - t * abx, apy - t * aby)
    return np.where(along > 0.0, d, np.inf)


# A detection is correct when it overlaps a true box by at least this IoU, or its centre lies in
# the true box (a ball split by a line gives half a box)
MATCH_IOU = 0.3

Box = tuple[int, int, int, int]  # pixels (x0, y0, x1, y1), x1 and y1 exclusive


def box_overlap(a, b) -> int:
    """The area (pixels) two pixel boxes share."""
    ix = max(0, min(a[2], b[2]) - max(a[0], b[0]))
    iy = max(0, min(a[3], b[3]) - max(a[1], b[1]))
    return ix * iy


def iou(a, b) -> float:
    """Intersection over union of two pixel boxes."""
    inter = box_overlap(a, b)
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


# A selection whose ground position lies within this of the true ball (m) is correct too, where
# a robot's own camera knows the truth (the simulator): an occluded or cut ball's box may not match
MATCH_DISTANCE = 0.3


def box_matches(detected, truth) -> bool:
    """The detection matches the true box (IoU >= MATCH_IOU or its centre inside)."""
    if iou(detected, truth) >= MATCH_IOU:
        return True
    cx, cy = (detected[0] + detected[2]) / 2, (detected[1] + detected[3]) / 2
    return truth[0] <= cx < truth[2] and truth[1] <= cy < truth[3]
