"""The games evidence table of the README: the shipped config against baselines/simple, with and
without wireless (both teams), with every kick blockable (the 2013 code), with passing off, with
the published kick search, without obstacle avoidance, with a drifting localisation error (both
teams), and the baseline against itself (how often goals fall without the 2013 strategy); means
with 95% confidence intervals on the same seeds.

    .venv/bin/python scripts/games_evidence.py [--games 24] [--minutes 5] [--seed 1] [--jobs 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from engine.config import load_tree  # noqa: E402
from engine.sim.batch import play_batch, summarize  # noqa: E402


def strategy(cfg, **update):
    ks = dict(cfg.kick_strategies)
    ks["default"] = ks["default"].model_copy(update=update)
    return dataclasses.replace(cfg, kick_strategies=ks)


def sim(cfg, part, **update):
    sims = dict(cfg.sims)
    s = sims[cfg.team.sim]
    sims[cfg.team.sim] = s.model_copy(update={part: getattr(s, part).model_copy(update=update)})
    return dataclasses.replace(cfg, sims=sims)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--games", type=int, default=24)
    ap.add_argument("--minutes", type=float, default=5.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    us, them = load_tree(REPO), load_tree(REPO / "baselines" / "simple")
    cells = [
        ("shipped", us),
        ("no wireless", sim(us, "wireless", enabled=False)),
        ("every kick blocked (block: all, the 2013 code)", strategy(us, block="all")),
        ("passing off (order: shot, kick)", strategy(us, order=["shot", "kick"])),
        (
            "published kick search (order: kick; search: kick)",
            strategy(us, order=["kick"], search="kick"),
        ),
        ("no obstacle avoidance", sim(us, "robot", avoid_distance=0.0)),
        ("drifting localisation error 0.3 m (both teams)", sim(us, "perception", pose_bias=0.3)),
        ("the baseline against itself", them),
    ]
    print(f"{a.games} games of 2 x {a.minutes:g} min against baselines/simple, seed {a.seed}\n")
    print(
        "| cell | W / D / L | goals for | goals against | goal difference | passes (completed) |"
        " role switches / min | falls |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, cfg in cells:
        records = play_batch(cfg, them, a.games, seed=a.seed, jobs=a.jobs, minutes=a.minutes)
        s = summarize(records)
        m = s["metrics"]
        gd, gd_ci = m["goal difference"]["mean"], m["goal difference"]["ci95"]

        def f(key: str, m: dict = m) -> str:
            return f"{m[key]['mean']:.2f} +- {m[key]['ci95']:.2f}"

        print(
            f"| {name} | {s['wins']} / {s['draws']} / {s['losses']} | {f('goals for')} | "
            f"{f('goals against')} | {gd:+.2f} +- {gd_ci:.2f} | {m['passes']['mean']:.1f} "
            f"({m['passes completed']['mean']:.1f}) | {m['role switches / min']['mean']:.1f} | "
            f"{m['falls']['mean']:.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
