"""The size experiment of Table 1 with soccer balls of several diameters: the decoy's mean
fitness depends on a size the paper does not give (README, "villa experiment table1").

    .venv/bin/python scripts/table1_decoy_size.py [--frames 100] [--seed 0]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from engine.config import load_tree  # noqa: E402
from engine.scene.table1 import SOCCER_RADIUS, calibrate_for_renders, run_experiment  # noqa: E402

DIAMETERS = (0.10, 0.12, 0.14, 0.16, 0.18, 2 * SOCCER_RADIUS)  # m; the last: villa's decoy


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    cfg = load_tree(REPO)
    det = calibrate_for_renders(cfg.detector, cfg.field, a.seed)
    print(f"size experiment, {a.frames} frames, seed {a.seed}; paper: soccer ball 0.39, sd 0.01")
    print(f"{'diameter m':>10}{'mean':>8}{'sd':>7}{'left selected':>15}")
    for d in DIAMETERS:
        row = run_experiment("size", det, cfg.field, a.frames, a.seed, soccer_radius=d / 2)
        _, _, mean, sd = row.stats
        print(f"{d:>10.2f}{mean:>8.2f}{sd:>7.2f}{row.left_selected:>15.2f}")


if __name__ == "__main__":
    main()
