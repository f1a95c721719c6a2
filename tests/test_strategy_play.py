"""Strategy in open play (games issue): far balls, separation, blocking, commitment, passing,
area offsets and hysteresis, and previous decisions from world files."""

import dataclasses
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from helpers import REPO, with_formation

from engine.config import load_tree
from engine.geometry import path_distance
from engine.strategy import GameInfo, PreviousDecision, RobotState, Strategy, WorldSnapshot, decide
from engine.strategy.kicking import KickTable, choose_kick
from villa_cli.main import cli


@pytest.fixture(scope="module")
def config():
    return load_tree(REPO)


def robot(n, x, y, theta=0.0, ball=None, **kw):
    return RobotState(number=n, pose=(x, y, theta), ball=ball, **kw)


def world(robots, ball, opponents=(), previous=None, **game):
    return WorldSnapshot(
        robots=list(robots),
        ball=ball,
        opponents=list(opponents),
        game=GameInfo(**game),
        previous=previous,
    )


def with_strategy(config, **update):
    ks = dict(config.kick_strategies)
    ks["default"] = ks["default"].model_copy(update=update)
    return dataclasses.replace(config, kick_strategies=ks)


def test_a_lone_keeper_chases_a_ball_resting_in_midfield(config):
    ball = (0.5, 0.0)  # 4.7 m from the keeper: a bid of 7 m with the x 1.5
    d = decide(config, world([robot(1, -4.2, 0.0, ball=ball)], ball))
    assert d.chaser == 1
    assert d.bids[1] == pytest.approx(4.7 * 1.5)  # distance only: facing it, not downfield
    far = [robot(2, -4.0, 2.5, ball=ball), robot(3, -4.0, -2.8, ball=ball)]
    d = decide(config, world(far, ball))
    assert d.chaser == 2  # both bid over 6 m; the better one chases


def test_robots_that_may_not_chase_are_never_elected(config):
    ball = (0.0, 0.0)
    d = decide(config, world([robot(2, -0.2, 0, ball=ball, fallen=True)], ball))
    assert d.chaser is None and d.bids[2] == config.formation.chaser.no_bid


def _targets_apart(d):
    pts = [r.target[:2] for r in d.robots if r.role != "unavailable"]
    return min((math.dist(a, b) for i, a in enumerate(pts) for b in pts[i + 1 :]), default=9.0)


@pytest.mark.parametrize(
    "state,kickoff",
    [
        ("playing", None),
        ("set", "own"),
        ("set", "opponent"),
        ("ready", "own"),
        ("playing", "opponent"),
    ],
)
def test_no_two_targets_closer_than_a_robot_width(config, state, kickoff):
    rng = np.random.default_rng(3)
    worst = 9.0
    for bx in np.linspace(-4.4, 4.4, 12):
        for by in (-2.8, -1.0, 0.0, 1.3, 2.9):
            ball = (float(bx), float(by))
            for n in range(2, 6):
                poses = rng.uniform((-4.4, -2.9), (4.4, 2.9), (n, 2))
                robots = [robot(i + 1, *map(float, poses[i]), ball=ball) for i in range(n)]
                d = decide(config, world(robots, ball, state=state, kickoff=kickoff))
                worst = min(worst, _targets_apart(d))
    assert worst >= 0.3


def test_while_the_opponents_kickoff_is_pending_nobody_enters_the_circle_or_their_half(config):
    """In playing, `kickoff: opponent` (the opponent's kickoff has not yet put the ball in
    play): every target outside the centre circle and in our half, the chaser's too; without it
    the chaser goes to the ball."""
    circle = config.field.center_circle_diameter / 2  # 0.75 m
    ball = (0.0, 0.0)
    robots = [
        robot(1, -4.2, 0.0, ball=ball),
        robot(2, -0.9, 0.0, ball=ball),
        robot(3, -0.9, 1.0, ball=ball),
        robot(4, -1.5, -1.0, ball=ball),
        robot(5, -2.5, 0.5, ball=ball),
    ]
    waiting = decide(config, world(robots, ball, state="playing", kickoff="opponent"))
    assert waiting.chaser == 2
    for r in waiting.robots:
        x, y = r.target[:2]
        assert math.hypot(x, y) >= circle and x < 0.0, (r.number, r.role, x, y)
    free = decide(config, world(robots, ball, state="playing"))
    assert free.robot(2).role == "chaser" and free.robot(2).target[:2] == pytest.approx(ball)


def test_ball_side_roles_keep_their_side_until_the_ball_is_clearly_across(config):
    """A team ball near y = 0 changes sign with its noise; the ball_side roles (the defender's
    y offset 1.5 m) stay on the previous decision's side until the ball lies side_hysteresis
    beyond the centre line. Without a previous decision, and as published, the ball's sign."""
    band = config.formation.side_hysteresis
    assert band > 0
    robots = [robot(2, -1.0, 0.5), robot(3, -2.5, 1.0), robot(4, 0.5, -0.5)]

    def defender_y(ball_y, previous=None, cfg=config):
        ball = (-0.5, ball_y)
        team = [dataclasses.replace(r, ball=ball) for r in robots]
        d = decide(cfg, world(team, ball), previous)
        return d, next(r.target[1] for r in d.robots if r.role == "defender")

    left, y = defender_y(0.05)
    assert y == pytest.approx(1.5) and left.side == 1
    _, y = defender_y(-0.05, left)  # noise across the line: still left
    assert y == pytest.approx(1.5)
    right, y = defender_y(-(band + 0.05), left)  # clearly across
    assert y == pytest.approx(-1.5) and right.side == -1
    _, y = defender_y(0.05, right)
    assert y == pytest.approx(-1.5)
    _, y = defender_y(-0.05)  # no previous decision: the ball's side
    assert y == pytest.approx(-1.5)
    published = with_formation(config, side_hysteresis=0.0)
    _, y = defender_y(-0.05, left, published)
    assert y == pytest.approx(-1.5)


def test_deep_ball_cautious_defender_does_not_stand_on_the_chasers_spot(config):
    ball = (-3.8, 0.3)
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, -3.5, 0.3, ball=ball),
        robot(3, -2.0, 1.0, ball=ball),
        robot(4, 0.0, 0.0, ball=ball),
    ]
    d = decide(config, world(robots, ball))
    chaser = d.robot(d.chaser).target[:2]
    assert all(math.dist(chaser, r.target[:2]) >= 0.3 for r in d.robots if r.number != d.chaser)


def test_only_what_lies_ahead_blocks_a_path():
    a = (1.0, 0.0)
    ends_x, ends_y = np.array([3.0]), np.array([0.0])
    pts = np.array([[0.8, 0.0], [1.2, 0.1], [2.0, 0.25], [3.5, 0.0]])
    d = path_distance(a, ends_x, ends_y, pts)[0]
    # behind the start: never near; ahead: distance to the segment (the end point past its end)
    assert d[0] == math.inf
    assert d[1] == pytest.approx(0.1) and d[2] == pytest.approx(0.25)
    assert d[3] == pytest.approx(0.5)


def test_an_opponent_behind_the_ball_blocks_no_kick(config):
    table = KickTable.build(config.kick_strategies["default"], config.kick_profiles)
    ball = (1.0, 0.0)
    plan, _ = choose_kick(
        table, config.field, ball, np.array([[0.6, 0.05]]), (0.85, 0.0, 0.0)
    )  # the opponent 0.4 m behind the ball
    alone, _ = choose_kick(table, config.field, ball, np.zeros((0, 2)), (0.85, 0.0, 0.0))
    assert not plan.blocked and (plan.kick, plan.heading) == (alone.kick, alone.heading)


def test_direction_search_never_kicks_backwards_from_in_front_of_the_goal(config):
    ball, keeper = (3.0, 0.0), np.array([[4.2, 0.0]])
    kicker = (2.85, 0.0, 0.0)
    published = with_strategy(config, search="kick", order=["kick"])
    table = KickTable.build(published.kick_strategies["default"], config.kick_profiles)
    back, _ = choose_kick(table, config.field, ball, keeper, kicker)
    # the published rule: long_straight is the first kick with any valid unblocked direction,
    # and that direction is straight back (the keeper blocks it forwards, the rest leave the field)
    assert back.kick == "long_straight" and abs(back.heading) == pytest.approx(math.pi)
    table = KickTable.build(config.kick_strategies["default"], config.kick_profiles)
    plan, _ = choose_kick(table, config.field, ball, keeper, kicker)
    assert abs(plan.heading) < math.radians(60) and plan.landing[0] > ball[0]


def test_shots_aim_past_the_keeper(config):
    table = KickTable.build(config.kick_strategies["default"], config.kick_profiles)
    ball = (3.3, 0.0)  # the keeper a little off centre: it blocks the centre
    plan, _ = choose_kick(table, config.field, ball, np.array([[4.2, -0.1]]), (3.15, 0.0, 0.0))
    post = config.field.goal_width / 2 - config.kick_strategies["default"].margins.goal_post
    assert plan.goal and not plan.blocked
    # aimed at a point across the goal mouth, not at its centre where the keeper stands
    aim_y = ball[1] + (4.5 - ball[0]) * math.tan(plan.heading)
    assert 0.3 * post < aim_y <= post


def test_the_chaser_stays_committed_to_its_kick_while_it_stays_good(config):
    # every kick blockable (the 2013 rule), so that the kept walk kick can become blocked
    st = config.kick_strategies["default"].model_copy(update={"block": "all"})
    table = KickTable.build(st, config.kick_profiles)
    ball, kicker = (0.0, 0.5), (-0.15, 0.5, 0.0)
    first, _ = choose_kick(table, config.field, ball, np.zeros((0, 2)), kicker)
    # a kick that is still good is kept although another ranks first now
    other = dataclasses.replace(first, kick="walk_kick_front", heading=0.0)
    kept, notes = choose_kick(table, config.field, ball, np.zeros((0, 2)), kicker, keep=other)
    assert kept.kick == "walk_kick_front" and any("kept" in n for n in notes)
    # blocked now: the choice is made afresh
    wall = np.array([[0.6, 0.5], [0.6, 0.3], [0.6, 0.7]])
    fresh, _ = choose_kick(table, config.field, ball, wall, kicker, keep=other)
    assert not (fresh.kick == "walk_kick_front" and abs(fresh.heading) < 0.2)


def test_open_play_pass_to_a_teammate_ahead(config):
    # ball on the right wing in our half, too far for a shot; a teammate stands open 2.42 m
    # away upfield: the medium kick (2.4 m) lands 0.02 m from it
    ball = (-1.0, -1.8)
    opponents = [(3.0, 2.0)]
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, -1.15, -1.8, ball=ball),
        robot(3, 0.9, -0.3, math.pi, ball=ball),
        robot(4, -3.0, 0.5, ball=ball),
    ]
    d = decide(config, world(robots, ball, opponents))
    assert d.chaser == 2
    kick = d.robot(2).kick
    p = d.pass_intention
    assert kick.receiver == 3 and p is not None and (p.passer, p.receiver) == (2, 3)
    assert p.target == kick.landing
    # the landing lies within the receive radius of the receiver or of the point ahead of it
    passing = config.kick_strategies["default"].passing
    assert kick.kick == "medium_straight"
    aims = [(0.9, -0.3), (0.9 + passing.lead, -0.3)]
    assert min(math.dist(kick.landing, a) for a in aims) <= passing.receive_radius
    # the receiver walks to the landing point and faces the ball
    recv = d.robot(3)
    assert recv.target[:2] == pytest.approx(kick.landing)
    assert recv.target[2] == pytest.approx(
        math.atan2(ball[1] - kick.landing[1], ball[0] - kick.landing[0])
    )
    # without passing in the order, no pass
    off = with_strategy(config, order=["shot", "kick"])
    assert decide(off, world(robots, ball, opponents)).pass_intention is None


def test_area_offsets_move_role_targets(config):
    f = config.formation
    areas = [
        a.model_copy(update={"offsets": {"defender": (-1.0, 0.5)}}) if a.name == "midfield" else a
        for a in f.areas
    ]
    moved = with_formation(config, areas=areas)
    ball = (0.0, 0.0)
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, -0.2, 0, ball=ball),
        robot(3, -1.5, 1.0, ball=ball),
        robot(4, 1.0, 0.5, ball=ball),
        robot(5, -3.0, 0.0, ball=ball),
    ]
    d = decide(moved, world(robots, ball))
    defender = next(r for r in d.robots if r.role == "defender")
    # ball + (-1.0, 0.5): x -1.0 inside the clamp [-3.0, -0.6], y on the ball's side (by >= 0)
    assert defender.target[:2] == pytest.approx((-1.0, 0.5))
    base = decide(config, world(robots, ball))
    assert next(r for r in base.robots if r.role == "defender").target[:2] == pytest.approx(
        (-1.8, 1.5)
    )


def test_area_hysteresis_keeps_the_area_near_its_boundary(config):
    sticky = with_formation(config, area_hysteresis=0.3)
    config = with_formation(config, area_hysteresis=0.0)
    ball = (0.6, 0.0)  # midfield_up starts at 0.5
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, 0.3, 0, ball=ball),
        robot(3, -1.0, 1.0, ball=ball),
    ]
    prev = PreviousDecision(area="midfield")
    assert decide(config, world(robots, ball, previous=prev)).area == "midfield_up"
    assert decide(sticky, world(robots, ball, previous=prev)).area == "midfield"
    far = (0.9, 0.0)  # 0.4 m past the boundary: the area changes
    assert decide(sticky, world(robots, far, previous=prev)).area == "midfield_up"


def test_previous_decision_from_the_world_keeps_the_chaser(config):
    ball = (0.0, 0.0)
    robots = [robot(2, -1.0, 0, ball=ball), robot(3, -1.1, 0.05, ball=ball)]
    fresh = decide(config, world(robots, ball))
    assert fresh.chaser == 2
    kept = decide(config, world(robots, ball, previous=PreviousDecision(chaser=3)))
    assert kept.chaser == 3 and any("chaser 3 kept" in n for n in kept.notes)


def test_villa_decide_reads_the_previous_decision(tmp_path):
    f = tmp_path / "w.yaml"
    f.write_text(
        "ball: [0, 0]\n"
        "robots:\n"
        "  - {number: 2, pose: [-1.0, 0, 0], ball: [0, 0]}\n"
        "  - {number: 3, pose: [-1.1, 0.05, 0], ball: [0, 0]}\n"
        "previous: {chaser: 3, roles: {2: supporter, 3: chaser}, set_play: null}\n"
    )
    r = CliRunner().invoke(cli, ["decide", str(f), "--format", "json"])
    assert r.exit_code == 0, r.output
    import json

    assert json.loads(r.stdout)["chaser"] == 3
    f.write_text("ball: [0, 0]\nrobots: []\nprevious: {chaser: 3, rolez: {}}\n")
    r = CliRunner().invoke(cli, ["decide", str(f)])
    assert r.exit_code == 1 and "w.yaml:3" in r.output and "Traceback" not in r.output


def test_strategy_stages_are_pure_functions(config):
    from engine.strategy.decide import plan_support
    from engine.strategy.roles import apply_rules

    s = Strategy(config)
    ball = (1.0, 0.0)
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, 0.8, 0, ball=ball),
        robot(3, -1.0, 1.0, ball=ball),
        robot(4, 2.0, -1.0, ball=ball),
    ]
    w = world(robots, ball)
    plan = apply_rules(s.formation, w.game)
    a = plan_support(s.formation, plan, w, ball, 2, None, config.field)
    b = plan_support(s.formation, plan, w, ball, 2, None, config.field)
    assert a == b and a.area == "midfield_up" and a.keeper == 1
    assert sorted(a.role_of.values()) == sorted(["defender", "forward"])


def test_readme_decide_example_matches_the_command():
    readme = (REPO / "README.md").read_text()
    start = readme.index("```\nformation default   area defence")
    shown = readme[start + 4 : readme.index("```", start + 4)]
    r = CliRunner().invoke(cli, ["decide", str(REPO / "examples" / "world_pass.yaml")])
    assert r.exit_code == 0, r.output

    def norm(text):
        return [line.rstrip() for line in text.strip().splitlines()]

    assert norm(r.stdout) == norm(shown)


def test_the_published_2013_profile_decides_by_the_published_hysteresis(tmp_path):
    # robot 2 chased last decision, 0.4 m from the ball; robot 3 stands 0.1 m from it. By the
    # published rule a robot bidding more than 0.15 m better takes over (0.30 here); the shipped
    # tree's assumed keep_at_ball (0.5 m) keeps the chaser in its duel at the ball
    world = tmp_path / "w.yaml"
    world.write_text(
        "ball: [1.0, 0.0]\nrobots:\n"
        "  - {number: 1, pose: [-4.2, 0, 0], ball: [1.0, 0.0]}\n"
        "  - {number: 2, pose: [0.6, 0, 0], ball: [1.0, 0.0]}\n"
        "  - {number: 3, pose: [0.9, 0, 0], ball: [1.0, 0.0]}\n"
        "previous: {chaser: 2}\n"
    )
    chaser = {}
    for profile in ("base", "published_2013"):
        r = CliRunner().invoke(
            cli, ["--profile", profile, "decide", str(world), "--format", "json"]
        )
        assert r.exit_code == 0, r.output
        chaser[profile] = json.loads(r.stdout)["chaser"]
    assert chaser == {"base": 2, "published_2013": 3}
    # within the hysteresis the published rule keeps the chaser too: robot 3 at 0.3 m, 0.1 better
    world.write_text(world.read_text().replace("pose: [0.9, 0, 0]", "pose: [0.7, 0, 0]"))
    r = CliRunner().invoke(
        cli, ["--profile", "published_2013", "decide", str(world), "--format", "json"]
    )
    assert json.loads(r.stdout)["chaser"] == 2
