"""The field boundary in the image and the ball's share above it: clutter beyond the carpet is
told from a ball on it without a camera pose."""

import math

import numpy as np
import pytest
from PIL import Image, ImageDraw
from test_vision import R, draw_ball, project

from engine.config.detectors import Feature
from engine.kinematics import CameraModel, Intrinsics
from engine.vision.calibrate import fit_features
from engine.vision.detect import measure_frame, select
from engine.vision.field_boundary import (
    FieldBoundary,
    field_boundary,
    sample_grid,
    share_above,
)
from engine.vision.images import Frame, rgb_to_yuv

ORANGE, GREEN, WHITE, WALL = (255, 110, 0), (40, 140, 40), (250, 250, 250), (190, 150, 110)
K = Intrinsics.from_fov(math.radians(60.97), math.radians(47.64), 640, 480)


def boundary_of(carpet, field):
    """`field_boundary` of whole-image carpet and field-colour masks."""
    h, w = carpet.shape
    x, y = sample_grid(w, h)
    return field_boundary(np.stack([carpet[y, x], field[y, x]], -1).view(np.uint8), x, h)


def edge(x):
    """A convex carpet edge (image rows grow downward): highest at the middle column."""
    return 60 + 0.002 * (x - 160) ** 2


@pytest.mark.parametrize("coverage, tolerance", [(1.0, 1.0), (0.35, 3.0)])
def test_the_boundary_follows_a_convex_edge_and_bridges_what_stands_before_it(coverage, tolerance):
    """A class that takes all the carpet gives its edge to within a pixel, one that takes a
    third of a dim carpet's pixels to within 3 px."""
    h, w = 240, 320
    rng = np.random.default_rng(3)
    rows, cols = np.mgrid[:h, :w]
    carpet = rows >= edge(cols)
    green = carpet & (rng.random((h, w)) < coverage)
    lines = np.zeros((h, w), bool)
    lines[:60, 200:] = True  # a white wall above the carpet on the right: not the field
    robot = (cols >= 100) & (cols < 140) & (rows >= 30) & (rows < 120)  # hides the edge
    green &= ~robot
    b = boundary_of(green, green | lines)
    assert b is not None
    for c in range(10, 311, 10):
        assert b.highest(c, c) == pytest.approx(edge(c), abs=tolerance), c
    assert b.density == pytest.approx(coverage, abs=0.05)
    # where nothing but the sky shows, there is no boundary to judge by
    assert boundary_of(np.zeros_like(green), lines) is None


def test_a_carpet_reaching_the_image_top_puts_the_boundary_out_of_view():
    green = np.ones((240, 320), bool)
    b = boundary_of(green, green)
    assert b is not None and b.highest(0, 319) < -200


def test_an_edge_above_the_image_lifts_no_column_beside_it():
    """The carpet goes on above the image's top on the left (columns 0-99) and shows its far
    edge at row 20 further right: clutter at the top on the right stands above that edge, and
    a ball at the top on the left is below an edge it cannot see."""
    h, w = 240, 320
    rows, cols = np.mgrid[:h, :w]
    green = (cols < 100) | (rows >= 20)
    b = boundary_of(green, green)
    assert b is not None
    # the chord from the columns that see the carpet at the top to those that see the edge
    # lies between rows 0 and 20, not far above the image
    for c in range(120, 311, 20):
        assert 0.0 <= b.highest(c, c) <= 20.0 + 1.0, c
    assert share_above(b, 250, 8, 8) > 0.7  # rows 0-16, the edge at 20: above it
    assert share_above(b, 40, 8, 8) == 0.0  # the carpet goes on above the image here
    assert b.highest(30, 50) == -math.inf


def test_columns_that_see_no_field_tell_nothing_of_the_edge():
    """A middle stretch of columns (120-199) shows no field at all (something dark in front of
    the camera): a candidate there has no boundary to be judged by, its neighbours do."""
    h, w = 240, 320
    rows, cols = np.mgrid[:h, :w]
    green = (rows >= 60) & ((cols < 120) | (cols >= 200))
    b = boundary_of(green, green)
    assert b is not None
    assert b.highest(150, 170) is None and share_above(b, 160, 40, 10) is None
    assert b.highest(40, 60) == pytest.approx(60.0, abs=2.0)  # ROW_STEP


def test_share_of_a_circle_above_the_boundary():
    flat = FieldBoundary(np.array([0.0, 320.0]), np.array([100.0, 100.0]), 5.0, 1.0)
    assert share_above(flat, 160, 80, 10) == 1.0  # rows 70-90: wholly above row 100
    assert share_above(flat, 160, 100, 10) == pytest.approx(0.5)
    assert share_above(flat, 160, 120, 10) == 0.0
    assert share_above(None, 160, 80, 10) is None
    # a column beside the candidate that sees the carpet higher up speaks for it (a ball that
    # hides the edge behind itself); one three diameters away does not
    peak = FieldBoundary(np.array([0.0, 150.0, 320.0]), np.array([100.0, -240.0, 100.0]), 5, 1)
    assert share_above(peak, 140, 80, 10) == 0.0
    far = FieldBoundary(np.array([0.0, 200.0, 320.0]), np.array([100.0, 80.0, 100.0]), 5, 1)
    expected = (np.interp(140, [0, 200], [100, 80]) - 80) / 20  # the highest row within reach
    assert expected == pytest.approx(0.3)
    assert share_above(far, 120, 90, 10) == pytest.approx(expected)


def test_a_cut_blobs_share_above_the_boundary_is_judged_beside_what_it_shows():
    """A cut blob's fitted circle may be far wider than what it shows: the carpet going on
    above the image's top 340 px to its left does not speak for a strip at the top right that
    shows only columns 400-639 (its width either side: from column 161), above an edge at row
    20 there."""
    flat = np.array([0.0, 640.0]), np.array([20.0, 20.0])
    edge = FieldBoundary(*flat, 20.0, 1.0, above=np.array([60.0]))
    cx, cy, r = 520.0, -560.0, 600.0  # the circle through a strip 240 px wide, rows 0-20
    assert share_above(edge, cx, cy, r) == 0.0  # its diameter either side reaches column 60
    expected = (20.0 - (cy - r)) / (2 * r)
    assert share_above(edge, cx, cy, r, (400.0, 639.0)) == pytest.approx(expected)
    # a narrower visible extent never widens the circle's own reach
    assert share_above(edge, 520, 30, 5, (0.0, 639.0)) == share_above(edge, 520, 30, 5)


def test_without_a_pose_an_orange_strip_along_the_image_top_beyond_the_carpet_is_no_ball(
    det, shipped
):
    """The hall's orange floor seen as a strip along the top right, above the carpet's edge
    (a wall above it from column 100), while on the left the carpet goes on above the image:
    no ball. A ball the image's top cuts on the carpet there keeps its share 0."""
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.rectangle([100, 0, 639, 6], fill=WALL)
    d.polygon([(400, 0), (639, 0), (639, 8), (400, 6)], fill=ORANGE)
    d.ellipse([30, -12, 60, 18], fill=ORANGE)
    frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    cands = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    strip = next(c for c in cands if c.bbox[0] >= 390)
    ball = next(c for c in cands if c.bbox[0] < 100)
    assert strip.measured.partial and ball.measured.partial
    assert strip.measured.values["above_field_boundary"] > 0.9
    assert ball.measured.values["above_field_boundary"] == 0.0
    assert select([strip], det.ball, "gaussian") is None
    assert select(cands, det.ball, "gaussian") is ball


def hall(ball=True, chair=True):
    """A frame without a pose: a wall above the carpet (edge at row 150), an orange chair
    standing on the floor beyond it, and an orange ball on the carpet."""
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.rectangle([0, 0, 639, 149], fill=WALL)
    if chair:
        d.rectangle([420, 70, 470, 140], fill=ORANGE)
    if ball:
        d.ellipse([185, 285, 215, 315], fill=ORANGE)
    return Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")


def test_without_a_pose_clutter_beyond_the_carpet_loses_to_a_ball_and_alone_is_no_ball(
    det, shipped
):
    cands = measure_frame(hall(), det, shipped.field, ("ball",)).candidates["ball"]
    chair = next(c for c in cands if c.bbox[0] >= 400)
    ball = next(c for c in cands if c.bbox[0] < 400)
    assert chair.measured.values["above_field_boundary"] == 1.0
    assert ball.measured.values["above_field_boundary"] == 0.0
    assert select(cands, det.ball, "gaussian") is ball
    # alone, the chair is no ball: the boundary's factor, exp(-(1 / 0.3)^2 / 2), rejects it
    # where the other features, a rectangle's colour and shape, would have let it pass
    [alone] = measure_frame(hall(ball=False), det, shipped.field, ("ball",)).candidates["ball"]
    assert select([alone], det.ball, "gaussian") is None
    factor = {s.name: s.factor for s in alone.scores}
    assert factor["above_field_boundary"] == pytest.approx(math.exp(-0.5 / 0.3**2), rel=1e-6)
    del factor["above_field_boundary"]
    others = math.prod(f for f in factor.values() if f is not None)
    assert others > det.ball.threshold


def test_with_the_robots_field_pose_the_boundary_and_the_distance_outside_judge_together(
    det, shipped
):
    """The field pose adds the distance outside the carpet; the image's boundary still judges
    (a blob of the floor beyond the carpet whose ray meets the ground at the carpet's edge)."""
    pose = np.eye(4)
    pose[2, 3] = 0.5
    cam = CameraModel(K, pose)
    frame = hall()
    for robot_pose in (None, (0.0, 0.0, 0.0)):
        f = Frame("x.png", frame.yuv, K, cam, "test", robot_pose=robot_pose)
        cands = measure_frame(f, det, shipped.field, ("ball",)).candidates["ball"]
        assert {c.measured.values["above_field_boundary"] for c in cands} == {0.0, 1.0}
        placed = [c.measured.values["field_distance"] is not None for c in cands]
        assert placed == [robot_pose is not None] * len(cands)


@pytest.mark.parametrize("name", ["above_field_boundary", "width_distance_excess"])
def test_fitting_keeps_the_template_sd_of_the_boundary_features(name):
    template = [
        Feature(name="circle_deviation", mean=0.0, sd=0.3, one_sided="below"),
        Feature(name=name, mean=0.0, sd=0.3, one_sided="below"),
    ]
    samples = {"circle_deviation": [0.1, 0.1, 0.1], name: [0.0, 0.0, 0.0]}
    fitted = {e["name"]: e for e in fit_features(samples, template)}
    assert fitted["circle_deviation"]["sd"] == pytest.approx(0.1)  # rms from the bound
    assert fitted[name]["sd"] == 0.3  # true balls all at 0 say nothing


def test_a_blob_the_field_pose_cannot_place_is_judged_by_the_boundary(det, shipped):
    """With the robot's field pose, an orange chair cut by the image's top edge above the
    horizon has no point on the ground (its width says nothing, its centre's ray meets no
    floor), so no distance outside the carpet judges it: the image's field boundary does (the
    chair lies wholly above it); the ball on the carpet is judged by both."""
    pose = np.eye(4)
    pose[2, 3] = 0.5  # level camera: the horizon is the image's middle row
    cam = CameraModel(K, pose)
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.rectangle([0, 0, 639, 149], fill=WALL)
    d.rectangle([420, 0, 500, 80], fill=ORANGE)  # cut by the top edge
    draw_ball(d, cam, (1.5, 0.4, R))
    f = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, cam, "test", robot_pose=(0.0, 0.0, 0.0))
    cands = measure_frame(f, det, shipped.field, ("ball",)).candidates["ball"]
    chair = next(c for c in cands if c.bbox[0] >= 400)
    ball = next(c for c in cands if c.bbox[0] < 400)
    assert chair.measured.partial and chair.measured.values["field_distance"] is None
    assert chair.measured.values["above_field_boundary"] == 1.0
    assert ball.measured.values["above_field_boundary"] == 0.0
    assert ball.measured.values["field_distance"] == 0.0
    assert select([chair], det.ball, "gaussian") is None
    assert select(cands, det.ball, "gaussian") is ball


def pitched(pitch: float, height: float = 0.5) -> CameraModel:
    """A camera `height` m up, pitched down by `pitch` rad (x forward, y left, z up)."""
    c, s = math.cos(pitch), math.sin(pitch)
    pose = np.eye(4)
    pose[:3, :3] = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    pose[2, 3] = height
    return CameraModel(K, pose)


def carpet_to(cam: CameraModel, far: float = 6.0) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    """Carpet up to `far` m ahead of the camera, a wall above its edge."""
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.rectangle([0, 0, 639, int(project(cam, (far, 0.0, 0.0))[1])], fill=WALL)
    return img, d


@pytest.mark.parametrize("pitch", [0.1, 0.3, 0.5])
def test_without_a_pose_a_ball_on_the_carpet_is_within_the_reach_its_row_allows(
    det, shipped, pitch
):
    """A ball on the ground is never farther than its dip below the field boundary allows,
    whatever the head's pitch (the boundary lies below the horizon): nothing to penalise."""
    cam = pitched(pitch)
    for dist in (0.6, 1.0, 2.0, 3.0):
        img, d = carpet_to(cam)
        u, v, _ = project(cam, (dist, 0.2, R))
        if not 40 < v < 440:
            continue
        draw_ball(d, cam, (dist, 0.2, R))
        frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
        [ball] = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
        assert ball.measured.values["width_distance_excess"] == 0.0, (pitch, dist)


@pytest.mark.parametrize("arm", [False, True])
def test_without_a_pose_a_speck_too_small_for_its_row_is_no_ball(det, shipped, arm):
    """Low in the image the ground is near: a 65 mm ball there is big. A 6 px orange speck at
    row 419 is about 5 m away by its width, where the ground at that row is within about 1 m
    of a camera at most 0.523 m up; the excess rejects it where its colour and shape would let
    it pass. The same with the robot's own arm across the image just above it (rows 300-410):
    the carpet goes on behind the arm, and its top is still the carpet's far edge."""
    cam = pitched(0.3)
    img, d = carpet_to(cam)
    if arm:
        d.rectangle([150, 300, 500, 410], fill=WALL)
    d.ellipse([300, 416, 306, 422], fill=ORANGE)
    frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [speck] = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    # by hand: the centre's ray dips below the carpet edge's row by at least a; the ball's
    # centre is R above the ground, the camera at most the detector's `height` up
    edge = project(cam, (6.0, 0.0, 0.0))[1]
    a = math.atan((419 - K.cy) / K.fy) - math.atan((edge - K.cy) / K.fy)
    reach = (det.camera.height - R) / math.sin(a)
    far = speck.measured.distance  # by its width
    assert reach < 1.0 and far > 4.0
    expected = (far - reach) / (far + reach)
    assert speck.measured.values["width_distance_excess"] == pytest.approx(expected, abs=0.01)
    assert select([speck], det.ball, "gaussian") is None
    factor = {s.name: s.factor for s in speck.scores}
    assert factor["width_distance_excess"] == pytest.approx(
        math.exp(-0.5 * (expected / 0.4) ** 2), abs=0.02
    )
    del factor["width_distance_excess"]
    assert math.prod(f for f in factor.values() if f is not None) > det.ball.threshold


def test_a_speck_cut_by_the_image_bottom_may_be_a_near_balls_edge(det, shipped):
    """A blob cut by the border, less than half of it in view, may be the edge of a big ball:
    its width bounds nothing."""
    img, d = carpet_to(pitched(0.3))
    d.ellipse([300, 476, 308, 484], fill=ORANGE)
    frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [cut] = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    assert cut.measured.partial
    assert cut.measured.values["width_distance_excess"] is None


def test_a_speck_cut_by_the_image_bottom_with_its_centre_in_view_is_too_small(det, shipped):
    """Most of an 8 px speck above the image's bottom edge (centre row 476): its outline's
    circle gives its size, about 4.4 m away by it, where the ground at that row is within
    1 m; the excess (by hand, from the drawn radius) rejects it."""
    cam = pitched(0.3)
    img, d = carpet_to(cam)
    d.ellipse([300, 472, 308, 480], fill=ORANGE)
    frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [cut] = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    assert cut.measured.partial
    edge = project(cam, (6.0, 0.0, 0.0))[1]
    a = math.atan((476 - K.cy) / K.fy) - math.atan((edge - K.cy) / K.fy)
    reach = (det.camera.height - R) / math.sin(a)
    far = R / math.sin(math.atan(4.0 / K.fx))
    expected = (far - reach) / (far + reach)
    assert reach < 1.0 and far > 4.0
    assert cut.measured.values["width_distance_excess"] == pytest.approx(expected, abs=0.05)
    assert select([cut], det.ball, "gaussian") is None


def test_a_white_wall_above_the_carpet_is_no_carpet_for_the_reach(det, shipped):
    """A far ball just below the carpet's edge, a white wall above it and a green banner 13 px
    tall along the image's top (which lifts the field boundary's hull to the top): the reach
    is taken from the carpet's own colour above the ball, and a green stretch that short
    beyond a wall is not the carpet, so the far ball is not called too small."""
    cam = pitched(0.05)
    img, d = carpet_to(cam, far=7.0)
    d.rectangle([0, 0, 639, int(project(cam, (7.0, 0.0, 0.0))[1])], fill=WHITE)
    d.rectangle([0, 0, 639, 12], fill=GREEN)
    draw_ball(d, cam, (4.0, -0.3, R))
    frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [ball] = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    assert ball.measured.values["width_distance_excess"] == 0.0
    assert select([ball], det.ball, "gaussian") is ball


def test_a_ball_below_the_robots_own_arm_is_within_its_reach(det, shipped):
    """A ball 1 m ahead seen just below the robot's own arm (across the image above it): the
    carpet behind the arm is still carpet, below the horizon, so the ball keeps no excess."""
    cam = pitched(0.3)
    img, d = carpet_to(cam)
    top = project(cam, (1.0, 0.2, 2 * R))[1]
    d.rectangle([0, int(top) - 120, 639, int(top) - 8], fill=WALL)
    draw_ball(d, cam, (1.0, 0.2, R))
    frame = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [ball] = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    assert ball.measured.values["width_distance_excess"] == 0.0
    assert select([ball], det.ball, "gaussian") is ball


def dull_carpet_detector(det):
    """The shipped detector with about the 2009 log's carpet class (`detectors/nao2009.yaml`):
    a dull carpet whose class takes grey."""
    from engine.config.detectors import GaussianColor

    dull = GaussianColor(
        model="gaussian",
        mean=(92.6, 120.6, 122.5),
        covariance=((865.0, 0.0, 27.0), (0.0, 20.5, 12.1), (27.0, 12.1, 23.9)),
    )
    colors = {"orange": det.colors["orange"], "green": dull, "white": det.colors["white"]}
    return det.model_copy(update={"colors": colors})


def test_a_dull_carpet_class_that_takes_grey_finds_the_carpet_by_the_frames_own_colour(
    det, shipped
):
    """A dull carpet (the 2009 camera's: chroma 10 and 8 code values from grey) fitted with a
    class wide enough to take grey: a grey wall above the carpet is carpet to the class, so by
    the class alone the carpet would reach the image's top. The frame's own carpet colour tells
    the wall from it, and the boundary lies at the wall's foot (row 80)."""
    from engine.vision.colors import compile_colors
    from engine.vision.detect import frame_scene
    from engine.vision.field_boundary import takes_grey
    from engine.vision.images import yuv_to_rgb

    dull_det = dull_carpet_detector(det)
    h, w, wall_foot = 240, 320, 80
    rng = np.random.default_rng(5)
    yuv = np.empty((h, w, 3))
    yuv[:wall_foot] = (130.0, 126.0, 128.0)  # a grey wall, a little greenish
    yuv[wall_foot:] = (85.0, 117.4, 119.1)  # the carpet
    yuv += rng.normal(0.0, (6.0, 3.0, 3.0), yuv.shape)
    yuv = np.clip(np.rint(yuv), 0, 255).astype(np.uint8)
    rgb = yuv_to_rgb(yuv)
    frame = Frame("x.png", rgb_to_yuv(rgb), Intrinsics.from_fov(1.0, 0.78, w, h), None, "none")
    scene = frame_scene(frame, dull_det, shipped.field)
    table, green = scene.colors, scene.colors.id("green")
    assert takes_grey(table, green)
    # by the class alone: most of the wall is carpet, and the carpet goes on above the image
    on_wall = scene.class_map[:wall_foot] == green
    assert on_wall.mean() > 0.5
    alone = boundary_of(scene.class_map == green, scene.class_map > 0)
    assert alone is not None and alone.highest(0, w - 1) <= 0.0
    # by the frame's own carpet colour: the wall's foot, to within the scan's window and step
    b = scene.boundary
    assert b is not None
    for c in range(20, 301, 40):
        assert b.highest(c, c) == pytest.approx(wall_foot, abs=4.0), c
    # a clearly green class (the shipped one) takes no grey: the frame's colour is not asked
    assert not takes_grey(compile_colors(det.colors), compile_colors(det.colors).id("green"))


@pytest.mark.parametrize("body", [0.2, 0.45, 0.6])
def test_a_grey_robot_filling_the_image_below_the_carpet_does_not_lower_the_boundary(
    det, shipped, body
):
    """The frame's own carpet colour is the median of what a dull class takes: a grey robot's
    body across the image's bottom (up to 60% of the rows, which the dull class takes too)
    widens that colour's spread rather than replacing the carpet, so a ball on the carpet above
    the body is never judged above the boundary."""
    from engine.vision.images import yuv_to_rgb

    dull_det = dull_carpet_detector(det)
    h, w = 240, 320
    yuv = np.empty((h, w, 3))
    yuv[:40] = (130.0, 126.0, 128.0)  # a grey wall
    yuv[40:] = (85.0, 117.4, 119.1)  # the carpet
    yuv[round(h * (1 - body)) :] = (110.0, 125.0, 127.0)  # a grey robot's body
    yuv += np.random.default_rng(5).normal(0.0, (6.0, 3.0, 3.0), yuv.shape)
    img = Image.fromarray(yuv_to_rgb(np.clip(np.rint(yuv), 0, 255).astype(np.uint8)))
    ImageDraw.Draw(img).ellipse([150, 70, 166, 86], fill=ORANGE)  # on the carpet, rows 70-86
    frame = Frame(
        "x.png", rgb_to_yuv(np.asarray(img)), Intrinsics.from_fov(1.0, 0.78, w, h), None, "none"
    )
    [c] = measure_frame(frame, dull_det, shipped.field, ("ball",)).candidates["ball"]
    assert c.measured.values["above_field_boundary"] == 0.0
    assert select([c], dull_det.ball, "gaussian") is c
