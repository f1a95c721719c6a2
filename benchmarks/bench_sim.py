"""Simulator speed (issues 7 and 19): one full 2 x 10 minute 5-a-side game, headless, one core,
in CPU time beside its limit measured in the same run - raw pymunk with the same bodies, the same
100 Hz physics and a trivial 10 Hz control (`raw_pymunk`) - and N games with --jobs."""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, machine  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.sim.batch import play_batch  # noqa: E402
from engine.sim.game import Game  # noqa: E402
from engine.sim.physics import Physics  # noqa: E402

GAME_S = 1200.0


def raw_pymunk(cfg, seed: int = 0) -> float:
    """CPU seconds of a game's physics alone (the floor under any game loop): the game's bodies
    at its physics rate and a trivial control at its control rate - each robot walks to a random
    spot of the field (a new one every 5 s), the ball rolls and is kicked 1.5 m in a random
    direction every 3 s."""
    g = cfg.sim.game
    rng = np.random.default_rng(seed)
    phys = Physics(cfg.field, cfg.sim, g.players)
    hl, hw = cfg.field.length / 2, cfg.field.width / 2
    keys = list(phys.robots)
    spots = rng.uniform((-hl, -hw), (hl, hw), (round(GAME_S / 5) + 1, len(keys), 2)).tolist()
    for key, (x, y) in zip(keys, spots[0]):
        phys.place_robot(key, x, y, 0.0)
    speed = cfg.sim.robot.forward_speed
    dt, every = 1.0 / g.physics_rate, round(g.physics_rate / g.control_rate)
    kick_every, spot_every = round(3 * g.physics_rate), round(5 * g.physics_rate)
    kicks = rng.uniform(-math.pi, math.pi, round(GAME_S / 3) + 1).tolist()
    v0 = phys.kick_speed(1.5, every * dt)
    t0 = time.process_time()
    for k in range(round(GAME_S * g.physics_rate)):
        if k % every == 0:
            phys.roll(every * dt)
            if k % kick_every == 0:
                a = kicks[k // kick_every]
                phys.ball.velocity = (v0 * math.cos(a), v0 * math.sin(a))
            poses = phys.poses()
            for key, (sx, sy) in zip(keys, spots[k // spot_every]):
                x, y, _ = poses[key]
                a, d = math.atan2(sy - y, sx - x), math.hypot(sx - x, sy - y)
                v = min(speed, d)
                phys.drive(key, v * math.cos(a), v * math.sin(a), a)
            phys.apply_drives()
        phys.step(dt)
    return time.process_time() - t0


def main() -> None:
    print(f"machine: {machine()}")
    home, away = load_tree(), load_tree(REPO / "baselines" / "simple")
    times, limits = [], []
    for seed in range(3):
        limits.append(raw_pymunk(home))
        t0 = time.process_time()
        Game(home, away, seed=seed, log=False).run()
        times.append(time.process_time() - t0)
    med, lim = statistics.median(times), statistics.median(limits)
    print(
        f"one 2 x 10 min game, shipped config vs baseline: {med:.2f} s CPU, median of 3 "
        f"({GAME_S / med:.0f} x real time; target >= 200 x)"
    )
    print(
        f"raw pymunk limit, same run: {lim:.2f} s CPU ({GAME_S / lim:.0f} x real time); "
        f"the game runs at {lim / med:.0%} of it (target >= 40%)"
    )
    for jobs in (1, 2):
        t0 = time.perf_counter()
        play_batch(home, away, 4, seed=1, jobs=jobs)
        dt = time.perf_counter() - t0
        print(f"4 full games, --jobs {jobs}: {dt:.1f} s ({4 * GAME_S / dt:.0f} x real time)")


if __name__ == "__main__":
    main()
