"""`villa validate`, `villa schema`, `villa summary`: exit codes, formats, no tracebacks."""

import json
import subprocess
import sys

import pytest
from click.testing import CliRunner
from helpers import REPO

from villa_cli.main import cli


def run(*args, env=None):
    return CliRunner().invoke(cli, list(args), env=env, catch_exceptions=False)


def test_validate_shipped_config_exits_zero():
    r = run("validate")
    assert r.exit_code == 0, r.output
    assert "valid" in r.output


def test_validate_broken_tree_lists_every_problem_and_exits_one(tree):
    f = tree / "formations" / "default.yaml"
    f.write_text(
        f.read_text()
        .replace("kick_strategy: default", "kick_strategy: defualt")
        .replace("\n  hysteresis: 0.3", "\n  hysteresis: -0.3")
    )
    r = run("--root", str(tree), "validate")
    assert r.exit_code == 1
    lines = [ln for ln in r.stdout.splitlines() if ln]
    assert len(lines) == 1 and "chaser.hysteresis" in lines[0]  # schema errors first
    f.write_text(f.read_text().replace("\n  hysteresis: -0.3", "\n  hysteresis: 0.3"))
    r = run("--root", str(tree), "validate")
    assert r.exit_code == 1
    assert "default.yaml:4:16: kick_strategy: unknown kick strategy 'defualt'" in r.stdout


def test_validate_json_format(tree):
    (tree / "kicks" / "x.yaml").write_text("profiles: {chip: {distance: 1}}\n")
    r = run("validate", "--format", "json", str(tree / "kicks" / "x.yaml"))
    assert r.exit_code == 1
    out = json.loads(r.stdout)
    assert out["valid"] is False
    assert out["errors"][0]["line"] == 1 and out["errors"][0]["path"] == "profiles.chip.time"


def test_env_var_points_at_another_tree(tree):
    (tree / "team.yaml").write_text(
        "name: testers\nformation: default\ndetector: default\nsim: default\n"
    )
    r = run("summary", env={"VILLA_CONFIG_ROOT": str(tree)})
    assert r.exit_code == 0, r.output
    assert "team testers" in r.stdout


def test_usage_error_exits_two():
    r = CliRunner().invoke(cli, ["validate", "--format", "xml"])
    assert r.exit_code == 2


@pytest.mark.parametrize(
    "content",
    [
        b"\x00\x01\x02",
        b"\xff\xfe\xfd",
        b"",
        b"{{{",
        b"[1, 2]",
        b"a: !!python/name:os.system\n",
        b"a: *undefined\n",
    ],
)
def test_no_traceback_for_any_file(tmp_path, content):
    f = tmp_path / "formations" / "x.yaml"
    f.parent.mkdir()
    f.write_bytes(content)
    proc = subprocess.run(
        [sys.executable, "-m", "villa_cli", "validate", str(f)],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stdout + proc.stderr
    assert str(f) in proc.stdout or "x.yaml" in proc.stdout


def test_validate_offers_every_family_and_document_kind():
    # the CLI lists them by hand (importing the models would slow every start): keep it complete
    from engine.config.kinds import DOCUMENTS
    from engine.config.tree import FAMILIES, ROOT_FILES

    option = next(p for p in cli.commands["validate"].params if p.name == "family")
    assert sorted(option.type.choices) == sorted([*FAMILIES, *ROOT_FILES, *DOCUMENTS])


def test_schema_writes_one_file_per_family(tmp_path):
    r = run("schema", "--out", str(tmp_path / "schema"))
    assert r.exit_code == 0, r.output
    names = sorted(p.name for p in (tmp_path / "schema").iterdir())
    assert names == sorted(
        f"{n}.schema.json"
        for n in (
            "team",
            "field",
            "detectors",
            "formations",
            "set_plays",
            "kicks",
            "sim",
            "venues",
            "world",
            "scene",
            "sweep",
            "tune",
            "profile",
        )
    )
    formations = json.loads((tmp_path / "schema" / "formations.schema.json").read_text())
    assert formations["additionalProperties"] is False
    assert "roles" in formations["required"]


def test_every_schema_property_has_a_description():
    from engine.config.schema import json_schemas

    def walk(node, where):
        if isinstance(node, dict):
            for name, prop in node.get("properties", {}).items():
                assert "description" in prop, f"{where}.{name} has no description"
            for k, v in node.items():
                walk(v, f"{where}.{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{where}[{i}]")

    for family, s in json_schemas().items():
        walk(s, family)


def test_length_fields_name_their_unit_in_the_schema():
    from engine.config.schema import json_schemas

    role = json_schemas()["formations"]["$defs"]["Role"]["properties"]
    assert "metres" in role["offset"]["description"]
    chaser = json_schemas()["formations"]["$defs"]["ChaserBid"]["properties"]
    assert "seconds" in chaser["ball_lost_after"]["description"]
    assert "radians" in chaser["bearing_dead_zone"]["description"]


def test_global_options_after_the_command(tmp_path):
    from villa_cli.main import hoist_global_options

    commands = {"validate": None, "config": None, "summary": None}
    assert hoist_global_options(["validate", "--root", "D", "a.yaml"], commands) == [
        "--root",
        "D",
        "validate",
        "a.yaml",
    ]
    assert hoist_global_options(["summary", "--profile=x"], commands) == ["--profile=x", "summary"]
    # config's own subcommands have --profile: left where it is
    assert hoist_global_options(["config", "show", "--profile", "p"], commands) == [
        "config",
        "show",
        "--profile",
        "p",
    ]
    r = CliRunner().invoke(cli, ["validate", "--root", str(tmp_path / "nosuch")])
    assert "No such option" not in r.output


def test_counts_read_as_english():
    from villa_cli.main import plural

    assert [plural(1, "game"), plural(2, "game"), plural(1, "miss"), plural(3, "miss")] == [
        "1 game",
        "2 games",
        "1 miss",
        "3 misses",
    ]
    r = CliRunner().invoke(cli, ["simulate", "game", "--minutes", "0.05", "--seed", "1"])
    assert r.exit_code == 0 and "(2 x 0.05 min, seed 1)" in r.stdout


def test_the_shipped_schemas_are_current_and_every_shipped_yaml_names_its_own():
    import os

    from engine.config.schema import schema_texts

    texts = schema_texts()
    shipped = {p.name: p.read_text() for p in (REPO / "schema").glob("*.schema.json")}
    assert shipped == texts, "schema/ is stale: run `villa schema --out schema/`"
    settings = json.loads((REPO / ".vscode" / "settings.json").read_text())["yaml.schemas"]
    assert set(settings) == {f"./schema/{n}" for n in texts}
    folders = {
        "detectors": "detectors",
        "formations": "formations",
        "set_plays": "set_plays",
        "kicks": "kicks",
        "sim": "sim",
        "venues": "venues",
        "profiles": "profile",
        "scenes": "scene",
        "examples": None,
    }
    yamls = sorted(
        p for p in REPO.rglob("*.yaml") if not {".venv", "out", "tests", "schema"} & set(p.parts)
    )
    assert len(yamls) > 20
    for p in yamls:
        kind = (
            p.stem
            if p.parent in (REPO, REPO / "baselines" / "simple")
            else folders.get(p.parent.name) or p.stem.split("_")[0]
        )
        first = p.read_text().splitlines()[0]
        want = os.path.relpath(REPO / "schema" / f"{kind}.schema.json", p.parent)
        assert first == f"# yaml-language-server: $schema={want}", p


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "game", "--minutes", "nan"],
        ["simulate", "game", "--minutes", "inf"],
        ["detector", "new", "x", "--camera-height", "nan"],
    ],
)
def test_a_number_option_refuses_nan_and_inf_in_one_line(args):
    # click's FloatRange lets nan (and inf without a maximum) through: comparisons are false
    r = CliRunner().invoke(cli, args)
    assert r.exit_code == 2, r.output
    assert f"'{args[-1]}' is not a finite number" in r.output


@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "game", "--minutes", "0.05"],
        ["simulate", "formation", "default", "--games", "1", "--minutes", "0.05"],
        ["render", "scenes/two_balls.yaml", "--out", "unused", "--frames", "1"],
        ["experiment", "table1", "--frames", "2"],
        ["decide", "examples/world_midfield.yaml"],
        ["sweep", "examples/sweep_chaser.yaml", "--out", "unused.jsonl"],
    ],
)
def test_a_negative_seed_is_a_usage_error_not_an_internal_one(args):
    # numpy's generators refuse negative seeds with a ValueError deep in a game
    r = CliRunner().invoke(cli, [*args, "--seed", "-5"])
    assert r.exit_code == 2 and "'--seed': -5 is not in the range x>=0" in r.output, r.output


@pytest.mark.parametrize(
    "args",
    [
        ["score-detections", "/dev/null"],
        ["calibrate-colors", "/dev/null", "/dev/null", "--out", "unused.yaml"],
    ],
)
def test_a_device_given_as_a_folder_is_a_usage_error(args):
    # click's Path(file_okay=False) lets a device through: listing it was an internal error
    r = CliRunner().invoke(cli, args)
    assert r.exit_code == 2 and "'/dev/null' is not a folder" in r.output, r.output
