"""A ray-casting renderer: for each pixel, the ray through the camera model meets the carpet (its
lines from the field config), the hall floor and walls, the goal posts, and the scene's balls,
boxes and robots; the nearest hit gives the colour, shaded by a light from above. Then a lighting
gain and sensor noise, and the camera pose jittered per frame, all from the seed.

Objects are intersected only within their projected bounding box, so small objects cost little.
An id buffer records which object each pixel shows: labels get exact visible boxes."""

from __future__ import annotations

import functools
import json
import math
from dataclasses import dataclass

import numpy as np

from ..config.field import FieldConfig
from ..config.scene import BallObject, BoxObject, RobotObject, SceneConfig, SoccerBallObject
from ..kinematics import CameraModel, Intrinsics, nao_camera

TEXTURE_SCALE = 100.0                       # texture pixels per metre (1 cm)
LIGHT = np.array([0.3, 0.2, 1.0]) / math.sqrt(0.3 ** 2 + 0.2 ** 2 + 1.0)
CEILING = (70, 70, 75)
# soccer-ball patch centres: the 12 vertices of an icosahedron
_PHI = (1 + 5 ** 0.5) / 2
_ICO = np.array([(0, 1, _PHI), (0, -1, _PHI), (0, 1, -_PHI), (0, -1, -_PHI), (1, _PHI, 0),
                 (-1, _PHI, 0), (1, -_PHI, 0), (-1, -_PHI, 0), (_PHI, 0, 1), (-_PHI, 0, 1),
                 (_PHI, 0, -1), (-_PHI, 0, -1)], float)
_ICO /= np.linalg.norm(_ICO, axis=1, keepdims=True)


@dataclass
class Shape:
    """A primitive: a sphere (centre, radius) or a yawed box (centre, half sizes, yaw)."""

    obj: int                 # index of the scene object (-2: the venue)
    kind: str                # 'sphere' or 'box'
    centre: np.ndarray
    colour: tuple
    radius: float = 0.0
    half: np.ndarray | None = None
    yaw: float = 0.0
    patches: tuple | None = None
    material: str = "clutter"


MATERIALS = {"none": 0, "carpet": 1, "line": 2, "floor": 3, "wall": 4, "ball": 5, "jersey": 6,
             "robot": 7, "clutter": 8, "goal": 9}


@dataclass
class Frame:
    rgb: np.ndarray                   # (H, W, 3) uint8
    ids: np.ndarray                   # (H, W) int16: object index, -1 background, -2 venue
    material: np.ndarray              # (H, W) uint8: MATERIALS (what a colour mask would say)
    camera: CameraModel               # the nominal camera (robot frame), as a sidecar reports it
    objects: list[dict]               # kind, name, world position, visible bbox (or None)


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


def _rot(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _pose(x: float, y: float, th: float) -> np.ndarray:
    m = np.eye(4)
    m[:3, :3] = _rot(0, 0, th)
    m[0, 3], m[1, 3] = x, y
    return m


class Renderer:
    """Renders a scene's frames. `size` overrides the scene camera's image size."""

    def __init__(self, scene: SceneConfig, field: FieldConfig,
                 size: tuple[int, int] | None = None):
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
        self.rays_cam = self.camera.pixel_to_camera_ray(np.stack([u, v], -1).reshape(-1, 2))
        self.texture = field_texture(field.model_dump_json(), scene.venue.carpet,
                                     scene.venue.lines)
        self.radius = field.ball_diameter / 2

    # -- the scene at time t --------------------------------------------------------------

    def shapes(self, t: float) -> tuple[list[Shape], list[dict]]:
        shapes, info = [], []
        for i, o in enumerate(self.scene.objects):
            if isinstance(o, BallObject):    # also SoccerBallObject
                r = o.radius or self.radius
                c = np.array([o.position[0] + o.velocity[0] * t, o.position[1] + o.velocity[1] * t,
                              o.lift + r])
                shapes.append(Shape(i, "sphere", c, o.colour, radius=r,
                                    patches=o.patches if isinstance(o, SoccerBallObject) else None,
                                    material="ball"))
                info.append({"kind": o.kind, "name": o.name, "world": c.round(4).tolist(),
                             "label": o.label})
            elif isinstance(o, BoxObject):
                sx, sy, sz = o.size
                c = np.array([o.position[0], o.position[1], sz / 2])
                shapes.append(Shape(i, "box", c, o.colour, half=np.array(o.size) / 2, yaw=o.yaw))
                info.append({"kind": "box", "name": o.name, "world": c.round(4).tolist(),
                             "label": False})
            elif isinstance(o, RobotObject):
                for (dx, dz, size, colour, mat) in (
                        (0.0, 0.15, (0.10, 0.16, 0.30), (235, 235, 235), "robot"),   # legs
                        (0.0, 0.38, (0.16, 0.16, 0.16), o.jersey, "jersey"),         # jersey
                        (0.0, 0.52, (0.12, 0.12, 0.12), (235, 235, 235), "robot"),   # head
                        (0.0, 0.36, (0.08, 0.30, 0.10), (225, 225, 225), "robot")):  # shoulders
                    c = np.array([o.position[0] + dx * math.cos(o.heading),
                                  o.position[1] + dx * math.sin(o.heading), dz])
                    shapes.append(Shape(i, "box", c, colour, half=np.array(size) / 2,
                                        yaw=o.heading, material=mat))
                info.append({"kind": "robot", "name": o.name,
                             "world": [o.position[0], o.position[1], 0.38], "label": False})
        f = self.field
        for sx in (-1, 1):   # goal posts and crossbar (the venue)
            for sy in (-1, 1):
                shapes.append(Shape(-2, "box", np.array([sx * f.length / 2, sy * f.goal_width / 2,
                                                         f.goal_height / 2]),
                                    self.scene.venue.goal, half=np.array(
                                        [f.goal_post_diameter / 2] * 2 + [f.goal_height / 2]),
                                    material="goal"))
            shapes.append(Shape(-2, "box", np.array([sx * f.length / 2, 0.0, f.goal_height]),
                                self.scene.venue.goal, half=np.array(
                                    [f.goal_post_diameter / 2, f.goal_width / 2,
                                     f.goal_post_diameter / 2]), material="goal"))
        return shapes, info

    # -- rendering ----------------------------------------------------------------------------

    def render(self, rng: np.random.Generator, t: float = 0.0) -> Frame:
        var = self.scene.variation
        cam = self.scene.camera
        jitter = np.eye(4)
        jitter[:3, :3] = _rot(*rng.normal(0.0, var.angle_jitter, 3))
        jitter[:3, 3] = rng.normal(0.0, var.position_jitter, 3)
        true_pose = _pose(*cam.robot_pose) @ self.camera.pose @ jitter
        o = true_pose[:3, 3]
        d = self.rays_cam @ true_pose[:3, :3].T
        n = len(d)
        depth = np.full(n, np.inf)
        colour = np.empty((n, 3))
        colour[:] = CEILING
        ids = np.full(n, -1, np.int16)
        material = np.zeros(n, np.uint8)
        self._venue(o, d, depth, colour, material)
        shapes, info = self.shapes(t)
        for s in shapes:
            self._shape(s, o, d, true_pose, depth, colour, ids, material)
        gain = 1.0 + rng.normal(0.0, var.gain_sd)
        noise = rng.standard_normal(colour.shape, dtype=np.float32)
        img = colour * gain + noise * np.float32(var.noise_sd)
        w, h = self.size
        rgb = np.clip(img, 0, 255).astype(np.uint8).reshape(h, w, 3)
        ids2 = ids.reshape(h, w)
        for i, item in enumerate(info):
            mask = ids2 == i
            rows, cols = np.flatnonzero(mask.any(1)), np.flatnonzero(mask.any(0))
            item["bbox"] = (None if rows.size == 0 else
                            [int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1])
        return Frame(rgb, ids2, material.reshape(h, w), self.camera, info)

    def _venue(self, o, d, depth, colour, material) -> None:
        f, v = self.field, self.scene.venue
        down = d[:, 2] < -1e-9
        t = np.where(down, -o[2] / np.where(down, d[:, 2], -1.0), np.inf)
        x, y = o[0] + t * d[:, 0], o[1] + t * d[:, 1]
        ex, ey = f.length / 2 + f.border_strip, f.width / 2 + f.border_strip
        wx, wy = ex + v.wall_distance, ey + v.wall_distance
        inside = down & (np.abs(x) < wx) & (np.abs(y) < wy)
        depth[inside] = t[inside]
        colour[inside] = v.floor
        material[inside] = MATERIALS["floor"]
        tex = inside & (np.abs(x) < ex) & (np.abs(y) < ey)
        th, tw = self.texture.shape[:2]
        ix = np.clip(((x[tex] + ex) * TEXTURE_SCALE).astype(np.int64), 0, tw - 1)
        iy = np.clip(((ey - y[tex]) * TEXTURE_SCALE).astype(np.int64), 0, th - 1)
        texel = self.texture[iy, ix]
        colour[tex] = texel
        material[tex] = np.where((texel == v.lines).all(-1), MATERIALS["line"], MATERIALS["carpet"])
        # the four walls of the hall, for the rays that do not come down on the floor first
        up = np.flatnonzero(~inside)
        du = d[up]
        for axis, lim in ((0, wx), (1, wy)):
            for sign in (-1.0, 1.0):
                comp = du[:, axis] * sign
                ok = comp > 1e-9
                tw_ = np.where(ok, (lim - sign * o[axis]) / np.where(ok, comp, 1.0), np.inf)
                z = o[2] + tw_ * du[:, 2]
                hit = ok & (tw_ < depth[up]) & (z >= 0) & (z <= v.wall_height)
                depth[up[hit]] = tw_[hit]
                colour[up[hit]] = v.wall
                material[up[hit]] = MATERIALS["wall"]

    def _bbox(self, s: Shape, pose: np.ndarray) -> np.ndarray | None:
        """Indices of the pixels that may show the shape (None: all of them)."""
        if s.kind == "sphere":
            pts = s.centre[None, :] + np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1)
                                                for c in (-1, 1)]) * s.radius
        else:
            cy, sy = math.cos(s.yaw), math.sin(s.yaw)
            corners = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)])
            local = corners * s.half
            pts = s.centre + np.stack([cy * local[:, 0] - sy * local[:, 1],
                                       sy * local[:, 0] + cy * local[:, 1], local[:, 2]], -1)
        rel = (pts - pose[:3, 3]) @ pose[:3, :3]
        if np.all(rel[:, 0] <= 0.02):
            return np.zeros(0, np.int64)          # wholly behind the camera
        if np.any(rel[:, 0] <= 0.02):
            return None                           # around the camera: test every pixel
        k = self.k
        u = k.cx - k.fx * rel[:, 1] / rel[:, 0]
        v = k.cy - k.fy * rel[:, 2] / rel[:, 0]
        w, h = self.size
        u0, u1 = max(0, int(u.min()) - 2), min(w, int(u.max()) + 3)
        v0, v1 = max(0, int(v.min()) - 2), min(h, int(v.max()) + 3)
        if u0 >= u1 or v0 >= v1:
            return np.zeros(0, np.int64)
        cols, rows = np.arange(u0, u1), np.arange(v0, v1)
        return (rows[:, None] * w + cols[None, :]).ravel()

    def _shape(self, s, o, d, pose, depth, colour, ids, material) -> None:
        idx = self._bbox(s, pose)
        dd = d if idx is None else d[idx]
        if idx is not None and idx.size == 0:
            return
        if s.kind == "sphere":
            oc = o - s.centre                      # |d|^2 t^2 + 2 (d.oc) t + |oc|^2 - r^2 = 0
            a = np.einsum("ij,ij->i", dd, dd)
            b = dd @ oc
            disc = b * b - a * (oc @ oc - s.radius ** 2)
            ok = disc >= 0
            t = np.where(ok, (-b - np.sqrt(np.where(ok, disc, 0.0))) / a, np.inf)
            ok &= t > 0
            normal = (o + t[:, None] * dd - s.centre) / s.radius
        else:
            cy, sy = math.cos(s.yaw), math.sin(s.yaw)
            rot = np.array([[cy, sy, 0], [-sy, cy, 0], [0, 0, 1.0]])
            lo = rot @ (o - s.centre)
            ld = dd @ rot.T
            with np.errstate(divide="ignore", invalid="ignore"):
                t1 = (-s.half - lo) / ld
                t2 = (s.half - lo) / ld
            tmin, tmax = np.minimum(t1, t2), np.maximum(t1, t2)
            tmin = np.where(np.isnan(tmin), -np.inf, tmin)
            tmax = np.where(np.isnan(tmax), np.inf, tmax)
            near, far = tmin.max(1), tmax.min(1)
            ok = (near <= far) & (far > 0) & (near > 0)
            t = np.where(ok, near, np.inf)
            face = tmin.argmax(1)
            normal = np.zeros_like(dd)
            normal[np.arange(len(dd)), face] = -np.sign(ld[np.arange(len(dd)), face])
            normal = normal @ rot
        sel = ok & (t < (depth if idx is None else depth[idx]))
        if not sel.any():
            return
        where = np.flatnonzero(sel) if idx is None else idx[sel]
        nrm = normal[sel]
        shade = 0.65 + 0.35 * np.clip(nrm @ LIGHT, 0.0, 1.0)
        base = np.empty((len(where), 3))
        base[:] = s.colour
        mat = np.full(len(where), MATERIALS[s.material], np.uint8)
        if s.patches is not None:
            patch = (nrm @ _ICO.T).max(1) > math.cos(0.33)
            base[patch] = s.patches
            mat[patch] = MATERIALS["none"]
        depth[where] = t[sel]
        colour[where] = base * shade[:, None]
        ids[where] = s.obj
        material[where] = mat


def render_sequence(scene: SceneConfig, field: FieldConfig, frames: int, seed: int = 0,
                    size: tuple[int, int] | None = None):
    """(index, time, Frame) for each frame, reproducibly from the seed."""
    r = Renderer(scene, field, size)
    rng = np.random.default_rng(seed)
    for i in range(frames):
        t = i / scene.camera.fps
        yield i, t, r.render(rng, t)


def sidecar(scene: SceneConfig, frame: Frame, index: int, t: float) -> str:
    """What the robot would log with the image: the nominal camera pose (its kinematics), the
    intrinsics, its field pose, frame number and time."""
    k = frame.camera.intrinsics
    return json.dumps({"camera": scene.camera.camera, "frame": index, "time": round(t, 6),
                       "camera_pose": frame.camera.pose.round(9).tolist(),
                       "intrinsics": {"fx": k.fx, "fy": k.fy, "cx": k.cx, "cy": k.cy},
                       "robot_pose": list(scene.camera.robot_pose)}, indent=1)


def label_line(name: str, frame: Frame) -> dict:
    """The ground truth: `bbox` of the labelled ball (for score-detections and fit-detector)
    and every object's visible bbox and world position."""
    target = next((o for o in frame.objects if o.get("label")), None)
    return {"image": name, "bbox": target["bbox"] if target else None,
            "objects": [{k: v for k, v in o.items() if k != "label"} for o in frame.objects]}
