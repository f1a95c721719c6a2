"""Shadows: the renderer's shadowed floor and contact shadows, the colour classes under less
light, and balls found in shadow (issue 12)."""

import math

import numpy as np
import pytest
from test_vision import GREEN, ORANGE, R, camera, frame_of, project

from engine.config.scene import BallObject, SceneCamera, SceneConfig, Shadow, Variation
from engine.kinematics import Intrinsics
from engine.scene.render import Renderer
from engine.vision.colors import compile_colors
from engine.vision.detect import measure_frame, select
from engine.vision.images import Frame, rgb_to_yuv


def rendered(shipped, shadows=(), contact=0.0, ball=(1.5, 0.0)):
    scene = SceneConfig(
        camera=SceneCamera(robot_pose=(0.0, 0.0, 0.0), joints={"HeadPitch": 0.35}, size=(160, 120)),
        variation=Variation(
            gain_sd=0.0, noise_sd=0.0, angle_jitter=0.0, position_jitter=0.0, contact_shadow=contact
        ),
        objects=[BallObject(position=ball, label=True)],
        shadows=list(shadows),
    )
    r = Renderer(scene, shipped.field)
    return r, r.render(np.random.default_rng(0))


def pixel_of(r, frame, p):
    """The pixel (u, v) where the robot-frame ground point p is seen, by hand."""
    cam = frame.camera
    d = np.asarray(p, float) - cam.position
    x, y, z = cam.rotation.T @ d
    return int(r.k.cx - r.k.fx * y / x), int(r.k.cy - r.k.fy * z / x)


def test_a_shadow_takes_its_share_of_the_light_and_fades_at_its_edge(shipped):
    r, lit = rendered(shipped, ball=(5.0, 2.5))
    _, dark = rendered(
        shipped, [Shadow(position=(1.2, 0.3), radius=0.3, strength=0.5)], ball=(5.0, 2.5)
    )
    inside, outside = pixel_of(r, lit, (1.2, 0.3, 0.0)), pixel_of(r, lit, (1.2, -0.5, 0.0))
    ratio = dark.rgb[inside[1], inside[0]].astype(float) / lit.rgb[inside[1], inside[0]]
    assert ratio == pytest.approx([0.5, 0.5, 0.5], abs=0.02)
    assert (dark.rgb[outside[1], outside[0]] == lit.rgb[outside[1], outside[0]]).all()


def test_a_ball_darkens_the_carpet_right_under_it(shipped):
    r, lit = rendered(shipped)
    _, shaded = rendered(shipped, contact=0.4)
    # just beside the ball on the ground (1.2 radii from its contact point), and far from it
    beside, far = pixel_of(r, lit, (1.5, 1.2 * R, 0.0)), pixel_of(r, lit, (1.5, 0.5, 0.0))
    expected = 1 - 0.4 * math.exp(-(1.2**2) / 2)  # the contact shadow's falloff, by hand
    ratio = shaded.rgb[beside[1], beside[0]].astype(float) / lit.rgb[beside[1], beside[0]]
    assert ratio == pytest.approx([expected] * 3, abs=0.03)
    assert (shaded.rgb[far[1], far[0]] == lit.rgb[far[1], far[0]]).all()


def test_a_colour_under_less_light_is_near_its_class_and_other_colours_are_not(det):
    table = compile_colors(det.colors)
    orange = table.id("orange")
    for gain in (0.7, 0.5, 0.35):  # the ball's colour in shadows taking 30-65% of the light
        dim = rgb_to_yuv(np.array([[[round(c * gain) for c in ORANGE]]], np.uint8))
        assert table.chroma_near(dim, orange, det.ball.chroma_tolerance)[0, 0]
    assert table.classify(dim)[0, 0] != orange  # the darkest has left the class
    for colour in (GREEN, (110, 20, 40), (120, 120, 120)):  # carpet, maroon, grey, also dimmed
        dim = rgb_to_yuv(np.array([[[round(c * 0.5) for c in colour]]], np.uint8))
        assert not table.chroma_near(dim, orange, det.ball.chroma_tolerance)[0, 0]


def test_a_ball_in_shadow_is_found_only_with_the_shadow_search(shipped, det):
    ball = (1.6, 0.1)
    shadow = [Shadow(position=ball, radius=0.5, strength=0.6)]
    r, f = rendered(shipped, shadow, contact=0.4, ball=ball)
    truth = f.objects[0]["bbox"]
    frame = frame_of(f.rgb, f.camera)
    frame = type(frame)(frame.name, frame.yuv, r.k, f.camera, "test")
    table = compile_colors(det.colors)
    x0, y0, x1, y1 = truth
    assert not (table.classify(frame.yuv[y0:y1, x0:x1]) == table.id("orange")).any()
    od = det.ball.model_copy(
        update={"features": [x for x in det.ball.features if x.name != "velocity"]}
    )
    best = select(
        measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"], od, "gaussian"
    )
    assert best is not None
    bx0, by0, bx1, by1 = best.bbox
    assert abs((bx0 + bx1) / 2 - (x0 + x1) / 2) <= 2 and abs((by0 + by1) / 2 - (y0 + y1) / 2) <= 2
    off = det.model_copy(update={"ball": det.ball.model_copy(update={"shadow_search": False})})
    assert measure_frame(frame, off, shipped.field, ("ball",)).candidates["ball"] == []


def test_a_speck_cut_by_the_border_is_judged_by_the_chord_a_cut_ball_shows(det, shipped):
    from engine.vision.blobs import Blob
    from engine.vision.features import Scene, is_speck

    cam = camera()
    table = compile_colors(det.colors)
    scene = Scene(
        np.zeros((480, 640), np.uint8),
        table,
        frame_of(np.zeros((480, 640, 3), np.uint8), cam).intrinsics,
        cam,
        shipped.field,
        None,
    )
    u, v, depth = project(cam, (0.5, 0.0, R))  # where a ball half a metre ahead is seen
    # a ball there, cut by the bottom border with 4 px showing, shows a chord of about
    # 2 sqrt(4 (d - 4)) px; a 3 px wide blob there is a speck, a chord-wide one is not
    d = 2 * scene.intrinsics.fx * R / depth
    chord = 2 * math.sqrt(4 * (d - 4))
    for width, speck in ((3, True), (int(chord), False)):
        x0 = int(u) - width // 2
        blob = Blob((x0, 476, x0 + width, 480), 4 * width, (u, 478.0), np.ones((4, width), bool))
        assert is_speck(blob, scene, R, 0.2) is speck


@pytest.mark.parametrize("rows, kept", [(1, False), (2, True)])
def test_a_blob_seen_only_in_shadow_keeps_the_two_pixel_minimum(shipped, det, rows, kept):
    """The 2013 hard reject (blobs under 2 px wide or tall) holds for blobs found in the ball's
    shaded colour as for lit ones: a streak one pixel tall of dim orange in a shadow (a
    trolley's edge beyond the carpet, measured as a far ball) is no candidate; two tall, it is
    measured. Without a pose, so that nothing else sizes it."""
    o, g = np.array(det.colors["orange"].mean), np.array(det.colors["green"].mean)

    def dim(c, k):  # a colour under k of the light: Y and the chroma offsets scale alike
        return np.array([k * c[0], 128 + k * (c[1] - 128), 128 + k * (c[2] - 128)])

    h, w = 120, 160
    yuv = np.empty((h, w, 3))
    yuv[:] = g
    yuv[50:90, 40:120] = dim(g, 0.45)  # a shadow on the carpet
    yuv[70 : 70 + rows, 78:86] = dim(o, 0.45)  # dim orange, 8 px wide
    yuv = np.clip(np.rint(yuv), 0, 255).astype(np.uint8)
    frame = Frame("x.png", yuv, Intrinsics.from_fov(1.06, 0.83, w, h), None, "none")
    cands = measure_frame(frame, det, shipped.field, ("ball",)).candidates["ball"]
    assert [c.bbox for c in cands] == ([(78, 70, 86, 70 + rows)] if kept else [])
