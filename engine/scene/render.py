"""A ray-casting renderer: for each pixel, the ray through the camera model meets the venue (the
carpet with the field config's lines, the hall floor and walls: `venue.py`), the goal posts, and
the scene's balls, boxes and robots; the nearest hit gives the colour, shaded by a light from
above. Then a lighting gain and sensor noise, and the camera pose jittered per frame, all from the
seed.

Objects are intersected only within their projected bounding box, so small objects cost little.
An id buffer records which object each pixel shows: labels get exact visible boxes."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from ..config.field import FieldConfig
from ..config.scene import BallObject, BoxObject, RobotObject, SceneConfig, SoccerBallObject
from ..kinematics import CameraModel, Intrinsics, nao_camera
from .shadows import light_factor
from .shapes import (
    MATERIALS,
    PATCH_CENTRES,
    Shape,
    field_pose,
    goal_shapes,
    robot_shapes,
    rotation,
    visible_box,
    yaw_matrix,
)
from .venue import VenueView

LIGHT = np.array([0.3, 0.2, 1.0]) / math.sqrt(0.3**2 + 0.2**2 + 1.0)
CEILING = (70, 70, 75)


@dataclass
class Frame:
    rgb: np.ndarray  # (H, W, 3) uint8
    ids: np.ndarray  # (H, W) int16: object index, -1 background, -2 venue
    material: np.ndarray  # (H, W) uint8: MATERIALS (what a colour mask would say)
    camera: CameraModel  # the nominal camera (robot frame), as a sidecar reports it
    objects: list[dict]  # kind, name, world position, visible bbox (or None)


_CORNERS = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
_NEAR = 0.01  # m, the near plane
_EMPTY = (0, 0, 0, 0)  # a pixel window (u0, u1, v0, v1) with no pixels
_EDGES = np.array(
    [(i, j) for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]
)  # the 12 edges of a box


Window = tuple[int, int, int, int]  # pixels of columns u0..u1-1 and rows v0..v1-1


class Renderer:
    """Renders a scene's frames. `size` overrides the scene camera's image size."""

    def __init__(self, scene: SceneConfig, field: FieldConfig, size: tuple[int, int] | None = None):
        self.scene, self.field = scene, field
        cam = scene.camera
        w, h = size or cam.size
        self.size = (w, h)
        self.k = Intrinsics.from_fov(cam.fov[0], cam.fov[1], w, h)
        if cam.camera_pose is not None:
            nominal = np.asarray(cam.camera_pose, float)
        else:
            nominal = nao_camera(cam.camera, cam.joints, intrinsics=self.k).pose
        self.camera = CameraModel(self.k, nominal)
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        # float32 rays: half the memory traffic; 10 um at 10 m is far below a pixel
        self.rays_cam = self.camera.pixel_to_camera_ray(np.stack([u, v], -1).reshape(-1, 2)).astype(
            np.float32
        )
        v = scene.venue
        self.venue = VenueView(field, v, self.k, self.size)
        # one colour per venue material
        self.palette = np.zeros((len(MATERIALS), 3), np.float32)
        self.palette[MATERIALS["none"]] = CEILING
        for name, colour in (
            ("carpet", v.carpet),
            ("line", v.lines),
            ("floor", v.floor),
            ("wall", v.wall),
        ):
            self.palette[MATERIALS[name]] = colour
        self.radius = field.ball_diameter / 2
        self.goals = goal_shapes(field, scene.venue.goal)
        # sensor noise: a bank drawn once, read at a random offset per frame (cheaper than
        # drawing 3 x W x H normals per frame; frames still differ and follow the seed)
        bank_rng = np.random.default_rng(12345)
        self.noise = bank_rng.standard_normal(6 * w * h, dtype=np.float32)
        self.noise *= np.float32(scene.variation.noise_sd)

    # -- the scene at time t --------------------------------------------------------------

    def shapes(self, t: float) -> tuple[list[Shape], list[dict]]:
        shapes, info = [], []
        for i, o in enumerate(self.scene.objects):
            if isinstance(o, BallObject):  # also SoccerBallObject
                r = o.radius or self.radius
                c = np.array(
                    [
                        o.position[0] + o.velocity[0] * t,
                        o.position[1] + o.velocity[1] * t,
                        o.lift + r,
                    ]
                )
                shapes.append(
                    Shape(
                        i,
                        "sphere",
                        c,
                        o.colour,
                        radius=r,
                        patches=o.patches if isinstance(o, SoccerBallObject) else None,
                        material="ball",
                    )
                )
                info.append(
                    {"kind": o.kind, "name": o.name, "world": c.round(4).tolist(), "label": o.label}
                )
            elif isinstance(o, BoxObject):
                sx, sy, sz = o.size
                c = np.array([o.position[0], o.position[1], sz / 2])
                shapes.append(Shape(i, "box", c, o.colour, half=np.array(o.size) / 2, yaw=o.yaw))
                info.append(
                    {"kind": "box", "name": o.name, "world": c.round(4).tolist(), "label": False}
                )
            elif isinstance(o, RobotObject):
                shapes += robot_shapes(i, o.position[0], o.position[1], o.heading, o.jersey)
                info.append(
                    {
                        "kind": "robot",
                        "name": o.name,
                        "world": [o.position[0], o.position[1], 0.38],
                        "label": False,
                    }
                )
        return shapes + self.goals, info

    # -- rendering ----------------------------------------------------------------------------

    def render(self, rng: np.random.Generator, t: float = 0.0) -> Frame:
        """The scene at time t, seen with this frame's pose jitter, gain and noise."""
        cam = self.scene.camera
        true_pose = field_pose(*cam.robot_pose) @ self.camera.pose @ self.jitter(rng)
        shapes, info = self.shapes(t)
        rgb, ids, material = self.draw(true_pose, shapes, rng)
        for i, item in enumerate(info):
            box = visible_box(ids == i)
            item["bbox"] = None if box is None else list(box)
        return Frame(rgb, ids, material, self.camera, info)

    def jitter(self, rng: np.random.Generator) -> np.ndarray:
        """A small random camera pose error (the scene's variation)."""
        var = self.scene.variation
        m = np.eye(4)
        m[:3, :3] = rotation(*rng.normal(0.0, var.angle_jitter, 3))
        m[:3, 3] = rng.normal(0.0, var.position_jitter, 3)
        return m

    def draw(
        self, true_pose: np.ndarray, shapes: list[Shape], rng: np.random.Generator
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Render shapes (and the venue) from a camera at `true_pose` (4x4, field frame):
        (rgb (H, W, 3) uint8, object ids (H, W) int16, materials (H, W) uint8)."""
        var = self.scene.variation
        o = true_pose[:3, 3]
        # cv2.transform: 3x faster than a matmul here, and no BLAS threads
        d = cv2.transform(
            self.rays_cam.reshape(-1, 1, 3), true_pose[:3, :3].astype(np.float32)
        ).reshape(-1, 3)
        n = len(d)
        depth = np.empty(n, np.float32)  # the venue sets both for every pixel
        ids = np.full(n, -1, np.int16)
        material = np.empty(n, np.uint8)
        w, h = self.size
        # the rays' x, y and z as three (H, W) images (a copy 1.5x faster than cv2.split)
        planes = np.ascontiguousarray(d.reshape(h, w, 3).transpose(2, 0, 1))
        self.venue.draw(true_pose, planes, depth, material)
        painted = []  # objects' (pixels, colours), applied over the venue in drawing order
        for s, win in zip(shapes, self._pixels(shapes, true_pose)):
            if win[0] >= win[1] or win[2] >= win[3]:
                continue
            hit = self._shape(s, o, planes, depth, ids, material, win)
            if hit is not None:
                painted.append(hit)
        balls = [s for s in shapes if s.material == "ball"]
        light = light_factor(o, d, depth, material, self.scene.shadows, balls, var.contact_shadow)
        gain = np.float32(var.gain * (1.0 + rng.normal(0.0, var.gain_sd)))
        off = int(rng.integers(0, len(self.noise) - 3 * n))
        if light is None:  # the gain applied to the palette and objects' colours, not per pixel
            colour = _gather(self.palette * gain, material)
            for where, cols in painted:
                colour[where] = cols * gain
        else:
            colour = _gather(self.palette, material)
            for where, cols in painted:
                colour[where] = cols
            # not colour * light[:, None]: numpy runs that in 3-element loops
            colour = (colour.reshape(-1) * np.repeat(light, 3)).reshape(n, 3)
            colour *= gain
        colour += self.noise[off : off + 3 * n].reshape(n, 3)
        rgb = np.clip(colour, 0, 255, out=colour).astype(np.uint8).reshape(h, w, 3)
        return rgb, ids.reshape(h, w), material.reshape(h, w)

    def _pixels(self, shapes: list[Shape], pose: np.ndarray) -> list[Window]:
        """For every shape, the window of the pixels that may show it, from one
        vectorised projection of all the shapes' corners: none for shapes wholly behind the
        camera or beside the view, the exact clipped box of `_clipped` for shapes that straddle
        the camera plane."""
        if not shapes:
            return []
        half = np.array([(s.radius,) * 3 if s.kind == "sphere" else s.half for s in shapes])
        cy = np.cos([0.0 if s.kind == "sphere" else s.yaw for s in shapes])[:, None]
        sy = np.sin([0.0 if s.kind == "sphere" else s.yaw for s in shapes])[:, None]
        local = _CORNERS[None, :, :] * half[:, None, :]
        x = cy * local[..., 0] - sy * local[..., 1]
        y = sy * local[..., 0] + cy * local[..., 1]
        world = np.stack([x, y, local[..., 2]], -1) + np.array([s.centre for s in shapes])[:, None]
        rel = (world - pose[:3, 3]) @ pose[:3, :3]  # camera frame, x forward
        front = rel[..., 0] > _NEAR
        k = self.k
        with np.errstate(divide="ignore", invalid="ignore"):
            u = k.cx - k.fx * rel[..., 1] / rel[..., 0]
            v = k.cy - k.fy * rel[..., 2] / rel[..., 0]
        allf, nonef = front.all(1), ~front.any(1)
        w, h = self.size
        # wholly outside one side of the view (the plane through the camera and an image edge,
        # 2 px out): no pixel's ray can meet it, wherever it stands relative to the camera
        xr, yr, zr = rel[..., 0], rel[..., 1], rel[..., 2]
        nonef |= (
            ((k.cx + 2) * xr - k.fx * yr < 0).all(1)
            | ((w + 2 - k.cx) * xr + k.fx * yr < 0).all(1)
            | ((k.cy + 2) * xr - k.fy * zr < 0).all(1)
            | ((h + 2 - k.cy) * xr + k.fy * zr < 0).all(1)
        )
        with np.errstate(invalid="ignore"):  # shapes not wholly in front: clipped below
            u0 = np.maximum(np.floor(u.min(1)) - 1, 0)
            u1 = np.minimum(np.ceil(u.max(1)) + 2, w)
            v0 = np.maximum(np.floor(v.min(1)) - 1, 0)
            v1 = np.minimum(np.ceil(v.max(1)) + 2, h)
            seen = allf & ~nonef & (u0 < u1) & (v0 < v1)
        out: list[Window] = [_EMPTY] * len(shapes)
        for i in np.flatnonzero(seen):
            out[i] = (int(u0[i]), int(u1[i]), int(v0[i]), int(v1[i]))
        for i in np.flatnonzero(~allf & ~nonef):  # straddling the camera plane
            out[i] = self._clipped(shapes[i], rel[i], pose)
        return out

    def _clipped(self, s: Shape, rel: np.ndarray, pose: np.ndarray) -> Window:
        """Pixels of a shape straddling the camera plane: its edges (`rel`, its 8 corners in
        the camera frame) clipped at the near plane, so a shape beside the camera costs only
        what it covers; the whole image when the camera is inside it."""
        half = np.full(3, s.radius) if s.kind == "sphere" else s.half
        axes = np.eye(3) if s.kind == "sphere" else yaw_matrix(s.yaw)
        if np.all(np.abs((pose[:3, 3] - s.centre) @ axes) <= half):
            return (0, self.size[0], 0, self.size[1])
        front = rel[:, 0] > _NEAR
        a, b = rel[_EDGES[:, 0]], rel[_EDGES[:, 1]]
        cross = (a[:, 0] > _NEAR) != (b[:, 0] > _NEAR)
        t = (_NEAR - a[cross, 0]) / (b[cross, 0] - a[cross, 0])
        pts = np.concatenate([rel[front], a[cross] + t[:, None] * (b[cross] - a[cross])])
        k = self.k
        u = k.cx - k.fx * pts[:, 1] / pts[:, 0]
        v = k.cy - k.fy * pts[:, 2] / pts[:, 0]
        return self._rect(
            int(np.floor(u.min())),
            int(np.ceil(u.max())),
            int(np.floor(v.min())),
            int(np.ceil(v.max())),
        )

    def _rect(self, u0: int, u1: int, v0: int, v1: int) -> Window:
        """The window of a rectangle (with a margin), clipped to the image."""
        w, h = self.size
        a, b = max(0, u0 - 1), min(w, u1 + 2)
        c, d = max(0, v0 - 1), min(h, v1 + 2)
        return (a, b, c, d) if a < b and c < d else _EMPTY

    def _shape(self, s, o, planes, depth, ids, material, win: Window):
        """Intersect one shape within the pixel window `win` (rays from `planes`, (3, H, W):
        their x, y, z): updates depth, ids and materials (flat, row by row); returns the
        (pixels, shaded colours) it won, or None."""
        w, h = self.size
        u0, u1, v0, v1 = win
        # (3, N) rays, each coordinate contiguous: numpy's loops over an (N, 3) array broadcast
        # against a 3-vector run 3 elements at a time, 10x slower; slicing the window's rows is
        # 7x faster than gathering it by flat indices
        dd = planes[:, v0:v1, u0:u1].reshape(3, -1)
        current = depth.reshape(h, w)[v0:v1, u0:u1].ravel()
        hit = (_sphere_hits if s.kind == "sphere" else _box_hits)(s, o, dd, current)
        if hit is None:
            return None
        sel, t, cols, mat = hit
        rw = u1 - u0
        where = sel + v0 * w if rw == w else (sel // rw + v0) * w + sel % rw + u0
        depth[where] = t
        ids[where] = s.obj
        material[where] = mat
        return where, cols


def _gather(palette: np.ndarray, material: np.ndarray) -> np.ndarray:
    """palette[material]: (N, 3) float32 colours of (N,) material codes. The rows are gathered
    as 16-byte units (padded to four floats) and the padding dropped by OpenCV: 3-5x faster than
    `take(axis=0)` on 12-byte rows (itself 6x faster than fancy indexing), the same values."""
    padded = np.zeros((len(palette), 4), np.float32)
    padded[:, :3] = palette
    rows = padded.view(np.complex128).ravel().take(material).view(np.float32)
    out: np.ndarray = cv2.cvtColor(rows.reshape(1, -1, 4), cv2.COLOR_BGRA2BGR)
    return out.reshape(-1, 3)


_AMBIENT, _DIFFUSE = 0.65, 0.35  # light on a surface facing away from LIGHT, and added facing it


def _shade(nrm: np.ndarray) -> np.ndarray:
    """Light on surfaces of normals `nrm` (N, 3): 0.65 (facing away) to 1.0 (facing LIGHT)."""
    return _AMBIENT + _DIFFUSE * np.minimum(np.maximum(nrm @ LIGHT, 0.0), 1.0)


def _sphere_hits(s: Shape, o, dd, current):
    """The rays `dd` (3, N) from `o` that meet sphere `s` nearer than `current`: (their
    indices, distances, shaded colours (K, 3) float32, materials), or None."""
    oc = (o - s.centre).astype(np.float32)  # |d|^2 t^2 + 2 (d.oc) t + |oc|^2 - r^2 = 0
    a = dd[0] * dd[0] + dd[1] * dd[1] + dd[2] * dd[2]  # 3x einsum's speed
    b = oc @ dd
    disc = b * b - a * np.float32(oc @ oc - s.radius**2)
    t = (-b - np.sqrt(np.maximum(disc, 0.0))) / a
    sel = np.flatnonzero((disc >= 0) & (t > 0) & (t < current))
    if not sel.size:
        return None
    t = t[sel]
    nrm = (o + t[:, None] * dd[:, sel].T - s.centre) / s.radius
    base = np.empty((len(sel), 3), np.float32)
    base[:] = s.colour
    mat = np.full(len(sel), MATERIALS[s.material], np.uint8)
    if s.patches is not None:
        patch = (nrm @ PATCH_CENTRES.T).max(1) > math.cos(0.33)
        base[patch] = s.patches
        mat[patch] = MATERIALS["none"]
    return sel, t, base * _shade(nrm)[:, None].astype(np.float32), mat


def _box_hits(s: Shape, o, dd, current):
    """As `_sphere_hits` for a yawed box (slab test in the box's frame); each face is flat, so
    its six shaded colours are computed once."""
    cy, sy = math.cos(s.yaw), math.sin(s.yaw)
    rot = np.array([[cy, sy, 0], [-sy, cy, 0], [0, 0, 1.0]], np.float32)
    lo = rot @ (o - s.centre).astype(np.float32)
    ld = rot @ dd  # (3, N): the same values as (N, 3) @ rot.T
    if not ld.all():
        ld[ld == 0] = np.float32(1e-12)
    inv = np.float32(1.0) / ld
    half = np.asarray(s.half, np.float32)
    t1 = (-half - lo)[:, None] * inv
    t2 = (half - lo)[:, None] * inv
    tmin, tmax = np.minimum(t1, t2), np.maximum(t1, t2)
    near = np.maximum(np.maximum(tmin[0], tmin[1]), tmin[2])
    far = np.minimum(np.minimum(tmax[0], tmax[1]), tmax[2])
    sel = np.flatnonzero((near <= far) & (near > 0) & (near < current))
    if not sel.size:
        return None
    t = near[sel]
    tsel = tmin[:, sel]  # the entry face: the first axis whose slab is entered last
    face = np.where(tsel[0] == t, 0, np.where(tsel[1] == t, 1, 2))
    # a ray entering through the face of axis k moves against its outward normal
    outward = ld.ravel().take(face * ld.shape[1] + sel) < 0
    colours = np.array(s.colour, np.float32) * _face_shades(float(rot[0, 0]), float(rot[0, 1]))
    return sel, t, colours.take(face + 3 * outward, axis=0), MATERIALS[s.material]


_LX, _LY, _LZ = (float(x) for x in LIGHT)


def _face_shades(c: float, s: float) -> np.ndarray:
    """(6, 1) float32 `_shade` of a box's faces, outward normals -x, -y, -z, +x, +y, +z of a box
    yawed by (cos, sin) = (c, s), in plain floats (a tenth of the numpy calls' time)."""
    dots = (c * _LX + s * _LY, -s * _LX + c * _LY, _LZ)
    out = [_AMBIENT + _DIFFUSE * min(max(x, 0.0), 1.0) for x in (*(-x for x in dots), *dots)]
    return np.array(out, np.float32)[:, None]
