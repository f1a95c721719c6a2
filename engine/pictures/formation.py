"""A formation at a glance: role targets for a grid of ball positions and 1 to 5 players, our
kickoff and the desperation rule, with the field areas' boundaries."""

from __future__ import annotations

from PIL import Image, ImageDraw, ImageFont

from ..config import TeamConfig
from ..strategy.decide import Strategy
from ..strategy.world import GameInfo, RobotState, WorldSnapshot
from .field import BALL, CHASER, KEEPER, ROLE_COLOURS, FieldCanvas

BALL_GRID = ((-3.6, 1.2), (-2.2, -0.8), (-0.6, 1.5), (0.9, -1.0), (2.6, 0.6), (3.9, -1.6))
# extra rows: (title, ball, game)
SITUATIONS = (
    ("our kickoff (set)", (0.0, 0.0), GameInfo(state="set", kickoff="own")),
    ("behind, 20 s left", (0.9, -1.0), GameInfo(half=2, seconds_remaining=20.0, score=(0, 1))),
)
AREA_LINE = (255, 255, 255)


def settle(
    strategy: Strategy,
    ball: tuple[float, float],
    players: int,
    rounds: int = 4,
    game: GameInfo | None = None,
):
    """Players 1..n walk to their targets for a few decisions; returns the last decision."""
    f = strategy.field
    poses = {
        n: (-f.length / 2 + 0.3 + (n - 1) * 1.6, (-1) ** n * 0.8, 0.0)
        for n in range(1, players + 1)
    }
    decision = None
    for _ in range(rounds):
        world = WorldSnapshot(
            robots=[RobotState(number=n, pose=p, ball=ball) for n, p in poses.items()],
            ball=ball,
            game=game or GameInfo(),
        )
        decision = strategy.decide(world, decision)
        poses = {r.number: r.target for r in decision.robots}
    return decision


def _legend(d, font, colour: dict, y: int, x: int) -> None:
    for name, fill in colour.items():
        if name == "chaser":
            d.ellipse([x, y, x + 11, y + 11], outline=fill, width=3)
        else:
            d.ellipse([x, y, x + 11, y + 11], fill=fill, outline=(0, 0, 0))
        d.text((x + 15, y), name, fill=(0, 0, 0), font=font)
        x += 15 + int(d.textlength(name, font=font)) + 14
    d.ellipse([x + 2, y + 2, x + 9, y + 9], fill=BALL, outline=(0, 0, 0), width=2)
    d.text((x + 15, y), "ball", fill=(0, 0, 0), font=font)
    x += 15 + int(d.textlength("ball", font=font)) + 14
    d.line([x, y + 6, x + 16, y + 6], fill=(90, 90, 90), width=1)
    d.text((x + 20, y), "field area boundary (ball x)", fill=(0, 0, 0), font=font)


def _areas(d, canvas: FieldCanvas, strategy: Strategy, font) -> None:
    """Dashed lines where the ball's area changes (the areas' ball_x bounds)."""
    f = canvas.field
    xs = sorted(
        {
            v
            for a in strategy.formation.areas
            for v in (a.ball_x.min, a.ball_x.max)
            if v is not None and abs(v) < f.length / 2
        }
    )
    for x in xs:
        (px, top), (_, bottom) = canvas.px(x, f.width / 2), canvas.px(x, -f.width / 2)
        for y0 in range(int(top), int(bottom), 6):
            d.line([px, y0, px, min(y0 + 3, bottom)], fill=AREA_LINE, width=1)


def _panel(d, font, canvas: FieldCanvas, strategy: Strategy, dec, ball, colour) -> None:
    canvas.draw(d)
    _areas(d, canvas, strategy, font)
    for r in dec.robots:
        cx, cy = canvas.px(r.target[0], r.target[1])
        text = str(r.number)
        if r.role == "chaser":  # a ring around the ball it stands at, its number beside it
            d.ellipse([cx - 8, cy - 8, cx + 8, cy + 8], outline=CHASER, width=3)
            d.text((cx + 9, cy - 14), text, fill=(255, 255, 255), font=font)
            continue
        d.ellipse(
            [cx - 7, cy - 7, cx + 7, cy + 7], fill=colour.get(r.role, (0, 0, 0)), outline=(0, 0, 0)
        )
        d.text(
            (cx - d.textlength(text, font=font) / 2, cy - 6),
            text,
            fill=(0, 0, 0) if r.role == "keeper" else (255, 255, 255),
            font=font,
        )
    cx, cy = canvas.px(*ball)
    d.ellipse([cx - 4, cy - 4, cx + 4, cy + 4], fill=BALL, outline=(0, 0, 0), width=2)


def formation_sheet(config: TeamConfig, formation: str, scale: float = 22.0) -> Image.Image:
    """Rows: ball positions, then our kickoff and the desperation rule; columns: 1 to 5
    players. Each panel shows the ball and every robot's target, numbered and coloured by role,
    over the field areas' boundaries."""
    strategy = Strategy(config, formation)
    roles = list(strategy.formation.roles)
    colour = {"chaser": CHASER, "keeper": KEEPER}
    colour.update({r: ROLE_COLOURS[i % len(ROLE_COLOURS)] for i, r in enumerate(roles)})
    probe = FieldCanvas(config.field, scale)
    pw, ph = probe.size
    pad, head, label = 6, 46, 16
    rows = [(None, b, None) for b in BALL_GRID] + list(SITUATIONS)
    img = Image.new(
        "RGB", (pad + 5 * (pw + pad), head + len(rows) * (ph + label + pad)), (250, 250, 250)
    )
    d = ImageDraw.Draw(img)
    font = ImageFont.load_default()
    d.text(
        (pad, 4),
        f"formation {formation}: every robot's target (numbered) by ball position "
        f"(rows) and number of players (columns); we attack to the right",
        fill=(0, 0, 0),
        font=font,
    )
    _legend(d, font, colour, 22, pad)
    for row, (title, ball, game) in enumerate(rows):
        for col in range(5):
            left, top = pad + col * (pw + pad), head + row * (ph + label + pad)
            canvas = FieldCanvas(config.field, scale, left, top + label)
            dec = settle(strategy, ball, col + 1, game=game)
            what = title or f"ball ({ball[0]:.1f}, {ball[1]:.1f})"
            extra = "".join(f" [{x}]" for x in [dec.set_play, *dec.rules] if x)
            d.text(
                (left, top + 2), f"{col + 1}p, {what}, {dec.area}{extra}", fill=(0, 0, 0), font=font
            )
            _panel(d, font, canvas, strategy, dec, ball, colour)
    return img
