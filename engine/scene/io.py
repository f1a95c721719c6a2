"""Scene files and writing rendered sequences to a folder."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..config.documents import load_validated
from ..config.field import FieldConfig
from ..config.scene import SceneConfig
from ..files import write_atomic
from .render import Frame, Renderer


def load_scene(path: Path | str, field: FieldConfig) -> SceneConfig:
    """A scene from YAML, validated like the config (file:line errors)."""
    return load_validated(path, SceneConfig, {"names": field.names()})[0]


def write_sequence(
    scene: SceneConfig,
    field: FieldConfig,
    frames: int,
    out: Path,
    seed: int = 0,
    size: tuple[int, int] | None = None,
    on_frame=None,
) -> Path:
    """frame_NNNN.png + frame_NNNN.json per frame, and labels.jsonl (image, bbox of the labelled
    ball, every object's visible bbox and world position). Returns the labels path."""
    import cv2

    out = Path(out)
    lines = []
    for i, t, frame in render_sequence(scene, field, frames, seed, size):
        name = f"frame_{i:04d}.png"
        ok, png = cv2.imencode(".png", frame.rgb[..., ::-1], [cv2.IMWRITE_PNG_COMPRESSION, 1])
        if not ok:  # pragma: no cover - OpenCV could not encode an 8-bit image
            raise RuntimeError("PNG encoding failed")
        write_atomic(out / name, png.tobytes())
        write_atomic(out / f"frame_{i:04d}.json", sidecar(scene, frame, i, t))
        lines.append(json.dumps(label_line(name, frame)))
        if on_frame:
            on_frame(i)
    labels = out / "labels.jsonl"
    write_atomic(labels, "\n".join(lines) + "\n")
    return labels


def render_sequence(
    scene: SceneConfig,
    field: FieldConfig,
    frames: int,
    seed: int = 0,
    size: tuple[int, int] | None = None,
):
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
    return json.dumps(
        {
            "camera": scene.camera.camera,
            "frame": index,
            "time": round(t, 6),
            "camera_pose": frame.camera.pose.round(9).tolist(),
            "intrinsics": {"fx": k.fx, "fy": k.fy, "cx": k.cx, "cy": k.cy},
            "robot_pose": list(scene.camera.robot_pose),
        },
        indent=1,
    )


def label_line(name: str, frame: Frame) -> dict:
    """The ground truth: `bbox` of the labelled ball (for score-detections and fit-detector)
    and every object's visible bbox and world position."""
    target = next((o for o in frame.objects if o.get("label")), None)
    return {
        "image": name,
        "bbox": target["bbox"] if target else None,
        "objects": [{k: v for k, v in o.items() if k != "label"} for o in frame.objects],
    }
