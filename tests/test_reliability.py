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
    )
    time.sleep(3.0)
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


def _cmdline(pid: str) -> str:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return fh.read().replace(b"\0", b" ").decode(errors="replace").strip()
    except OSError:
        return ""
