"""Profiles: overlays, errors at the profile's lines, explain and diff, swaps, bundles."""

import json
import multiprocessing as mp

import pytest
import yaml
from click.testing import CliRunner
from helpers import write

from engine.config import ConfigInvalid, bundles, load_tree
from engine.config import explain as explained
from engine.config import profiles as prof
from villa_cli.main import cli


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
    [f] = explained.explain(ptree, "shorter", "kicks/default.yaml:profiles.long_straight.distance")
    assert f["value"] == 2.8 and f["set_by"].endswith("profiles/shorter.yaml")
    assert f["line"] == 5 and f["overrides"]["value"] == 3.95
    rows = explained.diff(ptree, None, "short")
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
    text = bundles.bundle_text(ptree, "short")
    b = tmp_path / "robot.yaml"
    b.write_text(text)
    config = bundles.load_bundle(b, tmp_path / "unpacked")
    assert config.kick_profiles["long_straight"].distance == 3.0
    doc = yaml.safe_load(text)
    doc["files"]["kicks/default.yaml"]["profiles"]["long_straight"]["distance"] = 9.0
    b.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigInvalid, match="content hash does not match"):
        bundles.load_bundle(b, tmp_path / "again")


def test_a_bundle_unpacks_into_the_same_config_with_the_teams_comments(ptree, tmp_path):
    kicks = (ptree / "kicks" / "default.yaml").read_text()
    comments = [line.strip() for line in kicks.splitlines() if line.strip().startswith("#")]
    assert len(comments) >= 3
    b = tmp_path / "robot.yaml"
    run = lambda *a: CliRunner().invoke(cli, ["--root", str(ptree), *a])  # noqa: E731
    assert run("config", "bundle", "--out", str(b), "--profile", "short").exit_code == 0
    r = run("config", "verify", str(b))
    assert r.exit_code == 0 and "profile short" in r.output and "matches" in r.output
    into = tmp_path / "tree"
    r = run("config", "unbundle", str(b), "--into", str(into))
    assert r.exit_code == 0, r.output
    unpacked = (into / "kicks" / "default.yaml").read_text()
    for c in comments:  # every comment of the team's file survives the trip
        assert c in unpacked
    # the same config as the profile resolved over the tree, by its hash
    assert load_tree(into).content_hash() == prof.load(ptree, "short").content_hash()
    assert "distance: 3.0" in unpacked  # the profile's value, in the team's layout
    r = run("config", "unbundle", str(b), "--into", str(into))
    assert r.exit_code == 1 and "is not empty" in r.stderr
    b.write_text(b.read_text().replace("distance: 3.0", "distance: 3.1", 1))
    for cmd in (["verify", str(b)], ["unbundle", str(b), "--into", str(tmp_path / "t2")]):
        r = run("config", *cmd)
        assert r.exit_code == 1 and "content hash does not match" in r.stderr
    assert not (tmp_path / "t2").exists()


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
