"""The pose-less reach bound (`width_distance_excess`) checked against the 2009 log's own poses:
measures every frame of ../shared/data/nao2009 without its pose (as a robot villa knows nothing
of), and prints (1) for the candidates matching a labelled ball (as `score-detections` matches)
and for the others, how far their width puts them beyond the reach their row allows; (2) for
every candidate with a carpet above it, how often the row that bound was taken from lies above
the horizon the frame's logged camera pose puts it at (the bound holds only below it), for the
carpet's own top in the candidate's columns (what the feature uses) and for the field boundary's
hull there.

    .venv/bin/python scripts/width_reach_2009.py     # about 2 s
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

import engine.vision.features as features  # noqa: E402
from engine.config import load_tree  # noqa: E402
from engine.vision.detect import measure_frame  # noqa: E402
from engine.vision.images import load_frame  # noqa: E402
from engine.vision.labels import read_labels  # noqa: E402

TOLERANCE = 3.0  # px a row may lie above the horizon before it counts (the pose's own error)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--data", type=Path, default=REPO.parent / "shared" / "data" / "nao2009")
    args = ap.parse_args()
    tree = load_tree(REPO)
    det = tree.detectors["nao2009"]
    labels = read_labels(args.data / "labels.jsonl")
    rows: list[tuple[float, float, float]] = []  # (carpet top, hull, horizon) of each candidate
    excess = features.width_distance_excess

    def recorded(scene, cx, cy, r, radius, d_width):
        edge = features.carpet_top(
            scene.class_map, features.class_members(scene.ids("green")), cx, cy - r, r
        )
        hull = scene.boundary.highest(cx - r, cx + r) if scene.boundary is not None else None
        if edge is not None and hull is not None:
            rows.append((edge, max(hull, 0.0), horizon))
        return excess(scene, cx, cy, r, radius, d_width)

    features.width_distance_excess = recorded
    ball, other = [], []
    for path in sorted(args.data.glob("frame_*.png")):
        side = json.loads(path.with_suffix(".json").read_text())
        pose = side.get("camera_pose")
        k = side["intrinsics"]
        horizon = math.nan
        if pose is not None:  # the optical axis' pitch below the horizon
            horizon = k["cy"] - k["fy"] * math.tan(math.asin(-pose[2][0]))
        frame = load_frame(path, det.camera, pose="none")
        for c in measure_frame(frame, det, tree.field, ("ball",)).candidates["ball"]:
            value = c.measured.values.get("width_distance_excess")
            true = path.name in labels and labels[path.name].matched_by(c.bbox)
            (ball if true else other).append(value)
    features.width_distance_excess = excess
    for name, vals in (("on a labelled ball", ball), ("others", other)):
        got = [v for v in vals if v is not None]
        print(
            f"candidates {name}: {len(vals)}, {len(vals) - len(got)} without the feature; "
            f"largest {max(got, default=0.0):.3f}; above 0.3: {sum(v > 0.3 for v in got)}"
        )
    posed = [r for r in rows if not math.isnan(r[2])]
    for i, name in ((0, "the carpet's top in its columns"), (1, "the field boundary's hull")):
        above = sum(r[i] < r[2] - TOLERANCE for r in posed)
        print(f"row above the logged horizon, {name}: {above} of {len(posed)} candidates")


if __name__ == "__main__":
    main()
