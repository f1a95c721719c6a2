"""Vision mode, 5-a-side, 320x240 cameras at 5 Hz per robot: simulated seconds per CPU second of
one game on one core (issue 9: >= 2 x real time; issue 19: >= 4 x), and the wall time of a batch
with --jobs 1 and 2 (it should scale with the jobs). A 60 s game also pays for compiling each
detector's colour tables (about 0.7 s); `--minutes 2 --no-batch` shows a longer game's rate."""

from __future__ import annotations

import os

# one core: OpenBLAS would otherwise run the renderer's larger matmuls on a second thread (15%
# more CPU for a few % of wall time); set before numpy is first imported
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, bare_detection, machine  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.sim.batch import play_batch  # noqa: E402
from engine.sim.game import Game  # noqa: E402

LOOKS_PER_S = 50  # ten robots at 5 looks a second (sim/default.yaml vision.rate)


def bare_look(config, frames: int = 20, repeat: int = 10) -> float:
    """CPU seconds of the bare detection pass over one rendered 320x240 hall frame (the team's
    detector's ball colour), the median of `repeat` rounds over `frames` frames."""
    import numpy as np

    from engine.scene.io import load_scene
    from engine.scene.render import Renderer
    from engine.vision.colors import compile_colors
    from engine.vision.images import rgb_to_yuv

    scene = load_scene(REPO / "scenes" / "two_balls.yaml", config.field)
    renderer = Renderer(scene, config.field, (320, 240))
    rng = np.random.default_rng(0)
    yuvs = [rgb_to_yuv(renderer.render(rng).rgb) for _ in range(frames)]
    det = config.detectors[config.team.detector]
    table = compile_colors(det.colors)
    colour = table.id(det.ball.color)
    times = []
    for _ in range(repeat):
        t0 = time.process_time()
        for yuv in yuvs:
            bare_detection(table, colour, yuv)
        times.append((time.process_time() - t0) / frames)
    return sorted(times)[repeat // 2]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--minutes", type=float, default=0.5, help="per half (default: 60 s a game)")
    ap.add_argument("--no-batch", action="store_true", help="the single games only")
    a = ap.parse_args()
    minutes = a.minutes
    print(f"machine: {machine()}")
    home, away = load_tree(), load_tree(REPO / "baselines" / "simple")
    for venue in ("clean", "hall"):
        t0, c0 = time.perf_counter(), time.process_time()
        r = Game(home, away, seed=1, minutes=minutes, perception="vision", venue=venue).run()
        dt, cpu = time.perf_counter() - t0, time.process_time() - c0
        looks = r["home"]["vision"]["looks"] + r["away"]["vision"]["looks"]
        print(
            f"vision mode, venue {venue}, one game of {2 * minutes * 60:.0f} s: {cpu:.1f} s CPU "
            f"({dt:.1f} s wall) = {2 * minutes * 60 / cpu:.2f} x real time ({looks} looks, "
            f"{cpu / looks * 1e3:.1f} ms each; target >= 4 x)"
        )
        bare = bare_look(home)
        print(
            f"  beside the limit, same run: a bare colour-table + components pass over a "
            f"320x240 frame {bare * 1e3:.2f} ms, so {1 / (LOOKS_PER_S * bare):.0f} x real time "
            f"if a look cost only that; this game's look is {cpu / looks / bare:.1f} x the pass"
        )
    for jobs in () if a.no_batch else (1, 2):
        t0 = time.perf_counter()
        play_batch(home, away, 2, seed=1, jobs=jobs, minutes=minutes, perception="vision")
        dt = time.perf_counter() - t0
        print(
            f"2 games, --jobs {jobs}: {dt:.1f} s wall ({2 * 2 * minutes * 60 / dt:.2f} x real time)"
        )


if __name__ == "__main__":
    main()
