"""Reliability at the tournament: bad output paths, file permissions, profile names confined to
the tree, a damaged profile state."""

import json
import os
import stat

import pytest
from click.testing import CliRunner

from engine.config import ConfigInvalid
from engine.config.profiles import read_state, use
from engine.files import WriteError, write_atomic
from villa_cli.main import cli


def run(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_write_errors_are_one_line_and_keep_the_old_file(tmp_path):
    blocker = tmp_path / "afile"
    blocker.write_text("x")
    with pytest.raises(WriteError, match="cannot write .*afile/x.png"):
        write_atomic(blocker / "x.png", b"png")
    r = run("simulate", "formation", "default", "--static", "--out", blocker / "x.png")
    assert r.exit_code == 1 and "cannot write" in r.output and "internal error" not in r.output
    if os.path.exists("/dev/full") and stat.S_ISCHR(os.stat("/dev/full").st_mode):
        r = run("simulate", "formation", "default", "--static", "--out", "/dev/full")
        assert r.exit_code == 1 and "No space left on device" in r.output
        assert stat.S_ISCHR(os.stat("/dev/full").st_mode)  # a device is never replaced
    old = tmp_path / "keep.txt"
    old.write_text("old")
    os.chmod(tmp_path, 0o500)  # an unwritable folder
    try:
        if os.geteuid() != 0:  # root writes anyway
            with pytest.raises(WriteError):
                write_atomic(old, "new")
            assert old.read_text() == "old"
    finally:
        os.chmod(tmp_path, 0o700)


def test_written_files_follow_the_umask(tmp_path):
    before = os.umask(0o022)
    try:
        write_atomic(tmp_path / "a.txt", "x")
        assert stat.S_IMODE(os.stat(tmp_path / "a.txt").st_mode) == 0o644
        os.umask(0o077)
        write_atomic(tmp_path / "b.txt", "x")
        assert stat.S_IMODE(os.stat(tmp_path / "b.txt").st_mode) == 0o600
    finally:
        os.umask(before)


@pytest.mark.parametrize("name", ["../../evil", "/some/where/evil", "a/b", ".hidden", ""])
def test_a_profile_is_a_name_inside_profiles(tree, name):
    outside = tree.parent / "evil.yaml"
    outside.write_text("description: outside\noverrides: {}\n")
    with pytest.raises(ConfigInvalid, match="is not a profile name"):
        use(tree, name)
    r = run("--root", tree, "--profile", name, "summary")
    assert r.exit_code != 0 and "Traceback" not in r.output
    r = run("--root", tree, "config", "use", name)
    assert r.exit_code != 0 and not (tree / ".villa" / "active.json").exists()


@pytest.mark.parametrize("content", ['{"active": 5}', "not json", "[1, 2]", '{"active": "../x"}'])
def test_a_damaged_profile_state_is_reported_not_read_as_base(tree, content):
    (tree / ".villa").mkdir()
    (tree / ".villa" / "active.json").write_text(content)
    with pytest.raises(ConfigInvalid, match="active.json"):
        read_state(tree)
    r = run("--root", tree, "summary")
    assert r.exit_code == 1 and "active.json" in r.output and "Traceback" not in r.output
    # a swap repairs it
    assert run("--root", tree, "config", "use", "base").exit_code == 0
    assert json.loads((tree / ".villa" / "active.json").read_text())["active"] is None


def test_a_state_folder_that_is_a_file(tree):
    (tree / ".villa").write_text("oops")
    r = run("--root", tree, "config", "use", "base")
    assert r.exit_code == 1 and "is a file" in r.output and "internal error" not in r.output


def test_a_state_lock_that_cannot_be_opened_is_one_line(tree):
    (tree / ".villa" / "lock").mkdir(parents=True)
    r = run("--root", tree, "config", "use", "no_wireless")
    assert r.exit_code == 1 and "cannot lock the profile state" in r.output
    assert "internal error" not in r.output


@pytest.mark.parametrize(
    "args",
    [
        ["render", "scenes/two_balls.yaml", "--frames", "1", "--out"],
        ["config", "unbundle", "BUNDLE", "--into"],
    ],
)
def test_commands_writing_folders_name_an_unwritable_one(tmp_path, args):
    from helpers import REPO

    blocker = tmp_path / "afile"  # a file where the folder should go
    blocker.write_text("x")
    bundle = tmp_path / "b.yaml"
    assert run("config", "bundle", "--out", bundle).exit_code == 0
    args = [REPO / a if a.startswith("scenes/") else bundle if a == "BUNDLE" else a for a in args]
    r = run(*args, blocker / "sub")
    assert r.exit_code == 1, r.output
    assert f"cannot write {blocker}/sub" in r.output and "internal error" not in r.output


@pytest.mark.slow
@pytest.mark.parametrize("sig", ["TERM", "INT"])
def test_a_signal_ends_a_batch_quickly_without_tracebacks_or_leftovers(sig):
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    villa = Path(sys.executable).with_name("villa")
    seed = str(7_654_321 + len(sig))  # marks this test's processes
    p = subprocess.Popen(
        [
            str(villa),
            "simulate",
            "formation",
            "default",
            "--games",
            "8",
            "--minutes",
            "3",
            "--jobs",
            "2",
            "--seed",
            seed,
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
        preexec_fn=_as_from_a_terminal,
    )
    # signal the batch itself, once both workers run (on a slow machine the start-up alone can
    # take seconds; a signal then is a different case)
    children = Path(f"/proc/{p.pid}/task/{p.pid}/children")
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and p.poll() is None:
        if children.exists() and len(children.read_text().split()) >= 2:
            break
        time.sleep(0.05)
    time.sleep(0.5)
    t0 = time.monotonic()
    os.killpg(p.pid, getattr(signal, f"SIG{sig}"))  # as a terminal's Ctrl-C reaches all
    try:
        out, err = p.communicate(timeout=10)
    finally:
        try:
            os.killpg(p.pid, signal.SIGKILL)  # whatever happened, leave nothing behind
        except ProcessLookupError:
            pass
    assert time.monotonic() - t0 < 2.0
    assert p.returncode != 0 and b"Traceback" not in err and b"interrupted" in err
    time.sleep(0.3)
    left = [d for d in os.listdir("/proc") if d.isdigit() and _cmdline(d).endswith(seed)]
    assert left == []


def _as_from_a_terminal() -> None:
    # a shell without job control (CI runners, `cmd &` in a script) starts programs with Ctrl-C
    # ignored, and Python keeps it ignored, as every Unix program does: a terminal's foreground
    # command gets the default
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _cmdline(pid: str) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return fh.read().replace(b"\0", b" ").decode(errors="replace").strip()
    except OSError:
        return ""


@pytest.mark.parametrize(
    "body, problem",
    [
        ("robots:\n  - {number: true, pose: [0, 0, 0]}\n", "robots[0].number"),
        ("game: {score: [-1, 0]}\n", "game.score[0]"),
        ("announced_set_play: diagonl_pass\n", "did you mean 'diagonal_pass'?"),
        ("previous: {set_play: nosuch}\n", "previous.set_play: unknown set play 'nosuch'"),
        ("opponents:\n" + "  - [0, 0]\n" * 21, "at most 20"),
    ],
)
def test_world_files_refuse_what_no_game_can_hold(tmp_path, body, problem):
    w = tmp_path / "w.yaml"
    w.write_text(body)
    r = run("decide", w)
    assert r.exit_code == 1 and problem in r.stderr and f"{w}:" in r.stderr
    assert "Traceback" not in r.output


def test_non_utf8_logs_and_labels_are_named(tmp_path):
    log, labels = tmp_path / "g.jsonl", tmp_path / "l.jsonl"
    log.write_bytes(b'\xff\xfe{"type": "header"}\n')
    labels.write_bytes(b'{"image": "a.png", "bbox": null}\n\xff\n')
    r = run("replay", log, "--gif", tmp_path / "x.gif")
    assert r.exit_code == 1 and f"{log}: not UTF-8 text (byte 0 is 0xff)" in r.stderr
    frames = tmp_path / "frames"
    frames.mkdir()
    r = run("score-detections", frames, "--labels", labels)
    assert r.exit_code == 1 and f"{labels}: not UTF-8 text (byte 33 is 0xff)" in r.stderr


def test_files_from_a_windows_editor_are_read_as_written(tmp_path):
    # a byte-order mark and CRLF line ends: labels, a sidecar, a joints file
    from engine.vision.labels import read_labels

    bom = b"\xef\xbb\xbf"
    labels = tmp_path / "l.jsonl"
    labels.write_bytes(bom + b'{"image": "a.png", "bbox": [1, 2, 11, 12]}\r\n')
    assert read_labels(labels)["a.png"].boxes == ((1, 2, 11, 12),)
    joints = tmp_path / "j.json"
    joints.write_bytes(bom + b'{"HeadYaw": 0.5}\r\n')
    r = run("kinematics", "--joints", joints, "--format", "json")
    assert r.exit_code == 0, r.output
    frames = tmp_path / "frames"
    frames.mkdir()
    _png(frames / "a.png")
    (frames / "a.json").write_bytes(bom + b'{"frame": 7, "time": 1.5}\r\n')
    r = run("score-detections", frames)
    assert r.exit_code == 0 and "sidecar" not in r.stderr, r.output
    # a bad byte after the mark is still named where it is in the file
    labels.write_bytes(bom + b'{"image": "a.png", "bbox": null}\n\xff\n')
    with pytest.raises(ValueError, match="byte 36 is 0xff"):
        read_labels(labels)


def _png(path, extra: bytes = b"") -> None:
    import struct
    import zlib

    import cv2
    import numpy as np

    png = cv2.imencode(".png", np.full((24, 32, 3), 90, np.uint8))[1].tobytes()

    def chunk(kind, data):
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    path.write_bytes(png[:33] + (chunk(b"sRGB", extra) if extra else b"") + png[33:])


def test_sidecar_and_decoder_problems_name_the_file_in_one_line(tmp_path, capfd):
    frames = tmp_path / "frames"
    frames.mkdir()
    _png(frames / "a.png", extra=b"\x05")  # an sRGB chunk libpng warns about
    _png(frames / "b.png")
    (frames / "b.json").write_text('{"intrinsics": {"fx": 0, "fy": 300, "cx": 16, "cy": 12}}')
    _png(frames / "c.png")
    (frames / "c.json").write_text('{"size": [-160, -120]}')
    from engine.vision.images import ImageWarning
    from villa_cli.main import _show_warning

    with pytest.warns(ImageWarning) as caught:
        r = run("score-detections", frames)
    err = capfd.readouterr().err + r.stderr
    said = [str(w.message) for w in caught]
    assert said == [f"{frames / 'a.png'}: libpng warning: sRGB: invalid"]
    assert "libpng" not in err  # nothing raw from the C library on the terminal
    _show_warning(caught[0].message, ImageWarning, "images.py", 1)  # as the CLI prints it
    assert capfd.readouterr().err == f"villa: warning: {said[0]}\n"
    assert "b.json: intrinsics.pinhole.fx: Input should be greater than 0" in err
    assert "c.json: size.0: Input should be greater than 0" in err
    assert "Traceback" not in err and "FovIntrinsics" not in err


def test_fit_detector_names_missing_images_and_boxes_outside(tmp_path):
    frames = tmp_path / "frames"
    frames.mkdir()
    _png(frames / "a.png")
    labels = tmp_path / "l.jsonl"
    labels.write_text(
        '{"image": "a.png", "bbox": [10, 10, 900, 900]}\n'
        '{"image": "gone.png", "bbox": [1, 1, 5, 5]}\n'
    )
    r = run("fit-detector", labels, "--images", frames, "--out", tmp_path / "f.yaml")
    assert "no image for 1 labelled name(s): gone.png" in r.stderr
    assert "a.png: labelled box [10, 10, 900, 900] is outside the 32x24 image" in r.stderr
    assert r.exit_code == 1 and "no labelled detection could be measured" in r.stderr


def test_gc_listen_shows_an_oversized_packet_and_refuses_a_shared_port():
    import socket

    from engine.gamecontroller import PortInUse, Receiver

    rx = Receiver(0, "127.0.0.1").open()
    port = rx.sock.getsockname()[1]
    try:
        with pytest.raises(PortInUse, match=f"UDP port {port} is in use"):
            Receiver(port, "127.0.0.1").open()
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.sendto(b"RGme\x12" + bytes(65502), ("127.0.0.1", port))
        s.close()
        import time

        for _ in range(50):
            rx.poll()
            if rx.dropped:
                break
            time.sleep(0.02)
        assert rx.drop_reasons == {"a version 18 packet has 118 bytes, got 65507": 1}
    finally:
        rx.close()


def test_world_positions_no_game_can_hold_are_refused_with_a_hint(tmp_path):
    w = tmp_path / "w.yaml"
    w.write_text("robots:\n  - {number: 1, pose: [-4200, 0, 0]}\n")  # millimetres
    r = run("decide", w)
    assert r.exit_code == 1
    assert "robots[0].pose[0]: -4200 m is no length on an SPL field: write metres (-4.2)" in (
        r.stderr
    )
    # 6.3 m ahead is 1.1 m beyond the carpet (4.5 m half field + 0.7 m border); 6.1 m is 0.9
    w.write_text(
        "ball: [6.1, 0]\nrobots:\n  - {number: 1, pose: [0, 0, 0]}\nopponents: [[0, 4.8]]\n"
    )
    r = run("decide", w)
    assert r.exit_code == 1
    assert "opponents[0]: (0, 4.8) lies 1.1 m beyond the carpet" in r.stderr
    assert "ball:" not in r.stderr
