"""The YAML loader and the schemas: every rule gets a broken file, checked for line and message."""

import math
import textwrap
from pathlib import Path

import pytest
from click.testing import CliRunner
from helpers import REPO

from engine.config import check_paths, check_tree, load_tree
from engine.config.quantities import ExpressionError, evaluate
from engine.config.yaml_loader import YamlProblem, load_document
from villa_cli.main import cli

BOX = "{model: box, y: [0, 255], u: [0, 255], v: [0, 255]}"
FIELD_COLORS = f"{{orange: {BOX}, green: {BOX}, white: {BOX}}}"  # a detector needs all three


def write(root: Path, rel: str, text: str) -> Path:
    p = root / rel
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(textwrap.dedent(text).lstrip("\n"))
    return p


def errors_for(root: Path, rel: str) -> list:
    errs = check_paths([root / rel])
    assert errs, f"expected problems in {rel}"
    return errs


def only_error(root: Path, rel: str):
    errs = errors_for(root, rel)
    assert len(errs) == 1, [str(e) for e in errs]
    return errs[0]


def test_shipped_config_is_valid():
    config, errors = check_tree(REPO)
    assert errors == []
    assert config.team.formation in config.formations
    # spot-check the 2013 values converted to SI units (spl-facts sections 5 and 6)
    chaser = config.formation.chaser
    assert chaser.bearing_dead_zone == pytest.approx(math.radians(30))
    assert chaser.bearing_weight == pytest.approx(0.003 * 180 / math.pi, rel=1e-3)
    assert chaser.obstacle_memory == pytest.approx(0.25)
    assert config.kick_profiles["walk_kick_front"].time == pytest.approx(0.25)
    assert config.kick_profiles["walk_kick_angled_left"].heading == pytest.approx(math.pi / 4)
    assert config.formation.keeper.home[0] == pytest.approx(-4.2)
    assert config.formation.roles["defender"].offset == (-1.8, 1.5)
    ball = {f.name: f for f in config.detector.ball.features}
    assert len(ball) == 9 and ball["world_height"].sd == 0.26
    assert len([f for f in config.detector.robot.features if f.enabled]) == 8
    assert len(config.detector.penalty_cross.features) == 4
    assert set(config.set_plays) == {"diagonal_pass", "bury_deep"}


# (file, content, line, column or None, key path, words in the message)
BROKEN = [
    (
        "formations/f.yaml",
        """
        roles:
          defender: {offset: [0, 0]}
          defender: {offset: [1, 0]}
        areas: [{name: a, roles: [defender]}]
        """,
        3,
        3,
        "roles.defender",
        "duplicate key 'defender' (first at line 2)",
    ),
    (
        "formations/f.yaml",
        """
        roles:
          defender: {offset: [0, 0], goal_shadw: true}
        areas: [{name: a, roles: [defender]}]
        """,
        2,
        30,
        "roles.defender.goal_shadw",
        "did you mean 'goal_shadow'",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0]}}
        areas: [{name: a, roles: [defender]}]
        decision_rate: .inf
        """,
        3,
        16,
        "decision_rate",
        "finite",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, .nan]}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.offset[1]",
        "finite",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0], goal_shadow: maybe}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.goal_shadow",
        "boolean",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {x_clamp: {min: 1}}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.offset",
        "missing required key 'offset'",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [-half_lenght + 1, 0]}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.offset[0]",
        "unknown name 'half_lenght'",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: ["__import__('os').getcwd()", 0]}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.offset[0]",
        "cannot read",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0]}}
        areas: [{name: a, roles: [defender]}]
        chaser: {obstacle_memory: 2 hours}
        """,
        3,
        27,
        "chaser.obstacle_memory",
        "cannot read '2 hours' as a duration",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0], x_clamp: {min: 1, max: -1}}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.x_clamp",
        "min 1.0 is greater than max -1.0",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0]}}
        areas:
          - {name: a, roles: [defender]}
          - {name: b, ball_x: {min: 0}, roles: [defender]}
        """,
        4,
        None,
        "areas[1]",
        "last area must match any ball position",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0]}}
        areas: [{name: a, roles: [defender, suporter]}]
        """,
        2,
        None,
        "areas[0].roles[1]",
        "unknown role 'suporter'",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0]}}
        areas: [{name: a, roles: [defender]}]
        kick_strategy: defualt
        """,
        3,
        16,
        "kick_strategy",
        "did you mean 'default'",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0, 1]}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.offset",
        "too many items",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0]}}
        areas: [{name: a, roles: [defender]}]
        """,
        1,
        None,
        "roles.defender.offset",
        "too few items",
    ),
    (
        "formations/f.yaml",
        """
        roles: {defender: {offset: [0, 0]}}
        areas: [{name: a, roles: [defender]}]
        rules: [{name: r, when: {half: 3}, then: {}}]
        """,
        3,
        None,
        "rules[0].when.half",
        "got 3",
    ),
    (
        "detectors/d.yaml",
        """
        colors: {orange: {model: box, y: [0, 255], u: [0, 255], v: [0, 255]}}
        ball: {color: orange, features: [{name: orange_fraction, mean: 1, sd: 1}]}
        """,
        1,
        None,
        "",
        "no colour class 'green' or 'white': the ball features measure the carpet as 'green'",
    ),
    (
        "detectors/d.yaml",
        """
        colors: FIELD_COLORS
        ball: {color: orange, features: [{name: orange_fraction, mean: 1, sd: 0}]}
        """,
        2,
        None,
        "ball.features[0].sd",
        "greater than 0",
    ),
    (
        "detectors/d.yaml",
        """
        colors: FIELD_COLORS
        ball: {color: orange, threshold: 1.5, features: [{name: orange_fraction, mean: 1, sd: 1}]}
        """,
        2,
        None,
        "ball.threshold",
        "less than or equal to 1",
    ),
    (
        "detectors/d.yaml",
        """
        colors: FIELD_COLORS
        ball: {color: orang, features: [{name: orange_fraction, mean: 1, sd: 1}]}
        """,
        2,
        None,
        "ball.color",
        "did you mean 'orange'",
    ),
    (
        "detectors/d.yaml",
        """
        colors: FIELD_COLORS
        ball: {color: orange, features: [{name: orange_fracton, mean: 1, sd: 1}]}
        """,
        2,
        None,
        "ball.features[0].name",
        "did you mean 'orange_fraction'",
    ),
    (
        "detectors/d.yaml",
        """
        colors: FIELD_COLORS
        ball:
          color: orange
          features:
            - {name: velocity, mean: 0, sd: 1}
            - {name: velocity, mean: 0, sd: 1}
        """,
        6,
        None,
        "ball.features[1].name",
        "listed twice",
    ),
    (
        "detectors/d.yaml",
        """
        colors:
          orange: {model: gaussian, mean: [1, 2, 3], covariance: [[1, 0, 0], [0, -1, 0], [0, 0, 1]]}
        """,
        2,
        None,
        "colors.orange",
        "positive definite",
    ),
    (
        "detectors/d.yaml",
        """
        colors: {orange: {model: box, y: [200, 10], u: [0, 255], v: [0, 255]}}
        """,
        1,
        None,
        "colors.orange",
        "reversed",
    ),
    (
        "detectors/d.yaml",
        """
        colors: {orange: {model: gauss, mean: [1, 2, 3]}}
        """,
        1,
        None,
        "colors.orange",
        "'gaussian', 'mixture', 'box'",
    ),
    (
        "detectors/d.yaml",
        """
        colors: FIELD_COLORS
        ball: {color: orange, features: [{name: velocity, mean: 0, sd: 1, one_sided: up}]}
        """,
        2,
        None,
        "ball.features[0].one_sided",
        "'above' or 'below'",
    ),
    (
        "set_plays/s.yaml",
        """
        trigger: own_kickoff
        participants: [{role: chaser, action: {kick: dribble, move_to: [0, 0]}}]
        """,
        2,
        None,
        "participants[0].action",
        "not both",
    ),
    (
        "set_plays/s.yaml",
        """
        trigger: own_kickoff
        participants: [{role: chaser, action: {kick: dribble}}]
        """,
        2,
        None,
        "participants[0].action",
        "needs 'heading', 'target' or 'pass_to'",
    ),
    (
        "set_plays/s.yaml",
        """
        trigger: kickof
        participants: [{role: chaser, action: {kick: dribble, heading: 0}}]
        """,
        1,
        10,
        "trigger",
        "own_kickoff",
    ),
    (
        "set_plays/s.yaml",
        """
        trigger: own_kickoff
        participants: [{role: chaser, action: {kick: dribbel, heading: 0}}]
        """,
        2,
        None,
        "participants[0].action.kick",
        "did you mean 'dribble'",
    ),
    (
        "kicks/k.yaml",
        """
        profiles:
          dribble: {distance: 0.3, time: 1s}
        """,
        2,
        None,
        "profiles.dribble",
        "also defined in",
    ),
    (
        "kicks/k.yaml",
        """
        strategies:
          mine: {kicks: [supr], default_kick: dribble}
        """,
        2,
        None,
        "strategies.mine.kicks[0]",
        "did you mean 'super'",
    ),
    (
        "kicks/k.yaml",
        """
        profiles:
          chip: {distance: -1, time: 1}
        """,
        2,
        None,
        "profiles.chip.distance",
        "greater than 0",
    ),
    (
        "kicks/k.yaml",
        """
        profiles:
          chip: {distance: 1, time: 1 fortnight}
        """,
        2,
        None,
        "profiles.chip.time",
        "as a duration",
    ),
    (
        "field.yaml",
        """
        length: 9
        goal_width: 7
        """,
        1,
        None,
        "",
        "goal_width must be smaller",
    ),
    (
        "team.yaml",
        """
        formation: attack
        """,
        1,
        12,
        "formation",
        "unknown formation 'attack'",
    ),
]


@pytest.mark.parametrize(
    "rel,text,line,col,path,words", BROKEN, ids=[f"{b[0]}:{b[-1][:30]}" for b in BROKEN]
)
def test_broken_file_is_reported_with_line_and_message(tree, rel, text, line, col, path, words):
    write(tree, rel, text.replace("FIELD_COLORS", FIELD_COLORS))
    err = only_error(tree, rel)
    assert err.file.endswith(rel)
    assert err.line == line
    if col is not None:
        assert err.column == col
    assert err.path == path
    assert words in err.message
    assert load_fails(tree)


def load_fails(root: Path) -> bool:
    config, errors = check_tree(root)
    return config is None and bool(errors)


@pytest.mark.parametrize(
    "raw,words,line",
    [
        (b"", "is empty", 1),
        (b"a: [1, 2\n", "not valid YAML", 2),
        (b"\xff\xfe\x00x", "binary", 0),
        (b"a: 1\n\xe9t\xe9: 2\n", "not UTF-8", 2),
        (b"- 1\n- 2\n", "expected a mapping", 1),
        (b"a: &x [*x]\n", "", 0),
        (b"a: !!python/object:os.system x\n", "", 0),
        (b"a: !!binary aGVsbG8=\n", "unsupported YAML value", 1),
        # a tag on a mapping or list is no plain YAML either: refused, not silently dropped
        (b"a: 1\nb: !!python/object:os.system {cmd: ls}\n", "tag !!python/object:os.system", 2),
        (b"!!python/object/new:os.system [ls]\n", "tag !!python/object/new:os.system", 1),
        (b"a:\n  - !custom [1]\n", "unsupported YAML tag !custom", 2),
        (b"a:\n\tb: 1\n", "(a tab: YAML indents with spaces)", 2),
        (b"a: 1\nb: [2, *speed]\n", "(*speed: no anchor &speed comes before it)", 2),
    ],
)
def test_unreadable_files_get_one_clear_error(tree, raw, words, line):
    p = tree / "kicks" / "bad.yaml"
    p.write_bytes(raw)
    errs = check_paths([p])
    assert len(errs) >= 1
    assert words in errs[0].message
    if line:
        assert errs[0].line == line


def test_the_standard_tags_of_mappings_and_lists_still_load(tmp_path):
    p = tmp_path / "tags.yaml"
    p.write_text("a: !!map {b: 1}\nc: !!seq [1, 2]\nd: &x {e: 2}\nf:\n  <<: *x\n  g: 3\n")
    assert load_document(p).data == {
        "a": {"b": 1},
        "c": [1, 2],
        "d": {"e": 2},
        "f": {"e": 2, "g": 3},
    }


def test_directory_and_missing_file(tree):
    errs = check_paths([tree / "kicks" / "nope.yaml", tree / "kicks" / "sub.yaml"])
    assert [e.message for e in errs] == ["no such file; check the path"] * 2
    (tree / "detectors" / "dir.yaml").mkdir()
    errs = check_tree(tree)[1]
    assert any("is a directory" in e.message for e in errs)


def test_every_problem_is_reported_not_only_the_first(tree):
    write(
        tree,
        "formations/f.yaml",
        """
        roles:
          defender: {offset: [0, 0], goal_shadw: true}
          defender: {offset: [0, 0]}
        areas: [{name: a, roles: [defender]}]
        decision_rate: -1
        assignment: greedy
        """,
    )
    errs = errors_for(tree, "formations/f.yaml")
    assert {e.path for e in errs} == {"roles.defender", "decision_rate", "assignment"}
    assert [e.line for e in errs] == [3, 5, 6]


def test_yaml_merge_keys_and_anchors_work(tree):
    write(
        tree,
        "formations/f.yaml",
        """
        base: &base {offset: [0, 0], x_clamp: {min: -1}}
        """,
    )
    errs = errors_for(tree, "formations/f.yaml")
    assert "base" in {e.path for e in errs}  # an unknown top-level key, reported at its own line
    write(
        tree,
        "formations/f.yaml",
        """
        roles:
          defender: &d {offset: [0, 0], x_clamp: {min: -1}}
          supporter: {<<: *d, offset: [1, 1]}
        areas: [{name: a, roles: [defender, supporter]}]
        """,
    )
    config = load_tree(tree)
    assert config.formations["f"].roles["supporter"].offset == (1.0, 1.0)
    assert config.formations["f"].roles["supporter"].x_clamp.min == -1.0


def test_field_names_follow_the_field(tree):
    # one formation serves any field size: expressions follow field.yaml
    (tree / "field.yaml").write_text("length: 6.0\nwidth: 4.0\n")
    config = load_tree(tree)
    assert config.formation.keeper.home[0] == pytest.approx(-3.0 + 0.3)


def test_loose_file_needs_family(tree, tmp_path):
    loose = tmp_path / "mine.yaml"
    loose.write_text("profiles: {chip: {distance: 1, time: 1}}\n")
    errs = check_paths([loose])
    assert "cannot tell which config family" in errs[0].message
    assert check_paths([loose], root=tree, family="kicks") == []


@pytest.mark.parametrize(
    "text,kind,expected",
    [
        ("-half_length + 1.5", "length", -3.0),
        ("1500mm", "length", 1.5),
        ("2 * goal_half_width - 10cm", "length", 1.5),
        ("max(0.5, half_width / 2)", "length", 1.5),
        ("30deg", "angle", math.pi / 6),
        ("pi / 2", "angle", math.pi / 2),
        ("-45 deg", "angle", -math.pi / 4),
        ("300ms", "duration", 0.3),
        ("2.5s", "duration", 2.5),
        ("1min", "duration", 60.0),
        ("1e3mm", "length", 1.0),
    ],
)
def test_expressions(text, kind, expected):
    names = {"half_length": 4.5, "half_width": 3.0, "goal_half_width": 0.8}
    assert evaluate(text, kind, names) == pytest.approx(expected)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os')",
        "open('x')",
        "half_length.real",
        "[1, 2]",
        "1 if 1 else 2",
        "lambda: 1",
        "1/0",
        "10 ** 400",
        "2 ** 99",
        "x",
        "1 +",
        "1500 mm mm",
        "(1).__class__",
    ],
)
def test_expressions_reject_anything_else(text):
    with pytest.raises(ExpressionError):
        evaluate(text, "length", {"half_length": 4.5})


def test_duplicate_key_position(tmp_path):
    p = tmp_path / "x.yaml"
    p.write_text("a: 1\nb:\n  c: 1\n  c: 2\n")
    doc = load_document(p)
    assert len(doc.problems) == 1
    assert (doc.problems[0].line, doc.problems[0].column) == (4, 3)
    assert doc.marks[("b", "c")] == (4, 6)


def test_empty_document_raises_yaml_problem(tmp_path):
    p = tmp_path / "x.yaml"
    p.write_text("# only a comment\n")
    with pytest.raises(YamlProblem):
        load_document(p)


def test_references_are_declared_on_the_fields(tree):
    from engine.config.references import refs_in
    from engine.config.tree import load_tree

    config = load_tree(tree)
    found = {(path, r.table) for path, r, _ in refs_in(config.formation)}
    assert (("kick_strategy",), "kick_strategies") in found
    assert (("areas", 0, "roles", 0), "roles") in found
    assert (("set_plays", 0), "set_plays") in found
    # a new reference (an area's role offsets) is checked by the same walker, at its line
    p = tree / "formations" / "default.yaml"
    p.write_text(
        p.read_text().replace(
            "{name: attack,      ball_x: {min: 2.25},",
            "{name: attack,      ball_x: {min: 2.25}, offsets: {suporter: [0.5, 0.5]},",
            1,
        )
    )
    errs = [str(e) for e in check_paths([p])]
    assert any("unknown role 'suporter'; did you mean 'supporter'?" in e for e in errs), errs


def test_the_config_hash_covers_every_family(tree):
    from engine.config.tree import load_tree

    before = load_tree(tree).content_hash()
    v = tree / "venues" / "hall.yaml"
    v.write_text(v.read_text() + "\n# a comment changes nothing\n")
    assert load_tree(tree).content_hash() == before
    text = v.read_text()
    assert "gain" in text or "description" in text
    v.write_text(text.replace("description:", "description: changed -", 1))
    assert load_tree(tree).content_hash() != before


def billion_laughs(levels=8):
    lines = ['a: &a ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    prev = "a"
    for n in "bcdefghij"[:levels]:
        lines.append(f"{n}: &{n} [" + ", ".join([f"*{prev}"] * 9) + "]")
        prev = n
    return "\n".join(lines) + "\n"


def test_small_hostile_files_are_refused_quickly(tmp_path, monkeypatch):
    import os
    import time

    from engine.config import yaml_loader

    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(billion_laughs())
    assert bomb.stat().st_size < 2048
    t0 = time.process_time()
    errs = [str(e) for e in check_paths([bomb], family="kicks")]
    assert time.process_time() - t0 < 2.0
    assert len(errs) == 1 and "expands to more than" in errs[0] and "bomb.yaml:" in errs[0]
    # a bundle is hashed after loading: the expansion must stop before the hash
    bundle = tmp_path / "bundle.yaml"
    laughs = "".join("  " + line + "\n" for line in billion_laughs().splitlines())
    bundle.write_text(f"villa_bundle: 1\nbomb:\n{laughs}files: {{kicks/x.yaml: *i}}\n")
    t0 = time.process_time()
    r = CliRunner().invoke(cli, ["config", "verify", str(bundle)])
    assert time.process_time() - t0 < 2.0
    assert r.exit_code == 1 and "expands to more than" in r.output and f"{bundle}:" in r.output
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.yaml"
    zero.symlink_to("/dev/zero")
    for p in (fifo, zero):
        errs = [str(e) for e in check_paths([p], family="kicks")]
        assert errs == [
            f"{p}: is not a regular file (a FIFO, device or socket?); villa reads only plain files"
        ]
    monkeypatch.setattr(yaml_loader, "MAX_FILE_BYTES", 100)
    big = tmp_path / "big.yaml"
    big.write_text("profiles: {}\n" + "# padding\n" * 20)
    errs = [str(e) for e in check_paths([big], family="kicks")]
    assert len(errs) == 1 and "over the 100-byte limit" in errs[0]


def test_a_fifo_inside_a_tree_does_not_block_validate(tree):
    import os

    os.mkfifo(tree / "kicks" / "stuck.yaml")
    r = CliRunner().invoke(cli, ["--root", str(tree), "validate"])
    assert r.exit_code == 1 and "stuck.yaml: is not a regular file" in r.output
