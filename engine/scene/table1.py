"""The paper's Table 1 (Section VI): the Gaussian method against sequential checks on two balls
side by side, end to end - scene, camera image, colour classes, blobs, features, fitness.

Experiments: baseline (two equal balls), velocity (the same, with the velocity feature on, the
detector having settled on the left ball), height (the right ball on a box), size (the right ball
a larger soccer ball with black patches). Velocity is off except in the velocity experiment, as in
the paper. P_G = Phi((mu_L - mu_R) / sqrt(sd_L^2 + sd_R^2)); P_S is the share of frames in which
the sequential checker selects the left ball."""

from __future__ import annotations

import io
import math
from dataclasses import dataclass

import numpy as np

from ..config.detectors import DetectorConfig
from ..config.field import FieldConfig
from ..config.scene import BallObject, BoxObject, SceneCamera, SceneConfig, SoccerBallObject
from ..geometry import MATCH_IOU, iou
from ..kinematics import Intrinsics
from ..vision.detect import Candidate, SelectionHistory, measure_frame, select, unscored
from ..vision.features import Measured
from ..vision.images import Frame as VisionFrame
from ..vision.images import rgb_to_yuv
from .render import Renderer

EXPERIMENTS = ("baseline", "velocity", "height", "size")
# the paper's Table 1: (mu_L, sd_L, mu_R, sd_R, P_G, P_S)
PAPER = {
    "baseline": (0.92, 0.04, 0.89, 0.02, 0.7291, 0.68),
    "velocity": (0.88, 0.12, 0.15, 0.20, 0.9992, 0.00),
    "height": (0.90, 0.02, 0.78, 0.04, 0.9965, 0.87),
    "size": (0.89, 0.04, 0.39, 0.01, 0.9999, 1.00),
}
ROBOT = (1.0, 0.0, 0.0)
DISTANCE, SPREAD = 1.2, 0.15  # balls 1.2 m ahead, 0.15 m either side of the centre line


SOCCER_RADIUS = 0.11  # m: a size-5 soccer ball (the paper does not give its decoy's size)


def scene_for(experiment: str, soccer_radius: float = SOCCER_RADIUS) -> SceneConfig:
    """The experiment's scene; `soccer_radius` (m) sizes the size experiment's decoy."""
    x = ROBOT[0] + DISTANCE
    left = BallObject(name="left", position=(x, SPREAD), label=True)
    right: list = [BallObject(name="right", position=(x, -SPREAD))]
    if experiment == "height":
        lift = 0.05  # a small object under the ball
        right = [
            BoxObject(
                name="box", position=(x, -SPREAD), size=(0.06, 0.06, lift), colour=(90, 90, 95)
            ),
            BallObject(name="right", position=(x, -SPREAD), lift=lift),
        ]
    elif experiment == "size":
        right = [
            SoccerBallObject(
                name="right",
                position=(x, -SPREAD - 0.05),
                radius=soccer_radius,
                colour=(255, 110, 0),
            )
        ]
    return SceneConfig(
        description=f"Table 1 {experiment}",
        camera=SceneCamera(robot_pose=ROBOT, joints={"HeadPitch": 0.35}, size=(320, 240)),
        objects=[left, *right],
    )


@dataclass
class Row:
    experiment: str
    left: list[float]
    right: list[float]
    left_selected: float
    p_s: float

    @property
    def stats(self) -> tuple[float, float, float, float]:
        a, b = np.asarray(self.left), np.asarray(self.right)
        return float(a.mean()), float(a.std()), float(b.mean()), float(b.std())

    @property
    def p_g(self) -> float:
        ml, sl, mr, sr = self.stats
        spread = math.sqrt(sl * sl + sr * sr)
        if spread == 0:
            return 1.0 if ml > mr else 0.0 if ml < mr else 0.5
        return 0.5 * (1.0 + math.erf((ml - mr) / spread / math.sqrt(2.0)))


def _match(cands: list[Candidate], box) -> Candidate | None:
    if box is None:
        return None
    best = max(cands, key=lambda c: iou(c.bbox, box), default=None)
    return best if best is not None and iou(best.bbox, box) >= MATCH_IOU else None


def calibrate_for_renders(
    detector: DetectorConfig, field: FieldConfig, seed: int, frames: int = 6
) -> DetectorConfig:
    """The detector with its orange, green and white classes fitted to rendered frames of the
    baseline scene, as a team calibrates in a new hall (`villa calibrate-colors`): the masks come
    from the renderer's ground truth. Feature statistics are untouched."""
    from pydantic import TypeAdapter

    from ..config.detectors import ColorClass
    from ..vision.calibrate import fit_colors
    from .shapes import MATERIALS

    renderer = Renderer(scene_for("baseline"), field)
    rng = np.random.default_rng([seed, 999])
    pairs = []
    for _ in range(frames):
        f = renderer.render(rng)
        mask = np.zeros(f.ids.shape, np.uint8)
        mask[f.material == MATERIALS["ball"]] = 1
        mask[f.material == MATERIALS["carpet"]] = 2
        mask[f.material == MATERIALS["line"]] = 3
        pairs.append((rgb_to_yuv(f.rgb), mask))
    # exact masks: a rendered pixel shows one material, none blends at an edge
    fitted, _ = fit_colors(pairs, ["orange", "green", "white"], edge=0)
    colors = dict(detector.colors)
    adapter = TypeAdapter(ColorClass)
    for name, c in fitted.items():
        colors[name] = adapter.validate_python(c)
    return detector.model_copy(update={"colors": colors})


def _with_velocity(detector: DetectorConfig, use: bool) -> DetectorConfig:
    """The detector with its ball velocity feature on only where the experiment tests it."""
    od = detector.ball
    assert od is not None  # Table 1 needs a ball detector (the command checks it)
    features = [
        f.model_copy(update={"enabled": f.enabled and (f.name != "velocity" or use)})
        for f in od.features
    ]
    return detector.model_copy(update={"ball": od.model_copy(update={"features": features})})


def run_experiment(
    experiment: str,
    detector: DetectorConfig,
    field: FieldConfig,
    frames: int,
    seed: int,
    size: tuple[int, int] | None = None,
    on_frame=None,
    soccer_radius: float = SOCCER_RADIUS,
) -> Row:
    """One experiment of Table 1: each frame's fitness of the left and right ball and how often
    the Gaussian and the sequential method selected the left one."""
    scene = scene_for(experiment, soccer_radius)
    use_velocity = experiment == "velocity"
    det = _with_velocity(detector, use_velocity)
    od = det.ball
    assert od is not None
    renderer = Renderer(scene, field, size)
    k: Intrinsics = renderer.k
    rng = np.random.default_rng(seed)
    left_fit, right_fit = [], []
    selected_left = sequential_left = 0
    # the detector has settled on the left ball (the paper: "after ranking detections based on
    # the first frame of data, the detector settles on the left ball")
    settled = Measured({}, None, (ROBOT[0] + DISTANCE - ROBOT[0], SPREAD))
    history = {m: SelectionHistory() for m in ("gaussian", "sequential")}
    for h in history.values():
        h.push(-od.velocity.min_dt, settled)
    dt = 1.0 / scene.camera.fps
    for i in range(frames):
        frame = renderer.render(rng, i * dt)
        boxes = {o["name"]: o["bbox"] for o in frame.objects}
        vf = VisionFrame(
            f"{experiment}_{i}",
            rgb_to_yuv(frame.rgb),
            k,
            frame.camera,
            "sidecar",
            robot_pose=ROBOT,
            frame=i,
            time=i * dt,
        )
        cands = measure_frame(vf, det, field, ("ball",)).candidates["ball"]
        for method in ("gaussian", "sequential"):
            mine = cands if method == "gaussian" else unscored(cands)
            ref, gap = history[method].reference(i * dt, od.velocity)
            best = select(mine, od, method, ref if use_velocity else None, gap)
            if best is not None and best.measured.position is not None:
                history[method].push(i * dt, best.measured)
            is_left = best is not None and best is _match(mine, boxes.get("left"))
            if method == "gaussian":
                lc, rc = _match(mine, boxes.get("left")), _match(mine, boxes.get("right"))
                left_fit.append(lc.fitness if lc else 0.0)
                right_fit.append(rc.fitness if rc else 0.0)
                selected_left += is_left
            else:
                sequential_left += is_left
        if on_frame:
            on_frame(1)
    return Row(experiment, left_fit, right_fit, selected_left / frames, sequential_left / frames)


def csv_text(rows: list[Row]) -> str:
    out = ["experiment,mu_left,sd_left,mu_right,sd_right,p_g,left_selected,p_s"]
    for r in rows:
        ml, sl, mr, sr = r.stats
        out.append(
            f"{r.experiment},{ml:.4f},{sl:.4f},{mr:.4f},{sr:.4f},{r.p_g:.4f},"
            f"{r.left_selected:.4f},{r.p_s:.4f}"
        )
    return "\n".join(out) + "\n"


def plot_png(rows: list[Row], threshold: float = 0.3) -> bytes:
    """Fitness histograms of the left (blue) and right (red) ball, one panel per experiment:
    x the fitness, y the share of frames, the detector's threshold dashed."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    pw, ph, pad, bins = 300, 180, 30, 40
    img = Image.new("RGB", (pad + len(rows) * (pw + pad), ph + 3 * pad + 16), (255, 255, 255))
    d = ImageDraw.Draw(img)
    for i, r in enumerate(rows):
        x0, y0 = pad + i * (pw + pad), 2 * pad
        d.rectangle([x0, y0, x0 + pw, y0 + ph], outline=(0, 0, 0))
        hl = np.histogram(r.left, bins=bins, range=(0, 1))[0]
        hr = np.histogram(r.right, bins=bins, range=(0, 1))[0]
        top = max(1, hl.max(), hr.max())
        bw = pw / bins
        for b in range(bins):
            for h, colour, off in ((hl, (40, 90, 230), 0.0), (hr, (220, 40, 40), 0.5)):
                if h[b]:
                    hx = x0 + b * bw + off * bw
                    d.rectangle([hx, y0 + ph - ph * h[b] / top, hx + bw / 2, y0 + ph], fill=colour)
        ml, sl, mr, sr = r.stats
        d.text(
            (x0, 6), f"{r.experiment}: P_G {r.p_g:.4f}  P_S {r.p_s:.2f}", fill=(0, 0, 0), font=font
        )
        d.text(
            (x0, 20),
            f"left {ml:.2f}+-{sl:.2f} (blue)  right {mr:.2f}+-{sr:.2f} (red)",
            fill=(0, 0, 0),
            font=font,
        )
        tx = x0 + threshold * pw
        for yy in range(int(y0), int(y0 + ph), 6):
            d.line([tx, yy, tx, yy + 3], fill=(0, 150, 0), width=1)
        d.text((tx + 3, y0 + 2), f"threshold {threshold:g}", fill=(0, 130, 0), font=font)
        d.text(
            (x0 + 2, y0 + 14), f"{top / len(r.left):.0%} of frames", fill=(90, 90, 90), font=font
        )
        for v in (0.0, 0.5, 1.0):
            d.text((x0 + v * pw - 6, y0 + ph + 4), f"{v:.1f}", fill=(0, 0, 0), font=font)
    d.text(
        (pad, ph + 2 * pad + 18),
        f"x: fitness of the left (blue) and right (red) ball; y: share of the {len(rows[0].left)} "
        f"frames per bin (the top of a panel is its fullest bin); dashed: the detector's threshold",
        fill=(0, 0, 0),
        font=font,
    )
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()
