"""Real-frames vision (issue 12): labels with several boxes and partial balls, honest reports, the
naive baseline, explained misses, pixel limits, explicit poses, gated velocity, balls grown over
their dark side and cut by the border."""

import json
import math
import struct
import zlib

import numpy as np
import pytest
from click.testing import CliRunner
from helpers import REPO
from PIL import Image, ImageDraw
from test_vision import GREEN, ORANGE, R, camera, draw_ball, frame_of
from test_vision_cli import write_scene

from engine.config.detectors import VelocityGate
from engine.vision.colors import compile_colors
from engine.vision.detect import (
    Candidate,
    FrameMeasurement,
    SelectionHistory,
    measure_frame,
    select,
    velocity,
)
from engine.vision.features import Measured
from engine.vision.images import rgb_to_yuv, yuv_to_rgb
from engine.vision.labels import Label, evaluate, read_labels
from engine.vision.run import Selection, frame_interval
from villa_cli.main import cli


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def png_header(path, w, h):
    """A PNG whose header claims w x h pixels (a decompression bomb's header)."""

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IEND", b""))


@pytest.fixture
def frames(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    boxes = [write_scene(folder, f"f{i}.png", (1.0 + 0.05 * i, 0.2), frame=i) for i in range(4)]
    return folder, boxes


def test_labels_with_several_boxes_and_partial_balls(tmp_path):
    f = tmp_path / "l.jsonl"
    f.write_text(
        '{"image": "a.png", "bboxes": [[0, 0, 10, 10], [20, 20, 30, 30]]}\n'
        '{"image": "b.png", "bbox": null}\n'
        '{"image": "c.png", "bbox": [5, 5, 9, 9], "partial": true}\n'
    )
    labels = read_labels(f)
    assert labels["a.png"].boxes == ((0, 0, 10, 10), (20, 20, 30, 30))
    assert labels["b.png"] == Label(())
    assert labels["c.png"].partial
    f.write_text('{"image": "a.png", "bbox": [0, 0, 1e30, 1e30]}\n')
    with pytest.raises(ValueError, match=r"l.jsonl:1"):
        read_labels(f)

    def sel(image, box):
        m = Measured({}, None, None)
        c = Candidate(box, 10, m) if box else None
        return Selection(image, "ball", "gaussian", "sidecar", c, [c] if c else [])

    sels = [sel("a.png", (21, 21, 30, 30)), sel("b.png", None), sel("c.png", None)]
    ev = evaluate(sels, read_labels_text(tmp_path), "ball", "gaussian")
    # the second box of a.png matches; c.png's partial ball is missed unless left out
    assert (ev.tp, ev.fn, ev.tn, ev.fp) == (1, 1, 1, 0)
    full = evaluate(sels, read_labels_text(tmp_path), "ball", "gaussian", full_only=True)
    assert (full.tp, full.fn, full.partial) == (1, 0, 1)
    none = evaluate(sels, {}, "ball", "gaussian")
    assert none.precision is None and none.recall is None and none.unlabelled == 3


def test_labels_with_folders_and_one_line_per_ball(tmp_path):
    f = tmp_path / "l.jsonl"
    f.write_text(
        '{"image": "game1/a.png", "bbox": [0, 0, 10, 10]}\n'
        '{"image": "game1\\\\a.png", "bbox": [20, 20, 30, 30], "partial": true}\n'
        '{"image": "b.png", "bbox": null}\n'
    )
    labels = read_labels(f)
    assert labels["a.png"] == Label(((0, 0, 10, 10), (20, 20, 30, 30)), True)
    assert labels["b.png"] == Label(())


@pytest.mark.parametrize(
    "line, problem",
    [
        ('{"image": "a.png", "bbox": [20, 20, 10, 30]}', "is empty or reversed"),
        ('{"image": "a.png", "bbox": [1e400, 0, 10, 10]}', "four finite pixel numbers"),
        ('{"image": "a.png", "bbox": [0, 0, 10]}', "a box is [x0, y0, x1, y1], got [0, 0, 10]"),
        ('{"image": 7, "bbox": null}', '"image" is 7, not a file name'),
    ],
)
def test_a_bad_label_line_says_what_is_wrong_with_it(tmp_path, line, problem):
    f = tmp_path / "l.jsonl"
    f.write_text('{"image": "b.png", "bbox": null}\n' + line + "\n")
    with pytest.raises(ValueError, match="l.jsonl:2: ") as exc:  # no OverflowError, no guessing
        read_labels(f)
    assert problem in str(exc.value)


def test_labels_are_of_one_object_the_ball_by_default(tmp_path):
    f = tmp_path / "l.jsonl"
    f.write_text(
        '{"image": "a.png", "bbox": [0, 0, 10, 10]}\n'
        '{"image": "a.png", "object": "robot", "bbox": [40, 10, 60, 50]}\n'
        '{"image": "b.png", "object": "penalty_cross", "bbox": null}\n'
    )
    assert set(read_labels(f)) == {"a.png"} and read_labels(f)["a.png"].boxes == ((0, 0, 10, 10),)
    assert read_labels(f, "robot")["a.png"].boxes == ((40, 10, 60, 50),)
    assert read_labels(f, "penalty_cross")["b.png"] == Label(())
    f.write_text('{"image": "a.png", "object": "goal", "bbox": null}\n')
    with pytest.raises(ValueError, match=r"l.jsonl:1: \"object\": 'goal' is none of ball, robot"):
        read_labels(f)


def test_objects_without_labels_are_reported_na(frames, tmp_path):
    folder, boxes = frames
    labels = tmp_path / "l.jsonl"
    labels.write_text(
        "".join(f'{{"image": "f{i}.png", "bbox": {list(b)}}}\n' for i, b in enumerate(boxes))
    )
    r = run("score-detections", folder, "--labels", labels, "--object", "all")
    assert r.exit_code == 0, r.output
    assert "labels: no robot labels: its precision and recall are n/a" in r.output
    robot = [line for line in r.output.splitlines() if line.startswith("robot ")]
    assert robot and all(line.split()[-3:] == ["n/a", "n/a", "n/a"] for line in robot)
    assert all(line.split()[5:9] == ["0", "0", "0", "0"] for line in robot)


def read_labels_text(tmp_path):
    f = tmp_path / "m.jsonl"
    f.write_text(
        '{"image": "a.png", "bboxes": [[0, 0, 10, 10], [20, 20, 30, 30]]}\n'
        '{"image": "b.png", "bbox": null}\n'
        '{"image": "c.png", "bbox": [5, 5, 9, 9], "partial": true}\n'
    )
    return read_labels(f)


def test_a_folder_of_log_folders_names_them(frames, tmp_path):
    import shutil

    folder, _ = frames
    tree = tmp_path / "logs"
    for log in ("game1", "game2"):
        shutil.copytree(folder, tree / log)
    for cmd in (
        ["score-detections", tree],
        ["calibrate-colors", tree, tmp_path, "--out", tmp_path / "c.yaml"],
    ):
        r = run(*cmd)
        assert r.exit_code == 1 and "Traceback" not in r.output
        assert f"{tree}: no images here, but 2 subfolder(s) hold some (game1, game2)" in r.output
    empty = tmp_path / "empty"
    empty.mkdir()
    r = run("score-detections", empty)
    assert r.exit_code == 1 and f"{empty}: no .png, .jpg, .yuv or .yuyv images" in r.output


def test_labels_that_match_no_image_report_na_and_warn(frames, tmp_path):
    folder, _ = frames
    lab = tmp_path / "other.jsonl"
    lab.write_text('{"image": "nosuch.png", "bbox": [0, 0, 5, 5]}\n')
    r = run("score-detections", folder, "--labels", lab)
    assert "labels: 0 of 4 images have a ball label" in r.stdout
    assert "n/a" in r.stdout and "1.000" not in r.stdout
    assert "no ball label matches an image name" in r.stderr
    assert "labels: 1 labelled image not in the folder (nosuch.png)" in r.stdout


def test_labelled_images_missing_from_the_folder_are_named(frames, tmp_path):
    folder, boxes = frames
    lab = tmp_path / "l.jsonl"
    rows = [{"image": f"f{i}.png", "bbox": b} for i, b in enumerate(boxes)]
    rows += [{"image": f"gone{i}.png", "bbox": None} for i in range(5)]
    lab.write_text("".join(json.dumps(x) + "\n" for x in rows))
    r = run("score-detections", folder, "--labels", lab)
    assert r.exit_code == 0, r.output
    assert (
        "labels: 5 labelled images not in the folder (gone0.png, gone1.png, gone2.png, ...)"
        in r.stdout
    )
    rows = rows[: len(boxes)]
    lab.write_text("".join(json.dumps(x) + "\n" for x in rows))
    assert "not in the folder" not in run("score-detections", folder, "--labels", lab).stdout


def test_naive_method_and_explained_misses(frames, tmp_path):
    folder, boxes = frames
    lab = tmp_path / "l.jsonl"
    # f1's label points elsewhere: a miss with no overlapping candidate
    rows = [{"image": f"f{i}.png", "bbox": b} for i, b in enumerate(boxes)]
    rows[1]["bbox"] = [0, 0, 8, 8]
    lab.write_text("".join(json.dumps(x) + "\n" for x in rows))
    r = run("score-detections", folder, "--labels", lab, "--method", "all", "--explain-misses")
    assert r.exit_code == 0, r.output
    lines = {
        ln.split()[1]: ln.split()
        for ln in r.stdout.splitlines()
        if ln.startswith("ball ") and len(ln.split()) > 10
    }
    assert set(lines) == {"gaussian", "sequential", "naive"}
    assert lines["naive"][5:9] == ["3", "1", "1", "0"]  # TP FP FN TN
    assert "f1.png [0,0,8,8]: no candidate overlapped it" in r.stdout


def test_naive_selects_the_largest_blob(shipped, det):
    cam = camera()
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.rectangle([10, 10, 60, 30], fill=ORANGE)  # a big orange thing off the ground
    u, v, rp = draw_ball(d, cam, (1.0, 0.0, R))
    m = measure_frame(frame_of(np.asarray(img), cam), det, shipped.field, ("ball",))
    cands = m.candidates["ball"]
    naive = select(cands, det.ball, "naive")
    gauss = select([Candidate(c.bbox, c.pixels, c.measured) for c in cands], det.ball, "gaussian")
    assert naive.bbox[:2] == (10, 10) and naive.pixels == max(c.pixels for c in cands)
    assert abs((gauss.bbox[0] + gauss.bbox[2]) / 2 - u) < 2


def test_an_image_over_the_pixel_limit_is_refused_and_the_rest_scored(frames):
    folder, _ = frames
    png_header(folder / "f9.png", 60000, 60000)
    png_header(folder / "f8.png", 5000, 4000)
    r = run("score-detections", folder, "--max-pixels", 16_000_000)
    assert r.exit_code == 1 and "Traceback" not in r.output
    assert "f8.png: 5000 x 4000 pixels is over the limit" in r.stderr
    assert "f9.png: the header claims an image far over any pixel limit" in r.stderr
    assert "detector default: 6 images, 2 unreadable" in r.stdout
    assert "ball          gaussian          4        4" in r.stdout
    r = run("score-detections", folder, "--max-pixels", 10)  # every image refused
    assert r.exit_code == 1 and "no image could be scored: nothing to report" in r.stdout
    assert "gaussian" not in r.stdout


def test_pose_option_and_the_default_camera_is_reported(frames):
    folder, _ = frames
    (folder / "f0.json").unlink()
    r = run("score-detections", folder)
    assert "1 of 4 images had no camera pose in a sidecar: the detector's default camera" in (
        r.stdout
    )
    r = run("score-detections", folder, "--pose", "none", "--out", folder.parent / "o.jsonl")
    assert "4 of 4 images: no camera pose" in r.stdout
    rows = [json.loads(x) for x in (folder.parent / "o.jsonl").read_text().splitlines()]
    feats = rows[1]["candidates"][0]["features"]
    assert feats["world_height"]["value"] is None and feats["field_distance"]["value"] is None


def test_detector_by_path(frames, tmp_path):
    folder, _ = frames
    r = run("score-detections", folder, "--detector", REPO / "detectors" / "default.yaml")
    assert r.exit_code == 0 and "detector default:" in r.stdout
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        (REPO / "detectors" / "default.yaml")
        .read_text()
        .replace("color: orange", "color: orang", 1)
    )
    r = run("score-detections", folder, "--detector", bad)
    assert r.exit_code == 1 and "unknown colour class 'orang'" in r.output
    text = (REPO / "detectors" / "default.yaml").read_text()
    # a file given by its path gets the checks a tree gives it: feature names, value ranges
    for old, new, problem in (
        ("name: orange_fraction,", "name: orange_fractoin,", "did you mean 'orange_fraction'?"),
        ("min_dt: 0.03", "min_dt: 0.9", "min_dt 0.9 s is above max_dt"),
        ("mean: [104.83,", "mean: [300,", "[300.0, 69.4, 188.55]: Y, U and V are code values"),
    ):
        assert old in text, old
        bad.write_text(text.replace(old, new, 1))
        r = run("score-detections", folder, "--detector", bad)
        assert r.exit_code == 1 and problem in r.output and f"{bad.name}:" in r.output, r.output


def fm(name, frame=None, time=None):
    return FrameMeasurement(name, frame, time, "sidecar", (320, 240), {})


def test_velocity_only_within_one_sequence_and_the_interval():
    fps = 30.0
    assert frame_interval(fm("log_001.png", 1), fm("log_002.png", 2), fps) == pytest.approx(1 / 30)
    assert frame_interval(fm("log_001.png", 1), fm("log_009.png", 9), fps) is None  # a gap
    assert frame_interval(fm("a_001.png", 1), fm("b_002.png", 2), fps) is None  # other log
    assert frame_interval(fm("x.png"), fm("y.png"), fps) is None  # no time
    assert frame_interval(fm("s1.png", time=1.0), fm("s2.png", time=1.25), fps) == 0.25
    guessed = FrameMeasurement("log_002.png", 2, None, "default", (320, 240), {})
    assert frame_interval(fm("log_001.png", 1), guessed, fps) is None  # pose from elsewhere
    gate = VelocityGate(min_dt=0.1, max_dt=0.5, position_sd=0.1, position_sd_per_m=0.1)
    now = Measured({}, 2.0, (2.0, 0.0))
    before = Measured({}, 2.0, (1.8, 0.0))
    speed, extra = velocity(now, before, 0.2, gate)
    # 0.2 m in 0.2 s; the position's uncertainty max(0.1, 0.1 x 2 m) = 0.2 m over 0.2 s
    assert speed == pytest.approx(1.0) and extra == pytest.approx(1.0)
    assert velocity(now, before, 0.05, gate) == (None, 0.0)  # too close in time
    assert velocity(now, before, 0.8, gate) == (None, 0.0)  # too far apart
    # with the robot's pose both ways: field positions, the robot's own turn does not count
    turned = Measured({}, 2.0, (0.0, 2.0), field_position=(2.0, 0.0))
    still = Measured({}, 2.0, (2.0, 0.0), field_position=(2.0, 0.0))
    assert velocity(turned, still, 0.2, gate)[0] == pytest.approx(0.0)


def test_the_positions_own_spread_widens_the_velocity_sd():
    gate = VelocityGate(min_dt=0.1, max_dt=0.5, position_sd=0.1, position_sd_per_m=0.1)
    # a logged pose that lags the image put the ball 1.5 m beyond where its width put it: that
    # much of the 1.5 m it "moved" since the last frame may be the pose's
    lagged = Measured({}, 2.9, (2.9, 0.0), spread=1.5)
    before = Measured({}, 1.4, (1.4, 0.0), spread=0.05)
    speed, extra = velocity(lagged, before, 0.2, gate)
    assert speed == pytest.approx(7.5)
    assert extra == pytest.approx((1.5 + 0.05) / 0.2)
    # positions that agree keep the 2013 per-frame tolerance max(0.1, 0.1 x 2.9 m) = 0.29 m
    agreed = Measured({}, 2.9, (2.9, 0.0), spread=0.02)
    assert velocity(agreed, before, 0.2, gate)[1] == pytest.approx(0.29 / 0.2)
    # a previous selection given as a bare position has no spread of its own
    assert velocity(lagged, (1.4, 0.0), 0.2, gate)[1] == pytest.approx(1.5 / 0.2)


def test_history_gives_the_latest_selection_at_least_min_dt_old():
    gate = VelocityGate(min_dt=0.1, max_dt=0.5)
    h = SelectionHistory()
    for i in range(10):
        h.push(i / 30, Measured({}, 1.0, (float(i), 0.0)))
    ref, dt = h.reference(10 / 30, gate)
    assert ref.position == (7.0, 0.0) and dt == pytest.approx(0.1)
    assert h.reference(10.0, gate) == (None, None)


def shaded_ball(det):
    """A ball whose lower half is darker: the orange class's mean chroma at a brightness that
    leaves the class."""
    cam = camera()
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    u, v, rp = draw_ball(d, cam, (1.0, 0.0, R))
    c, table = det.colors["orange"], compile_colors(det.colors)
    k = table.id("orange")
    for y in range(int(c.mean[0]), 0, -2):  # the brightest such shade that leaves the class
        dark = yuv_to_rgb(np.array([[[y, c.mean[1], c.mean[2]]]], np.uint8))
        back = rgb_to_yuv(dark)
        if table.classify(back)[0, 0] != k and table.chroma_near(back, k, 3.0)[0, 0]:
            break
    dark = dark[0, 0]
    d.chord([u - rp, v - rp, u + rp, v + rp], 0, 180, fill=tuple(int(x) for x in dark))
    return np.asarray(img), cam, (u, v, rp)


def test_a_blob_grows_over_the_balls_dark_side(shipped, det):
    rgb, cam, (u, v, rp) = shaded_ball(det)
    field = shipped.field
    strict = det.model_copy(update={"ball": det.ball.model_copy(update={"chroma_tolerance": 0.0})})
    core = measure_frame(frame_of(rgb, cam), strict, field, ("ball",)).candidates["ball"][0]
    grown = measure_frame(frame_of(rgb, cam), det, field, ("ball",)).candidates["ball"][0]
    assert det.ball.chroma_tolerance > 0
    table = compile_colors(det.colors)
    dark = rgb_to_yuv(rgb[int(v + rp / 2) : int(v + rp / 2) + 1, int(u) : int(u) + 1])
    assert table.classify(dark)[0, 0] != table.id("orange")  # outside the class ...
    assert table.chroma_near(dark, table.id("orange"), det.ball.chroma_tolerance)[0, 0]  # ... near
    # the lit half alone ends at the ball's equator; grown, the blob reaches its bottom
    assert core.bbox[3] <= v + 2 and abs(grown.bbox[3] - (v + rp)) <= 2
    assert grown.measured.values["orange_fraction"] > 0.9


def test_a_ball_cut_by_the_border_is_partial_and_ranged_by_the_ground_ray(shipped, det):
    cam = camera()
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    u, v, rp = draw_ball(d, cam, (1.0, 0.64, R))  # cut by the left border
    assert u - rp < 0 < u + rp
    m = measure_frame(frame_of(np.asarray(img), cam), det, shipped.field, ("ball",))
    c = m.candidates["ball"][0].measured
    assert c.partial
    assert c.values["world_height"] is None and c.values["distance_discrepancy"] is None
    # the distance of the ground point under the ball centre the circle fit finds
    assert c.distance == pytest.approx(math.hypot(1.0, 0.64), rel=0.1)


def test_every_shipped_profile_keeps_the_render_example_detected(tmp_path):
    out = tmp_path / "frames"
    r = run(
        "render",
        REPO / "scenes" / "two_balls.yaml",
        "--frames",
        8,
        "--out",
        out,
        "--seed",
        1,
        "--size",
        "320x240",
    )
    assert r.exit_code == 0, r.output
    profiles = sorted(p.stem for p in (REPO / "profiles").glob("*.yaml"))
    assert "eindhoven" in profiles
    # the scene's two balls are equal: either is the ball
    lines = [json.loads(x) for x in (out / "labels.jsonl").read_text().splitlines()]
    both = tmp_path / "both.jsonl"
    both.write_text(
        "".join(
            json.dumps(
                {
                    "image": x["image"],
                    "bboxes": [
                        o["bbox"] for o in x["objects"] if o["kind"] == "ball" and o["bbox"]
                    ],
                }
            )
            + "\n"
            for x in lines
        )
    )
    for name in ["base", *profiles]:
        r = run("--profile", name, "score-detections", out, "--labels", both)
        assert r.exit_code == 0, (name, r.output)
        row = next(ln.split() for ln in r.stdout.splitlines() if ln.startswith("ball "))
        tp, fp, fn = int(row[5]), int(row[6]), int(row[7])
        assert tp >= 7 and fp == 0 and fn <= 1, (name, row)


def test_detector_new_writes_a_valid_detector(tree, tmp_path):
    import yaml

    colours = tmp_path / "colours.yaml"
    nao = yaml.safe_load((REPO / "detectors" / "nao2009.yaml").read_text())
    colours.write_text(yaml.safe_dump({"colors": nao["colors"]}))
    r = run(
        "--root",
        tree,
        "detector",
        "new",
        "ours",
        "--colors",
        colours,
        "--from",
        "default",
        "--ball-diameter",
        0.086,
        "--fov",
        "45.07,34.58",
        "--camera-height",
        0.49,
        "--camera-pitch",
        3,
    )
    assert r.exit_code == 0, r.output
    written = yaml.safe_load((tree / "detectors" / "ours.yaml").read_text())
    assert written["ball_diameter"] == 0.086 and written["colors"] == nao["colors"]
    assert written["camera"]["fov"] == pytest.approx([math.radians(45.07), math.radians(34.58)])
    assert written["camera"]["pitch"] == pytest.approx(math.radians(3))
    # the default detector's ball statistics; its robot section needs colour classes not given
    default = yaml.safe_load((REPO / "detectors" / "default.yaml").read_text())
    assert written["ball"]["features"][0]["sd"] == default["ball"]["features"][0]["sd"]
    # ... but not its velocity gate, which fits the renderer's exact 30 fps (min_dt 0.03 s)
    assert default["ball"]["velocity"]["min_dt"] == 0.03
    assert (
        written["ball"]["velocity"]["min_dt"] == 0.1
        and written["ball"]["velocity"]["max_dt"] == 0.5
    )
    assert "robot" not in written and "left out robot" in r.stdout
    assert run("--root", tree, "validate").exit_code == 0
    r = run("--root", tree, "detector", "new", "ours", "--colors", colours)
    assert r.exit_code == 1 and "exists; pass --force" in r.output
    r = run("--root", tree, "detector", "new", "blind", "--colors", colours, "--camera", "unknown")
    assert r.exit_code == 0
    blind = yaml.safe_load((tree / "detectors" / "blind.yaml").read_text())
    assert blind["camera"]["known"] is False and "auto_gain" not in blind
    # the pose-less reach bound's camera height is said, and may be set without a pose
    assert blind["camera"]["height"] == default["camera"]["height"]
    assert f"at most {default['camera']['height']:.3f} m above the ground" in r.stdout
    assert "--camera-height for a taller robot" in r.stdout
    r = run(
        "--root", tree, "detector", "new", "tall", "--colors", colours, "--camera", "unknown",
        "--camera-height", "1.1", "--fov", "70,55",
    )  # fmt: skip
    assert r.exit_code == 0, r.output
    tall = yaml.safe_load((tree / "detectors" / "tall.yaml").read_text())
    assert tall["camera"]["known"] is False and tall["camera"]["height"] == 1.1
    assert tall["camera"]["fov"] == pytest.approx([math.radians(70), math.radians(55)])
    assert "at most 1.100 m above the ground" in r.stdout and "taller robot" not in r.stdout
    r = run("--root", tree, "detector", "new", "lit", "--colors", colours, "--auto-gain")
    assert r.exit_code == 0, r.output
    lit = yaml.safe_load((tree / "detectors" / "lit.yaml").read_text())
    assert lit["auto_gain"] == {"reference": "green"}
    # the 2009 carpet's chroma lies near grey: the file says that the gain will not move
    _, u, v = nao["colors"]["green"]["mean"]
    offset = math.hypot(u - 128, v - 128)
    assert offset < 25
    assert f"lies {offset:.1f} code values from grey" in r.stdout
    chromatic = tmp_path / "chromatic.yaml"
    chromatic.write_text(yaml.safe_dump({"colors": default["colors"]}))
    r = run("--root", tree, "detector", "new", "lit2", "--colors", chromatic, "--auto-gain")
    assert r.exit_code == 0 and "from grey" not in r.stdout, r.output
    # colours fitted to flattened frames keep their lens shading in the detector
    flattened = tmp_path / "flattened.yaml"
    flattened.write_text(
        yaml.safe_dump({"colors": nao["colors"], "lens_shading": {"corner_light": 0.4}})
    )
    r = run("--root", tree, "detector", "new", "vig", "--colors", flattened)
    assert r.exit_code == 0, r.output
    vig = yaml.safe_load((tree / "detectors" / "vig.yaml").read_text())
    assert vig["lens_shading"] == {"corner_light": 0.4} and "lens_shading" not in lit
    frames = tmp_path / "frames"
    frames.mkdir()
    Image.new("RGB", (80, 60), (90, 140, 60)).save(frames / "a.png")
    for name, said in (("vig", True), ("ours", False)):
        r = run("--root", tree, "score-detections", frames, "--detector", name)
        assert r.exit_code == 0, r.output
        assert ("lens shading taken out of every frame (its corners at 40%" in r.stdout) == said
    flattened.write_text(
        yaml.safe_dump({"colors": nao["colors"], "lens_shading": {"corner_light": 1.5}})
    )
    r = run("--root", tree, "detector", "new", "bad", "--colors", flattened)
    assert r.exit_code == 1 and "lens_shading.corner_light" in r.output
    no_carpet = tmp_path / "no_carpet.yaml"
    no_carpet.write_text(yaml.safe_dump({"colors": {"orange": nao["colors"]["orange"]}}))
    r = run("--root", tree, "detector", "new", "y", "--colors", no_carpet, "--auto-gain")
    assert r.exit_code == 1 and "lacks" in r.output and "Traceback" not in r.output
    colours.write_text("nothing: here\n")
    r = run("--root", tree, "detector", "new", "x", "--colors", colours)
    assert r.exit_code == 1 and "no colors: section" in r.output
    # the colours file goes through the loader's limits like every config file
    colours.write_text("colors:\n  orange: [1, 2\n")
    r = run("--root", tree, "detector", "new", "x", "--colors", colours)
    assert r.exit_code == 1 and f"{colours}:3:1: not valid YAML" in r.output
    laughs = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 9)}]\n" for p, c in zip("abcdefg", "bcdefgh")
    )
    colours.write_text(laughs)
    r = run("--root", tree, "detector", "new", "x", "--colors", colours)
    assert r.exit_code == 1 and "VILLA_MAX_YAML_VALUES" in r.output


def test_auto_gain_follows_a_dimmer_or_brighter_hall(det):
    from engine.config.detectors import AutoGain
    from engine.vision.colors import estimate_gain, scaled_colors

    green = det.colors["green"]
    scaled = scaled_colors({"green": green}, 0.6)["green"]
    y, u, v = green.mean
    # by hand: Y and the chroma offsets scale by the gain, covariances by its square
    assert scaled.mean == pytest.approx((0.6 * y, 128 + 0.6 * (u - 128), 128 + 0.6 * (v - 128)))
    assert scaled.covariance[0][0] == pytest.approx(0.36 * green.covariance[0][0])
    rng = np.random.default_rng(0)
    for gain in (0.6, 1.0, 1.4):
        yuv = np.empty((120, 160, 3), np.uint8)
        mean = np.array([gain * y, 128 + gain * (u - 128), 128 + gain * (v - 128)])
        yuv[:] = np.clip(mean + rng.normal(0, 2, (120, 160, 3)), 0, 255)
        assert estimate_gain(yuv, green, AutoGain()) == pytest.approx(gain, abs=0.051)
    # nothing like the carpet in view: no estimate
    assert estimate_gain(np.full((40, 40, 3), 128, np.uint8), green, AutoGain()) == 1.0


def test_a_carpet_near_grey_tells_no_gain():
    from engine.config.detectors import AutoGain, GaussianColor
    from engine.vision.colors import estimate_gain

    # a carpet 10.6 code values from grey (the 2009 log's): a frame of that carpet under 0.6 of
    # the light beside grey walls of brightness 120 - the walls' chroma matches the carpet's
    # prediction within the vote's 3 sd, so they, the larger part, would set the gain (1.43)
    cov = ((60.0, 0.0, 0.0), (0.0, 9.0, 0.0), (0.0, 0.0, 9.0))
    grey = GaussianColor(model="gaussian", mean=(84.0, 120.0, 121.0), covariance=cov)
    yuv = np.empty((120, 160, 3), np.uint8)
    yuv[:, :60] = (round(0.6 * 84), round(128 - 0.6 * 8), round(128 - 0.6 * 7))
    yuv[:, 60:] = (120, 127, 127)
    assert estimate_gain(yuv, grey, AutoGain()) == 1.0
    # the same scene with a chromatic carpet (offset 34 from grey) follows the light
    green = GaussianColor(model="gaussian", mean=(84.0, 104.0, 104.0), covariance=cov)
    yuv[:, :60] = (round(0.6 * 84), round(128 - 0.6 * 24), round(128 - 0.6 * 24))
    assert estimate_gain(yuv, green, AutoGain()) == pytest.approx(0.6, abs=0.051)


def test_auto_gain_reference_must_be_a_colour_class(tree):
    p = tree / "detectors" / "default.yaml"
    p.write_text(
        p.read_text().replace("auto_gain: {reference: green}", "auto_gain: {reference: gren}")
    )
    r = run("--root", tree, "validate")
    assert r.exit_code == 1 and "unknown colour class 'gren'" in r.output and "green" in r.output


def test_the_2012_sequential_checks_each_fail_on_their_own(det):
    from engine.vision.fitness import passes_checks

    checks = det.ball.checks
    assert [c.feature for c in checks] == [
        "orange_fraction",
        "below_green_white_fraction",
        "distance_discrepancy",
        "world_height",
    ]
    good = {
        "orange_fraction": 0.9,
        "below_green_white_fraction": 0.8,
        "distance_discrepancy": 0.05,
        "world_height": 0.0,
        "velocity": 50.0,
    }
    assert passes_checks(good, checks) == (True, None)  # no velocity check in 2012
    for c in checks:
        bad = dict(good)
        bad[c.feature] = (c.min - 0.01) if c.min is not None else (c.max + 0.01)
        assert passes_checks(bad, checks) == (False, c.feature)
    # unavailable passes, not-a-number fails
    assert passes_checks({**good, "world_height": None}, checks) == (True, None)
    assert passes_checks({**good, "world_height": float("nan")}, checks)[0] is False
