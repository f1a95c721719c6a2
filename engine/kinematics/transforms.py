"""Rigid transforms as 12 scalar components (r00 r01 r02 r10 r11 r12 r20 r21 r22 px py pz).

Each component is a Python float (one pose) or a numpy array of shape (N,) (a batch): the same
code serves both, so single-pose and batch results come from one implementation. Scalars avoid
numpy's per-call overhead for one pose; arrays keep the batch vectorised.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

Tf = tuple  # 12 components


def identity() -> Tf:
    return (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)


def compose(a: Tf, b: Tf) -> Tf:
    """a @ b."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22, ax, ay, az = a
    b00, b01, b02, b10, b11, b12, b20, b21, b22, bx, by, bz = b
    return (
        a00 * b00 + a01 * b10 + a02 * b20,
        a00 * b01 + a01 * b11 + a02 * b21,
        a00 * b02 + a01 * b12 + a02 * b22,
        a10 * b00 + a11 * b10 + a12 * b20,
        a10 * b01 + a11 * b11 + a12 * b21,
        a10 * b02 + a11 * b12 + a12 * b22,
        a20 * b00 + a21 * b10 + a22 * b20,
        a20 * b01 + a21 * b11 + a22 * b21,
        a20 * b02 + a21 * b12 + a22 * b22,
        a00 * bx + a01 * by + a02 * bz + ax,
        a10 * bx + a11 * by + a12 * bz + ay,
        a20 * bx + a21 * by + a22 * bz + az,
    )


def inverse(a: Tf) -> Tf:
    """Inverse of a rigid transform."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22, x, y, z = a
    return (
        r00,
        r10,
        r20,
        r01,
        r11,
        r21,
        r02,
        r12,
        r22,
        -(r00 * x + r10 * y + r20 * z),
        -(r01 * x + r11 * y + r21 * z),
        -(r02 * x + r12 * y + r22 * z),
    )


def yaw_of(a: Tf, atan2: Any = math.atan2) -> Any:
    """Rotation about z (rad) of a transform, as getAngleZ: atan2(r10, r00)."""
    return atan2(a[3], a[0])


def planar(x: Any, y: Any, yaw: Any, cos: Any = math.cos, sin: Any = math.sin) -> Tf:
    """Translation (x, y, 0) then rotation yaw about z."""
    c, s = cos(yaw), sin(yaw)
    zero = x * 0.0
    return (c, -s, zero, s, c, zero, zero, zero, zero + 1.0, x, y, zero)


def to_matrix(t: Tf, out: np.ndarray | None = None) -> np.ndarray:
    """4x4 array (or (N, 4, 4) for a batch), written into `out` when given."""
    arrays: list = [c for c in t if isinstance(c, np.ndarray)]
    dtype = np.result_type(*(arrays or [np.float64]))
    comps = np.broadcast_arrays(*[np.asarray(c, dtype=dtype) for c in t])
    shape = comps[0].shape
    m = np.empty(shape + (4, 4), dtype=dtype) if out is None else out
    for k in range(9):
        m[..., k // 3, k % 3] = comps[k]
    for k in range(3):
        m[..., k, 3] = comps[9 + k]
    m[..., 3, :3] = 0.0
    m[..., 3, 3] = 1.0
    return m


def rpy(r: np.ndarray) -> np.ndarray:
    """Roll, pitch, yaw (rad; R = Rz(yaw) Ry(pitch) Rx(roll)) of (..., 3, 3) rotations."""
    r = np.asarray(r, dtype=float)
    roll = np.arctan2(r[..., 2, 1], r[..., 2, 2])
    pitch = np.arcsin(np.clip(-r[..., 2, 0], -1.0, 1.0))
    yaw = np.arctan2(r[..., 1, 0], r[..., 0, 0])
    return np.stack([roll, pitch, yaw], axis=-1)
