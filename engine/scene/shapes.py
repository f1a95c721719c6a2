"""The scene's primitives for the renderer: spheres and yawed boxes with their materials, a Nao
as boxes, the goal posts, and the poses and rotations they are placed with."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..config.field import FieldConfig

# soccer-ball patch centres: the 12 vertices of an icosahedron
_PHI = (1 + 5**0.5) / 2
PATCH_CENTRES = np.array(
    [
        (0, 1, _PHI),
        (0, -1, _PHI),
        (0, 1, -_PHI),
        (0, -1, -_PHI),
        (1, _PHI, 0),
        (-1, _PHI, 0),
        (1, -_PHI, 0),
        (-1, -_PHI, 0),
        (_PHI, 0, 1),
        (-_PHI, 0, 1),
        (_PHI, 0, -1),
        (-_PHI, 0, -1),
    ],
    float,
)
PATCH_CENTRES /= np.linalg.norm(PATCH_CENTRES, axis=1, keepdims=True)


@dataclass
class Shape:
    """A primitive: a sphere (centre, radius) or a yawed box (centre, half sizes, yaw)."""

    obj: int  # index of the scene object (-2: the venue)
    kind: str  # 'sphere' or 'box'
    centre: np.ndarray
    colour: tuple
    radius: float = 0.0
    half: np.ndarray | None = None
    yaw: float = 0.0
    patches: tuple | None = None
    material: str = "clutter"


MATERIALS = {
    "none": 0,
    "carpet": 1,
    "line": 2,
    "floor": 3,
    "wall": 4,
    "ball": 5,
    "jersey": 6,
    "robot": 7,
    "clutter": 8,
    "goal": 9,
}


def yaw_matrix(yaw: float) -> np.ndarray:
    """Columns: the box's axes in the field frame (for the point-in-box test)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# a Nao as boxes: (centre height m, half sizes m, colour or None for the jersey's, material)
_NAO_BOXES = tuple(
    (dz, np.array(size) / 2, colour, mat)
    for dz, size, colour, mat in (
        (0.15, (0.10, 0.16, 0.30), (235, 235, 235), "robot"),  # legs
        (0.38, (0.16, 0.16, 0.16), None, "jersey"),  # jersey band
        (0.52, (0.12, 0.12, 0.12), (235, 235, 235), "robot"),  # head
        (0.36, (0.08, 0.30, 0.10), (225, 225, 225), "robot"),  # shoulders
    )
)


def robot_shapes(obj: int, x: float, y: float, heading: float, jersey: tuple) -> list[Shape]:
    """A Nao as boxes: white legs, head and shoulders, a 160 mm jersey band at chest height."""
    return [
        Shape(
            obj,
            "box",
            np.array([x, y, dz]),
            jersey if colour is None else colour,
            half=half,  # shared, never written
            yaw=heading,
            material=mat,
        )
        for dz, half, colour, mat in _NAO_BOXES
    ]


def goal_shapes(field: FieldConfig, colour: tuple) -> list[Shape]:
    f, out = field, []
    for sx in (-1, 1):  # posts and crossbar (the venue)
        for sy in (-1, 1):
            out.append(
                Shape(
                    -2,
                    "box",
                    np.array([sx * f.length / 2, sy * f.goal_width / 2, f.goal_height / 2]),
                    colour,
                    half=np.array([f.goal_post_diameter / 2] * 2 + [f.goal_height / 2]),
                    material="goal",
                )
            )
        out.append(
            Shape(
                -2,
                "box",
                np.array([sx * f.length / 2, 0.0, f.goal_height]),
                colour,
                half=np.array(
                    [f.goal_post_diameter / 2, f.goal_width / 2, f.goal_post_diameter / 2]
                ),
                material="goal",
            )
        )
    return out


def visible_box(mask: np.ndarray) -> tuple[int, int, int, int] | None:
    """Pixel box (x0, y0, x1, y1; x1 and y1 exclusive) of a mask's pixels, or None."""
    rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
    if rows.size == 0:
        return None
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (
        math.cos(roll),
        math.sin(roll),
        math.cos(pitch),
        math.sin(pitch),
        math.cos(yaw),
        math.sin(yaw),
    )
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def field_pose(x: float, y: float, th: float) -> np.ndarray:
    """The 4x4 pose of a robot standing at (x, y) with heading th on the field (m, rad)."""
    m = np.eye(4)
    m[:3, :3] = rotation(0, 0, th)
    m[0, 3], m[1, 3] = x, y
    return m
