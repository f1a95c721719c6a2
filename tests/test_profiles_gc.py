"""Profiles and swaps, the run loop, and GameController packets."""

import json
import multiprocessing as mp
import random
import socket
import struct
import textwrap

import pytest
import yaml
from click.testing import CliRunner
from conftest import REPO
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.config import ConfigInvalid
from engine.config import profiles as prof
from engine.gamecontroller import PacketError, Receiver, build, parse
from engine.run import FileWorld, RunLoop, apply_gc
from engine.strategy.io import load_world
from villa_cli.main import cli


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


@pytest.fixture
def ptree(tree):
    write(
        tree / "profiles" / "short.yaml",
        """
        description: short carpet
        overrides:
          kicks/default.yaml:
            profiles:
              long_straight: {distance: 3.0}
          formations/default.yaml:
            roles:
              forward: {offset: [2.0, 0.5]}
        """,
    )
    write(
        tree / "profiles" / "shorter.yaml",
        """
        base: short
        overrides:
          kicks/default.yaml:
            profiles:
              long_straight: {distance: 2.8}
        """,
    )
    write(
        tree / "profiles" / "broken.yaml",
        """
        overrides:
          kicks/default.yaml:
            profiles:
              long_straight: {distance: -1}
        """,
    )
    return tree


# -- profiles -------------------------------------------------------------------------------


def test_profile_deep_merges_over_the_tree(ptree):
    base = prof.load(ptree, None)
    short = prof.load(ptree, "short")
    shorter = prof.load(ptree, "shorter")
    assert base.kick_profiles["long_straight"].distance == 3.95
    assert short.kick_profiles["long_straight"].distance == 3.0
    assert shorter.kick_profiles["long_straight"].distance == 2.8  # built on short
    assert shorter.formations["default"].roles["forward"].offset == (2.0, 0.5)
    # untouched siblings survive the merge
    assert short.formations["default"].roles["forward"].x_clamp.max == 3.5
    assert short.kick_profiles["long_straight"].time == 2.0


def test_invalid_profile_errors_point_at_the_profile(ptree):
    with pytest.raises(ConfigInvalid) as exc:
        prof.load(ptree, "broken")
    [e] = exc.value.errors
    assert e.file.endswith("profiles/broken.yaml") and e.line == 4
    assert e.path == "profiles.long_straight.distance"


def test_validate_a_profile_file(ptree):
    from engine.config import check_paths

    assert check_paths([ptree / "profiles" / "short.yaml"]) == []
    [e] = check_paths([ptree / "profiles" / "broken.yaml"])
    assert e.file.endswith("profiles/broken.yaml") and e.line == 4


def test_unknown_and_circular_profiles(ptree):
    with pytest.raises(ConfigInvalid, match="did you mean 'short'"):
        prof.load(ptree, "shrt")
    write(ptree / "profiles" / "a.yaml", "base: b\n")
    write(ptree / "profiles" / "b.yaml", "base: a\n")
    with pytest.raises(ConfigInvalid, match="circle: a -> b -> a"):
        prof.load(ptree, "a")


def test_explain_and_diff(ptree):
    [f] = prof.explain(ptree, "shorter", "kicks/default.yaml:profiles.long_straight.distance")
    assert f["value"] == 2.8 and f["set_by"].endswith("profiles/shorter.yaml")
    assert f["line"] == 5 and f["overrides"]["value"] == 3.95
    rows = prof.diff(ptree, None, "short")
    assert ("kicks/default.yaml", "profiles.long_straight.distance", 3.95, 3.0) in rows
    assert ("formations/default.yaml", "roles.forward.offset", [3.0, 0.7], [2.0, 0.5]) in rows
    assert len(rows) == 2


def test_use_validates_first_and_rollback(ptree):
    with pytest.raises(ConfigInvalid):
        prof.use(ptree, "broken")
    assert prof.read_state(ptree).active is None  # nothing changed
    prof.use(ptree, "short")
    prof.use(ptree, "shorter")
    st_ = prof.read_state(ptree)
    assert (st_.active, st_.previous) == ("shorter", "short")
    prof.rollback(ptree)
    assert prof.read_state(ptree).active == "short"


def _swap_many(args):
    root, name, n = args
    for _ in range(n):
        prof.use(root, name)
    return name


def test_concurrent_swaps_leave_one_consistent_active_profile(ptree):
    ctx = mp.get_context("fork")
    with ctx.Pool(2) as pool:
        pool.map(_swap_many, [(ptree, "short", 15), (ptree, "shorter", 15)])
    raw = json.loads(prof.state_path(ptree).read_text())
    assert raw["active"] in ("short", "shorter")
    assert raw["previous"] in ("short", "shorter", None)
    assert not list((ptree / ".villa").glob(".active.json.*"))  # no temporary leftovers
    assert prof.load(ptree, raw["active"])


def test_bundle_round_trip_and_tamper_check(ptree, tmp_path):
    text = prof.bundle_text(ptree, "short")
    b = tmp_path / "robot.yaml"
    b.write_text(text)
    config = prof.load_bundle(b, tmp_path / "unpacked")
    assert config.kick_profiles["long_straight"].distance == 3.0
    doc = yaml.safe_load(text)
    doc["files"]["kicks/default.yaml"]["profiles"]["long_straight"]["distance"] = 9.0
    b.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigInvalid, match="content hash does not match"):
        prof.load_bundle(b, tmp_path / "again")


def test_config_cli(ptree, tmp_path):
    run = lambda *a: CliRunner().invoke(cli, ["--root", str(ptree), *a])  # noqa: E731
    r = run("config", "use", "broken")
    assert r.exit_code == 1 and "nothing was changed" in r.stderr
    r = run("config", "use", "short")
    assert r.exit_code == 0 and "active profile: short" in r.stdout
    r = run("config", "list")
    assert "* short" in r.stdout
    r = run("config", "show", "--explain", "profiles.long_straight.distance")
    assert "= 3.0" in r.stdout and "short.yaml:5" in r.stdout
    r = run("config", "diff", "base", "shorter")
    assert "profiles.long_straight.distance: 3.95 -> 2.8" in r.stdout
    r = run("config", "bundle", "--out", str(tmp_path / "b.yaml"))
    assert r.exit_code == 0 and "profile short" in r.stdout
    r = run("validate")  # every profile is validated with the tree
    assert r.exit_code == 1 and "broken.yaml:4" in r.stdout
    r = run("config", "rollback")
    assert "active profile: base" in r.stdout


# -- the run loop -------------------------------------------------------------------------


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


# -- GameController packets ---------------------------------------------------------------


def v7_packet():
    """Built byte by byte from the published 2013 layout (spl-facts section 7)."""
    b = bytearray(116)
    b[0:4] = b"RGme"
    b[4:8] = (7).to_bytes(4, "little")
    b[8], b[9], b[10], b[11], b[12] = 5, 3, 0, 1, 0  # 5 players, playing, 2nd half, red
    b[16:20] = (412).to_bytes(4, "little")
    b[20], b[21], b[22], b[23] = 12, 0, 1, 2  # team 12, blue, score 2
    b[68], b[69], b[70], b[71] = 34, 1, 1, 3  # team 34, red, score 3
    b[72 + 2 * 4 : 72 + 2 * 4 + 2] = (2).to_bytes(2, "little")  # team 34 player 3: penalty 2
    b[72 + 2 * 4 + 2 : 72 + 2 * 4 + 4] = (25).to_bytes(2, "little")
    return bytes(b)


def v18_packet():
    """Built byte by byte from the current layout (spl-facts section 7)."""
    b = bytearray(118)
    b[0:4] = b"RGme"
    b[4], b[5], b[6] = 18, 77, 7
    b[9], b[10], b[11], b[12], b[13] = 0, 3, 4, 1, 34  # normal, playing, kick-in, 1st half
    b[14:16] = (-5).to_bytes(2, "little", signed=True)
    b[18], b[22] = 12, 1  # team 12, score 1
    b[68], b[72] = 34, 4  # team 34, score 4
    b[28 + 2 * 1], b[28 + 2 * 1 + 1] = 5, 17  # team 12 player 2: penalty 5, 17 s
    return bytes(b)


def test_version_7_packet_decodes():
    s = parse(v7_packet())
    assert (s.version, s.state, s.half, s.secs_remaining) == (7, "playing", 2, 412)
    assert s.kicking_team == 34  # red kicks off, team 34 is red
    assert [(t.number, t.score) for t in s.teams] == [(12, 2), (34, 3)]
    assert s.team(34).penalties[2] == (2, 25) and s.team(34).penalised(3)
    assert not s.team(12).penalised(3)


def test_version_18_packet_decodes():
    s = parse(v18_packet())
    assert (s.version, s.packet_number, s.players_per_team) == (18, 77, 7)
    assert (s.state, s.set_play, s.half, s.kicking_team) == ("playing", "kick_in", 1, 34)
    assert s.secs_remaining == -5
    assert [(t.number, t.score) for t in s.teams] == [(12, 1), (34, 4)]
    assert s.team(12).penalties[1] == (5, 17) and len(s.team(12).penalties) == 20


def test_version_18_fields_a_strategy_may_need():
    b = bytearray(v18_packet())
    b[7], b[8] = 1, 1  # playoff, most passes
    b[16:18] = (25).to_bytes(2, "little", signed=True)  # secondary time 25 s
    b[18 + 3] = 1  # team 12: goalkeeper is player 1
    b[18 + 2] = 6  # goalkeeper colour 6
    b[18 + 6 : 18 + 8] = (3).to_bytes(2, "little")  # single shots bits
    b[18 + 8 : 18 + 10] = (1150).to_bytes(2, "little")  # message budget 1150
    s = parse(bytes(b))
    assert (s.competition_phase, s.competition_type, s.secondary_time) == (
        "playoff",
        "most_passes",
        25,
    )
    t = s.team(12)
    assert (t.goalkeeper, t.goalkeeper_colour, t.single_shots, t.message_budget) == (1, 6, 3, 1150)
    from villa_cli.run_cmds import describe

    line = describe(s)
    assert "1150 messages left" in line and "keeper 1" in line and "playoff" in line
    v7 = bytearray(v7_packet())
    v7[13], v7[14:16] = 1, (42).to_bytes(2, "little")  # drop-in by red, 42 s ago
    s7 = parse(bytes(v7))
    assert (s7.drop_in_team, s7.drop_in_time) == (1, 42)


def test_build_matches_the_layouts():
    assert parse(build(7, "ready", True, 600, 12, ((12, 0), (34, 1)))).kicking_team == 12
    s = parse(build(18, "finished", False, 0, None, ((1, 3), (2, 4)), {1: [5]}))
    assert (s.state, s.half, s.kicking_team, s.team(1).penalised(5)) == ("finished", 2, None, True)
    # the penalty code itself, read by hand from the v18 layout (spl-facts 7): the first team's
    # 50 bytes start at byte 18, its players' (penalty u8, secs u8) after 10 bytes; pushing is 2
    raw = build(18, "playing", True, 300, None, ((1, 0), (2, 0)), {1: [5]})
    player5 = 18 + 10 + 2 * 4
    assert raw[player5] == 2 and raw[player5 + 1] == 30


@pytest.mark.parametrize(
    "data,reason",
    [
        (b"", "too short"),
        (b"RGme\x12", "too short"),
        (b"XXXX" + bytes(114), "wrong header"),
        (b"RGme" + bytes([9]) + bytes(113), "unknown version"),
        (v18_packet()[:-1], "118 bytes"),
        (v18_packet() + b"\x00", "118 bytes"),
        (v7_packet()[:100], "116 bytes"),
    ],
)
def test_anything_else_is_rejected(data, reason):
    with pytest.raises(PacketError, match=reason):
        parse(data)


@settings(max_examples=500, deadline=None)
@given(st.binary(max_size=200))
def test_random_bytes_never_raise_in_the_receiver(data):
    rx = Receiver()
    rx.feed(data)
    assert rx.received + rx.dropped == 1


@settings(max_examples=500, deadline=None)
@given(st.sampled_from([v7_packet(), v18_packet()]), st.integers(0, 2**32 - 1), st.integers(1, 8))
def test_mutated_packets_never_raise(packet, seed, flips):
    rng = random.Random(seed)
    b = bytearray(packet)
    for _ in range(flips):
        b[rng.randrange(len(b))] = rng.randrange(256)
    rx = Receiver()
    state = rx.feed(bytes(b))
    assert (state is None) == (rx.dropped == 1)


def test_receiver_over_udp_loopback():
    probe = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    probe.bind(("127.0.0.1", 0))
    port = probe.getsockname()[1]
    probe.close()
    rx = Receiver(port, "127.0.0.1").open()
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        tx.sendto(b"nonsense", ("127.0.0.1", port))
        tx.sendto(v18_packet(), ("127.0.0.1", port))
        import time

        for _ in range(50):
            state = rx.poll()
            if state is not None:
                break
            time.sleep(0.01)
        assert state is not None and state.version == 18
        assert rx.dropped == 1
    finally:
        tx.close()
        rx.close()


def test_return_packet_byte_by_byte():
    from engine.gamecontroller import return_packet

    raw = return_packet(3, 12, True, (1.5, -0.25, 0.5), 0.75, (0.4, 0.1))
    assert len(raw) == 32
    # RoboCupGameControlReturnData v4, read by hand: "RGrt", version, player, team, fallen,
    # pose x, y (mm) and theta (rad), ball age (s), ball x, y (mm, relative to the robot)
    assert raw[:4] == b"RGrt" and raw[4] == 4 and raw[5] == 3 and raw[6] == 12 and raw[7] == 1
    floats = struct.unpack("<6f", raw[8:32])
    assert floats == pytest.approx((1500.0, -250.0, 0.5, 0.75, 400.0, 100.0))
    never = return_packet(1, 12, False, (0.0, 0.0, 0.0), None, None)
    assert never[7] == 0 and struct.unpack("<f", never[20:24])[0] == -1.0


def test_villa_run_answers_the_gamecontroller_over_loopback(tmp_path):
    import time

    from engine.gamecontroller import Receiver, ReturnSender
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
