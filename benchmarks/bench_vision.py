"""Issue 4 targets, on 640x480 frames made from the real 2009 frames (upscaled 2x, with a little
noise so no two are alike):
- the ball pipeline (colour table, blobs, features, fitness, selection), decoding excluded:
  >= 200 frames/s on one core;
- `villa score-detections` on 500 PNG frames with --jobs 2, decoding and start-up included:
  >= 100 images/s."""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _util import REPO, bare_detection, machine, villa  # noqa: E402

from engine.config import load_tree  # noqa: E402
from engine.kinematics import Intrinsics  # noqa: E402
from engine.vision.detect import measure_frame, select  # noqa: E402
from engine.vision.images import Frame, load_frame, rgb_to_yuv  # noqa: E402

DATA = REPO.parent / "shared" / "data" / "nao2009"


def frames_640(n: int, folder: Path | None = None) -> list[np.ndarray]:
    rng = np.random.default_rng(0)
    src = [
        np.asarray(
            Image.open(DATA / f"frame_{i:03d}.png").convert("RGB").resize((640, 480), Image.BICUBIC)
        )
        for i in range(80)
    ]
    out = []
    for i in range(n):
        rgb = np.clip(
            src[i % 80].astype(np.int16) + rng.integers(-3, 4, (480, 640, 3)), 0, 255
        ).astype(np.uint8)
        if folder is not None:
            Image.fromarray(rgb).save(folder / f"frame_{i:04d}.png", compress_level=1)
            shutil.copy(DATA / f"frame_{i % 80:03d}.json", folder / f"frame_{i:04d}.json")
        out.append(rgb)
    return out


def main() -> None:
    if not DATA.is_dir():
        sys.exit(f"needs the shared data folder {DATA}")
    print(f"machine: {machine()}")
    config = load_tree()
    det = config.detectors["nao2009"]
    k = Intrinsics(385.54 * 2, 385.54 * 2, 320, 240, 640, 480)
    cam = load_frame(DATA / "frame_010.png", det.camera).camera
    cam = type(cam)(k, cam.pose)
    frames = [
        Frame(f"f{i}", rgb_to_yuv(rgb), k, cam, "sidecar") for i, rgb in enumerate(frames_640(200))
    ]
    for f in frames[:5]:
        select(
            measure_frame(f, det, config.field, ("ball",)).candidates["ball"], det.ball, "gaussian"
        )
    rates = []
    for _ in range(3):
        t0 = time.perf_counter()
        for f in frames:
            m = measure_frame(f, det, config.field, ("ball",))
            select(m.candidates["ball"], det.ball, "gaussian")
        rates.append(len(frames) / (time.perf_counter() - t0))
    print(
        f"ball pipeline, 640x480, decoding excluded: {sorted(rates)[1]:,.0f} frames/s "
        f"(target >= 200)"
    )
    raw_yuyv(frames, det, config, k, cam)


def raw_yuyv(frames, det, config, k, cam) -> None:
    """Issue 12: from raw YUYV bytes, CPU time on one core, beside the limit measured in the same
    run: a bare colour-table lookup + connected components of the ball colour."""
    from engine.config.detectors import LensShading
    from engine.vision.colors import compile_colors
    from engine.vision.images import decode_yuyv, encode_yuyv

    raws = [encode_yuyv(f.yuv) for f in frames]
    table = compile_colors(det.colors)
    orange = table.id(det.ball.color)
    # the 2009 camera's own shading taken out, as `calibrate-colors` writes it for a new camera
    flat = det.model_copy(update={"lens_shading": LensShading(corner_light=0.68)})

    def run(detector) -> None:
        for i, raw in enumerate(raws):
            f = Frame(f"f{i}", decode_yuyv(raw, 640, 480), k, cam, "sidecar")
            m = measure_frame(f, detector, config.field, ("ball",))
            select(m.candidates["ball"], detector.ball, "gaussian")

    def pipeline() -> None:
        run(det)

    def lens() -> None:
        run(flat)

    def bare() -> None:
        for raw in raws:
            bare_detection(table, orange, decode_yuyv(raw, 640, 480))

    for fn in (pipeline, bare, lens):
        fn()  # warm-up
    out = {}
    for name, fn in (("pipeline", pipeline), ("bare", bare), ("lens", lens)):
        cpu = []
        for _ in range(3):
            t0 = time.process_time()
            fn()
            cpu.append(time.process_time() - t0)
        out[name] = len(raws) / sorted(cpu)[1]
    print(
        f"ball pipeline from raw YUYV 640x480, CPU time: {out['pipeline']:,.0f} frames/s "
        f"(target >= 200); bare colour table + components, same run: {out['bare']:,.0f} "
        f"frames/s; ratio {out['bare'] / out['pipeline']:.2f} (target <= 1.5)"
    )
    print(
        f"the same with the lens shading taken out (lens_shading, corners at 68%): "
        f"{out['lens']:,.0f} frames/s; ratio to the bare pass {out['bare'] / out['lens']:.2f}"
    )
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        frames_640(500, folder)
        for jobs in (1, 2):
            times = []
            for _ in range(3):
                t0 = time.perf_counter()
                subprocess.run(
                    villa()
                    + [
                        "score-detections",
                        str(folder),
                        "--detector",
                        "nao2009",
                        "--jobs",
                        str(jobs),
                    ],
                    check=True,
                    capture_output=True,
                )
                times.append(time.perf_counter() - t0)
            print(
                f"villa score-detections, 500 PNG frames 640x480, --jobs {jobs}: "
                f"{500 / sorted(times)[1]:,.0f} images/s (target >= 100 with --jobs 2)"
            )


if __name__ == "__main__":
    main()
