"""Analytic Nao forward kinematics and the virtual base (paper Section IV, Algorithm 2).

`solve(joints, fsr)` takes one pose (a dict of joint angles or a (24,) array, radians) or a batch
((N, 24) array, columns in `JOINTS` order) and returns a `BodyPose`: every frame in the torso frame,
the stance foot, and the virtual base. Body parts are re-expressed in the virtual base frame on
request (`in_base`), so the hot path pays only for the parts it uses; `parts=` limits the chain
to those parts and the soles the virtual base needs, e.g. the cameras for a camera pose.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import transforms as tf
from .nao import FSR_NAMES, JOINT_INDEX, JOINTS, LIMITS, LINKS, PARTS

_KIND = {None: 0, "x": 1, "y": 2, "z": 3}


def _compile(links: tuple = LINKS) -> list[tuple]:
    ops = []
    for link in links:
        if isinstance(link.axis, tuple):
            kind = 4
        elif link.axis is None and link.fixed_pitch:
            kind = 5
        else:
            kind = _KIND[link.axis]
        j = JOINT_INDEX[link.joint] if link.joint else -1
        ops.append(
            (
                link.parent,
                link.name,
                *link.offset,
                kind,
                j,
                link.axis if kind == 4 else None,
                math.cos(link.fixed_pitch),
                math.sin(link.fixed_pitch),
            )
        )
    return ops


_OPS = _compile()
_SOLES = ("LSole", "RSole")
_PARENT = {link.name: link.parent for link in LINKS}
_PART_OPS: dict[tuple, tuple[list[tuple], list[int]]] = {}


def _ops_for(parts: tuple[str, ...], soles: tuple[str, ...]) -> tuple[list[tuple], list[int]]:
    """The chain's operations for these parts, the soles and their ancestors, and the joints
    they turn."""
    key = (frozenset(parts), soles)
    found = _PART_OPS.get(key)
    if found is None:
        unknown = [p for p in parts if p not in PARTS]
        if unknown:
            raise KeyError(f"unknown body part '{unknown[0]}'; known: {', '.join(PARTS)}")
        need: set[str] = set()
        for part in (*parts, *soles):
            while part in _PARENT and part not in need:
                need.add(part)
                part = _PARENT[part]
        ops = _compile(tuple(link for link in LINKS if link.name in need))
        found = _PART_OPS[key] = (ops, sorted({op[6] for op in ops if op[6] >= 0}))
    return found


def _rotation(kind: int, c: Any, s: Any, axis: Any) -> tuple:
    """The 9 components of a rotation about x (1), y (2), z (3) or a unit axis (4, Rodrigues)."""
    if kind == 1:
        return (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    if kind == 2:
        return (c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
    if kind == 3:
        return (c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    ax, ay, az = axis
    v = 1.0 - c
    return (
        c + ax * ax * v,
        ax * ay * v - az * s,
        ax * az * v + ay * s,
        ay * ax * v + az * s,
        c + ay * ay * v,
        ay * az * v - ax * s,
        az * ax * v - ay * s,
        az * ay * v + ax * s,
        c + az * az * v,
    )


def _chain(sq: Any, cq: Any, ops: list[tuple] = _OPS) -> dict[str, tf.Tf]:
    """The link frames of `ops` (every link: `_OPS`) in the torso frame. sq[j], cq[j]: sine and
    cosine of joint j (floats for one pose, (N,) arrays for a batch)."""
    frames: dict[str, tf.Tf] = {"Torso": tf.identity()}
    for parent, name, ox, oy, oz, kind, j, axis, fc, fs in ops:
        if parent == "Torso":  # identity parent: the frame is the joint rotation at the offset
            frames[name] = _rotation(kind, cq[j], sq[j], axis) + (ox, oy, oz)
            continue
        r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz = frames[parent]
        if ox:
            px, py, pz = px + r00 * ox, py + r10 * ox, pz + r20 * ox
        if oy:
            px, py, pz = px + r01 * oy, py + r11 * oy, pz + r21 * oy
        if oz:
            px, py, pz = px + r02 * oz, py + r12 * oz, pz + r22 * oz
        if kind == 1:  # about x: columns 1 and 2 turn
            c, s = cq[j], sq[j]
            r01, r02 = r01 * c + r02 * s, r02 * c - r01 * s
            r11, r12 = r11 * c + r12 * s, r12 * c - r11 * s
            r21, r22 = r21 * c + r22 * s, r22 * c - r21 * s
        elif kind == 2 or kind == 5:  # about y (kind 5: a fixed camera pitch)
            c, s = (cq[j], sq[j]) if kind == 2 else (fc, fs)
            r00, r02 = r00 * c - r02 * s, r00 * s + r02 * c
            r10, r12 = r10 * c - r12 * s, r10 * s + r12 * c
            r20, r22 = r20 * c - r22 * s, r20 * s + r22 * c
        elif kind == 3:  # about z: columns 0 and 1 turn
            c, s = cq[j], sq[j]
            r00, r01 = r00 * c + r01 * s, r01 * c - r00 * s
            r10, r11 = r10 * c + r11 * s, r11 * c - r10 * s
            r20, r21 = r20 * c + r21 * s, r21 * c - r20 * s
        elif kind == 4:  # about a unit axis
            r00, r01, r02, r10, r11, r12, r20, r21, r22, _, _, _ = tf.compose(
                (r00, r01, r02, r10, r11, r12, r20, r21, r22, 0.0, 0.0, 0.0),
                _rotation(4, cq[j], sq[j], axis) + (0.0, 0.0, 0.0),
            )
        frames[name] = (r00, r01, r02, r10, r11, r12, r20, r21, r22, px, py, pz)
    return frames


def _virtual_base(frames: dict[str, tf.Tf], left: Any, batch: bool) -> tf.Tf:
    """Algorithm 2: the virtual base in the torso frame, from the stance sole."""
    if batch:
        foot = tuple(np.where(left, a, b) for a, b in zip(frames["LSole"], frames["RSole"]))
        atan2, cos, sin = np.arctan2, np.cos, np.sin
    else:
        foot = frames["LSole" if left else "RSole"]
        atan2, cos, sin = math.atan2, math.cos, math.sin  # type: ignore[assignment]
    torso_in_foot = tf.inverse(foot)
    base_in_foot = tf.planar(
        torso_in_foot[9], torso_in_foot[10], tf.yaw_of(torso_in_foot, atan2), cos, sin
    )
    return tf.compose(foot, base_in_foot)


@dataclass(frozen=True)
class BodyPose:
    """Forward kinematics of one pose or a batch (`batch` True: every array has a leading N)."""

    frames: dict[str, tf.Tf]  # every part in the torso frame
    base: tf.Tf  # the virtual base in the torso frame
    torso_in_base: tf.Tf  # inverse of `base`
    stance_left: Any  # bool, or (N,) bool array
    batch: bool

    def torso_frame(self, part: str) -> tf.Tf:
        try:
            return self.frames[part]
        except KeyError:
            if part in PARTS:
                raise KeyError(
                    f"body part '{part}' was not computed: pass it in solve(parts=...)"
                ) from None
            raise KeyError(f"unknown body part '{part}'; known: {', '.join(PARTS)}") from None

    def base_frame(self, part: str) -> tf.Tf:
        """Components of `part` in the virtual base frame."""
        return tf.compose(self.torso_in_base, self.torso_frame(part))

    def in_torso(self, part: str) -> np.ndarray:
        """4x4 pose (m) of a part in the torso frame; (N, 4, 4) for a batch."""
        return tf.to_matrix(self.torso_frame(part))

    def in_base(self, part: str, out: np.ndarray | None = None) -> np.ndarray:
        """4x4 pose (m) of a part in the virtual base frame; (N, 4, 4) for a batch."""
        return tf.to_matrix(self.base_frame(part), out)

    def base_in_torso(self) -> np.ndarray:
        return tf.to_matrix(self.base)

    def footprint(self) -> np.ndarray:
        """REP-120 base_footprint in the virtual base frame: at the midpoint of the soles, on the
        lower sole's height, with the virtual base's orientation (4x4 or (N, 4, 4))."""
        ls, rs = self.base_frame("LSole"), self.base_frame("RSole")
        mid_x, mid_y = (ls[9] + rs[9]) / 2, (ls[10] + rs[10]) / 2
        low_z = np.minimum(ls[11], rs[11]) if self.batch else min(ls[11], rs[11])
        zero = mid_x * 0.0
        return tf.to_matrix(
            (
                zero + 1.0,
                zero,
                zero,
                zero,
                zero + 1.0,
                zero,
                zero,
                zero,
                zero + 1.0,
                mid_x,
                mid_y,
                low_z,
            )
        )


def stance_is_left(fsr: Any, tie: str = "right") -> Any:
    """Stance foot from the FSRs (N): the foot with the larger sum; equal sums go to `tie`.
    `fsr` is (8,) or (N, 8) in FSR_NAMES order, or None (both feet equal)."""
    if tie not in ("left", "right"):
        raise ValueError("tie must be 'left' or 'right'")
    if fsr is None:
        return tie == "left"
    if isinstance(fsr, Mapping):
        fsr = fsr_vector(fsr)
    if isinstance(fsr, (list, tuple)) or (isinstance(fsr, np.ndarray) and fsr.ndim == 1):
        values = [float(v) for v in fsr]  # one pose: plain floats are faster than numpy here
        left, right = sum(values[:4]), sum(values[4:])
        return tie == "left" if left == right else left > right
    f = np.asarray(fsr, dtype=float)
    left, right = f[..., :4].sum(axis=-1), f[..., 4:].sum(axis=-1)
    result = np.where(left == right, tie == "left", left > right)
    return bool(result) if result.ndim == 0 else result


def solve(
    joints: Mapping[str, float] | np.ndarray,
    fsr: Mapping[str, float] | np.ndarray | None = None,
    tie: str = "right",
    dtype: Any = np.float64,
    parts: tuple[str, ...] | None = None,
) -> BodyPose:
    """Forward kinematics, stance foot and virtual base for one pose or a batch of poses.
    A batch is computed in `dtype`; float32 is about 1.5x faster with errors below 1e-6 m.
    `parts`: compute only these frames and the stance sole (a batch: both soles), which the
    virtual base needs; default every frame."""
    if isinstance(joints, Mapping):
        q, _ = joint_vector(joints)
    else:
        q = np.asarray(joints, dtype=dtype if np.ndim(joints) == 2 else np.float64)
    if isinstance(fsr, Mapping):
        fsr = fsr_vector(fsr)
    if q.ndim == 1:
        if q.shape != (len(JOINTS),):
            raise ValueError(f"expected {len(JOINTS)} joint angles, got {q.shape[0]}")
        values = q.tolist()
        left = stance_is_left(fsr, tie)
        if parts is None:
            sq = [math.sin(v) for v in values]
            cq = [math.cos(v) for v in values]
            frames = _chain(sq, cq)
        else:  # the stance leg is the only leg the virtual base needs
            ops, used = _ops_for(parts, ("LSole",) if left else ("RSole",))
            sq, cq = [0.0] * len(values), [1.0] * len(values)
            for j in used:
                sq[j], cq[j] = math.sin(values[j]), math.cos(values[j])
            frames = _chain(sq, cq, ops)
        base = _virtual_base(frames, left, batch=False)
        return BodyPose(frames, base, tf.inverse(base), left, False)
    if q.ndim != 2 or q.shape[1] != len(JOINTS):
        raise ValueError(f"expected joint angles of shape (N, {len(JOINTS)}), got {q.shape}")
    qt = np.ascontiguousarray(q.T)
    if parts is None:
        frames = _chain(np.sin(qt), np.cos(qt))
    else:  # the trigonometry of the chain's joints only (a third of a batch's time)
        ops, used = _ops_for(parts, _SOLES)
        sines, cosines = np.zeros_like(qt), np.ones_like(qt)
        sines[used], cosines[used] = np.sin(qt[used]), np.cos(qt[used])
        frames = _chain(sines, cosines, ops)
    left = stance_is_left(fsr, tie)
    left = np.broadcast_to(np.asarray(left), (q.shape[0],))
    base = _virtual_base(frames, left, batch=True)
    return BodyPose(frames, base, tf.inverse(base), left, True)


def base_poses(
    joints: np.ndarray,
    fsr: np.ndarray | None = None,
    parts: tuple[str, ...] = ("CameraTop", "CameraBottom"),
    tie: str = "right",
    chunk: int = 4096,
    dtype: Any = np.float64,
    full_body: bool = False,
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Kinematics and the virtual base for a large batch, in cache-sized chunks: the chain of
    `parts` and the soles only (`full_body`: every frame, as a full solve). Returns the
    (N, 4, 4) base-frame poses of `parts` and the (N,) stance-is-left flags."""
    q = np.asarray(joints, dtype=dtype)
    n = q.shape[0]
    out = {part: np.empty((n, 4, 4), dtype=dtype) for part in parts}
    left = np.empty(n, dtype=bool)
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        pose = solve(
            q[start:stop],
            None if fsr is None else fsr[start:stop],
            tie,
            dtype,
            None if full_body else parts,
        )
        left[start:stop] = pose.stance_left
        for part in parts:
            pose.in_base(part, out[part][start:stop])
    return out, left


class UnknownName(ValueError):
    pass


def _named_values(
    values: Mapping[str, float], names: tuple[str, ...], what: str, unit: str
) -> np.ndarray:
    """A vector in `names` order from a name -> number mapping; missing names are 0."""
    unknown = sorted(set(values) - set(names))
    if unknown:
        close = {u: difflib.get_close_matches(u, names, n=1, cutoff=0.6) for u in unknown}
        hints = [f"'{u}' (did you mean '{c[0]}'?)" if c else f"'{u}'" for u, c in close.items()]
        raise UnknownName(f"unknown {what} name(s) {', '.join(hints)}; known: {', '.join(names)}")
    out = np.zeros(len(names))
    for name, value in values.items():
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not math.isfinite(value)
        ):
            raise ValueError(f"{what} {name}: expected a finite number of {unit}, got {value!r}")
        out[names.index(name)] = value
    return out


def joint_vector(joints: Mapping[str, float]) -> tuple[np.ndarray, list[str]]:
    """(24,) angles (rad) from a name -> angle mapping; missing joints are 0. Returns the vector
    and warnings for angles outside the joint limits (never clamped)."""
    q = _named_values(joints, JOINTS, "joint", "radians")
    if "RHipYawPitch" in joints and "LHipYawPitch" not in joints:
        q[JOINT_INDEX["LHipYawPitch"]] = joints["RHipYawPitch"]
    elif "RHipYawPitch" in joints and joints["RHipYawPitch"] != joints["LHipYawPitch"]:
        raise ValueError(
            "LHipYawPitch and RHipYawPitch share one motor and must be equal; give one of them"
        )
    q[JOINT_INDEX["RHipYawPitch"]] = q[JOINT_INDEX["LHipYawPitch"]]
    warnings = []
    for name, value in joints.items():
        lo, hi = LIMITS[name]
        if not lo <= value <= hi:
            warnings.append(
                f"{name} = {value:.4f} rad is outside its limits "
                f"[{lo:.4f}, {hi:.4f}] rad; used as given"
            )
    return q, warnings


def fsr_vector(fsr: Mapping[str, float]) -> np.ndarray:
    """(8,) FSR readings (N) in FSR_NAMES order; missing sensors read 0."""
    return _named_values(fsr, FSR_NAMES, "FSR", "newtons")
