"""A ray-casting renderer: for each pixel, the ray through the camera model meets the carpet (its
lines from the field config), the hall floor and walls, the goal posts, and the scene's balls,
boxes and robots; the nearest hit gives the colour, shaded by a light from above. Then a lighting
gain and sensor noise, and the camera pose jittered per frame, all from the seed.

Objects are intersected only within their projected bounding box, so small objects cost little.
An id buffer records which object each pixel shows: labels get exact visible boxes."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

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

TEXTURE_SCALE = 100.0  # texture pixels per metre (1 cm)
LIGHT = np.array([0.3, 0.2, 1.0]) / math.sqrt(0.3**2 + 0.2**2 + 1.0)
CEILING = (70, 70, 75)


@dataclass
class Frame:
    rgb: np.ndarray  # (H, W, 3) uint8
    ids: np.ndarray  # (H, W) int16: object index, -1 background, -2 venue
    material: np.ndarray  # (H, W) uint8: MATERIALS (what a colour mask would say)
    camera: CameraModel  # the nominal camera (robot frame), as a sidecar reports it
    objects: list[dict]  # kind, name, world position, visible bbox (or None)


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


_CORNERS = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)], float)
_NEAR = 0.01  # m, the near plane
_EMPTY = np.zeros(0, np.int64)
_EDGES = np.array(
    [(i, j) for i in range(8) for j in range(i + 1, 8) if bin(i ^ j).count("1") == 1]
)  # the 12 edges of a box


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
        self.texture = field_texture(field.model_dump_json(), scene.venue.carpet, scene.venue.lines)
        v = scene.venue
        # the carpet as materials (carpet or line), and one colour per venue material
        self.texture_material = (
            np.where((self.texture == v.lines).all(-1), MATERIALS["line"], MATERIALS["carpet"])
            .astype(np.uint8)
            .ravel()
        )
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
        self.noise_bank = bank_rng.standard_normal(6 * w * h, dtype=np.float32)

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
        import cv2  # cv2.transform: 3x faster than a matmul here, and no BLAS threads

        d = cv2.transform(
            self.rays_cam.reshape(-1, 1, 3), true_pose[:3, :3].astype(np.float32)
        ).reshape(-1, 3)
        n = len(d)
        depth = np.full(n, np.inf, np.float32)
        ids = np.full(n, -1, np.int16)
        material = np.zeros(n, np.uint8)
        self._venue(o, d, depth, material)
        painted = []  # objects' (pixels, colours), applied over the venue in drawing order
        for s, idx in zip(shapes, self._pixels(shapes, true_pose)):
            if idx is not None and idx.size == 0:
                continue
            hit = self._shape(s, o, d, true_pose, depth, ids, material, idx)
            if hit is not None:
                painted.append(hit)
        colour = self.palette.take(material, axis=0)  # take: ~6x faster than fancy indexing
        for where, cols in painted:
            colour[where] = cols
        balls = [s for s in shapes if s.material == "ball"]
        light = light_factor(o, d, depth, material, self.scene.shadows, balls, var.contact_shadow)
        if light is not None:
            colour *= light[:, None]
        gain = np.float32(var.gain * (1.0 + rng.normal(0.0, var.gain_sd)))
        off = int(rng.integers(0, len(self.noise_bank) - 3 * n))
        noise = self.noise_bank[off : off + 3 * n].reshape(n, 3)
        img = colour * gain + noise * np.float32(var.noise_sd)
        w, h = self.size
        rgb = np.clip(img, 0, 255).astype(np.uint8).reshape(h, w, 3)
        return rgb, ids.reshape(h, w), material.reshape(h, w)

    def _venue(self, o, d, depth, material) -> None:
        """Carpet (its lines from the texture), hall floor, and the walls (where a ray leaves
        the hall): depth and material per pixel; colours come from the palette."""
        f, v = self.field, self.scene.venue
        ex, ey = f.length / 2 + f.border_strip, f.width / 2 + f.border_strip
        wx, wy = ex + v.wall_distance, ey + v.wall_distance
        dz = d[:, 2]
        down = dz < -1e-9
        gi = np.flatnonzero(down)
        t = np.float32(-o[2]) / dz[gi]
        x, y = o[0] + t * d[gi, 0], o[1] + t * d[gi, 1]
        inside = (np.abs(x) < wx) & (np.abs(y) < wy)
        if not inside.all():
            gi, t, x, y = gi[inside], t[inside], x[inside], y[inside]
            down[:] = False
            down[gi] = True
        depth[gi] = t
        tex = (np.abs(x) < ex) & (np.abs(y) < ey)
        th, tw = self.texture.shape[:2]
        ix = np.clip(((x + ex) * TEXTURE_SCALE).astype(np.int32), 0, tw - 1)
        iy = np.clip(((ey - y) * TEXTURE_SCALE).astype(np.int32), 0, th - 1)
        material[gi] = np.where(tex, self.texture_material.take(iy * tw + ix), MATERIALS["floor"])
        # the other rays leave the hall's floor rectangle through a wall (or over it)
        ui = np.flatnonzero(~down)
        if not ui.size:
            return
        du = d[ui]
        with np.errstate(divide="ignore", invalid="ignore"):
            tx = (np.copysign(wx, du[:, 0]) - o[0]) / du[:, 0]
            ty = (np.copysign(wy, du[:, 1]) - o[1]) / du[:, 1]
        tw_ = np.fmin(np.where(tx > 0, tx, np.inf), np.where(ty > 0, ty, np.inf))
        z = o[2] + tw_ * du[:, 2]
        hit = np.isfinite(tw_) & (z >= 0) & (z <= v.wall_height)
        wi = ui[hit]
        depth[wi] = tw_[hit]
        material[wi] = MATERIALS["wall"]

    def _pixels(self, shapes: list[Shape], pose: np.ndarray) -> list[np.ndarray | None]:
        """For every shape, the indices of the pixels that may show it (None: all), from one
        vectorised projection of all the shapes' corners; shapes that straddle the camera plane
        get the exact clipped box of `_clipped`."""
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
        u0, u1 = np.floor(u.min(1)).astype(int), np.ceil(u.max(1)).astype(int)
        v0, v1 = np.floor(v.min(1)).astype(int), np.ceil(v.max(1)).astype(int)
        out: list[np.ndarray | None] = []
        for i, s in enumerate(shapes):
            if nonef[i]:
                out.append(_EMPTY)  # wholly behind the camera
            elif allf[i]:
                out.append(self._rect(u0[i], u1[i], v0[i], v1[i]))
            else:
                out.append(self._clipped(s, rel[i], pose))
        return out

    def _clipped(self, s: Shape, rel: np.ndarray, pose: np.ndarray) -> np.ndarray | None:
        """Pixels of a shape straddling the camera plane: its edges (`rel`, its 8 corners in
        the camera frame) clipped at the near plane, so a shape beside the camera costs only
        what it covers; None (all pixels) when the camera is inside it."""
        half = np.full(3, s.radius) if s.kind == "sphere" else s.half
        axes = np.eye(3) if s.kind == "sphere" else yaw_matrix(s.yaw)
        if np.all(np.abs((pose[:3, 3] - s.centre) @ axes) <= half):
            return None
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

    def _rect(self, u0: int, u1: int, v0: int, v1: int) -> np.ndarray:
        """Pixel indices of a rectangle (with a margin), clipped to the image."""
        w, h = self.size
        a, b = max(0, u0 - 1), min(w, u1 + 2)
        c, d = max(0, v0 - 1), min(h, v1 + 2)
        if a >= b or c >= d:
            return _EMPTY
        return (np.arange(c, d)[:, None] * w + np.arange(a, b)[None, :]).ravel()

    def _shape(self, s, o, d, pose, depth, ids, material, idx):
        """Intersect one shape within pixels `idx` (None: all): updates depth, ids and
        materials; returns the (pixels, shaded colours) it won, or None."""
        dd = d if idx is None else d[idx]
        current = depth if idx is None else depth[idx]
        if s.kind == "sphere":
            oc = (o - s.centre).astype(np.float32)  # |d|^2 t^2 + 2 (d.oc) t + |oc|^2 - r^2 = 0
            a = np.einsum("ij,ij->i", dd, dd)
            b = dd @ oc
            disc = b * b - a * np.float32(oc @ oc - s.radius**2)
            ok = disc >= 0
            t = (-b - np.sqrt(np.maximum(disc, 0.0))) / a
            sel = np.flatnonzero(ok & (t > 0) & (t < current))
            if not sel.size:
                return None
            t = t[sel]
            nrm = (o + t[:, None] * dd[sel] - s.centre) / s.radius
        else:
            cy, sy = math.cos(s.yaw), math.sin(s.yaw)
            rot = np.array([[cy, sy, 0], [-sy, cy, 0], [0, 0, 1.0]], np.float32)
            lo = rot @ (o - s.centre).astype(np.float32)
            ld = dd @ rot.T
            ld[ld == 0] = np.float32(1e-12)
            inv = np.float32(1.0) / ld
            t1 = (-s.half.astype(np.float32) - lo) * inv
            t2 = (s.half.astype(np.float32) - lo) * inv
            tmin = np.minimum(t1, t2)
            near = tmin.max(1)
            far = np.maximum(t1, t2).min(1)
            sel = np.flatnonzero((near <= far) & (near > 0) & (near < current))
            if not sel.size:
                return None
            t = near[sel]
            face = tmin[sel].argmax(1)
            nrm = np.zeros((len(sel), 3), np.float32)
            nrm[np.arange(len(sel)), face] = -np.sign(ld[sel, face])
            nrm = nrm @ rot
        where = sel if idx is None else idx[sel]
        shade = 0.65 + 0.35 * np.clip(nrm @ LIGHT, 0.0, 1.0)
        base = np.empty((len(where), 3), np.float32)
        base[:] = s.colour
        mat = np.full(len(where), MATERIALS[s.material], np.uint8)
        if s.patches is not None:
            patch = (nrm @ PATCH_CENTRES.T).max(1) > math.cos(0.33)
            base[patch] = s.patches
            mat[patch] = MATERIALS["none"]
        depth[where] = t
        ids[where] = s.obj
        material[where] = mat
        return where, base * shade[:, None].astype(np.float32)
