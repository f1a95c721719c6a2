"""Drawing the field from above. A `FieldCanvas` maps field metres to image pixels."""

from __future__ import annotations

from dataclasses import dataclass

from ..config.field import FieldConfig

GREEN, LINE, GOAL = (40, 120, 50), (235, 235, 235), (230, 200, 40)
ROLE_COLOURS = [
    (40, 90, 220),
    (0, 190, 200),
    (160, 60, 200),
    (250, 140, 0),
    (20, 30, 120),
    (120, 200, 60),
    (200, 100, 160),
    (120, 120, 120),
]
CHASER, KEEPER, BALL = (220, 30, 30), (250, 230, 60), (255, 120, 0)


@dataclass(frozen=True)
class FieldCanvas:
    """Pixel mapping for a field drawn with its top-left carpet corner at (left, top)."""

    field: FieldConfig
    scale: float  # pixels per metre
    left: int = 0
    top: int = 0

    @property
    def size(self) -> tuple[int, int]:
        f = self.field
        return (
            round((f.length + 2 * f.border_strip) * self.scale),
            round((f.width + 2 * f.border_strip) * self.scale),
        )

    def px(self, x: float, y: float) -> tuple[float, float]:
        """Field point (m) -> pixel; +x to the right, +y up."""
        f = self.field
        return (
            self.left + (x + f.length / 2 + f.border_strip) * self.scale,
            self.top + (f.width / 2 + f.border_strip - y) * self.scale,
        )

    def draw(self, d, carpet=GREEN, line=LINE, goals: bool = True) -> None:
        """Carpet, lines, penalty areas, centre circle, penalty crosses and (seen from above)
        the goals."""
        f, s = self.field, self.scale
        w, h = self.size
        d.rectangle([self.left, self.top, self.left + w, self.top + h], fill=carpet)
        hl, hw = f.length / 2, f.width / 2
        lw = max(1, round(f.line_width * s))
        d.rectangle([*self.px(-hl, hw), *self.px(hl, -hw)], outline=line, width=lw)
        d.line([self.px(0, hw), self.px(0, -hw)], fill=line, width=lw)
        r = f.center_circle_diameter / 2
        d.ellipse([*self.px(-r, r), *self.px(r, -r)], outline=line, width=lw)
        pw = f.penalty_area_width / 2
        for sign in (-1, 1):
            x0, x1 = sign * hl, sign * (hl - f.penalty_area_depth)
            d.rectangle(
                [*self.px(min(x0, x1), pw), *self.px(max(x0, x1), -pw)], outline=line, width=lw
            )
            cx = sign * (hl - f.penalty_cross_distance)
            c = f.penalty_cross_size / 2
            d.line([self.px(cx - c, 0), self.px(cx + c, 0)], fill=line, width=lw)
            d.line([self.px(cx, c), self.px(cx, -c)], fill=line, width=lw)
            if not goals:
                continue
            gw = f.goal_width / 2
            gx = sign * (hl + f.goal_depth)
            d.line(
                [
                    self.px(sign * hl, gw),
                    self.px(gx, gw),
                    self.px(gx, -gw),
                    self.px(sign * hl, -gw),
                ],
                fill=GOAL,
                width=max(2, lw),
            )

    def dot(self, d, x: float, y: float, radius_px: float, fill, outline=None) -> None:
        cx, cy = self.px(x, y)
        d.ellipse(
            [cx - radius_px, cy - radius_px, cx + radius_px, cy + radius_px],
            fill=fill,
            outline=outline,
        )
