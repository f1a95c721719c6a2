"""Scene files and writing rendered sequences to a folder."""

from __future__ import annotations

import json
from pathlib import Path

from ..config.documents import load_validated
from ..config.field import FieldConfig
from ..config.scene import SceneConfig
from ..files import write_atomic
from .render import label_line, render_sequence, sidecar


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
    out.mkdir(parents=True, exist_ok=True)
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
