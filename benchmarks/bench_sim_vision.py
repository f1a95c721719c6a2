"""Issue 9 target: simulated seconds per wall second in vision mode, 5-a-side, 320x240 cameras at
5 Hz per robot: at least 2 x real time on one core, scaling with --jobs."""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, machine  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.sim.batch import play_batch  # noqa: E402
from engine.sim.game import Game  # noqa: E402

MINUTES = 0.5  # per half: 60 simulated seconds a game


def main() -> None:
    print(f"machine: {machine()}")
    home, away = load_tree(), load_tree(REPO / "baselines" / "simple")
    for venue in ("clean", "hall"):
        t0 = time.perf_counter()
        r = Game(home, away, seed=1, minutes=MINUTES, perception="vision", venue=venue).run()
        dt = time.perf_counter() - t0
        looks = r["home"]["vision"]["looks"] + r["away"]["vision"]["looks"]
        print(
            f"vision mode, venue {venue}, one game of {2 * MINUTES * 60:.0f} s: {dt:.1f} s wall "
            f"= {2 * MINUTES * 60 / dt:.2f} x real time ({looks} looks, "
            f"{dt / looks * 1e3:.1f} ms each; target >= 2 x)"
        )
    for jobs in (1, 2):
        t0 = time.perf_counter()
        play_batch(home, away, 2, seed=1, jobs=jobs, minutes=MINUTES, perception="vision")
        dt = time.perf_counter() - t0
        print(f"2 games, --jobs {jobs}: {dt:.1f} s ({2 * 2 * MINUTES * 60 / dt:.2f} x real time)")


if __name__ == "__main__":
    main()
