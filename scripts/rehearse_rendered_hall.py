"""Rehearse the README's "Your own robot and hall, step by step" in a rendered hall villa was not
calibrated for: another carpet, floor and walls, a redder ball, skin- and orange-coloured clutter
beyond the border, shadows, lighting from 0.7 to 1.3, top and bottom cameras at 640x480, balls
from 0.3 to 5 m, some cut by the image border. Ten frames are masked (exactly, from the
renderer's materials: ball orange, carpet green, lines and robots white), and the detector is
built and scored on the other frames with villa commands alone, without sidecars (no camera
pose), or with `--sidecars` (each frame's camera pose, as a robot logs it; stills 10 s apart).

    .venv/bin/python scripts/rehearse_rendered_hall.py [--frames 80] [--seed 0] [--sidecars]
        [--size 640x480] [--jpeg] [--keep DIR] [--auto-gain]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from rehearse_new_robot import LOOKS, build_detector, camera_look, score  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.config.scene import (  # noqa: E402
    BallObject,
    BoxObject,
    RobotObject,
    SceneCamera,
    SceneConfig,
    Shadow,
    Variation,
    Venue,
)
from engine.scene.io import sidecar  # noqa: E402
from engine.scene.render import Renderer  # noqa: E402
from engine.scene.shapes import MATERIALS  # noqa: E402

# the foreign hall (assumed colours: a bluer carpet, a wooden floor, beige walls, a redder ball)
VENUE = Venue(
    carpet=(35, 120, 75), lines=(240, 240, 228), floor=(165, 128, 90), wall=(190, 178, 160)
)
BALL = (250, 92, 28)
CLUTTER = ((228, 172, 140), (240, 84, 34), (120, 30, 30))  # skin, an orange chair, a red bag
MASKED = 10


def scene(rng: np.random.Generator, size=(640, 480)) -> tuple[SceneConfig, bool]:
    """One frame's scene: a robot somewhere on the field looking at a ball (or, one frame in
    ten, away from it); returns the scene and whether the ball should be in view."""
    near = rng.random() < 0.35
    in_view = rng.random() >= 0.1
    while True:  # a game ball: inside the field's lines
        dist = rng.uniform(0.3, 0.9) if near else rng.uniform(0.9, 5.0)
        rx, ry, rth = rng.uniform(-3.0, 1.0), rng.uniform(-2.0, 2.0), rng.uniform(-0.6, 0.6)
        # the bearing: inside the view, near its edges (cut by the border) now and then
        bearing = (
            rng.uniform(-0.58, 0.58) if in_view else rng.uniform(1.6, 2.6) * rng.choice([-1, 1])
        )
        bx, by = rx + dist * math.cos(rth + bearing), ry + dist * math.sin(rth + bearing)
        if abs(bx) < 4.4 and abs(by) < 2.9:
            break
    pitch = rng.uniform(-0.05, 0.2) if near else float(np.clip(0.9 / dist, 0.05, 0.45))
    cam = SceneCamera(
        robot_pose=(rx, ry, rth),
        camera="bottom" if near else "top",
        joints={"HeadPitch": pitch, "HeadYaw": rng.uniform(-0.1, 0.1)},
        size=size,
    )
    objects: list = [BallObject(position=(bx, by), colour=BALL, label=True)]
    for colour in CLUTTER:  # beyond the border, roughly ahead of the robot
        cx = float(np.clip(rx + rng.uniform(3.0, 7.0), -5.6, 5.6))
        side = rng.choice([-1.0, 1.0]) * rng.uniform(3.4, 4.2)
        objects.append(
            BoxObject(position=(cx, side), size=(0.3, 0.4, rng.uniform(0.4, 0.9)), colour=colour)
        )
    if rng.random() < 0.5:
        objects.append(RobotObject(position=(bx + rng.uniform(0.6, 1.5), by + rng.uniform(-1, 1))))
    shadows = []
    if rng.random() < 0.25:
        shadows.append(Shadow(position=(bx, by), radius=0.4, strength=0.4, softness=0.15))
    variation = Variation(gain=rng.uniform(0.7, 1.3), contact_shadow=0.3)
    return (
        SceneConfig(camera=cam, venue=VENUE, objects=objects, shadows=shadows, variation=variation),
        in_view,
    )


def mask_of(frame) -> np.ndarray:
    m = np.zeros(frame.material.shape, np.uint8)
    m[frame.material == MATERIALS["ball"]] = 1
    m[frame.material == MATERIALS["carpet"]] = 2
    m[(frame.material == MATERIALS["line"]) | (frame.material == MATERIALS["robot"])] = 3
    return m


def prepare(
    work: Path,
    frames: int,
    seed: int,
    sidecars: bool = False,
    size=(640, 480),
    jpeg: bool = False,
    look: str | None = None,
) -> dict:
    """frames/ (sidecars optional; PNG, or JPEG of quality 75; through another camera's `look`)
    and labels.jsonl; masked/ and masks/ (PNG) for the first frames whose ball is in view.
    Returns counts."""
    for sub in ("frames", "masked", "masks"):
        (work / sub).mkdir(parents=True, exist_ok=True)
    field = load_tree(REPO).field
    rng = np.random.default_rng(seed)
    lines, masked, counts = [], 0, {"frames": 0, "balls": 0, "partial": 0}
    for i in range(frames + MASKED):
        sc, _ = scene(rng, size)
        f = Renderer(sc, field).render(rng)
        rgb = camera_look(f.rgb, look, seed * 1000 + i)
        ball = next(o for o in f.objects if o.get("kind") == "ball")
        box = ball.get("bbox")
        name = f"img{i:03d}" + (".jpg" if jpeg else ".png")
        if box is not None and masked < MASKED:
            Image.fromarray(rgb).save(work / "masked" / name, quality=75)
            Image.fromarray(mask_of(f), mode="L").save(work / "masks" / f"img{i:03d}.png")
            masked += 1
            continue
        w, h = sc.camera.size
        partial = box is not None and (box[0] <= 0 or box[1] <= 0 or box[2] >= w or box[3] >= h)
        Image.fromarray(rgb).save(work / "frames" / name, quality=75)
        if sidecars:  # stills 10 s apart: no velocity between them
            (work / "frames" / f"img{i:03d}.json").write_text(sidecar(sc, f, i, 10.0 * i))
        lines.append(json.dumps({"image": name, "bbox": box, "partial": partial}))
        counts["frames"] += 1
        counts["balls"] += box is not None
        counts["partial"] += partial
    (work / "labels.jsonl").write_text("\n".join(lines) + "\n")
    return counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=80, help="frames to score (besides the masked)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sidecars", action="store_true", help="write each frame's camera pose")
    ap.add_argument("--size", default="640x480", help="image size WxH")
    ap.add_argument("--jpeg", action="store_true", help="frames as JPEG of quality 75")
    ap.add_argument("--keep", type=Path, help="work in this folder and keep it")
    ap.add_argument("--auto-gain", action="store_true", help="detector new --auto-gain")
    ap.add_argument("--look", choices=LOOKS, help="the frames as another camera sees them")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        work = a.keep or Path(tmp)
        w, h = (int(v) for v in a.size.split("x"))
        counts = prepare(work, a.frames, a.seed, a.sidecars, (w, h), a.jpeg, a.look)
        print(
            f"{counts['frames']} frames to score: {counts['balls']} with the ball in view "
            f"({counts['partial']} cut by the border); {MASKED} more masked",
            flush=True,
        )
        det = build_detector(work, a.auto_gain)
        score(work, det, "--full-only")
        score(work, det)


if __name__ == "__main__":
    main()
