"""Issue 7 target: one full 2 x 10 minute 5-a-side game, headless, one core, >= 200 x real time
(under 6 s); N games scale with --jobs."""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, machine  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.sim.batch import play_batch  # noqa: E402
from engine.sim.game import Game  # noqa: E402


def main() -> None:
    print(f"machine: {machine()}")
    home, away = load_tree(), load_tree(REPO / "baselines" / "simple")
    times = []
    for seed in range(3):
        t0 = time.process_time()
        Game(home, away, seed=seed).run()
        times.append(time.process_time() - t0)
    med = statistics.median(times)
    print(
        f"one 2 x 10 min game, shipped config vs baseline: {med:.2f} s CPU, median of 3 "
        f"({1200 / med:.0f} x real time; target >= 200 x, under 6 s)"
    )
    for jobs in (1, 2):
        t0 = time.perf_counter()
        play_batch(home, away, 4, seed=1, jobs=jobs)
        dt = time.perf_counter() - t0
        print(f"4 full games, --jobs {jobs}: {dt:.1f} s ({4 * 1200 / dt:.0f} x real time)")


if __name__ == "__main__":
    main()
