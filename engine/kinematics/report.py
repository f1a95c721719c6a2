"""Plain-data report of one pose for `villa kinematics`."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .forward import fsr_vector, joint_vector, solve
from .nao import JOINTS, PARTS
from .transforms import rpy


def body_report(
    joints: Mapping[str, float],
    fsr: Mapping[str, float] | None = None,
    frame: str = "base",
    tie: str = "right",
) -> tuple[dict, list[str]]:
    """Every body part's pose in the virtual base (or torso) frame, the stance foot, the virtual
    base and the REP-120 base_footprint. Returns (report, warnings)."""
    if frame not in ("base", "torso"):
        raise ValueError("frame must be 'base' or 'torso'")
    q, warnings = joint_vector(joints)
    warnings += missing_joints(joints)
    body = solve(q, None if fsr is None else fsr_vector(fsr), tie)
    pick = body.in_base if frame == "base" else body.in_torso

    def entry(m: np.ndarray) -> dict:
        return {
            "position": [round(float(v), 9) for v in m[:3, 3]],
            "rotation": [[round(float(v), 9) for v in row] for row in m[:3, :3]],
            "rpy": [round(float(v), 9) for v in rpy(m[:3, :3])],
        }

    base_in_torso = body.base_in_torso()
    footprint = body.footprint()
    if frame == "torso":
        footprint = base_in_torso @ footprint
    report = {
        "stance_foot": "left" if body.stance_left else "right",
        "stance_from": "assumed (no FSR readings)" if fsr is None else "FSR",
        "frame": frame,
        "parts": {name: entry(pick(name)) for name in PARTS},
        "virtual_base_in_torso": entry(base_in_torso),
        "base_footprint": entry(footprint),
    }
    return report, warnings


def missing_joints(joints: Mapping[str, float]) -> list[str]:
    """A note when joints are taken as 0 rad because the input does not give them."""
    given = set(joints)
    if given & {"LHipYawPitch", "RHipYawPitch"}:  # one motor: either name gives both
        given |= {"LHipYawPitch", "RHipYawPitch"}
    missing = [j for j in JOINTS if j not in given]
    if not missing:
        return []
    shown = ", ".join(missing[:4]) + (", ..." if len(missing) > 4 else "")
    return [f"{len(missing)} of {len(JOINTS)} joints not given ({shown}): taken as 0 rad"]


def fsr_warnings(fsr: Mapping[str, float]) -> list[str]:
    """Readings no FSR gives: negative forces (used as given, as joint angles are)."""
    return [
        f"{name} = {value:g} N is negative (a sensor reads 0 or more); used as given"
        for name, value in fsr.items()
        if value < 0
    ]
