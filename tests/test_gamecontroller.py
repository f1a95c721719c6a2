"""GameController packets: v7 and v18 decoded byte by byte, built, refused, over UDP."""

import random
import socket
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from engine.gamecontroller import PacketError, Receiver, build, parse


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
    # players 6..20 of a 5-a-side team are substitutes (penalty 14), as a GameController sends
    first = [raw[18 + 10 + 2 * p] for p in range(20)]
    assert first[:4] == [0, 0, 0, 0] and first[5:] == [14] * 15
    # v7: 11 players of (penalty u16, secs u16) after number, colour, goal colour, score (4 B)
    # from byte 20 (spl-facts 7)
    v7 = build(7, "playing", True, 300, None, ((1, 0), (2, 0)), {1: [2]})
    codes = [struct.unpack_from("<HH", v7, 20 + 4 + 4 * p) for p in range(11)]
    assert codes[1] == (2, 30) and codes[0] == (0, 0) and codes[5:] == [(14, 0)] * 6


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


@pytest.mark.parametrize("version", ["7", "18"])
def test_villa_gc_send_packets_decode_to_what_was_asked(version):
    from click.testing import CliRunner

    from villa_cli.main import cli

    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.bind(("127.0.0.1", 0))
    rx.settimeout(5)
    port = str(rx.getsockname()[1])
    args = ["gc", "send", "--port", port, "--version", version, "--team", "5", "--opponent", "9"]
    args += ["--state", "playing", "--score", "3", "2", "--secs", "321", "--penalised", "2"]
    r = CliRunner().invoke(cli, [*args, "--count", "1"])
    assert r.exit_code == 0, r.output
    gs = parse(rx.recv(1024))
    rx.close()
    ours, theirs = gs.team(5), gs.team(9)
    assert gs.state == "playing" and gs.secs_remaining == 321
    assert (ours.score, theirs.score) == (3, 2)
    assert ours.penalties[1][0] != 0 and ours.penalties[0][0] == 0  # player 2 penalised, 1 not


@pytest.mark.parametrize(
    "extra, message",
    [
        (["--score", "300", "1"], "300 is not in the range 0<=x<=255"),
        (["--secs", "40000"], "40000 is not in the range 0<=x<=32767"),
        (["--version", "7", "--penalised", "15"], "a version 7 packet has players 1-11"),
        (["--penalised", "25"], "25 is not in the range 1<=x<=20"),
    ],
)
def test_villa_gc_send_refuses_what_a_packet_cannot_hold(extra, message):
    from click.testing import CliRunner

    from villa_cli.main import cli

    r = CliRunner().invoke(cli, ["gc", "send", "--count", "1", "--port", "9", *extra])
    assert r.exit_code == 2 and message in r.output, r.output
