"""Fit the shipped detector's colour classes (detectors/default.yaml) to villa's rendered hall.

The renderer knows what every pixel shows, so the masks are exact: ball pixels are orange, the
carpet green, lines and robot bodies white, jersey bands blue or red. The fit is
`villa calibrate-colors`; this script renders the frames, writes their masks and runs it.
For a real hall, fit your own classes the same way from hand-made masks.

    .venv/bin/python scripts/calibrate_render.py [OUT.yaml]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from engine.config import load_tree  # noqa: E402
from engine.config.scene import (
    BallObject,
    RobotObject,
    SceneCamera,
    SceneConfig,  # noqa: E402
    SoccerBallObject,
    Variation,
)
from engine.scene.render import Renderer  # noqa: E402
from engine.scene.shapes import MATERIALS  # noqa: E402

CLASSES = ["orange", "green", "white", "blue", "red"]


def scenes() -> list[SceneConfig]:
    out = []
    for pitch, (x, y) in ((0.35, (2.2, 0.15)), (0.15, (3.2, -0.6)), (0.55, (1.6, 0.3))):
        out.append(
            SceneConfig(  # twice the default lighting variation: the classes must hold
                camera=SceneCamera(robot_pose=(1.0, 0.0, 0.0), joints={"HeadPitch": pitch}),
                variation=Variation(gain_sd=0.06),
                objects=[
                    BallObject(position=(x, y)),
                    BallObject(position=(x + 0.4, -y)),
                    SoccerBallObject(position=(x + 1.0, y + 0.8), colour=(255, 110, 0)),
                    RobotObject(position=(x + 1.5, 0.7), heading=3.1),
                    RobotObject(position=(x + 1.2, -0.9), heading=2.0, jersey=(220, 20, 40)),
                ],
            )
        )
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", type=Path, default=Path("render_colors.yaml"))
    out = ap.parse_args().out
    field = load_tree(REPO).field
    with tempfile.TemporaryDirectory() as tmp:
        imgs, masks = Path(tmp) / "images", Path(tmp) / "masks"
        imgs.mkdir()
        masks.mkdir()
        k = 0
        for scene in scenes():
            r = Renderer(scene, field)
            rng = np.random.default_rng(k)
            for _ in range(6):
                f = r.render(rng)
                m = np.zeros(f.ids.shape, np.uint8)
                m[f.material == MATERIALS["ball"]] = 1
                m[f.material == MATERIALS["carpet"]] = 2
                m[(f.material == MATERIALS["line"]) | (f.material == MATERIALS["robot"])] = 3
                jersey = f.material == MATERIALS["jersey"]
                red = f.rgb[..., 0].astype(int) > f.rgb[..., 2]
                m[jersey & ~red] = 4
                m[jersey & red] = 5
                Image.fromarray(f.rgb).save(imgs / f"f{k:02d}.png")
                Image.fromarray(m, mode="L").save(masks / f"f{k:02d}.png")
                k += 1
        villa = Path(sys.executable).with_name("villa")
        subprocess.run(
            [
                str(villa),
                "calibrate-colors",
                str(imgs),
                str(masks),
                "--classes",
                ",".join(CLASSES),
                "--edge",  # exact masks: a rendered pixel shows one material, none blends
                "0",
                "--out",
                str(out),
            ],
            check=True,
        )


if __name__ == "__main__":
    main()
