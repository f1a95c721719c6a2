"""Why the shipped team and the baseline play even: the README's kick and chaser figures.

Plays GAMES games of 2 x MINUTES min (shipped config at home against baselines/simple, seeds
0..GAMES-1) and prints, per team and kick, how many kicks, the ball's progress towards the
kicker's attacking goal until the next touch (m), and the opponents within 1 m of the ball at
contact; per team, the duel at the ball (the chaser's seconds within 0.35 m of the ball per
kick, the share of them with an opponent within 0.6 m of the ball, and how often a second its
plan there turns it by more than 10 deg); per team, the seconds a game its chaser spends at the
ball with a shot planned and the shots it kicks; then the shipped team's chaser changes a minute
by cause.

    .venv/bin/python scripts/games_diagnostics.py [--games 6] [--minutes 5]
"""

from __future__ import annotations

import argparse
import collections
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from engine.config import load_tree  # noqa: E402
from engine.geometry import wrap  # noqa: E402
from engine.sim.game import Game  # noqa: E402

AT_BALL, CONTESTED, TURN = 0.35, 0.6, np.radians(10)  # m, m, rad


class Watched(Game):
    """A game that records each kick's contact and each chaser change of the home team."""

    def __init__(self, *a, **kw):
        self.duel: collections.Counter = collections.Counter()  # (team, measure) -> s or count
        self.plans: dict = {}  # (team, robot) -> the last robot heading planned at the ball
        self.kicks: list[tuple] = []
        self.changes: collections.Counter = collections.Counter()
        self.last_kick = -99.0
        super().__init__(*a, **kw)

    def event(self, kind: str, **data) -> None:
        if kind == "kick":
            bx, by = self.physics.ball_xy()
            near = sum(
                1
                for k, p in self.poses().items()
                if k[0] != data["team"] and np.hypot(p[0] - bx, p[1] - by) < 1.0
            )
            self.kicks.append(
                (self.t, data["team"], data["kick"], self.teams[data["team"]].side * bx, near)
            )
            if data["team"] == "home":
                self.last_kick = self.t
            self.duel[data["team"], "shots"] += bool(data.get("shot"))
        super().event(kind, **data)

    def _control(self, cdt: float, tick: int, look_every: int) -> None:
        self.at_ball(cdt)
        super()._control(cdt, tick, look_every)

    def at_ball(self, cdt: float) -> None:
        """One control tick of each team's chaser at the ball: time, contested time, re-aims."""
        poses, (bx, by) = self.poses(), self.physics.ball_xy()
        for name, team in self.teams.items():
            for r in team.robots.values():
                d = r.decision
                if d is None or d.role != "chaser" or r.out_until > self.t or r.kick is not None:
                    continue
                x, y, _ = poses[(name, r.number)]
                if np.hypot(bx - x, by - y) >= AT_BALL:
                    self.plans.pop((name, r.number), None)
                    continue
                self.duel[name, "s"] += cdt
                self.duel[name, "shot s"] += cdt * bool(d.kick is not None and d.kick.goal)
                self.duel[name, "contested s"] += cdt * any(
                    k[0] != name and np.hypot(p[0] - bx, p[1] - by) < CONTESTED
                    for k, p in poses.items()
                )
                last = self.plans.get((name, r.number))
                if last is not None:
                    self.duel[name, "turned"] += abs(wrap(d.target[2] - last)) > TURN
                self.plans[name, r.number] = d.target[2]

    def decide(self, team, state="playing", messages=True, look=True) -> None:
        prev = team.previous
        super().decide(team, state, messages, look)
        d = team.previous
        if team.name != "home" or state != "playing" or prev is None or d is None:
            return
        if d.chaser == prev.chaser or None in (prev.chaser, d.chaser):
            return
        robots = {r.number: r for r in (team.last_world.robots if team.last_world else [])}
        old = robots.get(prev.chaser)
        if old is None or old.fallen or old.ball is None or old.ball_age > 3:
            self.changes["the old chaser fell, left or lost the ball"] += 1
            return
        obstacle = old.obstacle_age is not None and old.obstacle_age <= 0.25
        after_kick = self.t - self.last_kick < 3.0
        cause = "within 3 s of a kick" if after_kick else "in open play"
        self.changes[cause + (", old chaser's obstacle penalty" if obstacle else "")] += 1


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--games", type=int, default=6)
    ap.add_argument("--minutes", type=float, default=5.0)
    a = ap.parse_args()
    us, them = load_tree(REPO), load_tree(REPO / "baselines" / "simple")
    gains: dict[tuple, list] = collections.defaultdict(list)
    changes: collections.Counter = collections.Counter()
    duel: collections.Counter = collections.Counter()
    for seed in range(a.games):
        g = Watched(us, them, seed=seed, minutes=a.minutes, log=False)
        g.run()
        changes.update(g.changes)
        duel.update(g.duel)
        duel.update((k[1], "kicks") for k in g.kicks)
        for k0, k1 in zip(g.kicks, g.kicks[1:]):
            if k1[0] - k0[0] > 30:
                continue  # a kickoff in between
            x1 = k1[3] if k1[1] == k0[1] else -k1[3]  # the next touch in the first kicker's frame
            gains[(k0[1], k0[2])].append((x1 - k0[3], k0[4]))
    minutes = a.games * 2 * a.minutes
    print(f"{a.games} games of 2 x {a.minutes:g} min, shipped (home) vs baselines/simple\n")
    print(f"{'team':<6}{'kick':<26}{'kicks':>7}{'progress m':>12}{'opponents <1 m':>16}")
    for (team, kick), v in sorted(gains.items()):
        arr = np.array(v)
        print(f"{team:<6}{kick:<26}{len(arr):>7}{arr[:, 0].mean():>12.2f}{arr[:, 1].mean():>16.2f}")
    print(f"\n{'team':<6}{'at the ball s / kick':>22}{'contested':>11}{'re-aims > 10 deg / s':>22}")
    for team in ("away", "home"):
        print(
            f"{team:<6}{duel[team, 's'] / max(1, duel[team, 'kicks']):>22.1f}"
            f"{duel[team, 'contested s'] / max(1e-9, duel[team, 's']):>11.0%}"
            f"{duel[team, 'turned'] / max(1e-9, duel[team, 's']):>22.1f}"
        )
    print(
        f"\n{'team':<6}{'s at the ball with a shot planned / game':>42}{'shots kicked / game':>21}"
    )
    for team in ("away", "home"):
        print(
            f"{team:<6}{duel[team, 'shot s'] / a.games:>42.1f}"
            f"{duel[team, 'shots'] / a.games:>21.2f}"
        )
    print(
        f"\nshipped team's chaser changes a minute ({sum(changes.values()) / minutes:.1f} in all):"
    )
    for cause, n in changes.most_common():
        print(f"  {n / minutes:5.1f}  {cause}")


if __name__ == "__main__":
    main()
