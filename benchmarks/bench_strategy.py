"""Issue 6 target: full team decisions per second for five robots (>= 5,000/s), one core.
Each decision is on a different random world: five own robots, five opponents, ball anywhere."""

from __future__ import annotations

import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import machine  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.strategy import GameInfo, RobotState, Strategy, WorldSnapshot  # noqa: E402


def worlds(n: int, seed: int = 0, at_ball: bool = False) -> list[WorldSnapshot]:
    """Random worlds; with `at_ball`, robot 5 stands 0.3 m from the ball, so the chaser plans
    its kick in every decision (the expensive case)."""
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        ball = (rng.uniform(-4.4, 4.4), rng.uniform(-2.9, 2.9))
        robots = [
            RobotState(
                number=i,
                pose=(rng.uniform(-4.5, 4.5), rng.uniform(-3, 3), rng.uniform(-3.1, 3.1)),
                ball=ball,
                ball_age=rng.uniform(0, 2),
            )
            for i in range(1, 6)
        ]
        if at_ball:
            robots[4] = RobotState(number=5, pose=(ball[0] - 0.3, ball[1], 0.0), ball=ball)
        opponents = [(rng.uniform(-4.5, 4.5), rng.uniform(-3, 3)) for _ in range(5)]
        out.append(
            WorldSnapshot(
                robots=robots,
                opponents=opponents,
                ball=ball,
                game=GameInfo(seconds_remaining=rng.uniform(0, 600)),
            )
        )
    return out


def main() -> None:
    print(f"machine: {machine()}")
    strategy = Strategy(load_tree())
    for label, at_ball in (("random worlds", False), ("chaser at the ball (kick planned)", True)):
        ws = worlds(1000, at_ball=at_ball)
        rates = []
        for _ in range(5):
            previous = None
            t0 = time.perf_counter()
            for i, w in enumerate(ws * 3):
                previous = strategy.decide(w, previous, seed=i)
            rates.append(3 * len(ws) / (time.perf_counter() - t0))
        rates.sort()
        print(
            f"team decisions, 5 robots, 5 opponents, {label}: {rates[2]:,.0f}/s median, "
            f"{rates[-1]:,.0f}/s best (target >= 5,000/s)"
        )


if __name__ == "__main__":
    main()
