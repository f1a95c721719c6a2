"""The kick choice on what a game asks it (issue 19): every `choose_kick` call of a seeded
2 x 1 min game (shipped config against the baseline) captured, then timed on those inputs (CPU,
best of 7 rounds, per table: the shipped 9-kick table and the baseline's 1-kick one); and how
often a reused choice would do - consecutive calls of one table whose ball, kicker and opponents
all lie within a tolerance of the previous call's."""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, machine  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.sim.game import Game  # noqa: E402
from engine.strategy import kicking  # noqa: E402

DECIDE = sys.modules["engine.strategy.decide"]  # the package exports a function of that name


def capture(seed: int = 0, minutes: float = 1.0) -> list[tuple]:
    """The positional arguments of every kick choice of one game."""
    calls: list[tuple] = []
    real = DECIDE.choose_kick

    def spy(*args):
        calls.append(args)
        return real(*args)

    DECIDE.choose_kick = spy
    try:
        home, away = load_tree(REPO), load_tree(REPO / "baselines" / "simple")
        Game(home, away, seed=seed, minutes=minutes, log=False).run()
    finally:
        DECIDE.choose_kick = real
    return calls


def cost(calls: list[tuple], rounds: int = 7) -> float:
    """CPU seconds a call, best of `rounds`."""
    best = math.inf
    for _ in range(rounds):
        t0 = time.process_time()
        for args in calls:
            kicking.choose_kick(*args)
        best = min(best, time.process_time() - t0)
    return best / len(calls)


def near(a: tuple, b: tuple, tol: float, opponents: bool) -> bool:
    """Ball and kicker within tol m (the kicker's heading within 2 tol rad) and, with
    `opponents`, as many opponents as before, each within tol m of the previous call's (sorted
    by x)."""
    (ba, oa, ka), (bb, ob, kb) = (x[2:5] for x in (a, b))
    moved = math.dist(ba, bb), math.dist(ka[:2], kb[:2]), abs(ka[2] - kb[2]) / 2
    if max(moved) >= tol:
        return False
    if not opponents:
        return True
    if len(oa) != len(ob):
        return False
    sa, sb = oa[np.argsort(oa[:, 0])], ob[np.argsort(ob[:, 0])]
    return bool(np.all(np.hypot(*(sa - sb).T) < tol))


def main() -> None:
    print(f"machine: {machine()}")
    calls = capture()
    by_table: dict[int, list[tuple]] = {}
    for args in calls:
        by_table.setdefault(id(args[0]), []).append(args)
    for group in by_table.values():
        k = len(group[0][0].names)
        print(f"{k}-kick table: {len(group)} calls, {cost(group) * 1e6:.0f} us a call (CPU)")
    for tol in (0.02, 0.05, 0.1):
        pairs = [(a, b) for g in by_table.values() for a, b in zip(g, g[1:])]
        alone = sum(near(a, b, tol, False) for a, b in pairs) / len(pairs)
        full = sum(near(a, b, tol, True) for a, b in pairs) / len(pairs)
        print(
            f"within {tol:g} m of the previous call: ball and kicker {alone:.0%}, "
            f"with the opponents {full:.0%}"
        )


if __name__ == "__main__":
    main()
