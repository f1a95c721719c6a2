"""--perception vision: rendered cameras and the real detector inside the simulator."""

import json

import numpy as np
import pytest
from click.testing import CliRunner
from helpers import REPO

from engine.sim.game import Game
from engine.sim.vision import VisionPerception
from villa_cli.main import cli


def perception(shipped, venue: str, detector: str = "default") -> VisionPerception:
    det = shipped.detectors[detector]
    return VisionPerception(
        shipped.field, shipped.sim.vision, shipped.venues[venue], {"home": det, "away": det}
    )


@pytest.mark.slow
def test_clean_venue_vision_finds_the_ball_when_it_is_in_view(baseline, shipped):
    g = Game(shipped, baseline, seed=4, minutes=0.12, perception="vision", venue="clean")
    r = g.run()
    for side in ("home", "away"):
        v = r[side]["vision"]
        assert v["looks"] > 100 and v["ball_in_view"] > 10
        assert v["recall"] >= 0.85  # nearly every time it is in view
        assert v["false"] == 0 and v["chasing_not_ball_s"] == 0.0
        assert v["false_per_min"] is None  # 0.24 min: too short for a rate a minute


def look_at_the_next_field(vp: VisionPerception):
    """A robot near the goal line looks out at the stray ball on the next field (7.7, 0.4) of
    the hall venue; the real ball is behind it."""
    robots = {("home", 2): (4.0, 0.4, 0.0)}
    best = None
    for k in range(12):  # the head scans: some looks face the stray ball
        look = vp.look(
            "home",
            ("home", 2),
            (4.0, 0.4, 0.0),
            0.1 * k,
            (-3.0, 0.0),
            robots,
            np.random.default_rng(k),
            None,
            None,
        )
        if look.candidates:
            best = look
            break
    return best


def test_a_decoy_off_the_field_fools_a_detector_without_the_field_distance_only(shipped):
    default = look_at_the_next_field(perception(shipped, "hall"))
    prone = look_at_the_next_field(perception(shipped, "hall", "no_field_distance"))
    assert prone is not None and prone.false and prone.ball is not None
    assert prone.ball[0] > 5.2  # it took the ball beyond the carpet
    assert default is not None and default.ball is None and not default.false


@pytest.mark.slow
def test_vision_game_logs_looks_and_replays_the_camera(baseline, shipped, tmp_path):
    g = Game(
        shipped,
        baseline,
        seed=1,
        minutes=0.05,
        perception="vision",
        venue="hall",
        detectors={"away": shipped.detectors["no_field_distance"]},
    )
    g.run()
    log = tmp_path / "v.jsonl"
    log.write_text(g.log_text())
    head = json.loads(log.read_text().splitlines()[0])
    assert head["perception"] == "vision" and head["venue"] == "hall"
    looks = [e for e in g.events if e["type"] == "look"]
    assert looks and {"cands", "pose", "head", "camera", "found", "false"} <= set(looks[0])
    out = tmp_path / "cam"
    r = CliRunner().invoke(
        cli, ["replay", str(log), "--camera", "home:2", "--out", str(out), "--max-frames", "3"]
    )
    assert r.exit_code == 0, r.output
    assert len(list(out.glob("home2_*.png"))) == 3
    r = CliRunner().invoke(cli, ["replay", str(log), "--camera", "nobody", "--out", str(out)])
    assert r.exit_code == 2


@pytest.mark.slow
def test_vision_determinism(baseline, shipped):
    a = Game(shipped, baseline, seed=3, minutes=0.03, perception="vision")
    b = Game(shipped, baseline, seed=3, minutes=0.03, perception="vision")
    a.run(), b.run()
    assert a.log_text() == b.log_text()


@pytest.mark.slow
def test_cli_compares_two_detectors_on_the_same_seeds():
    r = CliRunner().invoke(
        cli,
        [
            "simulate",
            "formation",
            "default",
            "--games",
            "1",
            "--minutes",
            "0.05",
            "--perception",
            "vision",
            "--venue",
            "hall",
            "--detectors",
            "default",
            "--compare-detectors",
            "no_field_distance",
        ],
    )
    assert r.exit_code == 0, r.output
    assert "no_field_distance" in r.stdout and "false ball detections / min" in r.stdout
    r = CliRunner().invoke(
        cli, ["simulate", "formation", "default", "--games", "1", "--detectors", "default"]
    )
    assert r.exit_code == 2 and "need --perception vision" in r.output
    r = CliRunner().invoke(cli, ["simulate", "game", "--vs-detectors", "nao2009"])
    assert r.exit_code == 2 and "need --perception vision" in r.output  # not ignored silently


def test_vision_games_take_a_detector_file_by_its_path(tmp_path):
    det = tmp_path / "ours.yaml"
    det.write_text((REPO / "detectors" / "default.yaml").read_text())
    args = ["simulate", "game", "--perception", "vision", "--minutes", "0.02"]
    r = CliRunner().invoke(cli, [*args, "--detectors", str(det)])
    assert r.exit_code == 0, r.output
    det.write_text(det.read_text().replace("name: orange_fraction,", "name: orange_frac,", 1))
    r = CliRunner().invoke(cli, [*args, "--vs-detectors", str(det)])
    assert r.exit_code == 1 and "did you mean 'orange_fraction'?" in r.output
