"""What a new user reads when a name is wrong or a file is of another kind: the hint names the
closest right name and the command to check with; read-only commands do not claim to have
protected anything."""

import json

import pytest
from click.testing import CliRunner
from helpers import REPO, write

from villa_cli.main import cli


def run(tree, *args):
    return CliRunner().invoke(cli, ["--root", str(tree), *args])


def test_an_unknown_profile_is_named_with_the_closest_one_and_base(ptree):
    (ptree / "profiles" / "broken.yaml").unlink()
    r = run(ptree, "config", "use", "shrt")
    assert r.exit_code == 1
    assert "did you mean 'short'?" in r.stderr
    assert "known: base, short, shorter" in r.stderr and "nothing was changed" in r.stderr
    r = run(ptree, "--profile", "shrt", "summary")
    assert r.exit_code == 1 and "`villa validate --profile shrt`" in r.stderr
    r = run(ptree, "--profile", "shrt", "validate")  # and that command does find the problem
    assert r.exit_code == 1 and "no profile 'shrt'" in r.output + r.stderr
    assert run(ptree, "--profile", "short", "validate").output.startswith(
        f"valid: {ptree} with profile short"
    )


@pytest.mark.parametrize(
    "cmd", [["config", "diff", "base", "shrt"], ["config", "show", "--profile", "shrt"]]
)
def test_read_only_commands_do_not_say_nothing_was_changed(ptree, cmd):
    r = run(ptree, *cmd)
    assert r.exit_code == 1 and "no profile 'shrt'" in r.stderr
    assert "nothing was changed" not in r.stderr


def test_explain_suggests_the_key_meant(ptree):
    r = run(
        ptree, "config", "show", "--explain", "kicks/default.yaml:profiles.long_straight.distnce"
    )
    assert r.exit_code == 1
    assert "did you mean 'kicks/default.yaml:profiles.long_straight.distance'?" in r.stderr
    r = run(ptree, "config", "show", "--explain", "slow_kick_clearnce")
    assert "did you mean 'strategies.default.slow_kick_clearance'?" in r.stderr


@pytest.mark.parametrize(
    "kind, name, text, problem",
    [
        (
            "world",
            "world_x.yaml",
            "robots:\n  - {number: 2, pose: [0, 0, 0], bal: [1, 1]}\n",
            "'bal'",
        ),
        ("scene", "s.yaml", "frames: 3\nballs: nope\n", "balls"),
        ("sweep", "sweep_x.yaml", "cells:\n  - {nam: a}\n", "nam"),
        ("tune", "tune_x.yaml", "parameters: []\n", "parameters"),
        ("venues", "v.yaml", "hall: {lighting: 3}\n", ""),
    ],
)
def test_every_yaml_kind_validates_by_family_and_by_name(tmp_path, tree, kind, name, text, problem):
    loose = write(tmp_path / "loose.yaml", text)
    r = run(tree, "validate", "--family", kind, str(loose))
    assert r.exit_code == 1, r.output
    assert f"{loose}:" in r.output and problem in r.output
    if kind in ("world", "sweep", "tune"):  # guessed from the name, like examples/world_*.yaml
        named = write(tmp_path / name, text)
        assert run(tree, "validate", str(named)).output == r.output.replace(str(loose), str(named))


def test_the_shipped_examples_and_scenes_validate():
    files = sorted(str(p) for p in (REPO / "examples").glob("*.yaml"))
    files += sorted(str(p) for p in (REPO / "scenes").glob("*.yaml"))
    r = CliRunner().invoke(cli, ["validate", *files])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(cli, ["validate", str(REPO / "README.md")])
    assert r.exit_code == 1 and "pass --family (one of" in r.output and "world" in r.output


def test_a_game_too_short_for_rates_shows_counts_not_rates():
    r = CliRunner().invoke(cli, ["simulate", "game", "--minutes", "0.001"])
    assert r.exit_code == 0, r.output
    rates = next(line for line in r.output.splitlines() if line.startswith("role switches / min"))
    assert rates.split()[-2:] == ["-", "-"]
    counts = next(line for line in r.output.splitlines() if line.startswith("role switches "))
    assert counts.split()[-1].isdigit()
    assert "need a game of at least 1 min" in r.output


def test_pictures_are_written_in_the_format_their_name_says(tmp_path):
    jpg = tmp_path / "f.jpg"
    r = CliRunner().invoke(cli, ["simulate", "formation", "default", "--static", "--out", str(jpg)])
    assert r.exit_code == 0, r.output
    assert jpg.read_bytes()[:3] == b"\xff\xd8\xff"  # JPEG, not PNG bytes under a .jpg name
    bmp = tmp_path / "f.bmp"
    r = CliRunner().invoke(cli, ["simulate", "formation", "default", "--static", "--out", str(bmp)])
    assert r.exit_code == 1 and "name it .png or .jpg" in r.stderr and not bmp.exists()
    r = CliRunner().invoke(
        cli, ["simulate", "formation", "default", "--games", "1", "--out", str(tmp_path / "x.png")]
    )
    assert r.exit_code == 2 and "--out goes with --static" in r.output


@pytest.mark.slow  # a vision game
def test_replay_says_when_max_frames_cut_the_camera_frames(tmp_path):
    log = tmp_path / "v.jsonl"
    r = CliRunner().invoke(
        cli,
        ["simulate", "game", "--perception", "vision", "--minutes", "0.02", "--log", str(log)],
    )
    assert r.exit_code == 0, r.output
    events = [json.loads(line) for line in log.read_text().splitlines()]
    looks = sum(1 for e in events if e["type"] == "look" and (e["team"], e["robot"]) == ("away", 1))
    assert looks > 1
    r = CliRunner().invoke(
        cli,
        [
            "replay",
            str(log),
            "--camera",
            "away:1",
            "--out",
            str(tmp_path / "f"),
            "--max-frames",
            "1",
        ],
    )
    assert r.exit_code == 0, r.output
    assert "wrote 1 camera frame of away:1" in r.output
    assert f"stopped at --max-frames 1 of {looks} looks" in r.output
    assert len(list((tmp_path / "f").iterdir())) == 1


def _readme_block_after(marker: str) -> list[str]:
    text = (REPO / "README.md").read_text()
    rest = text[text.index(marker) :]
    start = rest.index("```\n") + 4
    return rest[start : rest.index("```", start)].strip().splitlines()


def test_the_readme_validate_examples_are_what_validate_prints(tree):
    f, d = tree / "formations" / "default.yaml", tree / "detectors" / "default.yaml"
    formation, detector = f.read_text(), d.read_text()
    f.write_text(formation.replace("  hysteresis: 0.3", "  hysteresis: -0.3", 1))
    assert "  color: orange" in detector
    d.write_text(detector.replace("  color: orange", "  color: orang", 1))
    r = run(tree, "validate")
    shown = [line.replace(f"{tree}/", "") for line in r.output.splitlines() if ".yaml:" in line]
    assert shown == _readme_block_after("In a copy\nof the shipped tree")
    f.write_text(formation.replace("kick_strategy: default", "kick_strategy: defualt", 1))
    d.write_text(detector)
    r = run(tree, "validate")
    shown = [line.replace(f"{tree}/", "") for line in r.output.splitlines() if ".yaml:" in line]
    assert shown == _readme_block_after("With those two fixed")


def test_kinematics_tables_show_no_signed_zeros(tmp_path):
    j = write(tmp_path / "j.json", '{"HeadYaw": 0.0}')
    r = CliRunner().invoke(cli, ["kinematics", "--joints", str(j)])
    assert r.exit_code == 0 and "-0.0000" not in r.output and " 0.0000" in r.output


@pytest.mark.parametrize(
    "words, cword, expected",
    [
        ("villa config use e", "3", ["eindhoven"]),
        ("villa --profile ", "2", ["base", "eindhoven", "no_wireless", "published_2013"]),
        ("villa simulate formation d", "3", ["default"]),
        ("villa decide w.yaml --formation ", "4", ["default"]),
    ],
)
def test_shell_completion_offers_profile_and_formation_names(words, cword, expected):
    env = {"_VILLA_COMPLETE": "bash_complete", "COMP_WORDS": words, "COMP_CWORD": cword}
    r = CliRunner().invoke(cli, [], env=env, prog_name="villa")
    offered = [line.split(",", 1)[1] for line in r.output.splitlines() if line.startswith("plain,")]
    assert offered == expected


def test_the_gif_has_a_legend_and_the_heat_map_a_colour_scale():
    import io

    import numpy as np
    from PIL import Image

    from engine.config import load_tree
    from engine.pictures.field import FieldCanvas
    from engine.sim.game import Game
    from engine.sim.replay import TEAM_COLOURS, game_gif, heat_map_png

    cfg = load_tree(REPO)
    game = Game(cfg, load_tree(REPO / "baselines" / "simple"), seed=1, minutes=0.05)
    game.run()
    for scale in (24, 48):
        gif = Image.open(io.BytesIO(game_gif(game.events, cfg.field, 2.0, scale)))
        _, field_h = FieldCanvas(cfg.field, scale, 0, 16).size
        strip = np.asarray(gif.convert("RGB"))[field_h + 16 :]  # below the field: the legend
        assert strip.shape[0] >= 14
        for colour in TEAM_COLOURS.values():
            assert (np.abs(strip.astype(int) - colour).sum(-1) < 30).any()
    heat = np.zeros((45, 30))
    heat[20, 15], heat[5, 5] = 10, 1
    img = np.asarray(Image.open(io.BytesIO(heat_map_png(heat, cfg.field, "t"))).convert("RGB"))
    _, field_h = FieldCanvas(cfg.field, 60.0, 0, 24).size
    bar = img[field_h + 8 : field_h + 18, 10:210]
    assert bar[:, 0, 0].min() > 240 and abs(int(bar[5, 0, 1]) - 219) < 3  # yellow at the low end
    assert bar[5, -1, 1] < 5  # red at the top end


def test_millimetres_copied_from_the_2013_tables_are_refused_with_the_fix(tree):
    kicks = tree / "kicks" / "default.yaml"
    kicks.write_text(
        kicks.read_text()
        .replace("{distance: 1.5,", "{distance: 1500,", 1)
        .replace("heading: 45deg,", "heading: 45,", 1)  # degrees without their unit
    )
    sim = tree / "sim" / "default.yaml"
    sim.write_text(sim.read_text().replace("forward_speed: 0.25", "forward_speed: 250", 1))
    r = CliRunner().invoke(cli, ["--root", str(tree), "validate"])
    assert r.exit_code == 1
    assert (
        "profiles.short_straight.distance: 1500 m is no length on an SPL field: write metres "
        "(1.5) or give the unit ('1500mm')" in r.output
    )
    assert "robot.forward_speed: Input should be less than or equal to 3" in r.output
    turn = "heading: 45 rad is more than a full turn: write radians (0.7854) or give the unit"
    assert f"{turn} ('45deg')" in r.output
    # the unit written out is read as it says
    kicks.write_text(
        kicks.read_text()
        .replace("{distance: 1500,", "{distance: 1500mm,", 1)
        .replace("heading: 45,", "heading: 45deg,", 1)
    )
    sim.write_text(sim.read_text().replace("forward_speed: 250", "forward_speed: 0.25", 1))
    assert CliRunner().invoke(cli, ["--root", str(tree), "validate"]).exit_code == 0
