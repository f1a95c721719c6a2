"""Rehearse the README's "Your own robot and hall, step by step" on the 2009 frames as if they
came from a robot villa knows nothing of: no sidecars (no camera pose, no time), optionally
resized and saved as JPEG, masks (`calibrate_nao2009.heuristic_mask`) for 5 frames only
(`--masked`), and the detector scored on the other frames with villa commands alone.

    .venv/bin/python scripts/rehearse_new_robot.py [--scale 2] [--jpeg] [--data DIR] [--keep DIR]
        [--sidecars] [--masked 0,16,32] [--auto-gain] [--sets N] [--look LOOK] [--painter]

`--sets N` (the README's "at most 10 masked frames"): N masks spread evenly over the log (every
80 / N-th frame), at each of the 80 / N offsets (--sets 10: frames 0, 8, ..., 72, then 1, 9, ...,
73, ...), one line per set with the Gaussian and naive precision, recall and F1. `--look`: the
frames as another camera would see them (`camera_look`), the masks the original frames'.
`--painter`: the masks as a person paints them with a brush (`painted`).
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

sys.path.insert(0, str(Path(__file__).resolve().parent))

from calibrate_nao2009 import REPO, heuristic_mask  # noqa: E402

MASKED = (4, 20, 36, 52, 68)  # spread over the log: near and far balls, lit and dim carpet


LOOKS = ("cool", "warm", "dim", "blur", "washed", "vivid", "vignette")


def painted(mask: np.ndarray, bbox, partial: bool) -> np.ndarray:
    """The heuristic mask as a person paints it with a brush: the carpet filled over gaps of up
    to 8 px (lines, feet, specks inside it taken along), the lines with a 3-px brush over it,
    and a full ball as a disc over its whole box and a pixel beyond (its rim, shadow and the
    carpet at its edge taken along)."""
    import cv2

    out = np.zeros_like(mask)
    carpet = cv2.morphologyEx((mask == 2).astype(np.uint8), cv2.MORPH_CLOSE, np.ones((9, 9)))
    out[carpet > 0] = 2
    out[cv2.dilate((mask == 3).astype(np.uint8), np.ones((3, 3))) > 0] = 3
    if bbox:
        x0, y0, x1, y1 = bbox
        if partial:
            out[y0:y1, x0:x1] = 0
        else:
            h, w = mask.shape
            cx, cy, r = (x0 + x1) / 2, (y0 + y1) / 2, max(x1 - x0, y1 - y0) / 2 + 1
            yy, xx = np.mgrid[0:h, 0:w]
            out[(xx + 0.5 - cx) ** 2 + (yy + 0.5 - cy) ** 2 < r * r] = 1
    return out


def camera_look(rgb: np.ndarray, look: str | None, seed: int) -> np.ndarray:
    """The frame as another camera would see it (the masks stay the original frame's, as a
    person marks the same pixels): `cool` / `warm` white balance, `dim` (0.6 gain, a gamma of
    1.2, sensor noise sd 4, seeded by `seed`), `blur` (Gaussian, sd 1.2 px), `washed` / `vivid`
    (60% / 180% saturation), `vignette` (the corners at 55%)."""
    if look is None:
        return rgb
    x = rgb.astype(float)
    if look == "cool":
        x *= (0.8, 0.95, 1.2)
    elif look == "warm":
        x *= (1.2, 1.0, 0.8)
    elif look == "dim":
        x = 255 * (0.6 * x / 255) ** 1.2 + np.random.default_rng(seed).normal(0, 4, x.shape)
    elif look == "blur":
        from scipy.ndimage import gaussian_filter

        x = gaussian_filter(x, (1.2, 1.2, 0))
    elif look == "washed":
        luma = x @ (0.299, 0.587, 0.114)
        x = luma[..., None] + 0.6 * (x - luma[..., None])
    elif look == "vivid":
        luma = x @ (0.299, 0.587, 0.114)
        x = luma[..., None] + 1.8 * (x - luma[..., None])
    elif look == "vignette":
        h, w = x.shape[:2]
        yy, xx = np.mgrid[0:h, 0:w]
        r2 = ((xx - w / 2) / (w / 2)) ** 2 + ((yy - h / 2) / (h / 2)) ** 2
        x *= (1 - 0.45 * r2 / 2)[..., None]
    else:
        raise ValueError(f"unknown look {look!r}; one of {', '.join(LOOKS)}")
    return np.clip(np.rint(x), 0, 255).astype(np.uint8)


def prepare(
    data: Path,
    work: Path,
    scale: float,
    jpeg: bool,
    masked=MASKED,
    sidecars: bool = False,
    look: str | None = None,
    painter: bool = False,
) -> None:
    """frames/ (the frames not masked, no sidecars), masked/ and masks/, labels.jsonl."""
    for sub in ("frames", "masked", "masks"):
        (work / sub).mkdir(parents=True, exist_ok=True)
    rows = [json.loads(line) for line in (data / "labels.jsonl").read_text().splitlines() if line]
    lines = []
    for i, lab in enumerate(rows):
        im = Image.open(data / lab["image"]).convert("RGB")
        if scale != 1:
            im = im.resize(
                (round(im.width * scale), round(im.height * scale)), Image.Resampling.BILINEAR
            )
        name = f"img{i:03d}" + (".jpg" if jpeg else ".png")
        bbox = None if lab["bbox"] is None else [round(v * scale) for v in lab["bbox"]]
        seen = Image.fromarray(camera_look(np.asarray(im), look, i))
        if i in masked:
            im.save(work / "masked" / name, quality=80)
            rgb = np.asarray(Image.open(work / "masked" / name).convert("RGB"))
            mask = heuristic_mask(rgb, bbox, lab["partial"])
            if painter:
                mask = painted(mask, bbox, lab["partial"])
            Image.fromarray(mask, mode="L").save(work / "masks" / f"img{i:03d}.png")
            seen.save(work / "masked" / name, quality=80)
        else:
            seen.save(work / "frames" / name, quality=80)
            side = data / (Path(lab["image"]).stem + ".json")
            if sidecars and side.exists():  # the log's own poses, frame numbers and times
                meta = json.loads(side.read_text())
                if scale != 1 and "intrinsics" in meta:
                    k = meta["intrinsics"]
                    meta["intrinsics"] = {n: k[n] * scale for n in ("fx", "fy", "cx", "cy")}
                (work / "frames" / f"img{i:03d}.json").write_text(json.dumps(meta))
            lines.append(json.dumps({"image": name, "bbox": bbox, "partial": lab["partial"]}))
    (work / "labels.jsonl").write_text("\n".join(lines) + "\n")


def villa(*args, quiet: bool = False) -> str:
    """Run a villa command, printing it and streaming its output; `quiet`: neither, and its
    standard output is returned instead ("" otherwise)."""
    cmd = [str(Path(sys.executable).with_name("villa")), *map(str, args)]
    if quiet:
        return subprocess.run(cmd, check=False, capture_output=True, text=True).stdout
    print("$ villa " + " ".join(map(str, args)), flush=True)
    subprocess.run(cmd, check=False)
    return ""


def build_detector(work: Path, auto_gain: bool, *extra, quiet: bool = False) -> Path:
    """Steps 3 and 4: colours from work/masked and work/masks, then a detector without a camera
    (`extra`: more `detector new` options); returns its path."""
    colors, det = work / "colors.yaml", work / "ours.yaml"
    villa("calibrate-colors", work / "masked", work / "masks", "--out", colors, quiet=quiet)
    gain = ["--auto-gain"] if auto_gain else []
    villa(
        "detector",
        "new",
        "ours",
        "--colors",
        colors,
        "--camera",
        "unknown",
        "--out",
        det,
        "--force",
        *extra,
        *gain,
        quiet=quiet,
    )
    return det


def score(work: Path, det: Path, *extra, quiet: bool = False) -> str:
    """Step 6: every method on work/frames against work/labels.jsonl; returns the report when
    `quiet`."""
    labels = work / "labels.jsonl"
    return villa(
        "score-detections",
        work / "frames",
        "--detector",
        det,
        "--labels",
        labels,
        "--method",
        "all",
        *extra,
        quiet=quiet,
    )


def scores(report: str) -> dict[str, list[str]]:
    """method -> [precision, recall, F1] from a score-detections table."""
    rows = (line.split() for line in report.splitlines())
    return {r[1]: r[-3:] for r in rows if len(r) == 12 and r[0] == "ball"}


def rehearse_sets(a, count: int) -> None:
    """The rehearsal with `count` masked frames spread over the log, at every offset."""
    n = sum(1 for line in (a.data / "labels.jsonl").read_text().splitlines() if line)
    step = max(1, n // count)
    print(f"{count} masked frames, every {step}th; Gaussian and naive precision / recall / F1")
    ahead = 0
    for off in range(step):
        masked = {off + step * k for k in range(count) if off + step * k < n}
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            prepare(a.data, work, a.scale, a.jpeg, masked, a.sidecars, a.look, a.painter)
            det = build_detector(work, a.auto_gain, "--ball-diameter", 0.086, quiet=True)
            s = scores(score(work, det, "--full-only", quiet=True))
        g, nv = s.get("gaussian", ["-"] * 3), s.get("naive", ["-"] * 3)
        ahead += g[2] != "-" and nv[2] != "-" and float(g[2]) > float(nv[2])
        first = ",".join(map(str, sorted(masked)[:3]))
        print(f"masks {first},...  gaussian {' / '.join(g)}   naive {' / '.join(nv)}", flush=True)
    print(f"Gaussian F1 above the naive method's on {ahead} of {step} sets")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=REPO.parent / "shared" / "data" / "nao2009")
    ap.add_argument("--scale", type=float, default=1.0, help="resize the frames by this factor")
    ap.add_argument("--jpeg", action="store_true", help="save the frames as JPEG (quality 80)")
    ap.add_argument("--keep", type=Path, help="work in this folder and keep it")
    ap.add_argument("--sidecars", action="store_true", help="keep the log's sidecars (poses)")
    ap.add_argument(
        "--masked", default=",".join(map(str, MASKED)), help="the frames to mask, e.g. 0,16,32"
    )
    ap.add_argument("--auto-gain", action="store_true", help="detector new --auto-gain")
    ap.add_argument("--sets", type=int, help="N masks spread evenly, at every offset")
    ap.add_argument("--look", choices=LOOKS, help="the frames as another camera sees them")
    ap.add_argument("--painter", action="store_true", help="masks as painted with a brush")
    a = ap.parse_args()
    if not (a.data / "labels.jsonl").is_file():
        sys.exit(f"{a.data}: no labels.jsonl here; give the 2009 frames' folder with --data")
    if a.sets:
        rehearse_sets(a, a.sets)
        return
    with tempfile.TemporaryDirectory() as tmp:
        work = a.keep or Path(tmp)
        masked = {int(i) for i in a.masked.split(",")}
        prepare(a.data, work, a.scale, a.jpeg, masked, a.sidecars, a.look, a.painter)
        det = build_detector(work, a.auto_gain, "--ball-diameter", 0.086)
        score(work, det, "--full-only", "--explain-misses")


if __name__ == "__main__":
    main()
