"""Issue 5: rendered 640x480 frames per second (and 320x240), one core; and the time of
`villa experiment table1` with its default 500 frames per experiment (target: under 2 minutes)."""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # one core (before numpy is imported)

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, machine, villa  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.scene.io import load_scene  # noqa: E402
from engine.scene.render import Renderer  # noqa: E402


def main() -> None:
    print(f"machine: {machine()}")
    field = load_tree().field
    scene = load_scene(REPO / "scenes" / "two_balls.yaml", field)
    for size in ((640, 480), (320, 240)):
        r = Renderer(scene, field, size)
        rng = np.random.default_rng(0)
        r.render(rng)
        t0 = time.perf_counter()
        n = 40
        for i in range(n):
            r.render(rng, i / 30)
        print(
            f"render {size[0]}x{size[1]} (two balls, a robot, a soccer ball, clutter): "
            f"{n / (time.perf_counter() - t0):.1f} frames/s"
        )
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run(
            villa() + ["experiment", "table1", "--out", tmp], check=True, capture_output=True
        )
        print(
            f"villa experiment table1 (4 x 500 frames at 320x240): "
            f"{time.perf_counter() - t0:.1f} s (target < 120 s)"
        )


if __name__ == "__main__":
    main()
