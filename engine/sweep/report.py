"""Reports of sweeps and tunes: a sweep's summary (per cell the batch summary of `simulate
formation`, means with 95% confidence intervals and wins/draws/losses, and the paired difference
in goal difference to the reference cell over the same seeds), a picture of every cell's goal
difference, and a tune's convergence plot."""

from __future__ import annotations

import math

import numpy as np

from ..sim.batch import HEAT_BINS, GameRecord, mean_ci, summarize


def _record(r: dict) -> GameRecord:
    return GameRecord(r["index"], r["seed"], r["us_home"], r["us"], r["them"], np.zeros(HEAT_BINS))


def sweep_summary(cells: list[str], reference: str, records: list[dict]) -> list[dict]:
    """One row per cell, in cell order: name, games, summary, goal difference (mean, ci95) and
    the paired difference to the reference (None for the reference itself). Depends only on
    the records, never on their arrival order."""
    by_cell: dict[str, dict[int, GameRecord]] = {c: {} for c in cells}
    for r in records:
        by_cell[r["cell"]][r["index"]] = _record(r)
    ref = by_cell[reference]
    rows = []
    for c in cells:
        games = [by_cell[c][i] for i in sorted(by_cell[c])]
        summary = summarize(games)
        gd = summary["metrics"]["goal difference"]
        paired = None
        if c != reference:
            common = sorted(set(by_cell[c]) & set(ref))
            diffs = [by_cell[c][i].goal_difference - ref[i].goal_difference for i in common]
            paired = (*mean_ci(diffs), len(common))
        rows.append(
            {
                "cell": c,
                "games": len(games),
                "summary": summary,
                "goal_difference": (gd["mean"], gd["ci95"]),
                "vs_reference": paired,
            }
        )
    return rows


def sweep_png(rows: list[dict], title: str) -> bytes:
    """Each cell's mean goal difference a game with its 95% interval (a horizontal bar chart)."""
    import io

    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    label_w, plot_w, row_h, pad = 260, 420, 24, 30
    h = pad * 3 + row_h * len(rows)
    img = Image.new("RGB", (label_w + plot_w + 2 * pad, h), (255, 255, 255))
    d = ImageDraw.Draw(img)
    lo = min([0.0] + [r["goal_difference"][0] - r["goal_difference"][1] for r in rows])
    hi = max([0.0] + [r["goal_difference"][0] + r["goal_difference"][1] for r in rows])
    span = max(hi - lo, 0.5)
    lo, hi = lo - 0.1 * span, hi + 0.1 * span
    x0 = label_w + pad

    def sx(v: float) -> float:
        return x0 + (v - lo) / (hi - lo) * plot_w

    d.text((pad, 8), title, fill=(0, 0, 0), font=font)
    top, bottom = 2 * pad, 2 * pad + row_h * len(rows)
    d.line([sx(0), top - 4, sx(0), bottom], fill=(120, 120, 120))
    for k, r in enumerate(rows):
        m, ci = r["goal_difference"]
        y = top + k * row_h + row_h / 2
        d.text((pad, y - 6), f"{r['cell'][:40]} ({r['games']})", fill=(0, 0, 0), font=font)
        colour = (30, 120, 30) if m - ci > 0 else (200, 40, 40) if m + ci < 0 else (60, 60, 60)
        d.line([sx(m - ci), y, sx(m + ci), y], fill=colour, width=2)
        for e in (m - ci, m + ci):
            d.line([sx(e), y - 5, sx(e), y + 5], fill=colour, width=1)
        d.ellipse([sx(m) - 4, y - 4, sx(m) + 4, y + 4], fill=colour)
    step = next(s for s in (0.25, 0.5, 1.0, 2.0, 5.0, 10.0) if (hi - lo) / s <= 6)
    for v in np.arange(np.ceil(lo / step) * step, hi, step):
        d.line([sx(v), bottom, sx(v), bottom + 4], fill=(0, 0, 0))
        d.text((sx(v) - 12, bottom + 6), f"{v:+.1f}", fill=(0, 0, 0), font=font)
    d.text(
        (x0, bottom + 18),
        "goal difference a game, mean and 95% interval (green: above 0, red: below)",
        fill=(0, 0, 0),
        font=font,
    )
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def convergence_png(result, metric: str, maximize: bool, title: str) -> bytes:
    """Every candidate's objective by generation (grey), each generation's best (blue) and the
    best so far (green)."""
    import io

    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    w, h, pad = 560, 300, 50
    img = Image.new("RGB", (w + 2 * pad, h + 2 * pad), (255, 255, 255))
    d = ImageDraw.Draw(img)
    objs = [o for gen in result.generations for o in gen.objectives if not math.isnan(o)] or [0.0]
    lo, hi = min(objs), max(objs)
    lo, hi = (lo - 0.5, hi + 0.5) if hi - lo < 1e-9 else (lo, hi)
    n = max(1, len(result.generations) - 1)

    def pt(g: float, o: float) -> tuple[float, float]:
        return pad + g / n * w, pad + h - (o - lo) / (hi - lo) * h

    d.rectangle([pad, pad, pad + w, pad + h], outline=(0, 0, 0))
    pick = max if maximize else min
    best_gen, so_far, best = [], [], None
    for gen in result.generations:
        valid = [o for o in gen.objectives if not math.isnan(o)]
        for o in valid:
            x, y = pt(gen.index, o)
            d.ellipse([x - 2, y - 2, x + 2, y + 2], fill=(160, 160, 160))
        if valid:
            best_gen.append(pt(gen.index, pick(valid)))
            best = pick(valid) if best is None else pick(best, pick(valid))
            so_far.append(pt(gen.index, best))
    for line, colour in ((best_gen, (40, 90, 230)), (so_far, (30, 150, 30))):
        if len(line) > 1:
            d.line(line, fill=colour, width=2)
        for x, y in line:
            d.ellipse([x - 3, y - 3, x + 3, y + 3], outline=colour)
    d.text((pad, 10), title, fill=(0, 0, 0), font=font)
    d.text(
        (pad, 24),
        f"{metric} a game: candidates (grey), each generation's best (blue), best so far (green)",
        fill=(0, 0, 0),
        font=font,
    )
    for v in (lo, (lo + hi) / 2, hi):
        d.text((4, pt(0, v)[1] - 6), f"{v:+.2f}", fill=(0, 0, 0), font=font)
    d.text((pad + w / 2 - 30, pad + h + 8), "generation", fill=(0, 0, 0), font=font)
    for g in range(len(result.generations)):
        d.text((pt(g, lo)[0] - 3, pad + h + 22), str(g), fill=(0, 0, 0), font=font)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()
