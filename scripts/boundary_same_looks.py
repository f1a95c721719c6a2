"""The field boundary under a field pose, judged on the same looks: plays one vision game (the
arguments of `villa simulate game`, `--perception vision` added) and scores every ball look
twice - as the detector does (the boundary judges with and without the robot's field pose) and
with the boundary left out wherever the pose places the candidate (its first rule) - and prints,
for each, the looks with the ball in view, those it was found in and the false balls.

    .venv/bin/python scripts/boundary_same_looks.py --venue hall --minutes 0.5 --seed 1
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import engine.sim.vision as sim_vision  # noqa: E402
from engine.vision.detect import Candidate, select  # noqa: E402
from villa_cli.main import cli  # noqa: E402

WAYS = ("boundary always", "boundary without a pose only")
counts = {w: [0, 0, 0] for w in WAYS}  # looks with the ball in view, found, false balls
look: dict = {}


def pose_only(cands: list[Candidate]) -> list[Candidate]:
    """Fresh candidates whose boundary feature is left out where the pose places them."""
    out = []
    for c in cands:
        values = dict(c.measured.values)
        if values.get("field_distance") is not None:
            values["above_field_boundary"] = None
        out.append(Candidate(c.bbox, c.pixels, dataclasses.replace(c.measured, values=values)))
    return out


def both_selects(cands, od, method, previous=None, dt=None):
    best = select(cands, od, method, previous, dt)
    # the ball's selection comes right before the look is judged; a robot's comes after
    look["ways"] = (best, select(pose_only(cands), od, method, previous, dt))
    return best


def judged(mask, best, world_ball, ball):
    in_view, correct = judge(mask, best, world_ball, ball)
    for way, b in zip(WAYS, look["ways"]):
        at = None
        if b is not None and b.measured.position is not None:
            at = sim_vision.from_robot_frame(look["pose"], b.measured.position)
        ok = judge(mask, b, at, ball)[1]
        for i, hit in enumerate((in_view, in_view and ok, b is not None and not ok)):
            counts[way][i] += bool(hit)
    return in_view, correct


def looked(self, team, key, pose, *args, **kw):
    look["pose"] = pose
    return one_look(self, team, key, pose, *args, **kw)


judge, one_look = sim_vision._judged, sim_vision.VisionPerception.look
sim_vision.select, sim_vision._judged = both_selects, judged
sim_vision.VisionPerception.look = looked  # type: ignore[method-assign]

if __name__ == "__main__":
    try:
        cli(["simulate", "game", "--perception", "vision", *sys.argv[1:]], standalone_mode=False)
    finally:
        for way, (in_view, found, false) in counts.items():
            share = found / in_view if in_view else 0.0
            print(f"{way:30s} ball in view {in_view}, found {found} ({share:.3f}), false {false}")
