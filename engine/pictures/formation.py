"""A formation at a glance: role targets for a grid of ball positions and 1 to 5 players."""

from __future__ import annotations

from PIL import Image, ImageDraw, ImageFont

from ..config import TeamConfig
from ..strategy.decide import Strategy
from ..strategy.world import GameInfo, RobotState, WorldSnapshot
from .field import BALL, CHASER, KEEPER, ROLE_COLOURS, FieldCanvas

BALL_GRID = ((-3.6, 1.2), (-2.2, -0.8), (-0.6, 1.5), (0.9, -1.0), (2.6, 0.6), (3.9, -1.6))


def settle(strategy: Strategy, ball: tuple[float, float], players: int, rounds: int = 4):
    """Players 1..n walk to their targets for a few decisions; returns the last decision."""
    f = strategy.field
    poses = {n: (-f.length / 2 + 0.3 + (n - 1) * 1.6, (-1) ** n * 0.8, 0.0)
             for n in range(1, players + 1)}
    decision = None
    for _ in range(rounds):
        world = WorldSnapshot(
            robots=[RobotState(number=n, pose=p, ball=ball) for n, p in poses.items()],
            ball=ball, game=GameInfo())
        decision = strategy.decide(world, decision)
        poses = {r.number: r.target for r in decision.robots}
    return decision


def formation_sheet(config: TeamConfig, formation: str, scale: float = 22.0) -> Image.Image:
    """Rows: ball positions; columns: 1 to 5 players. Each panel shows the ball, the chaser, the
    keeper and each role's target, coloured by role."""
    strategy = Strategy(config, formation)
    roles = list(strategy.formation.roles)
    colour = {r: ROLE_COLOURS[i % len(ROLE_COLOURS)] for i, r in enumerate(roles)}
    colour.update(chaser=CHASER, keeper=KEEPER)
    probe = FieldCanvas(config.field, scale)
    pw, ph = probe.size
    pad, head, label = 6, 46, 16
    img = Image.new("RGB", (pad + 5 * (pw + pad), head + len(BALL_GRID) * (ph + label + pad)),
                    (250, 250, 250))
    d = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    d.text((pad, 4), f"formation {formation}: role targets by ball position (rows) and number of "
                     f"players (columns)", fill=(0, 0, 0), font=font)
    x = pad
    for name in ["chaser", "keeper"] + roles:
        d.rectangle([x, 22, x + 10, 32], fill=colour[name])
        d.text((x + 14, 21), name, fill=(0, 0, 0), font=font)
        x += 14 + int(d.textlength(name, font=font)) + 14
    for row, ball in enumerate(BALL_GRID):
        for col in range(5):
            left, top = pad + col * (pw + pad), head + row * (ph + label + pad)
            canvas = FieldCanvas(config.field, scale, left, top + label)
            canvas.draw(d)
            dec = settle(strategy, ball, col + 1)
            d.text((left, top + 2), f"{col + 1} player{'s' if col else ''}, ball ({ball[0]:.1f}, "
                                    f"{ball[1]:.1f}), area {dec.area}", fill=(0, 0, 0), font=font)
            for r in dec.robots:
                canvas.dot(d, r.target[0], r.target[1], 5, colour.get(r.role, (0, 0, 0)),
                           outline=(0, 0, 0))
            canvas.dot(d, ball[0], ball[1], 3, BALL, outline=(0, 0, 0))
    return img
