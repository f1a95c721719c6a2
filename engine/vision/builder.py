"""A detector file for a new robot and hall: its colours, ball size and camera, with the feature
statistics of an existing detector (`villa detector new`)."""

from __future__ import annotations

import math

from ..config.detectors import DetectorConfig, VelocityGate


def new_detector(
    colors: dict,
    template: DetectorConfig,
    ball_diameter: float | None,
    camera: dict,
    auto_gain: bool = False,
    lens_shading: dict | None = None,
) -> dict:
    """The new detector as plain data: `colors` (a colours file's `colors:`), the template's
    objects and statistics (only objects whose colour class the new colours define), the ball
    diameter (m; None: the field's) and the camera (name, fov rad, height m, pitch rad, each
    missing or None for the template's; `known` False: the standing pose is unknown, so frames
    without a pose in their sidecar get no pose features) and, with
    `auto_gain`, a lighting gain followed frame by frame from the carpet class `green`, and the
    colours file's lens shading (its colours were fitted to frames flattened by it). The
    velocity gate is the default one, not the template's."""
    out: dict = {}
    if ball_diameter is not None:
        out["ball_diameter"] = ball_diameter
    cam = template.camera.model_dump()
    cam.update({k: v for k, v in camera.items() if v is not None})
    cam["fov"] = list(cam["fov"])
    out["camera"] = cam
    out["own_feet"] = template.own_feet
    out["colors"] = colors
    if auto_gain:
        out["auto_gain"] = {"reference": "green"}
    if lens_shading is not None:
        out["lens_shading"] = lens_shading
    for obj in ("ball", "robot", "penalty_cross"):
        od = template.__dict__.get(obj)
        if od is not None and od.color in colors:
            out[obj] = od.model_dump(exclude_defaults=False)
            # the template's velocity gate fits its own frames' timing (the renderer's exact
            # 30 fps): a new robot's logs get the default gate, 0.1 to 0.5 s between frames
            out[obj]["velocity"] = VelocityGate().model_dump()
    return out


def describe_camera(camera: dict) -> str:
    if not camera.get("known", True):
        height = camera.get("height")
        at_most = "" if height is None else f", at most {height:.3f} m up"
        return f"camera unknown (frames need their poses in sidecars{at_most})"
    fov = camera.get("fov")
    parts = [f"{camera.get('name', 'top')} camera"]
    if fov:
        parts.append(f"fov {math.degrees(fov[0]):.1f} x {math.degrees(fov[1]):.1f} deg")
    if camera.get("height") is not None:
        parts.append(f"height {camera['height']:.3f} m")
    if camera.get("pitch") is not None:
        parts.append(f"pitch {math.degrees(camera['pitch']):.1f} deg")
    return ", ".join(parts)
