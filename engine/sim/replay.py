"""Pictures of simulated games: GIFs from event logs, and a batch's ball heat map."""

from __future__ import annotations

import io
import json
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..config.field import FieldConfig
from ..files import read_text
from ..pictures.field import BALL, FieldCanvas

TEAM_COLOURS = {"home": (40, 90, 230), "away": (220, 40, 40)}


# what a replay reads of each kind of event
REQUIRED = {
    "state": ("t", "home", "away"),
    "goal": ("t", "score"),
    "look": ("t", "team", "robot", "camera", "head", "pose", "ball", "robots", "cands"),
}


def read_log(path: Path, notes: list[str] | None = None) -> list[dict]:
    """Events of a JSONL game log; raises ValueError naming the line of a bad one. A cut last
    line (a game stopped while it was written) is left out, with a note in `notes`."""
    events = []
    text = read_text(path, "a villa game log (JSON lines)")
    lines = [(i, ln) for i, ln in enumerate(text.splitlines(), start=1) if ln.strip()]
    for i, line in lines:
        try:
            e = json.loads(line)
        except json.JSONDecodeError as exc:
            if i == lines[-1][0] and len(lines) > 1 and not text.endswith("\n"):
                if notes is not None:
                    notes.append(f"{path}:{i}: the last line is cut off (left out)")
                break
            raise ValueError(f"{path}:{i}: not a JSON line ({exc.msg})") from None
        kind = e.get("type") if isinstance(e, dict) else None
        missing = [k for k in REQUIRED.get(kind, ()) if k not in e] if isinstance(kind, str) else []
        if not isinstance(kind, str) or missing:
            what = f"a '{kind}' event without '{missing[0]}'" if missing else "not an event"
            raise ValueError(f"{path}:{i}: {what}: not a villa game log (of this version?)")
        events.append(e)
    if not events or events[0].get("type") != "header":
        raise ValueError(f"{path}: not a villa game log (no header line)")
    return events


def game_gif(
    events: list[dict],
    field: FieldConfig,
    every: float = 2.0,
    scale: float = 24.0,
    frame_ms: int = 100,
    on_frame: Callable[[], None] | None = None,
) -> bytes:
    """An animated GIF of a logged game: a frame every `every` seconds of game time, `scale`
    pixels a metre, with a legend of the teams, the chaser ring, fallen robots and the ball."""
    from PIL import Image, ImageDraw, ImageFont

    canvas = FieldCanvas(field, scale, 0, 16)
    font = ImageFont.load_default()
    background = _gif_background(canvas, font)
    frames = []
    score = [0, 0]
    goals = iter([e for e in events if e["type"] == "goal"])
    next_goal = next(goals, None)
    last = -1e9
    for e in events:
        if e["type"] != "state" or e["t"] - last < every - 1e-6:
            continue
        last = e["t"]
        while next_goal is not None and next_goal["t"] <= e["t"]:
            score = next_goal["score"]
            next_goal = next(goals, None)
        img = background.copy()
        _draw_state(ImageDraw.Draw(img), canvas, field, scale, e, score, font)
        frames.append(img.convert("P", palette=Image.Palette.ADAPTIVE, colors=32))
        if on_frame is not None:
            on_frame()
    if not frames:
        raise ValueError("the log has no state events to draw")
    buf = io.BytesIO()
    frames[0].save(
        buf,
        format="GIF",
        save_all=True,
        append_images=frames[1:],
        duration=frame_ms,
        loop=0,
        optimize=False,
    )
    return buf.getvalue()


def _gif_background(canvas: FieldCanvas, font):
    """The field with the legend below it, as many legend items a row as fit."""
    from PIL import Image, ImageDraw

    w, h = canvas.size
    legend = [
        ("home", TEAM_COLOURS["home"], (0, 0, 0)),
        ("away", TEAM_COLOURS["away"], (0, 0, 0)),
        ("chaser", (250, 250, 250), (255, 255, 0)),
        ("fallen", (120, 120, 120), (0, 0, 0)),
        ("ball", BALL, (0, 0, 0)),
        ("line: heading", None, None),
    ]
    places, x, row = [], 4, 0
    for label, fill, _ in legend:
        width = 14 * (fill is not None) + int(font.getlength(label)) + 10
        if x + width > w and x > 4:
            x, row = 4, row + 1
        places.append((x, row))
        x += width
    background = Image.new("RGB", (w, h + 18 + 14 * (row + 1)), (250, 250, 250))
    bd = ImageDraw.Draw(background)
    canvas.draw(bd)
    for (label, fill, ring), (x, r) in zip(legend, places):
        y = h + 18 + 14 * r
        if fill is not None:
            bd.ellipse([x, y + 1, x + 9, y + 10], fill=fill, outline=ring, width=2)
            x += 13
        bd.text((x, y), label, fill=(0, 0, 0), font=font)
    return background


def _draw_state(d, canvas: FieldCanvas, field: FieldConfig, scale: float, e: dict, score, font):
    """One logged state: robots (fallen grey, the chaser ringed, a heading line), the ball, the
    score and the game clock."""
    for team in ("home", "away"):
        for x, y, th, role, fallen in e[team]:
            if role == "out":
                continue
            colour = TEAM_COLOURS[team] if not fallen else (120, 120, 120)
            canvas.dot(
                d,
                x,
                y,
                max(3, field.ball_diameter * scale * 2),
                colour,
                outline=(255, 255, 0) if role == "chaser" else (0, 0, 0),
            )
            cx, cy = canvas.px(x, y)
            d.line([cx, cy, cx + 7 * np.cos(th), cy - 7 * np.sin(th)], fill=(0, 0, 0))
    canvas.dot(d, e["ball"][0], e["ball"][1], 3, BALL, outline=(0, 0, 0))
    minute, sec = divmod(int(e["t"]), 60)
    d.text(
        (4, 2),
        f"home {score[0]} : {score[1]} away   {minute:02d}:{sec:02d}",
        fill=(0, 0, 0),
        font=font,
    )


def heat_map_png(heat: np.ndarray, field: FieldConfig, title: str, scale: float = 60.0) -> bytes:
    """Where the ball was, the tested team attacking to the right (PNG)."""
    from PIL import Image, ImageDraw, ImageFont

    canvas = FieldCanvas(field, scale, 0, 24)
    w, h = canvas.size
    img = Image.new("RGB", (w, h + 44), (250, 250, 250))
    d = ImageDraw.Draw(img)
    canvas.draw(d)
    font = ImageFont.load_default()
    if heat.max() > 0:
        nx, ny = heat.shape
        cw, ch = field.length / nx, field.width / ny
        top = max(float(np.percentile(heat[heat > 0], 98)), 1.0)  # the kickoff spot saturates
        overlay = Image.new("RGBA", img.size, (0, 0, 0, 0))
        od = ImageDraw.Draw(overlay)
        for i in range(nx):
            for k in range(ny):
                v = min(1.0, float(np.sqrt(heat[i, k] / top)))
                if v <= 0:
                    continue
                x0, y0 = canvas.px(-field.length / 2 + i * cw, -field.width / 2 + (k + 1) * ch)
                x1, y1 = canvas.px(-field.length / 2 + (i + 1) * cw, -field.width / 2 + k * ch)
                od.rectangle([x0, y0, x1, y1], fill=(255, int(220 * (1 - v)), 0, int(60 + 170 * v)))
        img = Image.alpha_composite(img.convert("RGBA"), overlay).convert("RGB")
        d = ImageDraw.Draw(img)
        _heat_scale(d, font, 10, h + 8, top / heat.sum(), (cw, ch))
    d.text((6, 5), title, fill=(0, 0, 0), font=font)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def _heat_scale(d, font, x0: int, y0: int, top_share: float, cell: tuple[float, float]) -> None:
    """The heat map's colour scale: the share of the time the ball spent in one cell."""
    bar = 200
    for k in range(bar):
        v = (k + 1) / bar
        d.line([x0 + k, y0, x0 + k, y0 + 10], fill=(255, int(220 * (1 - v)), 0))
    for v in (0.25, 0.5, 1.0):
        x = x0 + v * bar
        d.line([x, y0 + 10, x, y0 + 14], fill=(0, 0, 0))
        d.text((x - 14, y0 + 15), f"{v * v * top_share:.2%}", fill=(0, 0, 0), font=font)
    d.text(
        (x0 + bar + 30, y0),
        f"share of the time the ball spent in a {cell[0]:.1f} x {cell[1]:.1f} m cell "
        "(the top 2% of cells saturate)",
        fill=(0, 0, 0),
        font=font,
    )


def camera_frames(
    events: list[dict], config, team: str, number: int, every: int = 1, limit: int = 200
):
    """(time, PNG bytes) of one robot's logged camera looks, re-rendered from the logged poses,
    with the candidates it scored boxed: selected green, others labelled with their fitness."""
    from PIL import Image, ImageDraw, ImageFont

    from ..config.scene import VenueFile
    from ..scene.shapes import Shape, field_pose, robot_shapes
    from .vision import BALL_ID, ROBOT_ID0, VisionPerception

    header = events[0]
    if header.get("perception") != "vision":
        raise ValueError("the log was not recorded with --perception vision: it holds no looks")
    venue = config.venues.get(header.get("venue") or "", VenueFile())
    sim = config.sim
    det = config.detector if config.team.detector else None
    if det is None:
        raise ValueError("the config tree has no detector to re-render with")
    vp = VisionPerception(config.field, sim.vision, venue, {"home": det, "away": det})
    looks = [
        e for e in events if e["type"] == "look" and e["team"] == team and e["robot"] == number
    ][::every][:limit]
    if not looks:
        raise ValueError(f"no looks of {team}:{number} in the log")
    rng = np.random.default_rng(0)
    font = ImageFont.load_default()
    for e in looks:
        cam = vp._camera(e["camera"], e["head"][0], e["head"][1])
        pose = field_pose(*e["pose"]) @ cam.pose
        shapes: list[Shape] = list(vp.static_shapes)
        shapes.append(
            Shape(
                BALL_ID,
                "sphere",
                np.array([e["ball"][0], e["ball"][1], vp.radius]),
                (255, 110, 0),
                radius=vp.radius,
                material="ball",
            )
        )
        for i, (side, _n, x, y, th) in enumerate(e["robots"]):
            shapes += robot_shapes(ROBOT_ID0 + i, x, y, th, sim.vision.jerseys[side])
        rgb, _, _ = vp.renderer.draw(pose, shapes, rng)
        img = Image.fromarray(rgb)
        d = ImageDraw.Draw(img)
        for x0, y0, x1, y1, fit, sel in e["cands"]:
            colour = (40, 230, 40) if sel else (240, 220, 0) if fit > 0.3 else (230, 40, 40)
            d.rectangle([x0, y0, x1 - 1, y1 - 1], outline=colour, width=2 if sel else 1)
            d.text((x0, max(0, y0 - 11)), f"{fit:.2f}", fill=colour, font=font)
        tag = "found" if e["found"] else "FALSE BALL" if e["false"] else ""
        d.text(
            (3, 3),
            f"{team}:{number} t={e['t']:.1f}s {e['camera']} {tag}",
            fill=(255, 255, 255),
            font=font,
        )
        buf = io.BytesIO()
        img.save(buf, format="PNG")
        yield e["t"], buf.getvalue()
