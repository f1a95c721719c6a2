"""The renderer, `villa render` and `villa experiment table1`."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from helpers import REPO

from engine.config.scene import BallObject, BoxObject, SceneCamera, SceneConfig, Variation
from engine.scene.render import Renderer
from engine.scene.table1 import EXPERIMENTS, calibrate_for_renders, csv_text, run_experiment
from engine.vision.detect import measure_frame, select
from engine.vision.images import Frame, rgb_to_yuv
from villa_cli.main import cli

QUIET = Variation(gain_sd=0.0, noise_sd=0.0, position_jitter=0.0, angle_jitter=0.0)


def scene(objects, robot=(0.0, 0.0, 0.0), pitch=0.35, variation=QUIET, size=(640, 480)):
    return SceneConfig(
        camera=SceneCamera(robot_pose=robot, joints={"HeadPitch": pitch}, size=size),
        variation=variation,
        objects=objects,
    )


def test_a_rendered_ball_lands_on_the_projected_pixel_with_the_projected_radius(shipped):
    robot = (0.5, -0.3, 0.4)
    ball = (1.9, 0.35)
    r = Renderer(scene([BallObject(name="b", position=ball)], robot=robot), shipped.field)
    f = r.render(np.random.default_rng(0))
    mask = f.ids == 0
    vs, us = np.nonzero(mask)
    centre = (us.mean() + 0.5, vs.mean() + 0.5)
    radius = math.sqrt(mask.sum() / math.pi)
    # by hand: the ball in the robot frame, then the camera frame, then the pinhole
    c, s = math.cos(robot[2]), math.sin(robot[2])
    dx, dy = ball[0] - robot[0], ball[1] - robot[1]
    p_robot = np.array([c * dx + s * dy, -s * dx + c * dy, 0.0325])
    cam = f.camera
    x, y, z = cam.rotation.T @ (p_robot - cam.position)
    k = cam.intrinsics
    u, v = k.cx - k.fx * y / x, k.cy - k.fy * z / x
    dist = float(np.linalg.norm(p_robot - cam.position))
    expected_r = k.fx * math.tan(math.asin(0.0325 / dist))
    # the image of a sphere is an ellipse slightly off its centre's projection: well within 1 px
    assert centre == pytest.approx((u, v), abs=1.0)
    assert radius == pytest.approx(expected_r, abs=1.0)
    assert f.objects[0]["bbox"] == [
        int(us.min()),
        int(vs.min()),
        int(us.max()) + 1,
        int(vs.max()) + 1,
    ]


@pytest.mark.parametrize(
    "robot, pitch",
    [((-1.2, 0.2, 0.1), 0.45), ((3.6, -2.2, -0.6), 0.05)],  # the centre circle; out to the wall
)
def test_the_floor_shows_the_texel_the_ray_through_each_pixel_meets(shipped, robot, pitch):
    from engine.scene.shapes import MATERIALS, field_pose

    r = Renderer(scene([], robot=robot, pitch=pitch), shipped.field, (320, 240))
    f = r.render(np.random.default_rng(0))
    # by hand, in float64: each pixel centre's ray, where it meets z = 0, the texel it lies in
    pose = field_pose(*robot) @ r.camera.pose
    u, v = np.meshgrid(np.arange(320) + 0.5, np.arange(240) + 0.5)
    k = r.k
    ray = np.stack([np.ones_like(u), -(u - k.cx) / k.fx, -(v - k.cy) / k.fy], -1) @ pose[:3, :3].T
    o = pose[:3, 3]
    with np.errstate(divide="ignore"):
        t = -o[2] / ray[..., 2]
    x, y = o[0] + t * ray[..., 0], o[1] + t * ray[..., 1]
    fld, venue = shipped.field, r.scene.venue
    ex, ey = fld.length / 2 + fld.border_strip, fld.width / 2 + fld.border_strip
    walls = (ex + venue.wall_distance, ey + venue.wall_distance)
    floor = (ray[..., 2] < 0) & (abs(x) < walls[0]) & (abs(y) < walls[1])
    carpet = floor & (abs(x) < ex) & (abs(y) < ey)
    col = np.clip(((x + ex) * 100).astype(int), 0, r.venue.texture.shape[1] - 1)
    row = np.clip(((ey - y) * 100).astype(int), 0, r.venue.texture.shape[0] - 1)
    line = carpet & (r.venue.texture[row, col] == venue.lines).all(-1)
    expected = np.where(line, MATERIALS["line"], MATERIALS["carpet"])
    expected = np.where(carpet, expected, np.where(floor, MATERIALS["floor"], -1))
    seen = np.where(
        np.isin(f.material, [MATERIALS[m] for m in ("carpet", "line", "floor")]),
        f.material.astype(int),
        -1,
    )
    assert (expected == MATERIALS["line"]).sum() > 500  # lines in view
    # the warp rounds in double precision: a pixel whose centre lies within ~1e-6 of a texel
    # edge may show the neighbouring texel; allow 1 in 10,000 pixels
    goals = f.ids == -2  # the posts stand in front of some of the floor
    assert (seen != expected)[~goals].sum() <= 8
    wall = f.material == MATERIALS["wall"]
    assert not (wall & floor).any() and wall.any() == (pitch < 0.1)


def test_boxes_show_on_the_pixels_whose_ray_meets_them(shipped):
    """Each pixel's object against a float64 slab test of its centre's ray: a yawed box, one
    behind it, and one so near and wide that it spans the image's full width (its window is
    whole rows)."""
    from engine.scene.shapes import field_pose

    boxes = [
        ((1.6, 0.1), (0.3, 0.4, 0.5), 0.6),
        ((2.4, -0.1), (0.5, 0.8, 0.3), -0.3),
        ((0.45, 0.0), (0.2, 3.0, 0.12), 0.0),
    ]
    objects = [
        BoxObject(name=f"b{i}", position=p, size=size, yaw=yaw, colour=(200, 30, 30))
        for i, (p, size, yaw) in enumerate(boxes)
    ]
    r = Renderer(scene(objects, pitch=0.4), shipped.field, (320, 240))
    f = r.render(np.random.default_rng(0))
    pose = field_pose(0.0, 0.0, 0.0) @ r.camera.pose
    u, v = np.meshgrid(np.arange(320) + 0.5, np.arange(240) + 0.5)
    k = r.k
    ray = np.stack([np.ones_like(u), -(u - k.cx) / k.fx, -(v - k.cy) / k.fy], -1) @ pose[:3, :3].T
    o = pose[:3, 3]
    nearest = np.full(u.shape, np.inf)
    expected = np.full(u.shape, -1)
    for i, ((x, y), size, yaw) in enumerate(boxes):
        c, s_ = math.cos(yaw), math.sin(yaw)
        axes = np.array([[c, s_, 0.0], [-s_, c, 0.0], [0.0, 0.0, 1.0]])  # field -> box frame
        lo = axes @ (o - np.array([x, y, size[2] / 2]))
        ld = ray @ axes.T
        with np.errstate(divide="ignore", invalid="ignore"):
            t1 = (-np.array(size) / 2 - lo) / ld
            t2 = (np.array(size) / 2 - lo) / ld
        t_in = np.minimum(t1, t2).max(-1)
        t_out = np.maximum(t1, t2).min(-1)
        hit = (t_in <= t_out) & (t_in > 0) & (t_in < nearest)
        nearest[hit], expected[hit] = t_in[hit], i
    for i in range(3):
        assert (expected == i).sum() > 300  # each box in view
    assert (expected == 2).any(axis=0).all()  # the near box spans every column
    # float32 rays: a pixel whose centre's ray grazes an edge may fall either way
    assert (np.where(f.ids >= 0, f.ids, -1) != expected).sum() <= 8


def test_same_seed_same_images(shipped):
    sc = scene([BallObject(position=(1.5, 0.0), velocity=(0.3, 0.0))], variation=Variation())
    a = [
        f.rgb
        for f in (
            Renderer(sc, shipped.field, (160, 120)).render(np.random.default_rng(5), t)
            for t in (0.0, 0.1)
        )
    ]
    b = [
        f.rgb
        for f in (
            Renderer(sc, shipped.field, (160, 120)).render(np.random.default_rng(5), t)
            for t in (0.0, 0.1)
        )
    ]
    c = Renderer(sc, shipped.field, (160, 120)).render(np.random.default_rng(6)).rgb
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c)


def test_pipeline_finds_the_ball_and_rejects_off_field_orange_clutter(shipped):
    robot = (3.0, 1.0, 0.0)
    sc = scene(
        [
            BallObject(name="ball", position=(4.3, 0.9)),
            BoxObject(
                name="shirt", position=(6.5, 1.4), size=(0.3, 0.3, 0.35), colour=(255, 110, 0)
            ),
        ],
        robot=robot,
        pitch=0.25,
        variation=Variation(),
    )
    r = Renderer(sc, shipped.field)
    f = r.render(np.random.default_rng(1))
    boxes = {o["name"]: o["bbox"] for o in f.objects}
    assert boxes["shirt"] is not None  # the clutter is in view
    vf = Frame("x", rgb_to_yuv(f.rgb), r.k, f.camera, "sidecar", robot_pose=robot)
    det = shipped.detector
    cands = measure_frame(vf, det, shipped.field, ("ball",)).candidates["ball"]
    best = select(cands, det.ball, "gaussian")
    bx = boxes["ball"]
    assert best is not None and abs(best.bbox[0] - bx[0]) <= 2 and abs(best.bbox[1] - bx[1]) <= 2
    sx = boxes["shirt"]
    in_shirt = [
        c
        for c in cands
        if c.bbox[0] >= sx[0] - 1
        and c.bbox[2] <= sx[2] + 1
        and c.bbox[1] >= sx[1] - 1
        and c.bbox[3] <= sx[3] + 1
    ]
    assert in_shirt and not any(c.accepted for c in in_shirt)
    assert all(c.measured.values["field_distance"] > 1.0 for c in in_shirt)


@pytest.mark.slow
def test_table1_shows_what_the_paper_shows(shipped):
    det = calibrate_for_renders(shipped.detector, shipped.field, 0)
    rows = {e: run_experiment(e, det, shipped.field, 40, i) for i, e in enumerate(EXPERIMENTS)}
    assert abs(rows["baseline"].p_g - 0.5) < 0.35  # close to even
    for e in ("velocity", "height", "size"):
        assert rows[e].p_g > 0.99 and rows[e].left_selected > 0.95
    # the baseline balls score high and tightly; the 2012 checks reject the soccer ball, have no
    # velocity check (no stickiness) and take the raised ball now and then
    base = rows["baseline"].stats
    assert min(base[0], base[2]) >= 0.8 and max(base[1], base[3]) <= 0.08
    assert rows["height"].stats[2] >= 0.5
    assert rows["size"].p_s >= 0.95 and rows["velocity"].p_s <= 0.9
    assert 0.6 <= rows["height"].p_s <= 1.0
    text = csv_text(list(rows.values()))
    assert text.splitlines()[0] == (
        "experiment,mu_left,sd_left,mu_right,sd_right,p_g,left_selected,p_s"
    )
    assert [ln.split(",")[0] for ln in text.splitlines()[1:]] == list(EXPERIMENTS)


def test_villa_render_writes_what_score_detections_reads(tmp_path):
    out = tmp_path / "frames"
    r = CliRunner().invoke(
        cli,
        [
            "render",
            str(REPO / "scenes" / "two_balls.yaml"),
            "--frames",
            "3",
            "--out",
            str(out),
            "--size",
            "320x240",
            "--seed",
            "2",
        ],
    )
    assert r.exit_code == 0, r.output
    assert sorted(p.name for p in out.glob("*.png")) == [f"frame_000{i}.png" for i in range(3)]
    side = json.loads((out / "frame_0001.json").read_text())
    assert side["frame"] == 1 and side["time"] == pytest.approx(1 / 30, abs=1e-6)
    assert len(side["camera_pose"]) == 4 and side["robot_pose"] == [1.0, 0.0, 0.0]
    labels = [json.loads(x) for x in (out / "labels.jsonl").read_text().splitlines()]
    assert labels[0]["bbox"] is not None and labels[0]["objects"][0]["name"] == "left"
    r = CliRunner().invoke(
        cli, ["score-detections", str(out), "--labels", str(out / "labels.jsonl")]
    )
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(
        cli,
        [
            "fit-detector",
            str(out / "labels.jsonl"),
            "--images",
            str(out),
            "--out",
            str(tmp_path / "fit.yaml"),
        ],
    )
    assert r.exit_code == 0, r.output


def test_bad_scene_file_is_reported_with_its_line(tmp_path):
    bad = tmp_path / "s.yaml"
    bad.write_text(
        "objects:\n  - {kind: ball, position: [1, 0]}\n  - {kind: bal, position: [2, 0]}\n"
    )
    r = CliRunner().invoke(cli, ["render", str(bad), "--out", str(tmp_path / "o")])
    assert r.exit_code == 1 and "s.yaml:3:" in r.stderr and "objects[1]" in r.stderr


@pytest.mark.slow  # renders and scores the four experiments
def test_experiment_table1_cli(tmp_path):
    r = CliRunner().invoke(
        cli, ["experiment", "table1", "--frames", "10", "--out", str(tmp_path), "--size", "160x120"]
    )
    assert r.exit_code == 0, r.output
    assert "paper" in r.stdout and "0.7291" in r.stdout
    assert (tmp_path / "table1.png").read_bytes()[:4] == b"\x89PNG"
    assert len((tmp_path / "table1.csv").read_text().splitlines()) == 5


@pytest.mark.parametrize(
    "camera, problem",
    [
        ("size: [100000, 100000]", "size 100000 x 100000 is 10000 MP, more than a camera frame"),
        ("size: [0, 480]", "camera.size[0]: Input should be greater than or equal to 2"),
        ("fov: [0deg, 40deg]", "camera.fov[0]: Input should be greater than 0"),
        ("fov: [200deg, 40deg]", "camera.fov[0]: Input should be less than 3.1416"),
        ("camera_pose: [[1, 0], [0, 1]]", "camera_pose must be a 4x4 matrix"),
        (
            "camera_pose: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 0, 1]]",
            "rotation must be orthonormal and right-handed",
        ),
        (
            "camera_pose: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.5], [0, 0, 1, 1]]",
            "its last row 0 0 0 1",
        ),
    ],
)
def test_a_camera_no_renderer_can_have_is_refused_in_one_line(tmp_path, camera, problem):
    scene = tmp_path / "s.yaml"
    scene.write_text(f"camera:\n  {camera}\nobjects: []\n")
    r = CliRunner().invoke(cli, ["render", str(scene), "--frames", "1", "--out", str(tmp_path)])
    assert r.exit_code == 1 and problem in r.output and "internal error" not in r.output


def test_a_render_size_over_a_camera_frame_is_a_usage_error(tmp_path):
    args = ["render", str(REPO / "scenes" / "two_balls.yaml"), "--out", str(tmp_path)]
    r = CliRunner().invoke(cli, [*args, "--size", "9000x9000"])
    assert r.exit_code == 2 and "'9000x9000' is 81 MP, more than a camera frame" in r.output


def test_colours_beyond_a_byte_are_refused_by_line(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("objects:\n  - {kind: robot, position: [1, 0], jersey: [300, 0, 0]}\n")
    r = CliRunner().invoke(cli, ["render", str(scene), "--frames", "1", "--out", str(tmp_path)])
    assert r.exit_code == 1 and "s.yaml:2:" in r.output
    assert "objects[0].jersey[0]: Input should be less than or equal to 255, got 300" in r.output
