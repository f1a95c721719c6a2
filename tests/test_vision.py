"""Vision: colour table, blobs, features, Gaussian fitness, selection, images and sidecars."""

import json
import math

import numpy as np
import pytest
from PIL import Image, ImageDraw

from engine.config.detectors import Feature
from engine.kinematics import CameraModel, Intrinsics
from engine.vision.blobs import Blob, drop_fragments, find_blobs
from engine.vision.colors import compile_colors
from engine.vision.detect import measure_frame, select
from engine.vision.features import fit_circle
from engine.vision.fitness import passes_sequential, score_features
from engine.vision.images import (
    Frame,
    FrameError,
    decode_yuyv,
    encode_yuyv,
    load_frame,
    rgb_to_yuv,
    sequence_order,
)

# the shipped colour classes are fitted to villa's rendered hall: draw in its palette (the ball and
# carpet colours of engine.config.scene, a jersey on a vertical face shaded to 70%)
ORANGE, GREEN, WHITE = (255, 110, 0), (40, 140, 40), (250, 250, 250)
JERSEY = (0, 42, 140)
K = Intrinsics.from_fov(math.radians(60.97), math.radians(47.64), 640, 480)
R = 0.0325  # 2013 ball radius


PITCH_25 = math.radians(25)


def camera(height=0.5, pitch=PITCH_25):
    c, s = math.cos(pitch), math.sin(pitch)
    pose = np.eye(4)
    pose[:3, :3] = [[c, 0, s], [0, 1, 0], [-s, 0, c]]
    pose[2, 3] = height
    return CameraModel(K, pose)


def project(cam, p):
    """Pinhole projection by hand: camera frame x forward, y left, z up."""
    d = np.asarray(p, float) - cam.position
    x, y, z = cam.rotation.T @ d
    return K.cx - K.fx * y / x, K.cy - K.fy * z / x, x


def draw_ball(d, cam, p, radius=R, colour=ORANGE):
    u, v, depth = project(cam, p)
    dist = np.linalg.norm(np.asarray(p) - cam.position)
    rp = K.fx * math.tan(math.asin(radius / dist))
    d.ellipse([u - rp, v - rp, u + rp, v + rp], fill=colour)
    return u, v, rp


def scene_image(balls=(), size=(640, 480), cam=None):
    img = Image.new("RGB", size, GREEN)
    d = ImageDraw.Draw(img)
    out = [draw_ball(d, cam, p, r) for p, r in balls]
    return np.asarray(img), out


def frame_of(rgb, cam, name="x.png", **kw):
    return Frame(name, rgb_to_yuv(rgb), K, cam, "test", **kw)


# -- colours and blobs ----------------------------------------------------------------------


def test_colour_table_classifies_pure_colours(det):
    table = compile_colors(det.colors)
    yuv = rgb_to_yuv(np.array([[ORANGE, GREEN, WHITE, (128, 0, 200)]], np.uint8))
    ids = table.classify(yuv)[0]
    assert [table.names[i - 1] if i else None for i in ids] == ["orange", "green", "white", None]
    assert compile_colors(det.colors) is table  # compiled once, cached


def test_a_gaussian_class_takes_the_cells_within_its_mahalanobis_cut_off():
    """The table against each cell centre's Mahalanobis distance worked out per cell with
    np.linalg.solve (cells within 1e-9 of the cut-off may fall either way), and the chroma
    test of `chroma_near` against the (U, V) distance the same way."""
    from engine.config.detectors import GaussianColor
    from engine.vision.colors import BITS, SHIFT

    colour = GaussianColor(
        model="gaussian",
        mean=(120.0, 90.0, 170.0),
        covariance=((300.0, -40.0, 60.0), (-40.0, 60.0, -20.0), (60.0, -20.0, 80.0)),
        max_mahalanobis=2.5,
    )
    table = compile_colors({"c": colour})
    c = (np.arange(2**BITS) << SHIFT) + (2**SHIFT - 1) / 2
    pts = np.stack(np.meshgrid(c, c, c, indexing="ij"), -1).reshape(-1, 3)
    d = pts - colour.mean
    dist = np.sqrt((d * np.linalg.solve(np.array(colour.covariance), d.T).T).sum(1))
    clear = np.abs(dist - 2.5) > 1e-9
    assert ((table.lut == 1) == (dist <= 2.5))[clear].all()
    assert 1000 < (table.lut == 1).sum() < len(pts) // 2
    u, v = (a.ravel() for a in np.meshgrid(np.arange(256), np.arange(256), indexing="ij"))
    yuv = np.stack([np.full(u.shape, 250), u, v], -1).astype(np.uint8)[None]  # no class's Y
    duv = np.stack([u - 90.0, v - 170.0], -1)
    cov_uv = np.array(colour.covariance)[1:, 1:]
    dist_uv = np.sqrt((duv * np.linalg.solve(cov_uv, duv.T).T).sum(1))
    near = table.chroma_near(yuv, 1, 2.0)[0]
    clear = np.abs(dist_uv - 2.0) > 1e-9
    assert (near == (dist_uv <= 2.0))[clear].all() and near.sum() > 100


def _stretched_class(mean, sd_along: float, sd_across: float, y_sd: float = 20.0):
    """A Gaussian colour class whose chroma spreads sd_along along its direction from grey
    (its saturation) and sd_across across it, with the cut-off 3."""
    from engine.config.detectors import GaussianColor

    off = np.array(mean[1:], float) - 128.0
    e = off / np.linalg.norm(off)
    n = np.array([-e[1], e[0]])
    cov_uv = sd_along**2 * np.outer(e, e) + sd_across**2 * np.outer(n, n)
    cov = np.zeros((3, 3))
    cov[0, 0], cov[1:, 1:] = y_sd**2, cov_uv
    colour = GaussianColor(
        model="gaussian",
        mean=tuple(float(v) for v in mean),
        covariance=tuple(tuple(float(v) for v in row) for row in cov),
        max_mahalanobis=3.0,
    )
    return colour, e


def _uv_plane(y: int):
    u, v = (a.ravel() for a in np.meshgrid(np.arange(256), np.arange(256), indexing="ij"))
    return u, v, np.stack([np.full(u.shape, y), u, v], -1).astype(np.uint8)[None]


@pytest.mark.parametrize("sd_along", [20.0, 30.0])
def test_a_chromatic_class_takes_no_colour_beyond_grey(sd_along):
    """An orange class (its chroma mean 42.5 code values from grey) stretched along its
    saturation so far that its cut-off reaches past grey (the mean 2.1 or 1.4 of its sds from
    grey): the cells and chroma on the far side of grey - dark green-grey, the colour of a
    shadow on the carpet - are not orange, however near the Gaussian puts them, nor is a
    chroma within 12 of grey at any brightness (a white line); those on its side are, as the
    Mahalanobis distance says (worked out here with np.linalg.solve, cells
    within 1e-9 of the cut-off left out)."""
    from engine.vision.calibrate import _inside

    colour, e = _stretched_class((80.0, 100.0, 160.0), sd_along=sd_along, sd_across=4.0)
    table = compile_colors({"orange": colour})
    u, v, yuv = _uv_plane(250)  # brighter than the class: the chroma test alone
    duv = np.stack([u - 100.0, v - 160.0], -1)
    cov_uv = np.array(colour.covariance)[1:, 1:]
    dist = np.sqrt((duv * np.linalg.solve(cov_uv, duv.T).T).sum(1))
    beyond = (u - 128.0) * e[0] + (v - 128.0) * e[1] <= 0
    clear = np.abs(dist - 3.0) > 1e-9
    assert (clear & (dist <= 3.0) & beyond).sum() > 50  # the Gaussian alone takes them
    # its own chroma at any brightness: nor within 12 of grey, where no hue can be told
    hueless = np.hypot(u - 128.0, v - 128.0) < 12.0
    assert (clear & (dist <= 3.0) & ~beyond & hueless).sum() > 20
    near = table.chroma_near(yuv, 1, 3.0)[0]
    assert (near == ((dist <= 3.0) & ~beyond & ~hueless))[clear].all() and near.sum() > 500
    yuv = _uv_plane(80)[2]  # the class's own brightness
    taken = table.classify(yuv)[0] == 1
    centres = (yuv[0] >> 2) * 4.0 + 1.5  # the table decides per cell of 4 code values
    # calibrate-colors' coverage report counts a pixel in the class as the table does
    parts = [(np.array(colour.mean), np.array(colour.covariance))]
    assert (taken == _inside(centres, parts, 3.0)).all()
    cell_beyond = ((centres[:, 1:] - 128.0) @ e) <= 0
    assert taken.any() and not (taken & cell_beyond).any()
    grey_green = rgb_to_yuv(np.array([[(40, 60, 45)]], np.uint8))  # a shadow on the carpet
    assert table.classify(grey_green)[0, 0] == 0


def test_a_class_near_grey_keeps_both_sides_of_grey():
    """A white class whose chroma mean lies 5 code values from grey (a camera's white
    balance): its direction from grey says nothing, so it keeps every chroma its cut-off
    takes, on both sides of grey."""
    colour, e = _stretched_class((170.0, 124.0, 131.0), sd_along=5.0, sd_across=5.0)
    table = compile_colors({"white": colour})
    u, v, yuv = _uv_plane(250)
    d2 = ((u - 124.0) ** 2 + (v - 131.0) ** 2) / 25.0
    beyond = (u - 128.0) * e[0] + (v - 128.0) * e[1] <= 0
    near = table.chroma_near(yuv, 1, 3.0)[0]
    clear = np.abs(d2 - 9.0) > 1e-9
    assert (near == (d2 <= 9.0))[clear].all() and (near & beyond).sum() > 50


def test_the_gain_estimates_median_by_counting_is_numpys_median():
    from engine.vision.colors import median_of_scaled

    rng = np.random.default_rng(3)
    for n in (1, 2, 3, 4, 999, 1000, 4800):
        for y in (
            rng.integers(0, 256, n).astype(np.uint8),
            rng.choice(np.array([0, 97, 98, 255], np.uint8), n),  # few values, many ties
        ):
            scale = float(rng.uniform(1.0, 200.0))
            assert median_of_scaled(y, scale) == float(np.median(y.astype(np.float32) / scale))


def test_a_frames_colour_table_is_the_detectors_classes_under_its_gain(det):
    from engine.vision.colors import lit_table, scaled_colors

    yuv = rgb_to_yuv(np.array([[ORANGE, GREEN, WHITE, (60, 70, 60), (200, 90, 30)]], np.uint8))
    seen = []
    for gain in (1.0, 0.7, 1.3):
        table = lit_table(det.colors, gain, "orange")
        fresh = compile_colors(scaled_colors(det.colors, gain), "orange")
        assert np.array_equal(table.classify(yuv), fresh.classify(yuv))
        assert table.names == fresh.names
        seen.append(tuple(table.classify(yuv)[0]))
    assert len(set(seen)) == 3  # the gains give three different classifications of these pixels
    # another detector's classes (a copy that differs) get their own table, not the remembered
    other = {**det.colors, "orange": det.colors["green"]}
    assert (
        lit_table(other, 1.0, None).classify(yuv)[0, 0]
        != lit_table(det.colors, 1.0, None).classify(yuv)[0, 0]
    )


def test_blobs_boxes_and_circle_fit(det):
    img = Image.new("RGB", (200, 120), GREEN)
    ImageDraw.Draw(img).ellipse([40, 30, 80, 70], fill=ORANGE)  # 41 px circle at (60, 50)
    ImageDraw.Draw(img).rectangle([150, 10, 159, 14], fill=ORANGE)
    table = compile_colors(det.colors)
    blobs = find_blobs(table.classify(rgb_to_yuv(np.asarray(img))), table.id("orange"))
    assert [b.bbox for b in blobs] == [(40, 30, 81, 71), (150, 10, 160, 15)]
    cx, cy, r, dev = fit_circle(blobs[0].edge_points((200, 120)))
    assert (cx, cy) == pytest.approx((60.5, 50.5), abs=0.3)
    assert r + 0.5 == pytest.approx(20.5, abs=0.5) and dev < 0.05


def test_blobs_are_the_whole_image_components_of_their_class():
    """Blobs (found over the rows and columns the class covers) against OpenCV's components of
    the whole image: boxes, pixel counts, centroids and masks, classes touching every border."""
    import cv2

    rng = np.random.default_rng(3)
    for k in range(40):
        cm = np.zeros((60, 80), np.uint8)
        for _ in range(int(rng.integers(1, 8))):
            x, y, r = (int(v) for v in rng.integers((15, 12, 1), (65, 48, 12)))
            cv2.circle(cm, (x, y), r, int(rng.integers(1, 3)), -1)
        if k % 2:  # specks anywhere, the class touching the top and bottom borders
            cm[rng.random(cm.shape) < 0.01] = 1
            cm[0, int(rng.integers(0, 80))] = cm[59, int(rng.integers(0, 80))] = 1
        n, labels, stats, cents = cv2.connectedComponentsWithStats((cm == 1).view(np.uint8), 8)
        expected = sorted(
            (
                (int(x), int(y), int(x + w), int(y + h)),
                int(a),
                (float(cx) + 0.5, float(cy) + 0.5),
                (labels[y : y + h, x : x + w] == i).tobytes(),
            )
            for i, ((x, y, w, h, a), (cx, cy)) in enumerate(zip(stats, cents))
            if i > 0
        )
        got = sorted(
            (b.bbox, b.count, b.centroid, b.mask.tobytes())
            for b in find_blobs(cm, 1, max_blobs=4800)
        )
        assert got == expected


def test_fragments_inside_a_bigger_blobs_box_are_dropped_and_order_is_kept():
    def blob(x0, y0, w, h, count):
        return Blob(
            (x0, y0, x0 + w, y0 + h), count, (x0 + w / 2, y0 + h / 2), np.ones((h, w), bool)
        )

    ball = blob(40, 30, 41, 41, 1300)  # a ball's disc: 1300 of its 1681 box pixels
    corner = blob(76, 66, 5, 5, 25)  # wholly inside the ball's box, beside its disc
    edge = blob(78, 50, 6, 4, 24)  # 3 of its 6 columns inside the box: half its area
    beside = blob(79, 40, 6, 4, 24)  # 2 of 6 columns inside: a third, kept
    other = blob(150, 40, 12, 12, 110)  # a second ball elsewhere
    got = drop_fragments([corner, other, ball, edge, beside])
    assert got == [other, ball, beside]
    # of two blobs with the same box, the first is kept
    assert drop_fragments([other, blob(150, 40, 12, 12, 110)]) == [other]
    # a wide blob (a floor of the ball's hue) whose pixels fill only its box's top 40 rows:
    # a ball 40 px below them lies in its box but is no fragment; a speck 2 px below is
    top = np.zeros((100, 300), bool)
    top[:40] = True
    floor = Blob((0, 0, 300, 100), int(top.sum()), (150.0, 20.0), top)
    far_ball = blob(140, 80, 12, 12, 110)
    speck = blob(200, 42, 4, 4, 16)
    assert drop_fragments([floor, far_ball, speck]) == [floor, far_ball]


def test_a_ball_with_a_fragment_in_its_box_is_one_candidate(det, shipped):
    """A compressed frame's chroma leaves ball-coloured specks at the ball's edge, inside its
    box: without a camera pose nothing says how big a ball should be there, and they are not
    measured as far balls of their own."""
    cam = camera()
    rgb, [(u, v, rp), (u2, v2, rp2)] = scene_image(
        [((1.2, 0.1, R), R), ((1.5, -0.4, R), R)], cam=cam
    )
    rgb = rgb.copy()
    x, y = int(u + rp - 1), int(v + rp - 1)  # in the box's corner, 2 px off the disc
    rgb[y - 1 : y + 2, x - 1 : x + 2] = ORANGE
    m = measure_frame(frame_of(rgb, None), det, shipped.field, ("ball",))  # no camera pose
    centres = sorted(
        ((c.bbox[0] + c.bbox[2]) / 2, (c.bbox[1] + c.bbox[3]) / 2) for c in m.candidates["ball"]
    )
    assert len(centres) == 2
    assert sorted([(u, v), (u2, v2)]) == [pytest.approx(c, abs=1.5) for c in centres]


# -- features on a ball drawn where the camera model says it is -----------------------------


def test_ball_features_of_a_true_ball(det, shipped):
    cam = camera()
    rgb, [(u, v, rp)] = scene_image([((1.2, 0.1, R), R)], cam=cam)
    m = measure_frame(frame_of(rgb, cam), det, shipped.field, ("ball",))
    [c] = m.candidates["ball"]
    vals = c.measured.values
    assert vals["orange_fraction"] == pytest.approx(1.0, abs=0.02)
    assert vals["below_green_white_fraction"] == pytest.approx(1.0, abs=0.02)
    assert vals["circle_deviation"] < 0.05
    assert vals["distance_discrepancy"] < 0.03
    assert vals["world_height"] == pytest.approx(0.0, abs=0.02)
    assert c.measured.position == pytest.approx((1.2, 0.1), abs=0.03)
    assert vals["field_distance"] is None and vals["velocity"] is None  # no field pose, no past


def test_specks_far_smaller_than_a_ball_there_are_not_measured(det, shipped):
    cam = camera()
    # a 1 cm speck 1 m ahead (a ball there spans about 30 px), a third-size ball beside it, and
    # a 4 cm blob 4 m ahead, where a ball spans only about 9 px
    objects = [((1.0, 0.2, 0.005), 0.005), ((1.0, -0.2, R / 3), R / 3), ((4.0, 0.0, 0.02), 0.02)]
    rgb, drawn = scene_image(objects, cam=cam)
    ratios = []
    for (_, _, rp), ((x, y, _), _) in zip(drawn, objects):
        ball = np.linalg.norm(np.array([x, y, R]) - cam.position)  # the ball there, by hand
        ratios.append(rp / (K.fx * math.tan(math.asin(R / ball))))
    assert ratios[0] < 0.2 < ratios[1] and ratios[2] > 0.2
    found = measure_frame(frame_of(rgb, cam), det, shipped.field, ("ball",)).candidates["ball"]
    near = [round(project(cam, p)[0]) for p, _ in objects]
    assert sorted(min(near, key=lambda n: abs(n - (c.bbox[0] + c.bbox[2]) / 2)) for c in found) == (
        sorted(near[1:])
    )
    off = det.model_copy(
        update={
            "ball": det.ball.model_copy(
                update={"prefilter": det.ball.prefilter.model_copy(update={"min_size_ratio": 0})}
            )
        }
    )
    assert (
        len(measure_frame(frame_of(rgb, cam), off, shipped.field, ("ball",)).candidates["ball"])
        == 3
    )


def test_a_raised_ball_has_height_and_discrepancy(det, shipped):
    cam = camera()
    rgb, _ = scene_image([((1.2, 0.0, R + 0.15), R)], cam=cam)  # 15 cm in the air
    [c] = measure_frame(frame_of(rgb, cam), det, shipped.field, ("ball",)).candidates["ball"]
    assert c.measured.values["world_height"] == pytest.approx(0.15, abs=0.03)
    assert c.measured.values["distance_discrepancy"] > 0.05


def test_field_distance_with_a_field_pose(det, shipped):
    cam = camera()
    rgb, _ = scene_image([((1.5, 0.0, R), R)], cam=cam)
    f = frame_of(rgb, cam, robot_pose=(5.0, 0.0, 0.0))  # looking off the field
    [c] = measure_frame(f, det, shipped.field, ("ball",)).candidates["ball"]
    # the ball is at field x = 6.5; the carpet ends at 4.5 + 0.7 = 5.2
    assert c.measured.values["field_distance"] == pytest.approx(6.5 - 5.2, abs=0.05)


def test_robot_features_on_a_drawn_robot(det, shipped):
    cam = camera(pitch=math.radians(5))
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    dist = 2.0

    def px(z, y=0.0):
        return project(cam, (dist, y, z))[:2]

    (l0, top), (r0, bottom) = px(0.46, 0.08), px(0.30, -0.08)  # 16 cm jersey at 0.38 m
    (bl, btop), (br, feet) = px(0.55, 0.12), px(0.0, -0.12)
    d.rectangle([bl, btop, br, feet], fill=(70, 70, 70))  # grey joints and gaps
    d.rectangle([bl, btop, br, bottom], fill=WHITE)  # white torso and head
    for y0, y1 in ((0.09, 0.05), (-0.05, -0.09)):  # two white legs
        (a, _), (b, _) = px(0.2, y0), px(0.2, y1)
        d.rectangle([a, bottom, b, feet], fill=WHITE)
    d.rectangle([l0, top, r0, bottom], fill=JERSEY)
    [c] = measure_frame(frame_of(np.asarray(img), cam), det, shipped.field, ("robot",)).candidates[
        "robot"
    ]
    v = c.measured.values
    assert v["width_over_height"] == pytest.approx(1.0, abs=0.1)
    assert v["kinematic_over_width_distance"] == pytest.approx(1.0, abs=0.1)
    assert v["kinematic_over_height_distance"] == pytest.approx(1.0, abs=0.1)
    assert v["chest_height"] == pytest.approx(0.38, abs=0.03)
    assert v["jersey_fraction"] > 0.95
    assert select([c], det.robot, "gaussian") is c and c.fitness > det.robot.threshold


def test_penalty_cross_features(det, shipped):
    cam = camera(pitch=math.radians(30))
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    x = 1.2
    pts = [
        project(cam, p)[:2]
        for p in ((x - 0.05, 0, 0), (x + 0.05, 0, 0), (x, 0.05, 0), (x, -0.05, 0))
    ]
    d.line([pts[0], pts[1]], fill=WHITE, width=4)
    d.line([pts[2], pts[3]], fill=WHITE, width=4)
    [c] = measure_frame(
        frame_of(np.asarray(img), cam, robot_pose=(1.5, 0.0, 0.0)),
        det,
        shipped.field,
        ("penalty_cross",),
    ).candidates["penalty_cross"]
    v = c.measured.values
    assert len(v["octant_green_fraction"]) == 8 and min(v["octant_green_fraction"]) > 0.9
    assert v["world_width"] == pytest.approx(0.1, abs=0.03)
    assert v["world_height"] == pytest.approx(0.1, abs=0.03)
    assert v["cross_distance"] == pytest.approx(0.0, abs=0.1)  # field x 2.7 = the cross


# -- fitness ---------------------------------------------------------------------------------


def feats(*specs):
    return [Feature(**s) for s in specs]


def test_fitness_is_the_normalised_gaussian():
    fs = feats({"name": "a", "mean": 1.0, "sd": 0.5}, {"name": "b", "mean": 0.0, "sd": 2.0})
    fit, scores = score_features({"a": 0.5, "b": 3.0}, None, fs)
    # z = -1 and 1.5: G(x)/G(mu) for a diagonal covariance, by hand
    assert fit == pytest.approx(math.exp(-0.5 * (1 + 2.25)))
    assert [s.z for s in scores] == pytest.approx([-1.0, 1.5])


def test_one_sided_distance_scaled_unavailable_and_nan():
    fs = feats(
        {"name": "frac", "mean": 1.0, "sd": 0.5, "one_sided": "above"},
        {"name": "vel", "mean": 0.0, "sd": 0.1, "sd_per_distance": 0.2, "one_sided": "below"},
        {"name": "h", "mean": 0.0, "sd": 0.26},
    )
    fit, s = score_features({"frac": 1.3, "vel": 0.4, "h": None}, 4.0, fs)
    assert s[0].z == 0.0  # above the mean of a bounded feature: no penalty
    assert s[1].sd == pytest.approx(0.8)  # max(0.1, 0.2 x 4 m)
    assert s[2].factor is None  # unavailable: left out, not set to the mean
    assert fit == pytest.approx(math.exp(-0.5 * 0.25))
    fit, _ = score_features({"frac": math.nan, "vel": 0.0, "h": 0.0}, 1.0, fs)
    assert fit == 0.0  # not a number counts as 0


def test_sequential_cutoffs():
    fs = feats({"name": "a", "mean": 0.0, "sd": 1.0})
    ok, _ = passes_sequential(score_features({"a": 1.4}, None, fs)[1], 1.5)
    bad, name = passes_sequential(score_features({"a": 1.6}, None, fs)[1], 1.5)
    assert ok and not bad and name == "a"


def test_selection_prefers_the_ball_on_the_ground_and_the_threshold_holds(det, shipped):
    cam = camera()
    rgb, _ = scene_image([((1.2, 0.25, R), R), ((1.2, -0.25, R + 0.2), R)], cam=cam)
    cands = measure_frame(frame_of(rgb, cam), det, shipped.field, ("ball",)).candidates["ball"]
    best = select(cands, det.ball, "gaussian")
    assert best.measured.position[1] > 0  # the one on the ground
    assert sum(c.selected for c in cands) == 1 and best.fitness > det.ball.threshold


def test_velocity_keeps_the_detector_on_one_of_two_equal_balls(det, shipped):
    cam = camera()
    rgb, _ = scene_image([((1.2, 0.3, R), R), ((1.2, -0.3, R), R)], cam=cam)
    cands = measure_frame(frame_of(rgb, cam), det, shipped.field, ("ball",)).candidates["ball"]
    for previous in ((1.2, 0.3), (1.2, -0.3)):
        best = select(cands, det.ball, "gaussian", previous, dt=1 / 30)
        assert best.measured.position == pytest.approx(previous, abs=0.03)
        other = next(c for c in cands if c is not best)
        assert other.fitness < 0.5 * best.fitness


def test_no_pose_leaves_kinematic_features_out(det, shipped):
    cam = camera()
    rgb, _ = scene_image([((1.2, 0.0, R), R)], cam=cam)
    f = Frame("x.png", rgb_to_yuv(rgb), K, None, "none")
    [c] = measure_frame(f, det, shipped.field, ("ball",)).candidates["ball"]
    select([c], det.ball, "gaussian")
    missing = {s.name for s in c.scores if s.factor is None}
    assert missing == {"world_height", "distance_discrepancy", "field_distance", "velocity"}
    assert c.fitness > 0.9


def test_a_far_balls_size_features_get_the_sd_a_pixel_of_radius_error_makes(det, shipped):
    cam = camera()
    far = (6.0, 0.0, R)
    rgb, _ = scene_image([(far, R)], cam=cam)
    [c] = measure_frame(frame_of(rgb, cam), det, shipped.field, ("ball",)).candidates["ball"]
    # by hand: d = R f / r, so one pixel of r moves d by d^2 / (R f); the centre's height moves by
    # that times (camera height - R) / d, the discrepancy |dk - dw| / (dk + dw) by half over d
    d = float(np.linalg.norm(np.array(far) - cam.position))
    f = (K.fx + K.fy) / 2
    height = d / (R * f) * (0.5 - R)
    assert c.measured.per_px["world_height"] == pytest.approx(height, rel=0.03)
    assert c.measured.per_px["distance_discrepancy"] == pytest.approx(d / (2 * R * f), rel=0.03)
    sds = {}
    for error in (0.0, 2.0):
        ball = det.ball.model_copy(update={"radius_error": error})
        select([c], ball, "gaussian")
        sds[error] = {s.name: s.sd for s in c.scores}
    assert sds[0.0]["world_height"] == 0.26  # the 2013 team's sd, as published
    assert sds[2.0]["world_height"] == pytest.approx(max(0.26, 2 * height), rel=0.03)
    assert sds[2.0]["orange_fraction"] == sds[0.0]["orange_fraction"]  # only the size features


def test_a_pose_that_lags_its_image_is_measured_as_the_balls_position_spread(det, shipped):
    # the image drawn from the true camera, measured with a logged pose pitched 4 deg too high
    # (a pose that lags a nodding head): the ray then meets the ground far beyond the ball
    # while the ball's width still says where it is
    true, logged = camera(), camera(pitch=PITCH_25 - math.radians(4))
    rgb, [(u, v, rp)] = scene_image([((1.5, 0.0, R), R)], cam=true)
    [c] = measure_frame(frame_of(rgb, logged), det, shipped.field, ("ball",)).candidates["ball"]
    # by hand: the centre pixel's ray in the logged camera, to the ball-centre plane and to the
    # distance the width gives
    ray = logged.rotation @ np.array([1.0, -(u - K.cx) / K.fx, -(v - K.cy) / K.fy])
    hit = logged.position + ray * (R - logged.position[2]) / ray[2]
    by_width = logged.position + ray / np.linalg.norm(ray) * R / math.sin(math.atan(rp / K.fx))
    spread = math.hypot(*(hit - by_width)[:2])
    assert spread > 0.3  # the lag is large
    # within what one pixel of the measured radius moves the width's distance, d^2 / (R f)
    d = float(np.linalg.norm(by_width - logged.position))
    assert c.measured.spread == pytest.approx(spread, abs=d * d / (R * K.fx))
    # measured with the true pose the two agree within that pixel
    [ok] = measure_frame(frame_of(rgb, true), det, shipped.field, ("ball",)).candidates["ball"]
    assert ok.measured.spread < d * d / (R * K.fx) < spread / 2


def test_without_a_pose_a_band_cut_by_the_bottom_edge_measures_nothing(det, shipped):
    # a near ball at the bottom of the image, the robot's own (red) feet along the bottom edge:
    # without a pose nothing says where they are, so the cut band below the ball is unavailable
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.ellipse([280, 360, 360, 440], fill=ORANGE)  # r = 40 px: the band runs to row 520
    d.rectangle([0, 450, 639, 479], fill=(150, 20, 30))
    nopose = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [c] = measure_frame(nopose, det, shipped.field, ("ball",)).candidates["ball"]
    assert c.measured.values["below_green_white_fraction"] is None
    assert select([c], det.ball, "gaussian") is c
    # the same ball higher up: its band (rows 340-420, red from 380) lies in the image, and counts
    img = Image.new("RGB", (640, 480), GREEN)
    d = ImageDraw.Draw(img)
    d.ellipse([280, 260, 360, 340], fill=ORANGE)
    d.rectangle([0, 380, 639, 479], fill=(150, 20, 30))
    high = Frame("x.png", rgb_to_yuv(np.asarray(img)), K, None, "none")
    [c] = measure_frame(high, det, shipped.field, ("ball",)).candidates["ball"]
    assert c.measured.values["below_green_white_fraction"] == pytest.approx(0.5, abs=0.05)


def test_a_band_below_mostly_out_of_the_image_measures_nothing(det, shipped):
    # a near ball at the image's bottom with a camera pose, the rows under it the ball's own rim
    # blurred into the carpet (neither green nor white): under half of its band (two radii
    # tall) in view, that band measures the rim and is left out; with most of it in view it
    # counts, and its rim rows count against it
    cam = camera()
    for x, measured in ((0.47, False), (0.52, True)):
        rgb, [(u, v, rp)] = scene_image([((x, 0.0, R), R)], cam=cam)
        bottom = v + rp
        in_view = (480 - bottom) / (2 * rp)  # by hand: the band's share inside the image
        assert (in_view < 0.5) != measured
        img = rgb.copy()
        img[math.ceil(bottom) :, :] = (140, 120, 30)  # the rim's blend of orange and green
        [c] = measure_frame(frame_of(img, cam), det, shipped.field, ("ball",)).candidates["ball"]
        band = c.measured.values["below_green_white_fraction"]
        if measured:
            assert band is not None and band < 0.1
        else:
            assert band is None
            assert select([c], det.ball, "gaussian") is c


# -- images, sidecars, sequences -------------------------------------------------------------


def test_yuyv_round_trip_and_errors(det, tmp_path):
    rng = np.random.default_rng(0)
    yuv = rng.integers(0, 256, (4, 6, 3), dtype=np.uint8)
    yuv[:, 1::2, 1:] = yuv[:, 0::2, 1:]  # chroma shared by pairs
    assert np.array_equal(decode_yuyv(encode_yuyv(yuv), 6, 4), yuv)
    p = tmp_path / "f.yuyv"
    p.write_bytes(encode_yuyv(yuv))
    with pytest.raises(FrameError, match="needs its size"):
        load_frame(p, det.camera)
    assert load_frame(p, det.camera, (6, 4)).yuv.shape == (4, 6, 3)
    with pytest.raises(FrameError, match="expected 64 bytes for 8x4 YUYV, got 48"):
        load_frame(p, det.camera, (8, 4))


def test_png_modes_and_bad_files(det, tmp_path):
    for mode in ("RGB", "RGBA", "L"):
        Image.new(mode, (8, 6)).save(tmp_path / f"{mode}.png")
        assert load_frame(tmp_path / f"{mode}.png", det.camera).yuv.shape == (6, 8, 3)
    (tmp_path / "bad.png").write_bytes(b"not an image")
    with pytest.raises(FrameError, match="bad.png: not a readable image"):
        load_frame(tmp_path / "bad.png", det.camera)
    Image.new("RGB", (8, 6)).save(tmp_path / "side.png")
    (tmp_path / "side.json").write_text('{"camera_pose": [[1, 0], [0, 1]]}')
    with pytest.raises(FrameError, match="side.json.*4x4"):
        load_frame(tmp_path / "side.png", det.camera)
    (tmp_path / "side.json").write_text('{"camera": "top",')
    with pytest.raises(FrameError, match=r"side.json:1:\d+: sidecar is not valid JSON"):
        load_frame(tmp_path / "side.png", det.camera)


def test_sequence_order_by_frame_then_time_then_natural_name(tmp_path):
    for name, side in (
        ("img10.png", None),
        ("img9.png", None),
        ("a.png", {"frame": 2}),
        ("b.png", {"frame": 1}),
        ("c.png", {"time": 0.5}),
        ("d.png", {"time": 0.1}),
    ):
        Image.new("RGB", (4, 4)).save(tmp_path / name)
        if side:
            (tmp_path / name).with_suffix(".json").write_text(json.dumps(side))
    order = [p.name for p in sequence_order(list(tmp_path.glob("*.png")))]
    assert order == ["b.png", "a.png", "d.png", "c.png", "img9.png", "img10.png"]


def test_sidecar_pose_from_joints(det, tmp_path):
    Image.new("RGB", (320, 240), GREEN).save(tmp_path / "j.png")
    (tmp_path / "j.json").write_text(
        json.dumps(
            {
                "camera": "bottom",
                "joints": {"HeadPitch": 0.2},
                "intrinsics": {"fov_deg": [60.97, 47.64]},
            }
        )
    )
    f = load_frame(tmp_path / "j.png", det.camera)
    assert f.pose_source == "joints"
    # bottom camera: 39.7 deg + head pitch down; z about 0.477 m above the ground
    assert f.camera.position[2] == pytest.approx(0.47, abs=0.02)
    assert f.camera.rotation[2, 0] == pytest.approx(-math.sin(math.radians(39.7) + 0.2), abs=1e-6)


# -- the real 2009 frames --------------------------------------------------------------------


def test_real_frames_ball_found_and_robot_parts_rejected(shipped, shared_data):
    from engine.vision.labels import evaluate, read_labels
    from engine.vision.run import score_directory

    folder = shared_data / "nao2009"
    det = shipped.detectors["nao2009"]
    result = score_directory(folder, det, shipped.field, ("ball",), ("gaussian", "sequential"))
    labels = read_labels(folder / "labels.jsonl")
    assert result.errors == [] and result.images == 80
    g = evaluate(result.selections, labels, "ball", "gaussian")
    s = evaluate(result.selections, labels, "ball", "sequential")
    assert g.precision == 1.0 and g.recall >= 0.75
    assert s.precision == 1.0 and s.recall >= 0.8
    # frames with red robot parts and no ball: nothing is selected
    decoys = {
        json.loads(x)["image"]
        for x in (folder / "labels.jsonl").read_text().splitlines()
        if json.loads(x)["decoys"] and json.loads(x)["bbox"] is None
    }
    assert decoys and all(sel.selected is None for sel in result.selections if sel.image in decoys)


def test_raw_hall_frame_has_no_ball(det, shipped, shared_data):
    from engine.vision.images import decode_yuyv

    raw = (shared_data / "raw" / "hall_640x480.yuyv").read_bytes()
    yuv = decode_yuyv(raw, 640, 480)
    f = Frame("hall", yuv, K, camera(height=0.52, pitch=math.radians(1.2)), "default")
    cands = measure_frame(f, det, shipped.field, ("ball",)).candidates["ball"]
    assert select(cands, det.ball, "gaussian") is None


def test_a_blob_cut_by_the_border_does_not_win_by_the_features_it_lacks(det):
    """Hand-made values with the shipped ball features and no pose (the pose features lacking
    for all alike): a whole ball (orange fraction 0.9 -> factor exp(-0.5 (0.1 / 0.5)^2)) beside
    a blob cut by the image's top edge whose orange fraction cannot be measured. Left out, the
    cut blob's product of fewer factors would win (1.0 > 0.980); counted at the expected factor
    of a ball's feature, 1 / sqrt(2), it does not (0.707 < 0.980). Alone it is still taken."""
    from engine.vision.detect import Candidate
    from engine.vision.features import Measured

    def cand(orange):
        values = {"orange_fraction": orange, "below_green_white_fraction": 1.0}
        values |= {"circle_deviation": 0.0, "velocity": None, "world_height": None}
        values |= {"distance_discrepancy": None, "field_distance": None}
        return Candidate((0, 0, 10, 10), 80, Measured(values, None, None, partial=orange is None))

    whole, cut = cand(0.9), cand(None)
    assert select([cut, whole], det.ball, "gaussian") is whole
    assert whole.fitness == pytest.approx(math.exp(-0.5 * (0.1 / 0.5) ** 2))
    assert cut.fitness == pytest.approx(1.0) and cut.accepted  # its own fitness is unchanged
    assert select([cand(None)], det.ball, "gaussian").measured.partial  # alone: selected
    both = [cand(0.9), cand(0.95)]  # features lacking for every candidate change no ranking
    assert select(both, det.ball, "gaussian") is both[1]
