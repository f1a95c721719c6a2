"""Nao H25 forward kinematics, the virtual base (paper Section IV) and the camera model."""

from .camera import NAO_FOV, CameraModel, Intrinsics, nao_camera
from .forward import (
    BodyPose,
    UnknownName,
    base_poses,
    fsr_vector,
    joint_vector,
    solve,
    stance_is_left,
)
from .nao import FSR_NAMES, JOINTS, LIMITS, PARTS
from .report import body_report

__all__ = [
    "NAO_FOV",
    "CameraModel",
    "Intrinsics",
    "nao_camera",
    "BodyPose",
    "UnknownName",
    "base_poses",
    "fsr_vector",
    "joint_vector",
    "solve",
    "stance_is_left",
    "FSR_NAMES",
    "JOINTS",
    "LIMITS",
    "PARTS",
    "body_report",
]
