"""Colour calibration that covers the object, not the pixel (issue 12 item 1)."""

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image
from pydantic import TypeAdapter

from engine.config.detectors import ColorClass
from engine.vision.calibrate import cutout_mask, fit_colors
from engine.vision.colors import compile_colors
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
            "--out",
            str(out),
        ],
    )
    assert r.exit_code == 0, r.output
    assert "b_green.png: mask is 10 x 10, its image b.png 40 x 40; skipped" in r.stderr
    lines = {ln.split()[0]: ln.split() for ln in r.stdout.splitlines()[1:3]}
    assert lines["orange"][1:3] == ["1", "400"] and lines["green"][2] == "200"
