"""Frames with their candidates drawn: the pictures of `score-detections --annotate`."""

from __future__ import annotations

from .run import Selection


def annotate(frame_rgb, selections: list[Selection], label_all: bool = False):
    """The frame with every candidate boxed: selected green, accepted yellow, rejected red;
    selected and accepted ones (every one with `label_all`) labelled with the object's initial
    and its fitness (Gaussian) or the check it failed (sequential); a key below (a PIL image)."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    src = Image.fromarray(frame_rgb)
    img = Image.new("RGB", (src.width, src.height + 26), (255, 255, 255))
    img.paste(src, (0, 0))
    d = ImageDraw.Draw(img)
    for s in selections:
        for c in s.candidates:
            colour = (40, 220, 40) if c.selected else (240, 220, 0) if c.accepted else (230, 40, 40)
            x0, y0, x1, y1 = c.bbox
            d.rectangle([x0, y0, x1 - 1, y1 - 1], outline=colour, width=2 if c.selected else 1)
            if not (label_all or c.accepted or c.selected):
                continue
            tag = (
                f"{s.object[0]} {c.fitness:.2f}"
                if s.method == "gaussian"
                else f"{s.object[0]} {'ok' if c.accepted else c.failed}"
            )
            d.text((x0, max(0, y0 - 11)), tag, fill=colour, font=font)
    key = "green selected, yellow accepted, red rejected" + ("" if label_all else " (unlabelled)")
    d.text((2, src.height + 1), key, fill=(0, 0, 0), font=font)
    d.text(
        (2, src.height + 13),
        "b ball, r robot, p penalty cross: fitness, or the failed check",
        fill=(0, 0, 0),
        font=font,
    )
    return img
