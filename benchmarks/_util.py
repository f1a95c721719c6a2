"""Shared benchmark helpers: timing, and a description of the machine for docs/performance.md."""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (
        f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, "
        f"{platform.system()} {platform.release()}"
    )


def time_command(argv: list[str], repeat: int = 7) -> tuple[float, float]:
    """Median and best wall time (s) of a whole process, after one warm-up run."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="0")
    subprocess.run(argv, cwd=REPO, capture_output=True, env=env, check=False)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(argv, cwd=REPO, capture_output=True, env=env, check=False)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times)


def villa() -> list[str]:
    exe = Path(sys.executable).with_name("villa")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "villa_cli"]


def bare_detection(table, colour: int, yuv) -> None:
    """The least any ball detector does with a frame, the limit its speed is measured beside: a
    colour-table lookup and the connected components of one colour (OpenCV's fastest)."""
    import cv2
    import numpy as np

    mask = (table.classify(yuv) == colour).astype(np.uint8)
    cv2.connectedComponentsWithStats(mask, connectivity=8)
