"""Derive the colour classes of detectors/nao2009.yaml from the shared 2009 frames.

Masks are made from every 8th frame only (10 of 80), so the detector is judged on frames it was
not calibrated on as much as on those it was:
  orange: the inner 80% disc of each labelled, uncut ball;
  green:  carpet pixels in the lower two thirds, by a loose seed box (U < 127, V < 131, Y < 150:
          the carpet is nearly grey where it is dark, near the bottom of the image);
  white:  bright, nearly grey pixels (Y > 160, |U - 122| < 12, |V - 128| < 12) outside the ball.
The fit itself is `villa calibrate-colors`; this script only writes its masks and runs it.

    .venv/bin/python scripts/calibrate_nao2009.py [../shared/data/nao2009] [OUT.yaml]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from engine.vision.images import rgb_to_yuv  # noqa: E402


def heuristic_mask(rgb: np.ndarray, bbox, partial: bool) -> np.ndarray:
    """A class-index mask (1 orange, 2 green, 3 white, 0 unlabelled) of a 2009 frame (module
    docstring) from its labelled ball box (x0, y0, x1, y1) or None."""
    yuv = rgb_to_yuv(rgb).astype(int)
    h, w = yuv.shape[:2]
    mask = np.zeros((h, w), np.uint8)
    y, u, v = yuv[..., 0], yuv[..., 1], yuv[..., 2]
    rows = np.arange(h)[:, None] >= h // 3
    mask[(u < 127) & (v < 131) & (y < 150) & rows] = 2
    mask[(y > 160) & (abs(u - 122) < 12) & (abs(v - 128) < 12)] = 3
    if bbox:
        x0, y0, x1, y1 = bbox
        mask[y0:y1, x0:x1] = 0
        if not partial:
            cx, cy, r = (x0 + x1) / 2, (y0 + y1) / 2, 0.8 * min(x1 - x0, y1 - y0) / 2
            yy, xx = np.mgrid[0:h, 0:w]
            mask[(xx + 0.5 - cx) ** 2 + (yy + 0.5 - cy) ** 2 < r * r] = 1
    return mask


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    shared = REPO.parent / "shared" / "data" / "nao2009"
    ap.add_argument("data", nargs="?", type=Path, default=shared)
    ap.add_argument("out", nargs="?", type=Path, default=Path("nao2009_colors.yaml"))
    # the masks take pixels by colour thresholds and a ball's inner 80%: no edge of a region
    # blends with its surroundings (0: as detectors/nao2009.yaml was fitted)
    ap.add_argument("--edge", default="0", help="calibrate-colors --edge (default 0)")
    # detectors/nao2009.yaml was fitted to the frames as the camera gave them, its corners at
    # 68% of the centre's light (`auto` takes that out, as a new team's calibration does)
    ap.add_argument("--lens-shading", default="off", help="calibrate-colors --lens-shading")
    a = ap.parse_args()
    data, out = a.data, a.out
    labels = {
        json.loads(line)["image"]: json.loads(line)
        for line in (data / "labels.jsonl").read_text().splitlines()
        if line.strip()
    }
    with tempfile.TemporaryDirectory() as tmp:
        imgs, masks = Path(tmp) / "images", Path(tmp) / "masks"
        imgs.mkdir()
        masks.mkdir()
        for i in range(0, 80, 8):
            name = f"frame_{i:03d}.png"
            rgb = np.asarray(Image.open(data / name).convert("RGB"))
            lab = labels.get(name) or {}
            mask = heuristic_mask(rgb, lab.get("bbox"), lab.get("partial", False))
            Image.open(data / name).save(imgs / name)
            Image.fromarray(mask, mode="L").save(masks / name)
        villa = Path(sys.executable).with_name("villa")
        subprocess.run(
            [
                str(villa),
                "calibrate-colors",
                str(imgs),
                str(masks),
                "--classes",
                "orange,green,white",
                "--edge",
                a.edge,
                "--lens-shading",
                a.lens_shading,
                "--out",
                str(out),
            ],
            check=True,
        )


if __name__ == "__main__":
    main()
