"""The Nao H25 body (V4/V5/V6): joint names, limits, link offsets and cameras, in SI units.

Numbers from spl-facts section 2 and 3. At the zero pose every joint frame is aligned with the
torso frame (x forward, y left, z up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

MM = 1e-3
DEG = math.pi / 180.0

JOINTS: tuple[str, ...] = (
    "HeadYaw",
    "HeadPitch",
    "LShoulderPitch",
    "LShoulderRoll",
    "LElbowYaw",
    "LElbowRoll",
    "LWristYaw",
    "RShoulderPitch",
    "RShoulderRoll",
    "RElbowYaw",
    "RElbowRoll",
    "RWristYaw",
    "LHipYawPitch",
    "LHipRoll",
    "LHipPitch",
    "LKneePitch",
    "LAnklePitch",
    "LAnkleRoll",
    "RHipYawPitch",
    "RHipRoll",
    "RHipPitch",
    "RKneePitch",
    "RAnklePitch",
    "RAnkleRoll",
)
JOINT_INDEX = {name: i for i, name in enumerate(JOINTS)}

# (min, max) in radians
LIMITS: dict[str, tuple[float, float]] = {
    name: (lo * DEG, hi * DEG)
    for name, (lo, hi) in {
        "HeadYaw": (-119.5, 119.5),
        "HeadPitch": (-38.5, 29.5),
        "LShoulderPitch": (-119.5, 119.5),
        "RShoulderPitch": (-119.5, 119.5),
        "LShoulderRoll": (-18.0, 76.0),
        "RShoulderRoll": (-76.0, 18.0),
        "LElbowYaw": (-119.5, 119.5),
        "RElbowYaw": (-119.5, 119.5),
        "LElbowRoll": (-88.5, -2.0),
        "RElbowRoll": (2.0, 88.5),
        "LWristYaw": (-104.5, 104.5),
        "RWristYaw": (-104.5, 104.5),
        "LHipYawPitch": (-65.62, 42.44),
        "RHipYawPitch": (-65.62, 42.44),
        "LHipRoll": (-21.74, 45.29),
        "RHipRoll": (-45.29, 21.74),
        "LHipPitch": (-88.0, 27.73),
        "RHipPitch": (-88.0, 27.73),
        "LKneePitch": (-5.29, 121.04),
        "RKneePitch": (-5.29, 121.04),
        "LAnklePitch": (-68.15, 52.86),
        "RAnklePitch": (-68.15, 52.86),
        "LAnkleRoll": (-22.79, 44.06),
        "RAnkleRoll": (-44.06, 22.80),
    }.items()
}

FSR_NAMES: tuple[str, ...] = (
    "LFsrFL",
    "LFsrFR",
    "LFsrRL",
    "LFsrRR",
    "RFsrFL",
    "RFsrFR",
    "RFsrRL",
    "RFsrRR",
)

_S = math.sqrt(0.5)


@dataclass(frozen=True)
class Link:
    """A frame: `offset` (m) from its parent frame, then a rotation about `axis` by joint `joint`
    (axis 'x', 'y', 'z' or a unit vector), or a fixed rotation `fixed_pitch` (rad) about y."""

    name: str
    parent: str
    offset: tuple[float, float, float]
    axis: str | tuple[float, float, float] | None = None
    joint: str | None = None
    fixed_pitch: float = 0.0


def _arm(side: str, sign: float) -> list[Link]:
    s = side
    return [
        Link(
            f"{s}ShoulderPitch",
            "Torso",
            (0.0, sign * 98.0 * MM, 100.0 * MM),
            "y",
            f"{s}ShoulderPitch",
        ),
        Link(f"{s}ShoulderRoll", f"{s}ShoulderPitch", (0.0, 0.0, 0.0), "z", f"{s}ShoulderRoll"),
        Link(
            f"{s}ElbowYaw",
            f"{s}ShoulderRoll",
            (105.0 * MM, sign * 15.0 * MM, 0.0),
            "x",
            f"{s}ElbowYaw",
        ),
        Link(f"{s}ElbowRoll", f"{s}ElbowYaw", (0.0, 0.0, 0.0), "z", f"{s}ElbowRoll"),
        Link(f"{s}WristYaw", f"{s}ElbowRoll", (55.95 * MM, 0.0, 0.0), "x", f"{s}WristYaw"),
        Link(f"{s}Hand", f"{s}WristYaw", (57.75 * MM, 0.0, -12.31 * MM)),
    ]


def _leg(side: str, sign: float) -> list[Link]:
    s = side
    return [
        # both HipYawPitch joints are driven by one motor: the right one takes the left's angle
        Link(
            f"{s}HipYawPitch",
            "Torso",
            (0.0, sign * 50.0 * MM, -85.0 * MM),
            (0.0, _S, -sign * _S),
            "LHipYawPitch",
        ),
        Link(f"{s}HipRoll", f"{s}HipYawPitch", (0.0, 0.0, 0.0), "x", f"{s}HipRoll"),
        Link(f"{s}HipPitch", f"{s}HipRoll", (0.0, 0.0, 0.0), "y", f"{s}HipPitch"),
        Link(f"{s}KneePitch", f"{s}HipPitch", (0.0, 0.0, -100.0 * MM), "y", f"{s}KneePitch"),
        Link(f"{s}AnklePitch", f"{s}KneePitch", (0.0, 0.0, -102.9 * MM), "y", f"{s}AnklePitch"),
        Link(f"{s}AnkleRoll", f"{s}AnklePitch", (0.0, 0.0, 0.0), "x", f"{s}AnkleRoll"),
        Link(f"{s}Sole", f"{s}AnkleRoll", (0.0, 0.0, -45.19 * MM)),
    ]


CAMERAS = {  # position from the HeadPitch joint (m), pitch down (rad)
    "top": ((58.71 * MM, 0.0, 63.64 * MM), 1.2 * DEG),
    "bottom": ((50.71 * MM, 0.0, 17.74 * MM), 39.7 * DEG),
}

LINKS: tuple[Link, ...] = tuple(
    [
        Link("HeadYaw", "Torso", (0.0, 0.0, 126.5 * MM), "z", "HeadYaw"),
        Link("HeadPitch", "HeadYaw", (0.0, 0.0, 0.0), "y", "HeadPitch"),
        Link("CameraTop", "HeadPitch", CAMERAS["top"][0], fixed_pitch=CAMERAS["top"][1]),
        Link("CameraBottom", "HeadPitch", CAMERAS["bottom"][0], fixed_pitch=CAMERAS["bottom"][1]),
    ]
    + _arm("L", 1.0)
    + _arm("R", -1.0)
    + _leg("L", 1.0)
    + _leg("R", -1.0)
)

PARTS: tuple[str, ...] = ("Torso",) + tuple(link.name for link in LINKS)
