"""Pictures of simulated games: GIFs from event logs, and a batch's ball heat map."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from ..config.field import FieldConfig
from ..pictures.field import BALL, FieldCanvas

TEAM_COLOURS = {"home": (40, 90, 230), "away": (220, 40, 40)}


def read_log(path: Path) -> list[dict]:
    """Events of a JSONL game log; raises ValueError naming the line of a bad one."""
    events = []
    for i, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            events.append(json.loads(line))
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}:{i}: not a JSON line ({exc.msg})") from None
    if not events or events[0].get("type") != "header":
        raise ValueError(f"{path}: not a villa game log (no header line)")
    return events


def game_gif(
    events: list[dict],
    field: FieldConfig,
    every: float = 2.0,
    scale: float = 24.0,
    frame_ms: int = 100,
) -> bytes:
    """An animated GIF of a logged game: a frame every `every` seconds of game time."""
    from PIL import Image, ImageDraw, ImageFont

    canvas = FieldCanvas(field, scale, 0, 16)
    w, h = canvas.size
    font = ImageFont.load_default()
    background = Image.new("RGB", (w, h + 16), (250, 250, 250))
    canvas.draw(ImageDraw.Draw(background))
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
        d = ImageDraw.Draw(img)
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
        frames.append(img.convert("P", palette=Image.ADAPTIVE, colors=32))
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


def heat_map_png(heat: np.ndarray, field: FieldConfig, title: str, scale: float = 60.0) -> bytes:
    """Where the ball was, the tested team attacking to the right (PNG)."""
    from PIL import Image, ImageDraw, ImageFont

    canvas = FieldCanvas(field, scale, 0, 24)
    w, h = canvas.size
    img = Image.new("RGB", (w, h + 24), (250, 250, 250))
    d = ImageDraw.Draw(img)
    canvas.draw(d)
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
    d.text((6, 5), title, fill=(0, 0, 0), font=ImageFont.load_default())
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def camera_frames(
    events: list[dict], config, team: str, number: int, every: int = 1, limit: int = 200
):
    """(time, PNG bytes) of one robot's logged camera looks, re-rendered from the logged poses,
    with the candidates it scored boxed: selected green, others labelled with their fitness."""
    from PIL import Image, ImageDraw, ImageFont

    from ..config.scene import VenueFile
    from ..scene.render import Shape, field_pose, robot_shapes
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
