"""The venue as a camera sees it: the carpet with its lines (a 1 cm top-down texture drawn once),
the hall floor beyond the border, and the walls around the hall.

The floor is a plane, so the texture under every pixel is one perspective warp of the texture
(OpenCV, nearest texel): the texel in which the ray through the pixel's centre meets the floor,
as a per-pixel ray test would find it (up to the warp's rounding in double precision: a pixel
whose centre lies within about 1e-6 of a texel's edge may show its neighbour). Walls are ray
tests, on the image rows that see above or beyond the floor only."""

from __future__ import annotations

import functools

import cv2
import numpy as np

from ..config.field import FieldConfig
from ..config.scene import Venue
from ..kinematics import Intrinsics
from .shapes import MATERIALS

TEXTURE_SCALE = 100.0  # texture pixels per metre (1 cm)
_ONE = np.ones((1, 1), np.uint8)  # the hall's floor as one texel
_NEAREST = cv2.INTER_NEAREST | cv2.WARP_INVERSE_MAP


@functools.lru_cache(maxsize=4)
def field_texture(field_json: str, carpet: tuple, line: tuple) -> np.ndarray:
    """The carpet seen from above at 1 cm per pixel, (rows: +y down, cols: +x)."""
    from PIL import Image, ImageDraw

    from ..pictures.field import FieldCanvas

    field = FieldConfig.model_validate_json(field_json)
    canvas = FieldCanvas(field, TEXTURE_SCALE)
    img = Image.new("RGB", canvas.size)
    canvas.draw(ImageDraw.Draw(img), carpet=carpet, line=line, goals=False)
    return np.asarray(img)


class VenueView:
    """Depth and material of the venue for every pixel of a camera of intrinsics `k`."""

    def __init__(self, field: FieldConfig, venue: Venue, k: Intrinsics, size: tuple[int, int]):
        self.venue, self.k, self.size = venue, k, size
        self.texture = field_texture(field.model_dump_json(), venue.carpet, venue.lines)
        # the carpet as materials: carpet or line
        self.material = np.where(
            (self.texture == venue.lines).all(-1), MATERIALS["line"], MATERIALS["carpet"]
        ).astype(np.uint8)
        self.carpet_half = (
            field.length / 2 + field.border_strip,
            field.width / 2 + field.border_strip,
        )
        self.hall_half = tuple(e + venue.wall_distance for e in self.carpet_half)
        # pixel (column, row, 1) -> camera ray (x forward) through the pixel's centre
        self._pixel_ray = np.array(
            [
                [0.0, 0.0, 1.0],
                [-1 / k.fx, 0.0, (k.cx - 0.5) / k.fx],
                [0.0, -1 / k.fy, (k.cy - 0.5) / k.fy],
            ]
        )

    def draw(self, pose: np.ndarray, planes, depth: np.ndarray, material: np.ndarray):
        """Set `depth` (m along the ray) and `material` of every pixel: the floor's or a wall's
        where its ray (field frame, from the camera at `pose`; `planes`: the rays' x, y and z,
        (3, H, W)) meets them, inf and 0 elsewhere."""
        w, h = self.size
        d = [p.ravel() for p in planes]  # contiguous views: 2x the speed of an (N, 3) column
        dz = d[2]
        to_texel, to_hall = self._floor_maps(pose)

        def warp(image: np.ndarray, homography: np.ndarray, outside: int) -> np.ndarray:
            return cv2.warpPerspective(
                image,
                homography,
                (w, h),
                flags=_NEAREST,
                borderMode=cv2.BORDER_CONSTANT,
                borderValue=outside,
            ).ravel()

        carpet = warp(self.material, to_texel, MATERIALS["floor"])
        hall = warp(_ONE, to_hall, 0)  # 1 where the floor point lies within the walls
        down = (dz < -1e-9) & hall.view(bool)
        # every pixel written (not copies under a mask: 2x faster)
        with np.errstate(divide="ignore", invalid="ignore"):
            np.divide(np.float32(-pose[2, 3]), dz, out=depth)
        up = ~down
        depth[up] = np.inf
        np.multiply(carpet, down, out=material)
        if down.all():
            return
        rows = np.flatnonzero(~down.reshape(h, w).all(1))
        part = slice(rows[0] * w, (rows[-1] + 1) * w)
        self._walls(pose[:3, 3], [x[part] for x in d], up[part], depth[part], material[part])

    def _floor_maps(self, pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """3x3 homographies from pixel (column, row) to where its centre's ray meets the floor:
        in texels of the carpet texture, shifted half a texel so that the nearest texel is the
        one the point lies in; and in units of the hall's size about its centre (within the
        walls: -0.5..0.5)."""
        o = pose[:3, 3]
        a = pose[:3, :3] @ self._pixel_ray  # rows: the ray's field x, y, z, linear in (u, v, 1)
        wx, wy = self.hall_half
        maps = []
        for sx, sy, x0, y0, shift in (
            (TEXTURE_SCALE, -TEXTURE_SCALE, *(e * TEXTURE_SCALE for e in self.carpet_half), -0.5),
            (1 / (2 * wx), -1 / (2 * wy), 0.0, 0.0, 0.0),
        ):
            # the floor point o - (o_z / d_z) d; its texel x0 + sx X + shift (and y), times d_z
            maps.append(
                np.stack(
                    [
                        (x0 + sx * o[0] + shift) * a[2] - sx * o[2] * a[0],
                        (y0 + sy * o[1] + shift) * a[2] - sy * o[2] * a[1],
                        a[2],
                    ]
                )
            )
        return maps[0], maps[1]

    def _walls(self, o, d, up, depth, material) -> None:
        """Rays `d` (their x, y, z; where `up`) that leave the hall's floor rectangle meet a
        wall, or pass over it (the ceiling: material and depth stay as they are)."""
        wx, wy = self.hall_half
        dx, dy, dz = d
        with np.errstate(divide="ignore", invalid="ignore"):
            tx = (np.copysign(wx, dx) - o[0]) / dx
            ty = (np.copysign(wy, dy) - o[1]) / dy
            t = np.fmin(np.where(tx > 0, tx, np.inf), np.where(ty > 0, ty, np.inf))
            z = o[2] + t * dz
        wall = up & np.isfinite(t) & (z >= 0) & (z <= self.venue.wall_height)
        np.copyto(depth, t, where=wall, casting="same_kind")
        material[wall] = MATERIALS["wall"]
