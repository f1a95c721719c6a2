"""Pinhole camera model for the Nao cameras: pixels <-> rays <-> points in the robot frame.

Image coordinates are continuous: u to the right, v down, pixel (i, j) covers [i, i+1) x [j, j+1),
so the centre of a W x H image is (W/2, H/2). The camera frame is x along the optical axis, y left,
z up (spl-facts section 1); the pose is the camera frame in the robot (virtual base) frame, metres.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .forward import solve
from .nao import CAMERAS

# V4/V5 sensor field of view (spl-facts section 3)
NAO_FOV = (60.97 * math.pi / 180.0, 47.64 * math.pi / 180.0)
PART_OF_CAMERA = {"top": "CameraTop", "bottom": "CameraBottom"}


@dataclass(frozen=True)
class Intrinsics:
    """Focal lengths and principal point in pixels, image size in pixels."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @classmethod
    def from_fov(cls, hfov: float, vfov: float, width: int, height: int) -> Intrinsics:
        """From the horizontal and vertical field of view (rad), principal point at the centre."""
        return cls(
            width / 2 / math.tan(hfov / 2),
            height / 2 / math.tan(vfov / 2),
            width / 2,
            height / 2,
            width,
            height,
        )

    def scaled(self, width: int, height: int) -> Intrinsics:
        """The same lens at another resolution."""
        sx, sy = width / self.width, height / self.height
        return Intrinsics(self.fx * sx, self.fy * sy, self.cx * sx, self.cy * sy, width, height)


@dataclass(frozen=True)
class CameraModel:
    """A camera: intrinsics and its 4x4 pose in the robot frame (metres)."""

    intrinsics: Intrinsics
    pose: np.ndarray

    def __post_init__(self) -> None:
        pose = np.asarray(self.pose, dtype=float)
        if pose.shape != (4, 4) or not np.all(np.isfinite(pose)):
            raise ValueError("camera pose must be a finite 4x4 matrix")
        r = pose[:3, :3]
        if not np.allclose(r @ r.T, np.eye(3), atol=1e-6) or np.linalg.det(r) < 0:
            raise ValueError("camera pose rotation must be orthonormal and right-handed")
        object.__setattr__(self, "pose", pose)

    @property
    def rotation(self) -> np.ndarray:
        return self.pose[:3, :3]

    @property
    def position(self) -> np.ndarray:
        return self.pose[:3, 3]

    # -- pixels and rays ----------------------------------------------------------------------

    def pixel_to_camera_ray(self, uv: np.ndarray) -> np.ndarray:
        """(..., 2) pixels -> (..., 3) unnormalised directions (x = 1) in the camera frame."""
        uv = np.asarray(uv, dtype=float)
        k = self.intrinsics
        return np.stack(
            [np.ones(uv.shape[:-1]), -(uv[..., 0] - k.cx) / k.fx, -(uv[..., 1] - k.cy) / k.fy],
            axis=-1,
        )

    def pixel_to_ray(self, uv: np.ndarray) -> np.ndarray:
        """(..., 2) pixels -> (..., 3) unit ray directions in the robot frame."""
        d = self.pixel_to_camera_ray(uv) @ self.rotation.T
        out: np.ndarray = d / np.linalg.norm(d, axis=-1, keepdims=True)
        return out

    def ground_point(self, uv: np.ndarray, height: float = 0.0) -> np.ndarray:
        """Where the ray through each pixel meets the plane z = height (m), robot frame.
        NaN where the ray does not come down to the plane (at or above the horizon)."""
        d = self.pixel_to_camera_ray(uv) @ self.rotation.T
        o = self.position
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (height - o[2]) / d[..., 2]
        t = np.where(t > 0, t, np.nan)
        out: np.ndarray = o + d * t[..., None]
        return out

    def project(self, points: np.ndarray) -> np.ndarray:
        """(..., 3) robot-frame points -> (..., 2) pixels; NaN behind the camera."""
        p = (np.asarray(points, dtype=float) - self.position) @ self.rotation
        k = self.intrinsics
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(p[..., 0] > 1e-9, p[..., 0], np.nan)
            return np.stack([k.cx - k.fx * p[..., 1] / x, k.cy - k.fy * p[..., 2] / x], axis=-1)

    def depth(self, points: np.ndarray) -> np.ndarray:
        """Distance (m) of robot-frame points along the optical axis."""
        out: np.ndarray = (np.asarray(points, dtype=float) - self.position) @ self.rotation[:, 0]
        return out

    # -- horizon, bearings, sizes --------------------------------------------------------------

    def horizon(self) -> tuple[float, float, float]:
        """Line a*u + b*v + c = 0 of pixels whose rays are parallel to the ground."""
        k = self.intrinsics
        r20, r21, r22 = self.rotation[2]
        a, b = -r21 / k.fx, -r22 / k.fy
        c = r20 + r21 * k.cx / k.fx + r22 * k.cy / k.fy
        return a, b, c

    def horizon_v(self, u: np.ndarray | float) -> np.ndarray:
        """Image row (v) of the horizon at column(s) u; NaN if the horizon is vertical."""
        a, b, c = self.horizon()
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(abs(b) > 1e-12, -(a * np.asarray(u, dtype=float) + c) / b, np.nan)

    def bearing_elevation(self, uv: np.ndarray) -> np.ndarray:
        """(..., 2) pixels -> (..., 2) bearing (about z, +left) and elevation (+up), rad, robot
        frame."""
        d = self.pixel_to_ray(uv)
        return np.stack(
            [
                np.arctan2(d[..., 1], d[..., 0]),
                np.arctan2(d[..., 2], np.hypot(d[..., 0], d[..., 1])),
            ],
            axis=-1,
        )

    def width_distance(self, width_px: np.ndarray | float, size: float) -> np.ndarray:
        """Distance (m) from the camera of an object `size` m wide that appears `width_px` wide,
        from the pinhole relation width_px = fx * size / distance."""
        with np.errstate(divide="ignore"):
            out: np.ndarray = self.intrinsics.fx * size / np.asarray(width_px, dtype=float)
        return out

    def sphere_radius_px(self, center: np.ndarray, radius: float) -> np.ndarray:
        """Apparent radius (px) of a sphere of `radius` m centred at a robot-frame point, from the
        half-angle it subtends: fx * tan(asin(radius / distance))."""
        dist = np.linalg.norm(np.asarray(center, dtype=float) - self.position, axis=-1)
        with np.errstate(invalid="ignore"):
            out: np.ndarray = self.intrinsics.fx * radius / np.sqrt(dist**2 - radius**2)
            return out


def nao_camera(
    name: str = "top",
    joints: Mapping[str, float] | None = None,
    fsr: Mapping[str, float] | None = None,
    intrinsics: Intrinsics | None = None,
    width: int = 640,
    height: int = 480,
) -> CameraModel:
    """A Nao camera posed by forward kinematics (virtual base frame). Defaults: standing at the
    zero pose, V4/V5 field of view at `width` x `height`."""
    if name not in CAMERAS:
        raise ValueError(f"unknown camera '{name}'; known: {', '.join(CAMERAS)}")
    body = solve(dict(joints or {}), fsr, parts=(PART_OF_CAMERA[name],))
    k = intrinsics or Intrinsics.from_fov(*NAO_FOV, width, height)
    return CameraModel(k, body.in_base(PART_OF_CAMERA[name]))
