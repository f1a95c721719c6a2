"""Colour calibration that covers the object, not the pixel (issue 12 item 1)."""

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image
from pydantic import TypeAdapter

from engine.config.detectors import ColorClass
from engine.vision.calibrate import fit_colors
from engine.vision.colors import compile_colors
from engine.vision.images import yuv_to_rgb
from engine.vision.masks import cutout_mask
from villa_cli.main import cli


def image(parts, size=(60, 80)):
    """A YUV image and an index mask: parts are (mask value, YUV, rows, cols) rectangles, the
    YUV given a small spread so a covariance exists."""
    rng = np.random.default_rng(1)
    yuv = np.zeros((*size, 3), np.uint8)
    mask = np.zeros(size, np.uint8)
    for k, colour, rows, cols in parts:
        block = np.asarray(colour, float) + rng.normal(
            0, 2.0, (rows.stop - rows.start, cols.stop - cols.start, 3)
        )
        yuv[rows, cols] = np.clip(block, 0, 255).astype(np.uint8)
        mask[rows, cols] = k
    return yuv, mask


def test_each_labelled_object_weighs_the_same():
    # a near ball of 1,600 pixels and a far one of 25 at another shade
    yuv, mask = image(
        [
            (1, (150, 90, 180), slice(0, 40), slice(0, 40)),
            (1, (110, 96, 170), slice(50, 55), slice(60, 65)),
        ]
    )
    colors, fits = fit_colors([(yuv, mask)], ["orange"], max_components=1)
    mean = colors["orange"]["mean"]
    # per object: halfway between the two shades (per pixel it would sit at 149)
    assert mean[0] == pytest.approx(130, abs=3)
    assert fits[0].objects == 2 and fits[0].coverage > 0.95


def test_a_blend_beyond_grey_does_not_stretch_a_colour_class():
    """Three masked balls and a far one whose chroma the image shares with the carpet (on the
    green side of grey): the orange class is fitted to the three alone - its mean is theirs,
    weighed per object, as worked out here, its covariance as without the far ball's mask -
    and the report shows the far ball uncovered."""
    balls = [(150, 90, 180), (120, 100, 165), (135, 95, 172)]
    blend = (100, 122, 112)  # V under grey: no orange in any light
    parts = [(1, c, slice(0, 12), slice(16 * i, 16 * i + 12)) for i, c in enumerate(balls)]
    yuv, mask = image([*parts, (1, blend, slice(40, 44), slice(60, 64))])
    colors, fits = fit_colors([(yuv, mask)], ["orange"], max_components=1, edge=0)
    own = [yuv[p[2], p[3]].reshape(-1, 3).astype(float).mean(0) for p in parts]
    assert colors["orange"]["mean"] == pytest.approx(list(np.mean(own, 0)), abs=0.01)
    assert fits[0].objects == 4 and fits[0].worst == 0.0
    unmasked = mask.copy()
    unmasked[40:44, 60:64] = 0
    without, _ = fit_colors([(yuv, unmasked)], ["orange"], max_components=1, edge=0)
    assert colors["orange"]["covariance"] == without["orange"]["covariance"]


def test_outliers_are_trimmed_and_two_shades_get_two_gaussians():
    # carpet: lit and shaded halves far apart in brightness, plus a few highlight pixels
    yuv, mask = image(
        [
            (1, (140, 110, 110), slice(0, 30), slice(0, 80)),
            (1, (60, 120, 120), slice(30, 60), slice(0, 80)),
            (1, (250, 128, 128), slice(0, 2), slice(0, 3)),
        ]
    )
    one, fits1 = fit_colors([(yuv, mask)], ["green"], max_components=1)
    two, fits2 = fit_colors([(yuv, mask)], ["green"], max_components=2)
    assert two["green"]["model"] == "mixture" and len(two["green"]["components"]) == 2
    assert fits2[0].coverage >= fits1[0].coverage - 0.02
    model = TypeAdapter(ColorClass).validate_python
    table = compile_colors({"green": model(two["green"])})
    wide = compile_colors({"green": model(one["green"])})
    between = np.array([[[100, 115, 115]]], np.uint8)  # neither lit nor shaded carpet
    assert wide.classify(between)[0, 0] == 1 and table.classify(between)[0, 0] == 0
    lit, shaded = np.array([[[140, 110, 110]]], np.uint8), np.array([[[60, 120, 120]]], np.uint8)
    assert table.classify(lit)[0, 0] == 1 and table.classify(shaded)[0, 0] == 1
    # the highlight (6 pixels) did not become part of the class
    assert table.classify(np.array([[[250, 128, 128]]], np.uint8))[0, 0] == 0


def test_the_report_shows_what_a_class_takes_of_the_others():
    yuv, mask = image(
        [
            (1, (150, 90, 180), slice(0, 20), slice(0, 20)),
            (2, (150, 94, 176), slice(30, 50), slice(0, 20)),
        ]
    )  # nearly the same
    _, fits = fit_colors([(yuv, mask)], ["orange", "skin"])
    assert fits[0].takes["skin"] > 0.5


def test_the_report_shows_how_much_of_the_unlabelled_pixels_a_class_takes():
    # carpet labelled on top; below it unlabelled, half more carpet and half a grey wall
    yuv, mask = image(
        [
            (1, (100, 110, 110), slice(0, 20), slice(0, 80)),
            (0, (100, 110, 110), slice(20, 40), slice(0, 80)),
            (0, (180, 128, 128), slice(40, 60), slice(0, 80)),
        ]
    )
    _, fits = fit_colors([(yuv, mask)], ["green"])
    assert fits[0].takes["unlabelled"] == pytest.approx(0.5, abs=0.03)
    colors, fits = fit_colors([], ["green"])  # no images: no classes, no share, no error
    assert colors == {} and fits[0].takes == {}


def test_cutouts_become_an_index_mask():
    ball = np.full((4, 5, 4), 255, np.uint8)
    ball[1, 2] = (200, 80, 0, 255)  # an orange pixel on white
    carpet = np.zeros((4, 5, 4), np.uint8)  # transparent ...
    carpet[3, :] = (30, 120, 30, 255)  # ... but the bottom row
    m = cutout_mask({1: ball, 2: carpet}, (4, 5))
    assert m[1, 2] == 1 and (m[3] == 2).all() and m.sum() == 1 + 2 * 5
    with pytest.raises(ValueError, match="differs"):
        cutout_mask({1: ball}, (8, 8))


def test_calibrate_colors_cli_with_cutouts_and_a_bad_mask(tmp_path):
    imgs, cuts = tmp_path / "img", tmp_path / "cut"
    (cuts / "orange").mkdir(parents=True)
    imgs.mkdir()
    rgb = np.zeros((40, 40, 3), np.uint8)
    rgb[:] = (40, 140, 40)
    rgb[10:30, 10:30] = (250, 110, 0)
    Image.fromarray(rgb).save(imgs / "a.png")
    cut = np.full((40, 40, 3), 255, np.uint8)
    cut[10:30, 10:30] = (250, 110, 0)
    Image.fromarray(cut).save(cuts / "orange" / "a.png")
    green = np.full((40, 40, 4), 0, np.uint8)
    green[:5] = (40, 140, 40, 255)
    Image.fromarray(green).save(cuts / "a_green.png")
    Image.fromarray(rgb).save(imgs / "b.png")
    Image.fromarray(np.zeros((10, 10, 3), np.uint8)).save(cuts / "b_green.png")  # wrong size
    out = tmp_path / "c.yaml"
    r = CliRunner().invoke(
        cli,
        [
            "calibrate-colors",
            str(imgs),
            str(cuts),
            "--cutouts",
            "--classes",
            "orange,green",
            "--edge",
            "0",
            "--out",
            str(out),
        ],
    )
    assert r.exit_code == 0, r.output
    assert "b_green.png: mask is 10 x 10, its image b.png 40 x 40; skipped" in r.stderr
    lines = {ln.split()[0]: ln.split() for ln in r.stdout.splitlines()[1:3]}
    assert lines["orange"][1:3] == ["1", "400"] and lines["green"][2] == "200"


def test_cutouts_named_unlike_their_frames_are_matched_by_their_pixels(tmp_path):
    imgs, cuts = tmp_path / "img", tmp_path / "cut"
    (cuts / "orange").mkdir(parents=True)
    imgs.mkdir()
    rng = np.random.default_rng(3)
    frames = {}
    for name, (y, x) in (("f1", (5, 5)), ("f2", (20, 22)), ("f3", (12, 30))):
        rgb = (rng.integers(0, 60, (40, 48, 3)) + (20, 110, 20)).astype(np.uint8)  # noisy carpet
        rgb[y : y + 10, x : x + 10] = (250, 110, 0)
        Image.fromarray(rgb).save(imgs / f"{name}.png")
        frames[name] = rgb
    # f2's ball and a few carpet pixels, cut out on white under a name of no frame
    cut = np.full_like(frames["f2"], 255)
    cut[18:32, 20:34] = frames["f2"][18:32, 20:34]
    Image.fromarray(cut).save(cuts / "orange" / "ball_0017.png")
    # a cut-out of pixels that no frame has
    other = np.full_like(cut, 255)
    other[0:8, 0:8] = (10, 10, 200)
    Image.fromarray(other).save(cuts / "orange" / "stray.png")
    Image.fromarray(np.full_like(cut, 255)).save(cuts / "orange" / "blank.png")  # all white
    out = tmp_path / "c.yaml"
    args = ["calibrate-colors", imgs, cuts, "--cutouts", "--classes", "orange", "--edge", "0"]
    args += ["--out", out]
    r = CliRunner().invoke(cli, [str(a) for a in args])
    assert r.exit_code == 0, r.output
    assert "1 cut-out matched to frames by their pixels" in r.stdout
    assert "stray.png: matches no frame by name or pixels; skipped" in r.stderr
    assert "blank.png: every pixel is white or transparent, no object; skipped" in r.stderr
    assert "f1.png: no cut-out" in r.stderr and "f3.png: no cut-out" in r.stderr
    # the class holds f2's 14 x 14 cut-out pixels: its ball and the carpet around it
    row = next(ln.split() for ln in r.stdout.splitlines() if ln.startswith("orange"))
    assert row[2] == str(14 * 14)


def test_a_cutout_goes_to_the_frame_it_equals_not_to_a_near_copy(tmp_path):
    from engine.vision.images import rgb_to_yuv
    from engine.vision.masks import match_cutouts

    rng = np.random.default_rng(5)
    a = rng.integers(30, 200, (30, 30, 3)).astype(np.uint8)
    b = (a.astype(int) + rng.integers(-2, 3, a.shape)).clip(0, 255).astype(np.uint8)  # next frame
    (tmp_path / "orange").mkdir()
    cut = np.full_like(a, 255)
    cut[5:15, 5:15] = b[5:15, 5:15]
    Image.fromarray(cut).save(tmp_path / "orange" / "x.png")
    frames = [(Path("a.png"), rgb_to_yuv(a)), (Path("b.png"), rgb_to_yuv(b))]
    found = match_cutouts(frames, tmp_path, ["orange"], 10**6)
    assert found.by_pixels == 1 and not found.by_frame[0] and 1 in found.by_frame[1]


def test_mask_values_beyond_the_classes_are_named(tmp_path):
    imgs, masks = tmp_path / "img", tmp_path / "mask"
    imgs.mkdir()
    masks.mkdir()
    rgb = np.zeros((40, 40, 3), np.uint8)
    rgb[:] = (40, 140, 40)
    Image.fromarray(rgb).save(imgs / "a.png")
    mask = np.full((40, 40), 1, np.uint8)
    mask[:10] = 7  # no seventh class: a mask painted for another --classes list
    Image.fromarray(mask).save(masks / "a.png")
    out = tmp_path / "c.yaml"
    args = ["calibrate-colors", imgs, masks, "--classes", "green,white", "--edge", "0"]
    args += ["--out", out]
    r = CliRunner().invoke(cli, [str(a) for a in args])
    assert r.exit_code == 0, r.output
    assert "a.png: mask values [7] name no class (--classes names 1-2)" in r.stderr
    row = next(ln.split() for ln in r.stdout.splitlines() if ln.startswith("green"))
    assert row[2] == str(30 * 40)


def test_the_report_notes_a_class_whose_masks_hold_no_far_object(tmp_path):
    # 80 px wide: a tenth is 8 px; a near ball of 20 px, a far one of 5, a carpet of 80
    near = (1, (150, 90, 180), slice(0, 20), slice(0, 20))
    far = (1, (140, 92, 178), slice(50, 55), slice(60, 65))
    carpet = (2, (90, 120, 90), slice(30, 45), slice(0, 80))
    _, fits = fit_colors([image([near, carpet])], ["orange", "green"])
    assert [f.across for f in fits] == [(20, 20), (80, 80)]
    assert [f.only_near for f in fits] == [True, False]  # a carpet is a region, not an object
    _, fits = fit_colors([image([near, far, carpet])], ["orange", "green"])
    assert fits[0].across == (5, 20) and not fits[0].only_near
    imgs, masks = tmp_path / "img", tmp_path / "mask"
    imgs.mkdir()
    masks.mkdir()
    yuv, mask = image([near, carpet])
    Image.fromarray(yuv_to_rgb(yuv)).save(imgs / "a.png")
    Image.fromarray(mask).save(masks / "a.png")
    args = ["calibrate-colors", imgs, masks, "--classes", "orange,green", "--out", tmp_path / "c"]
    r = CliRunner().invoke(cli, [str(a) for a in args])
    assert r.exit_code == 0, r.output
    assert "every orange object in the masks is 20 px across or more (25% of the image" in r.stderr
    assert "green object" not in r.stderr


@pytest.mark.parametrize(
    "classes, message",
    [
        ("orange,,white", "mask value 2 has no name"),  # would have shifted white to value 2
        ("orange,green,orange", "'orange' names two mask values"),
        ("orange,field line", "mask value 2 is named 'field line'"),
    ],
)
def test_class_names_that_would_mislabel_masks_are_refused(tmp_path, classes, message):
    args = ["calibrate-colors", str(tmp_path), str(tmp_path), "--classes", classes]
    r = CliRunner().invoke(cli, [*args, "--out", str(tmp_path / "c.yaml")])
    assert r.exit_code == 2 and message in r.output, r.output
    assert not (tmp_path / "c.yaml").exists()


def painted_ball(ball=(150.0, 90.0, 180.0), carpet=(90.0, 120.0, 100.0), size=(120, 320)):
    """A YUV frame of carpet with a ball of radius 13 px (half its light there) whose colour
    blends into the carpet's from 11 to 15 px (a camera's soft edge), and an index mask painting
    it to 16 px (a brush a pixel beyond the blend)."""
    h, w = size
    yy, xx = np.mgrid[0:h, 0:w]
    r = np.hypot(xx + 0.5 - 60, yy + 0.5 - 60)
    share = np.clip((15 - r) / 4, 0, 1)[..., None]  # ball's share of each pixel's light
    rng = np.random.default_rng(2)
    yuv = share * np.asarray(ball) + (1 - share) * np.asarray(carpet)
    yuv = np.clip(yuv + rng.normal(0, 1.5, yuv.shape), 0, 255).astype(np.uint8)
    return yuv, (r < 16).astype(np.uint8)


def test_a_region_painted_beyond_its_soft_edge_is_fitted_on_its_core():
    """By default (at most 4 px at 320 px wide) the blend at the edge is left out: the class
    keeps the ball's own colour and leaves a half-and-half blend of ball and carpet out, which a
    fit over every painted pixel takes."""
    ball = (150.0, 90.0, 180.0)
    yuv, mask = painted_ball(ball)
    core, _ = fit_colors([(yuv, mask)], ["orange"], max_components=1)
    every, _ = fit_colors([(yuv, mask)], ["orange"], max_components=1, edge=0)
    assert core["orange"]["mean"] == pytest.approx(ball, abs=3)
    v_core, v_every = core["orange"]["covariance"][2][2], every["orange"]["covariance"][2][2]
    assert v_every > 4 * v_core
    blend = np.array([[[120, 105, 140]]], np.uint8)  # halfway between ball and carpet
    model = TypeAdapter(ColorClass).validate_python
    assert compile_colors({"orange": model(core["orange"])}).classify(blend)[0, 0] == 0
    assert compile_colors({"orange": model(every["orange"])}).classify(blend)[0, 0] == 1


def test_only_a_blending_edge_is_left_out_and_never_the_image_border():
    """A block with a sharp edge keeps every pixel; a soft-edged ball cut by the image's left
    border loses rings inside the image but none along the border; a small soft ball keeps
    MIN_OBJECT pixels at least."""
    from engine.vision.calibrate import MIN_OBJECT, _core

    yuv, mask = image([(1, (150, 90, 180), slice(10, 30), slice(10, 30))], size=(60, 320))
    core, peeled = _core(yuv, mask == 1, (10, 10, 20, 20), 4)
    assert peeled == 0 and (core == (mask == 1)).all()
    yuv, mask = painted_ball()
    cut = np.roll(yuv, -55, axis=1), np.roll(mask, -55, axis=1).astype(bool)  # centre at x = 5
    cut[1][:, 200:] = False  # the part rolled round to the right
    xs = np.flatnonzero(cut[1].any(0))
    ys = np.flatnonzero(cut[1].any(1))
    box = (0, int(ys[0]), int(xs[-1]) + 1, int(ys[-1] - ys[0]) + 1)
    core, peeled = _core(*cut, box, 4)
    assert peeled >= 1 and not (core & ~cut[1]).any()
    # along the centre row the core reaches the border but ends `peeled` px inside the edge
    row = np.flatnonzero(core[60])
    assert row[0] == 0 and row[-1] == np.flatnonzero(cut[1][60])[-1] - peeled
    yy, xx = np.mgrid[0:120, 0:320]
    small = np.hypot(xx + 0.5 - 60, yy + 0.5 - 60) < 3.2  # 32 px
    core, _ = _core(painted_ball()[0], small, (57, 57, 7, 7), 4)
    assert small.sum() >= core.sum() >= MIN_OBJECT or (core == small).all()


def test_calibrate_colors_reports_the_edge_it_left_out(tmp_path):
    imgs, masks = tmp_path / "img", tmp_path / "mask"
    imgs.mkdir()
    masks.mkdir()
    yuv, mask = painted_ball()
    Image.fromarray(yuv_to_rgb(yuv)).save(imgs / "a.png")
    Image.fromarray(mask).save(masks / "a.png")
    rows = {}
    for extra in ([], ["--edge", "0"]):
        args = ["calibrate-colors", imgs, masks, "--classes", "orange", "--max-components", "1"]
        args += extra
        r = CliRunner().invoke(cli, [str(a) for a in [*args, "--out", tmp_path / "c.yaml"]])
        assert r.exit_code == 0, r.output
        rows[bool(extra)] = next(ln.split() for ln in r.stdout.splitlines() if ln[:6] == "orange")
        last = r.stdout.splitlines()[-2]  # before "wrote ..."
        assert last.startswith(
            "edge: every labelled pixel kept (--edge 0)" if extra else "edge: px left out"
        )
    # the edge column: px peeled (median over objects), none with --edge 0
    assert int(rows[False][6]) >= 1 and rows[True][6] == "0"
    assert int(rows[False][2]) < int(rows[True][2]) == int(mask.sum())


def test_lens_shading_is_measured_from_the_carpet_across_its_rows():
    """A carpet whose light falls to 60% in the image corners (Y = Y0 exp(ln(0.6) r^2 / 2), r = 1
    at the middle of each edge) and, independently, from 80 at the image's top row to 160 at its
    bottom (its distance): the corners' share is 0.6; without shading 1.0."""
    from engine.vision.lens import corner_light

    h, w = 120, 160
    yy, xx = np.mgrid[0:h, 0:w]
    r2 = ((xx + 0.5 - w / 2) / (w / 2)) ** 2 + ((yy + 0.5 - h / 2) / (h / 2)) ** 2
    rows = 80 + 80 * yy / (h - 1)
    mask = np.full((h, w), 2, np.uint8)
    mask[:30] = 0  # the wall above the carpet, not labelled
    for corners, expect in ((0.6, 0.6), (1.0, 1.0)):
        yuv = np.zeros((h, w, 3), np.uint8)
        yuv[..., 0] = np.rint(rows * np.exp(np.log(corners) * r2 / 2))
        yuv[..., 1:] = (110, 120)
        assert corner_light([(yuv, mask)], 2) == pytest.approx(expect, abs=0.01)
    assert corner_light([(yuv, np.zeros((h, w), np.uint8))], 2) is None  # no carpet


def table(colors: dict):
    """The colour table of a colours file's `colors:`."""
    model = TypeAdapter(ColorClass).validate_python
    return compile_colors({n: model(c) for n, c in colors.items()})


def shaded(yuv: np.ndarray, corners: float) -> np.ndarray:
    """The frame as a lens whose corners keep `corners` of the centre's light sees it: Y and
    the chroma offsets scaled by corners^(r^2 / 2), r = 1 at the middle of each edge."""
    h, w = yuv.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    r2 = ((xx + 0.5 - w / 2) / (w / 2)) ** 2 + ((yy + 0.5 - h / 2) / (h / 2)) ** 2
    g = corners ** (r2 / 2)
    out = yuv.astype(float) * g[..., None]
    out[..., 1:] += (128 * (1 - g))[..., None]
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def test_flatten_takes_out_the_lens_shading_it_models():
    from engine.vision.lens import flatten

    yuv = np.empty((48, 64, 3), np.uint8)
    yuv[:] = (150, 90, 180)
    yuv[:, :32] = (120, 110, 120)
    for corners in (0.4, 0.7):
        back = flatten(shaded(yuv, corners), corners)
        # the shaded frame's rounding, brightened by up to 1 / 0.4
        assert np.abs(back.astype(int) - yuv).max() <= 2
    assert flatten(yuv, 1.0) is yuv


def test_calibrate_colors_takes_dark_image_corners_out(tmp_path):
    """A carpet and a ball masked in the image's middle under a lens whose corners keep 40% of
    the light, and an unmasked ball near a corner: by default the shading is measured, taken
    out before fitting and written with the colours, so the corner ball is orange in the frame
    flattened by it; with --lens-shading off the corner ball (about half the light) is not,
    and a note says so. Lighter shading (95%) is left in."""
    import yaml

    from engine.vision.lens import flatten

    imgs, masks = tmp_path / "img", tmp_path / "mask"
    imgs.mkdir()
    masks.mkdir()
    h, w = 120, 160
    yy, xx = np.mgrid[0:h, 0:w]
    middle = (xx - 80) ** 2 + (yy - 60) ** 2 < 10**2
    corner = (xx - 20) ** 2 + (yy - 18) ** 2 < 10**2
    rng = np.random.default_rng(2)
    flat = rng.normal((120, 110, 118), 2.0, (h, w, 3))
    for ball in (middle, corner):
        flat[ball] = rng.normal((150, 90, 180), 2.0, (ball.sum(), 3))
    flat = np.clip(flat, 0, 255).astype(np.uint8)
    mask = np.where(middle, 1, 2).astype(np.uint8)
    mask[corner] = 0
    Image.fromarray(mask).save(masks / "a.png")

    def calibrate(corners, *extra):
        Image.fromarray(yuv_to_rgb(shaded(flat, corners))).save(imgs / "a.png")
        out = tmp_path / "c.yaml"
        args = ["calibrate-colors", imgs, masks, "--classes", "orange,green", "--out", out]
        r = CliRunner().invoke(cli, [str(a) for a in [*args, *extra]])
        assert r.exit_code == 0, r.output
        assert f"lens shading: the image corners keep {corners:.0%}" in r.stdout
        return r, yaml.safe_load(out.read_text())

    r, fitted = calibrate(0.4)
    assert fitted["lens_shading"]["corner_light"] == pytest.approx(0.4, abs=0.03)
    assert "taken out of the frames before fitting" in r.stdout and "corner" not in r.stderr
    frame = flatten(shaded(flat, 0.4), fitted["lens_shading"]["corner_light"])
    orange = table(fitted["colors"]).classify(frame) == 1
    assert orange[corner].mean() > 0.9 and orange[middle].mean() > 0.9
    r, kept = calibrate(0.4, "--lens-shading", "off")
    assert "lens_shading" not in kept and "mask a frame with a ball in a corner" in r.stderr
    orange = table(kept["colors"]).classify(shaded(flat, 0.4)) == 1
    assert orange[corner].mean() < 0.1 and orange[middle].mean() > 0.9
    r, light = calibrate(0.95)
    assert "lens_shading" not in light and "taken out" not in r.stdout
    r, given = calibrate(0.4, "--lens-shading", "0.5")
    assert given["lens_shading"] == {"corner_light": 0.5}
    # corners at 15%: no lens does that; left in, with a note
    r, dark = calibrate(0.15)
    assert "lens_shading" not in dark and "lit unevenly" in r.stderr
    args = ["calibrate-colors", imgs, masks, "--out", tmp_path / "x", "--lens-shading", "dark"]
    r = CliRunner().invoke(cli, [str(a) for a in args])
    assert r.exit_code == 2 and "none of auto, off or a share" in r.output
    assert not (tmp_path / "x").exists()


def test_a_detector_with_lens_shading_classifies_the_flattened_frame(det, shipped):
    """A ball near a frame's corner under a lens keeping 40% of the light, in a detector with
    narrow classes (as calibrated from one camera's frames): orange once the detector's lens
    shading takes it out, not before."""
    from engine.config.detectors import LensShading
    from engine.kinematics import Intrinsics
    from engine.vision.detect import frame_scene
    from engine.vision.images import Frame

    h, w = 120, 160
    yy, xx = np.mgrid[0:h, 0:w]
    ball = (xx - 20) ** 2 + (yy - 18) ** 2 < 10**2
    flat = np.empty((h, w, 3), np.uint8)
    flat[:] = (120, 110, 118)
    flat[ball] = (150, 90, 180)
    frame = Frame("x.png", shaded(flat, 0.4), Intrinsics.from_fov(1.0, 0.78, w, h), None, "none")
    model = TypeAdapter(ColorClass).validate_python
    colors = {
        name: model({"model": "gaussian", "mean": mean, "covariance": np.diag([25.0] * 3).tolist()})
        for name, mean in (("orange", [150, 90, 180]), ("green", [120, 110, 118]),
                           ("white", [220, 128, 128]))
    }  # fmt: skip
    for lens, share in ((None, 0.0), (LensShading(corner_light=0.4), 1.0)):
        narrow = det.model_copy(update={"colors": colors, "lens_shading": lens})
        scene = frame_scene(frame, narrow, shipped.field)
        orange = scene.class_map[ball] == scene.colors.id("orange")
        assert orange.mean() == pytest.approx(share, abs=0.05)


def test_calibrate_colors_notes_a_class_of_few_objects(tmp_path):
    """Two orange balls in the masks: too few for how the colour varies between balls, and
    the report says so; five: no note. The carpet (one region) is not judged by its count."""
    from engine.vision.calibrate import FEW_OBJECTS

    assert FEW_OBJECTS == 5
    imgs, masks = tmp_path / "img", tmp_path / "mask"
    imgs.mkdir()
    masks.mkdir()
    for balls in (2, 5):
        parts = [(2, (120, 110, 118), slice(0, 60), slice(0, 80))]
        parts += [
            (1, (150, 90, 180), slice(5, 15), slice(15 * i, 15 * i + 10)) for i in range(balls)
        ]
        yuv, mask = image(parts)
        Image.fromarray(yuv_to_rgb(yuv)).save(imgs / "a.png")
        Image.fromarray(mask).save(masks / "a.png")
        args = [
            "calibrate-colors",
            imgs,
            masks,
            "--classes",
            "orange,green",
            "--out",
            tmp_path / "c",
        ]
        r = CliRunner().invoke(cli, [str(a) for a in args])
        assert r.exit_code == 0, r.output
        noted = "orange is fitted from 2 objects" in r.stderr
        assert noted == (balls == 2) and "green is fitted" not in r.stderr, r.stderr
