"""The decision loop of `villa run`: live swaps, world files, the GameController in and out."""

import json
import socket

import pytest
from helpers import REPO

from engine.config import profiles as prof
from engine.gamecontroller import Receiver, build, parse
from engine.run import FileWorld, RunLoop, apply_gc
from engine.strategy.io import load_world


def test_swap_takes_effect_at_the_next_tick_and_keeps_state(ptree):
    world = load_world(REPO / "examples" / "world_midfield.yaml")
    loop = RunLoop(ptree)
    first = loop.tick(world)[-1]
    assert first["profile"] == "base"
    chaser = first["decision"]["chaser"]
    prof.use(ptree, "short")
    records = loop.tick(world)
    assert records[0]["type"] == "swap" and records[0]["to"] == "short"
    d = records[-1]
    assert d["profile"] == "short" and d["config"] != first["config"]
    fwd = next(r for r in d["decision"]["robots"] if r["role"] == "forward")
    assert fwd["target"][0] == pytest.approx(0.8 + 2.0)  # the new offset
    assert d["decision"]["chaser"] == chaser  # state kept


def test_invalid_swap_is_refused_and_the_old_config_keeps_running(ptree):
    world = load_world(REPO / "examples" / "world_midfield.yaml")
    loop = RunLoop(ptree)
    loop.tick(world)
    # activate the broken profile behind villa's back (as a hand edit would)
    prof.state_path(ptree).parent.mkdir(exist_ok=True)
    prof.state_path(ptree).write_text(
        json.dumps({"active": "broken", "previous": None, "changed_at": 1.0})
    )
    records = loop.tick(world)
    assert records[0]["type"] == "swap_refused" and records[0]["profile"] == "broken"
    assert records[-1]["type"] == "decision" and records[-1]["profile"] == "base"
    assert loop.tick(world)[0]["type"] == "decision"  # refused once, not each tick


def test_file_world_keeps_the_last_good_world(tmp_path):
    from engine.config import load_tree

    w = tmp_path / "w.yaml"
    w.write_text((REPO / "examples" / "world_midfield.yaml").read_text())
    src = FileWorld(w, load_tree(REPO))
    good = src.read()
    assert good is not None and src.error is None
    w.write_text("ball: [0, 0\n")
    assert src.read() is good and "not valid YAML" in src.error


def test_gamecontroller_state_reaches_the_world():
    world = load_world(REPO / "examples" / "world_midfield.yaml")
    gc = parse(
        build(18, "set", False, 123, kicking_team=7, teams=((7, 2), (9, 1)), penalised={7: [4]})
    )
    w = apply_gc(world, gc, 7)
    assert (w.game.state, w.game.half, w.game.seconds_remaining) == ("set", 2, 123)
    assert w.game.score == (2, 1) and w.game.kickoff == "own"
    assert [r.number for r in w.robots if r.penalised] == [4]


def test_gamecontroller_set_play_reaches_the_strategy():
    import dataclasses as dc

    from engine.config import load_tree
    from engine.strategy import decide

    world = load_world(REPO / "examples" / "world_midfield.yaml")
    gc = parse(build(18, "playing", True, 300, kicking_team=7, teams=((7, 0), (9, 0))))
    corner = dc.replace(gc, set_play="corner_kick")
    assert apply_gc(world, corner, 7).game.set_play == "corner_kick"  # ours
    assert apply_gc(world, corner, 9).game.set_play is None  # the opponent's
    assert apply_gc(world, gc, 7).game.set_play is None  # none in force
    # the world's word that the opponent's kickoff has not yet put the ball in play stays
    pending = dc.replace(world, game=dc.replace(world.game, kickoff="opponent"))
    assert apply_gc(pending, gc, 9).game.kickoff == "opponent"
    assert apply_gc(world, gc, 9).game.kickoff is None
    # the world file's own set play gives way to the GameController's
    kicking = dc.replace(world, game=dc.replace(world.game, set_play="goal_kick"))
    assert apply_gc(kicking, gc, 7).game.set_play is None
    # the strategy runs the formation's play for that trigger
    config = load_tree(REPO)
    plays = dict(config.set_plays)
    plays["bury_deep"] = plays["bury_deep"].model_copy(update={"trigger": "corner_kick"})
    config = dc.replace(config, set_plays=plays)
    assert decide(config, apply_gc(world, corner, 7)).set_play == "bury_deep"
    assert decide(config, apply_gc(world, corner, 9)).set_play is None


def test_villa_run_answers_the_gamecontroller_over_loopback(tmp_path):
    import time

    from engine.gamecontroller import ReturnSender
    from engine.run import FileWorld, RunLoop, run

    def free_port():
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
        s.close()
        return port

    gc_port, back_port = free_port(), free_port()
    rx = Receiver(gc_port, "127.0.0.1").open()
    gc = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    gc.bind(("127.0.0.1", back_port))
    gc.settimeout(2.0)
    returns = ReturnSender(port=back_port)
    try:
        gc.sendto(build(18, "playing", True, 300, None, ((7, 0), (9, 0))), ("127.0.0.1", gc_port))
        time.sleep(0.05)
        loop = RunLoop(REPO, follow_active=False, team_number=7)
        world = FileWorld(REPO / "examples" / "world_midfield.yaml", loop.config)
        run(loop, world, rx, 50.0, 3, lambda record: None, returns)
        data, _ = gc.recvfrom(64)
        assert data[:4] == b"RGrt" and data[4] == 4 and data[6] == 7
        assert returns.sent == 5  # one per robot of the world, once
    finally:
        gc.close()
        rx.close()
        returns.close()


@pytest.mark.parametrize("profile", ["base", "no_wireless"])
def test_run_sim_decides_with_and_without_wireless(profile):
    # without wireless every robot decides alone; the loop sees the lowest-numbered robot's view
    from click.testing import CliRunner

    from villa_cli.main import cli

    r = CliRunner().invoke(
        cli, ["--profile", profile, "run", "--sim", "--no-gc", "--ticks", "3", "--rate", "50"]
    )
    assert r.exit_code == 0, r.output
    records = [json.loads(line) for line in r.output.splitlines() if line.startswith("{")]
    decisions = [x for x in records if x["type"] == "decision"]
    assert len(decisions) == 3 and all(x["profile"] == profile for x in decisions)
    robots = decisions[0]["decision"]["robots"]
    assert len(robots) == (1 if profile == "no_wireless" else 5)


def test_villa_run_out_appends_in_a_new_folder_and_names_an_unwritable_one(tmp_path):
    from click.testing import CliRunner

    from villa_cli.main import cli

    world = str(REPO / "examples" / "world_midfield.yaml")
    out = tmp_path / "new" / "run.jsonl"
    args = ["run", "--world", world, "--no-gc", "--ticks", "2", "--rate", "50", "--out"]
    for _ in range(2):  # appended, not overwritten
        r = CliRunner().invoke(cli, [*args, str(out)])
        assert r.exit_code == 0, r.output
    assert sum(json.loads(ln)["type"] == "decision" for ln in out.read_text().splitlines()) == 4
    blocked = tmp_path / "file"
    blocked.write_text("a file where a folder should be")
    r = CliRunner().invoke(cli, [*args, str(blocked / "run.jsonl")])
    assert r.exit_code == 1 and "Traceback" not in r.output
    assert f"cannot write {blocked / 'run.jsonl'}" in r.stderr
