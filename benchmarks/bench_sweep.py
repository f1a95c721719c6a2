"""Issue 18 target: a sweep of 40 short games on a local 2-worker Dask cluster takes at most
1.2 x the time of `villa simulate formation --jobs 2` for the same games, start-up included
(wall time of each command, measured in the same run)."""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, machine  # noqa: E402

VILLA = str(Path(sys.executable).with_name("villa"))
SWEEP = """games: 40
minutes: 1
seed: 3
cells:
  - {name: shipped}
"""


def wall(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True, cwd=REPO)
    return time.perf_counter() - t0


def main() -> None:
    print(f"machine: {machine()}")
    with tempfile.TemporaryDirectory() as tmp:
        sweep = Path(tmp) / "sweep.yaml"
        sweep.write_text(SWEEP)
        batch, dask = [], []
        for k in range(2):  # alternate, so drift in the machine's load hits both alike
            batch.append(
                wall(
                    [
                        VILLA,
                        "simulate",
                        "formation",
                        "default",
                        "--games",
                        "40",
                        "--minutes",
                        "1",
                        "--seed",
                        "3",
                        "--jobs",
                        "2",
                    ]
                )
            )
            dask.append(
                wall(
                    [
                        VILLA,
                        "sweep",
                        str(sweep),
                        "--out",
                        str(Path(tmp) / f"s{k}.jsonl"),
                        "--workers",
                        "2",
                    ]
                )
            )
    b, d = min(batch), min(dask)
    print(
        f"40 games of 2 x 1 min: simulate formation --jobs 2 {b:.1f} s, sweep on a local "
        f"2-worker cluster {d:.1f} s (best of 2 each): {d / b:.2f} x (target <= 1.2 x)"
    )


if __name__ == "__main__":
    main()
