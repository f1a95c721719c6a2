"""Issue 12 target on rendered frames: balls from 0.3 m to 6 m, in the middle of the image and cut
by its border, and in the shadow of something beside the field (half the light), under lighting
gains 0.6-1.4, every ball with its contact shadow on the carpet, with orange and maroon clutter off
the field: recall >= 0.95 wherever the ball spans >= 6 px, precision >= 0.99, for the shipped
detector.

    .venv/bin/python benchmarks/bench_ball_scenes.py [--frames 3] [--size 320x240]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import machine

from engine.config import load_tree
from engine.config.scene import (
    BallObject,
    BoxObject,
    SceneCamera,
    SceneConfig,
    Shadow,
    Variation,
)
from engine.geometry import box_matches
from engine.scene.render import Renderer
from engine.vision.detect import measure_frame, select
from engine.vision.images import Frame, rgb_to_yuv

DISTANCES = (0.3, 0.5, 0.8, 1.2, 2.0, 3.0, 4.0, 5.0, 6.0)
GAINS = (0.6, 0.8, 1.0, 1.2, 1.4)
PLACES = ("middle", "border", "shadow")
CONTACT_SHADOW = 0.4  # assumed: a hall lit from above (see Variation.contact_shadow)
CLUTTER = [
    BoxObject(
        name="orange shirt", position=(6.2, 1.4), size=(0.3, 0.4, 0.6), colour=(255, 110, 20)
    ),
    BoxObject(name="maroon pot", position=(6.0, -1.6), size=(0.4, 0.4, 0.5), colour=(110, 20, 40)),
]


def scene(distance: float, place: str, gain: float) -> SceneConfig:
    """The robot at (-4, 0) facing +x; near balls through the bottom camera, far ones the top."""
    near = distance < 1.0
    cam = SceneCamera(
        robot_pose=(-4.0, 0.0, 0.0),
        camera="bottom" if near else "top",
        joints={"HeadPitch": 0.2 if near else (0.35 if distance < 2.5 else 0.05)},
        size=(320, 240),
    )
    # at the border: the ball's centre on the image's left edge (half the horizontal fov)
    y = distance * math.tan(cam.fov[0] / 2) if place == "border" else 0.1
    x = -4.0 + distance
    # in shadow: a disc of half the light around the ball, wider than the image shows of it
    shade = [Shadow(position=(x, y), radius=0.3 + 0.15 * distance, strength=0.5)]
    return SceneConfig(
        description=f"ball at {distance} m, {place}, gain {gain}",
        camera=cam,
        objects=[BallObject(name="ball", position=(x, y), label=True), *CLUTTER],
        variation=Variation(gain=gain, contact_shadow=CONTACT_SHADOW),
        shadows=shade if place == "shadow" else [],
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=3)
    a = ap.parse_args()
    config = load_tree()
    det = config.detector
    od = det.ball.model_copy(
        update={"features": [f for f in det.ball.features if f.name != "velocity"]}
    )
    print(f"machine: {machine()}")
    t0 = time.process_time()
    rows = {}
    for gain in GAINS:
        for place in PLACES:
            for d in DISTANCES:
                renderer = Renderer(scene(d, place, gain), config.field)
                rng = np.random.default_rng([int(d * 100), int(gain * 10), place == "border"])
                for i in range(a.frames):
                    f = renderer.render(rng)
                    truth = next(o["bbox"] for o in f.objects if o["name"] == "ball")
                    vf = Frame(
                        f"f{i}",
                        rgb_to_yuv(f.rgb),
                        renderer.k,
                        f.camera,
                        "sidecar",
                        robot_pose=(-4.0, 0.0, 0.0),
                    )
                    cands = measure_frame(vf, det, config.field, ("ball",)).candidates["ball"]
                    best = select(cands, od, "gaussian")
                    span = 0 if truth is None else max(truth[2] - truth[0], truth[3] - truth[1])
                    hit = best is not None and truth is not None and box_matches(best.bbox, truth)
                    r = rows.setdefault((gain, place, d), [0, 0, 0, 0, span])
                    r[0] += span >= 6
                    r[1] += hit and span >= 6
                    r[2] += best is not None
                    r[3] += best is not None and not hit
    cpu = time.process_time() - t0
    n = sum(r[0] for r in rows.values())
    tp = sum(r[1] for r in rows.values())
    sel = sum(r[2] for r in rows.values())
    fp = sum(r[3] for r in rows.values())
    print(f"{len(rows)} cases x {a.frames} frames at 320x240, {cpu:.1f} s CPU")
    print(f"recall where the ball spans >= 6 px: {tp}/{n} = {tp / max(n, 1):.3f} (target >= 0.95)")
    print(f"precision: {sel - fp}/{sel} = {(sel - fp) / max(sel, 1):.3f} (target >= 0.99)")
    missed = [(k, r) for k, r in rows.items() if r[0] and r[1] < r[0]]
    for (gain, place, d), r in missed:
        print(f"  missed: gain {gain}, {place}, {d} m (ball {r[4]} px): {r[0] - r[1]} of {r[0]}")
    wrong = [(k, r) for k, r in rows.items() if r[3]]
    for (gain, place, d), r in wrong:
        print(f"  false: gain {gain}, {place}, {d} m: {r[3]} of {r[2]} selections")


if __name__ == "__main__":
    main()
