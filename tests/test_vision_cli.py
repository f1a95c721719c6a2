"""`villa score-detections`, `villa calibrate-colors`, `villa fit-detector` end to end."""

import csv
import json
import math

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from PIL import Image, ImageDraw
from test_vision import GREEN, ORANGE, WHITE, R, camera, draw_ball

from engine.config import check_paths
from villa_cli.main import cli


def write_scene(folder, name, ball_xy=None, frame=0):
    """A 640x480 frame with its sidecar; a ball on the ground at ball_xy (robot frame)."""
    cam = camera()
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    box = None
    if ball_xy is not None:
        u, v, rp = draw_ball(d, cam, (ball_xy[0], ball_xy[1], R))
        box = [math.floor(u - rp), math.floor(v - rp), math.ceil(u + rp), math.ceil(v + rp)]
    img.save(folder / name)
    (folder / name).with_suffix(".json").write_text(
        json.dumps(
            {
                "camera": "top",
                "frame": frame,
                "time": frame / 30,
                "camera_pose": cam.pose.tolist(),
                "intrinsics": {"fov_deg": [60.97, 47.64]},
            }
        )
    )
    return box


@pytest.fixture
def frames(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    labels = []
    for i in range(6):
        xy = (1.0 + 0.05 * i, 0.2) if i != 3 else None
        box = write_scene(folder, f"f{i}.png", xy, frame=i)
        labels.append({"image": f"f{i}.png", "bbox": box})
    (tmp_path / "labels.jsonl").write_text("".join(json.dumps(x) + "\n" for x in labels))
    return folder


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_score_detections_jsonl_labels_and_annotations(frames, tmp_path):
    out, ann = tmp_path / "out.jsonl", tmp_path / "ann"
    r = run(
        "score-detections",
        frames,
        "--method",
        "both",
        "--out",
        out,
        "--annotate",
        ann,
        "--labels",
        tmp_path / "labels.jsonl",
    )
    assert r.exit_code == 0, r.output
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert len(lines) == 12 and {x["method"] for x in lines} == {"gaussian", "sequential"}
    g = [x for x in lines if x["method"] == "gaussian"]
    assert [x["image"] for x in g] == [f"f{i}.png" for i in range(6)]
    assert g[3]["selected"] is None and all(g[i]["selected"] for i in (0, 1, 2, 4, 5))
    c = g[1]["candidates"][0]
    assert c["selected"] and set(c["features"]) >= {"orange_fraction", "velocity"}
    assert c["features"]["velocity"]["value"] == pytest.approx(0.05 * 30, abs=0.3)  # m/s
    assert "1.000" in r.stdout.splitlines()[-1]  # precision and recall
    assert len(list(ann.glob("*.png"))) == 12


def test_score_detections_csv_and_jobs_give_the_same_result(frames, tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert run("score-detections", frames, "--out", a).exit_code == 0
    assert run("score-detections", frames, "--out", b, "--jobs", "2").exit_code == 0
    assert a.read_text() == b.read_text()
    rows = list(csv.DictReader(a.open()))
    assert rows and rows[0]["object"] == "ball" and "orange_fraction" in rows[0]


def test_unreadable_image_is_reported_and_the_rest_processed(frames, tmp_path):
    (frames / "zz_broken.png").write_bytes(b"garbage")
    out = tmp_path / "o.jsonl"
    r = run("score-detections", frames, "--out", out)
    assert r.exit_code == 1
    assert "zz_broken.png: not a readable image" in r.stderr
    assert len(out.read_text().splitlines()) == 6
    r = run("score-detections", frames, "--strict", "--out", out)
    assert r.exit_code == 1


def test_score_detections_usage_errors(frames, tmp_path):
    assert run("score-detections", frames, "--out", tmp_path / "x.txt").exit_code == 2
    assert run("score-detections", frames, "--detector", "nope").exit_code == 2
    assert run("score-detections", frames, "--size", "big").exit_code == 2


def test_calibrate_colors_recovers_the_colours(tmp_path):
    imgs, masks = tmp_path / "i", tmp_path / "m"
    imgs.mkdir()
    masks.mkdir()
    rng = np.random.default_rng(0)
    for k in range(3):
        rgb = np.zeros((40, 60, 3), np.uint8)
        mask = np.zeros((40, 60), np.uint8)
        for idx, (colour, rows) in enumerate(
            ((ORANGE, slice(0, 10)), (GREEN, slice(10, 30)), (WHITE, slice(30, 40))), start=1
        ):
            rgb[rows] = np.clip(np.array(colour) + rng.normal(0, 4, (rgb[rows].shape)), 0, 255)
            mask[rows] = idx
        Image.fromarray(rgb).save(imgs / f"{k}.png")
        Image.fromarray(mask, mode="L").save(masks / f"{k}.png")
    out = tmp_path / "colors.yaml"
    r = run("calibrate-colors", imgs, masks, "--classes", "orange,green,white", "--out", out)
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    from engine.vision.images import rgb_to_yuv

    for name, colour in (("orange", ORANGE), ("green", GREEN)):
        expect = rgb_to_yuv(np.array([[colour]], np.uint8))[0, 0]
        assert doc["colors"][name]["mean"] == pytest.approx(expect.tolist(), abs=2.0)
    assert check_paths([out], family="detectors") == []  # a valid detector file


def test_fit_detector_writes_a_valid_detector(frames, tmp_path):
    out = tmp_path / "fitted.yaml"
    r = run(
        "fit-detector",
        tmp_path / "labels.jsonl",
        "--images",
        frames,
        "--object",
        "ball",
        "--out",
        out,
    )
    assert r.exit_code == 0, r.output
    doc = yaml.safe_load(out.read_text())
    f = {x["name"]: x for x in doc["ball"]["features"]}
    assert f["orange_fraction"]["mean"] == 1.0 and f["orange_fraction"]["one_sided"] == "above"
    assert f["world_height"]["sd"] < 0.05  # drawn exactly where they are
    assert f["distance_discrepancy"]["mean"] == 0.0
    assert check_paths([out], family="detectors") == []
    assert "5 detections" in r.stdout


def _matches(sel, truth) -> bool:
    """IoU >= 0.3 or the selection's centre inside the true box (README: what a match is)."""
    ix = max(0, min(sel[2], truth[2]) - max(sel[0], truth[0]))
    iy = max(0, min(sel[3], truth[3]) - max(sel[1], truth[1]))
    area = lambda b: (b[2] - b[0]) * (b[3] - b[1])  # noqa: E731
    cx, cy = (sel[0] + sel[2]) / 2, (sel[1] + sel[3]) / 2
    inside = truth[0] <= cx < truth[2] and truth[1] <= cy < truth[3]
    return inside or ix * iy >= 0.3 * (area(sel) + area(truth) - ix * iy)


def _readme_steps(data, tmp_path, **prepare_options) -> tuple[dict, str]:
    """The README's step-by-step on the 2009 frames without sidecars (colours from the masked
    frames, a detector with an unknown camera, every method scored on the others;
    scripts/rehearse_new_robot.py): each method's (TP, FP, FN) on full balls, and the report."""
    import sys

    from helpers import REPO

    sys.path.insert(0, str(REPO / "scripts"))
    from rehearse_new_robot import prepare

    prepare(data, tmp_path, 1.0, False, **prepare_options)
    steps = [
        ["calibrate-colors", tmp_path / "masked", tmp_path / "masks", "--out", tmp_path / "c.yaml"],
        [
            "detector",
            "new",
            "ours",
            "--colors",
            tmp_path / "c.yaml",
            "--ball-diameter",
            "0.086",
            "--camera",
            "unknown",
            "--out",
            tmp_path / "ours.yaml",
        ],  # fmt: skip
        [
            "score-detections",
            tmp_path / "frames",
            "--detector",
            tmp_path / "ours.yaml",
            "--method",
            "all",
            "--out",
            tmp_path / "sel.jsonl",
        ],  # fmt: skip
    ]
    for args in steps:
        r = CliRunner().invoke(cli, [str(a) for a in args])
        assert r.exit_code == 0, r.output
    return _counts(tmp_path / "labels.jsonl", tmp_path / "sel.jsonl", full_only=True), r.output


@pytest.mark.slow
def test_a_new_robot_by_the_readme_steps_on_pose_less_real_frames(shared_data, tmp_path):
    # colours from 5 masked frames, scored on the other 75
    counts, report = _readme_steps(shared_data / "nao2009", tmp_path)
    assert "75 of 75 images: no camera pose" in report
    tp, fp, fn = counts["gaussian"]
    assert tp + fn == 47  # the 75 frames' full balls
    assert tp / (tp + fp) >= 0.95 and tp / (tp + fn) >= 0.85  # the goal, another robot
    f1 = {m: 2 * t / (2 * t + f + n) for m, (t, f, n) in counts.items()}
    assert f1["gaussian"] >= f1["naive"]


@pytest.mark.slow
def test_masks_painted_past_each_ball_keep_the_readme_steps_precise(shared_data, tmp_path):
    # 10 frames masked as a person paints them (each ball a disc a pixel past its box): before
    # region edges were left out of the colour fit, 0.786 / 0.767 on these frames
    masked = set(range(0, 80, 8))
    counts, _ = _readme_steps(shared_data / "nao2009", tmp_path, masked=masked, painter=True)
    tp, fp, fn = counts["gaussian"]
    assert tp + fn == 43  # the other 70 frames' full balls
    assert tp / (tp + fp) >= 0.95 and tp / (tp + fn) >= 0.95
    f1 = {m: 2 * t / (2 * t + f + n) for m, (t, f, n) in counts.items()}
    assert f1["gaussian"] > f1["naive"]


def _counts(labels_path, selections_path, full_only: bool) -> dict:
    """(TP, FP, FN) of each method, counted by hand from the labels and the --out JSONL."""
    labels = [json.loads(x) for x in labels_path.read_text().splitlines()]
    truth = {d["image"]: d["bbox"] for d in labels if not (full_only and d["partial"])}
    rows = [json.loads(x) for x in selections_path.read_text().splitlines()]
    counts = {}
    for method in ("gaussian", "naive"):
        tp = fp = fn = 0
        for row in rows:
            if row["method"] != method or row["image"] not in truth:
                continue
            box, sel = truth[row["image"]], row["selected"]
            hit = sel is not None and box is not None and _matches(sel["bbox"], box)
            tp, fp = tp + hit, fp + (sel is not None and not hit)
            fn += box is not None and not hit
        counts[method] = (tp, fp, fn)
    return counts


@pytest.mark.slow
def test_the_readme_steps_in_a_rendered_hall_villa_was_not_calibrated_for(tmp_path):
    # scripts/rehearse_rendered_hall.py, smaller: another carpet, floor, walls and ball colour,
    # ball-coloured clutter, 10 exactly masked frames, 40 scored with their camera poses
    import sys

    from helpers import REPO

    sys.path.insert(0, str(REPO / "scripts"))
    from rehearse_rendered_hall import prepare

    prepare(tmp_path, 40, 0, sidecars=True, size=(320, 240))
    colors, det, sel = tmp_path / "c.yaml", tmp_path / "ours.yaml", tmp_path / "sel.jsonl"
    steps = [
        ["calibrate-colors", tmp_path / "masked", tmp_path / "masks", "--out", colors],
        ["detector", "new", "ours", "--colors", colors, "--camera", "unknown", "--out", det],
        [
            "score-detections",
            tmp_path / "frames",
            "--detector",
            det,
            "--method",
            "all",
            "--out",
            sel,
        ],
    ]
    for args in steps:
        r = CliRunner().invoke(cli, [str(a) for a in args])
        assert r.exit_code == 0, r.output
    counts = _counts(tmp_path / "labels.jsonl", sel, full_only=False)
    (tp, fp, fn), (ntp, nfp, nfn) = counts["gaussian"], counts["naive"]
    assert tp + fn >= 25  # balls in view, the cut ones included
    assert tp / (tp + fp) >= 0.95 and tp / (tp + fn) >= 0.95
    assert 2 * tp / (2 * tp + fp + fn) > 2 * ntp / (2 * ntp + nfp + nfn)
