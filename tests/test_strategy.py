"""Strategy: bids, roles by team size and ball area, rules, kicks, set plays, passes."""

import dataclasses
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from helpers import REPO, with_formation
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from engine.strategy import GameInfo, RobotState, Strategy, WorldSnapshot, decide
from engine.strategy.kicking import KickTable, choose_kick
from engine.strategy.roles import assign
from engine.strategy.world import PreviousDecision
from villa_cli.main import cli

# spl-facts section 6, field areas by ball x, roles in order of importance
AREAS_2013 = [
    (2.25, ["defender", "supporter", "cautious_defender"]),
    (0.5, ["defender", "forward", "cautious_defender"]),
    (-1.0, ["defender", "forward", "cautious_defender"]),
    (-3.0, ["cautious_defender", "forward", "defender"]),
    (-99, ["cautious_defender", "forward", "supporter"]),
]


def expected_roles(ball_x):
    return next(roles for above, roles in AREAS_2013 if ball_x > above)


def robot(n, x, y, theta=0.0, ball=None, **kw):
    return RobotState(number=n, pose=(x, y, theta), ball=ball, **kw)


def world(robots, ball, opponents=(), **game):
    return WorldSnapshot(
        robots=list(robots), ball=ball, opponents=list(opponents), game=GameInfo(**game)
    )


def team(n, ball, spread=True):
    """Players 1..n; the keeper (1) in goal; everyone sees the ball."""
    poses = [(-4.2, 0.0), (-2.5, 1.2), (-1.5, -1.0), (0.5, 1.5), (2.0, -1.5)]
    return [robot(i + 1, *poses[i], ball=ball) for i in range(n)]


@pytest.mark.parametrize("ball_x", [3.0, 1.0, -0.5, -2.0, -3.5])
@pytest.mark.parametrize("players", [1, 2, 3, 4, 5])
def test_most_important_roles_are_filled_for_every_team_size(shipped, players, ball_x):
    ball = (ball_x, 0.4)
    d = decide(shipped, world(team(players, ball), ball))
    roles = [r.role for r in d.robots]
    assert len(roles) == players and roles.count("chaser") == (1 if d.chaser else 0)
    support = [r for r in roles if r not in ("chaser", "keeper")]
    # the area's roles in order of importance; a fourth field player (when the keeper chases)
    # takes one of the formation's other roles
    listed = expected_roles(ball_x)
    spare = [r for r in shipped.formation.roles if r not in listed]
    assert sorted(support) == sorted((listed + spare)[: len(support)])
    if players >= 2:
        assert d.chaser is not None
        assert "keeper" in roles or d.chaser == 1


def test_removed_robot_critical_role_refilled_next_decision(shipped):
    ball = (1.0, 0.4)
    robots = team(5, ball)
    d1 = decide(shipped, world(robots, ball))
    defender = next(r.number for r in d1.robots if r.role == "defender")
    robots = [dataclasses.replace(r, penalised=True) if r.number == defender else r for r in robots]
    d2 = decide(shipped, world(robots, ball), d1)
    roles = {r.number: r.role for r in d2.robots}
    assert roles[defender] == "unavailable"
    assert "defender" in roles.values()  # the most important role stays
    assert "cautious_defender" not in roles.values()  # the least important one goes


def test_far_chaser_approaches_facing_the_goal_and_plans_the_kick_near(shipped):
    ball = (1.0, 1.0)
    far = decide(shipped, world([robot(2, -1.0, 1.0, ball=ball)], ball)).robot(2)
    assert far.role == "chaser" and far.kick is None
    assert far.target[2] == pytest.approx(math.atan2(-1.0, 4.5 - 1.0))  # facing the goal
    near = decide(shipped, world([robot(2, 0.6, 1.0, ball=ball)], ball)).robot(2)
    assert near.kick is not None  # within 0.6 m


def test_best_bid_chases_and_bids_follow_the_2013_formula(shipped):
    ball = (0.0, 0.0)
    robots = [
        robot(2, -1.0, 0.0, 0.0, ball),  # 1 m, facing the ball
        robot(3, 0.0, -0.9, 0.0, ball),  # 0.9 m, ball 90 deg to the left
        robot(4, 0.7, 0.0, math.pi, ball),
    ]  # 0.7 m but downfield of the ball
    d = decide(shipped, world(robots, ball))
    w = 3e-3 * 180 / math.pi  # 3 mm per degree
    assert d.bids[2] == pytest.approx(1.0)
    assert d.bids[3] == pytest.approx(0.9 + w * math.radians(90 - 30))  # 1.08: nearer, slower
    assert d.bids[4] == pytest.approx(0.7 + 0.7)
    assert d.chaser == 2


def with_chaser(cfg, **rules):
    """The tree with the default formation's chaser rules changed."""
    return with_formation(cfg, chaser=cfg.formation.chaser.model_copy(update=rules))


def test_robots_that_may_not_chase_bid_6000mm(shipped):
    ball = (0.0, 0.0)
    robots = [
        robot(2, -0.5, 0, ball=ball, fallen=True),
        robot(3, -0.6, 0, ball=ball, ball_age=3.5),
        robot(4, -0.7, 0, ball=ball, last_heard=6.0),
        robot(5, -2.0, 0, ball=ball),
    ]
    d = decide(shipped, world(robots, ball))
    assert [d.bids[n] for n in (2, 3, 4)] == [6.0, 6.0, 6.0]
    assert d.chaser == 5
    assert d.role_of(4) == "unavailable"


def test_obstacle_and_keeper_multiplier(shipped):
    ball = (-3.0, 0.0)
    d = decide(
        shipped,
        world(
            [robot(1, -4.0, 0, ball=ball), robot(2, -2.0, 0, math.pi, ball=ball, obstacle_age=0.1)],
            ball,
        ),
    )
    assert d.bids[1] == pytest.approx(1.0 * 1.5)
    assert d.bids[2] == pytest.approx(1.0 + 0.8 + 0.5)  # downfield clamp 0.8, obstacle 0.5


BALL = (0.0, 0.0)
INCUMBENT_CHARGES = [
    # the chaser circles the ball to line up its kick, 0.6 m downfield of it and 0.7 m away
    # (beyond keep_at_ball), facing it within the bearing dead zone; a teammate 0.9 m behind the
    # ball faces it: the downfield cost (0.6 m) would hand the ball over
    pytest.param(
        "incumbent_downfield",
        [robot(2, -0.3, 0, ball=BALL), robot(3, -1.5, 0, ball=BALL)],
        [robot(2, 0.6, 0.36, -2.6, ball=BALL), robot(3, -0.9, 0, ball=BALL)],
        (math.hypot(0.6, 0.36), 0.9, 0.6),
        id="downfield",
    ),
    # the chaser, 0.7 m from the ball and facing it, has the opponent it duels with on its sonar;
    # a teammate 0.85 m from the ball sees nothing: the obstacle penalty (0.5 m) would hand it over
    pytest.param(
        "incumbent_obstacle",
        [robot(2, -0.5, 0, ball=BALL), robot(3, -1.5, 0, ball=BALL)],
        [robot(2, -0.7, 0, ball=BALL, obstacle_age=0.1), robot(3, -0.85, 0, ball=BALL)],
        (0.7, 0.85, 0.5),
        id="obstacle",
    ),
]


@pytest.mark.parametrize("rule, first, later, bids", INCUMBENT_CHARGES)
def test_the_current_chaser_is_not_charged_for_its_own_approach(shipped, rule, first, later, bids):
    chaser_bid, teammate_bid, charge = bids
    assert not getattr(shipped.formation.chaser, rule)
    d1 = decide(shipped, world(first, BALL))
    assert d1.chaser == 2
    clock = {"seconds_remaining": 590.0}  # past the chaser's min_tenure
    kept = decide(shipped, world(later, BALL, **clock), d1)
    assert kept.chaser == 2 and kept.bids[2] == pytest.approx(chaser_bid)
    assert kept.bids[3] == pytest.approx(teammate_bid)
    published = with_chaser(shipped, **{rule: True})
    handed = decide(published, world(later, BALL, **clock), d1)
    assert handed.chaser == 3 and handed.bids[2] == pytest.approx(chaser_bid + charge)
    # a robot that is not the chaser is charged as the 2013 rule says
    fresh = decide(shipped, world(later, BALL, **clock))
    assert fresh.chaser == 3 and fresh.bids[2] == pytest.approx(chaser_bid + charge)


def test_hysteresis_keeps_the_chaser_unless_beaten_by_the_margin(shipped):
    ball = (0.0, 0.0)
    a = [robot(2, -1.0, 0, ball=ball), robot(3, -1.1, 0.05, ball=ball)]
    d1 = decide(shipped, world(a, ball))
    assert d1.chaser == 2
    later = {"seconds_remaining": 590.0}  # past the chaser's min_tenure
    margin = shipped.formation.chaser.hysteresis
    # both face the ball (no bearing cost), behind it (no downfield cost): bids are distances
    b = [robot(2, -1.0, 0, ball=ball), robot(3, -1.0 + margin - 0.05, 0, ball=ball)]
    assert decide(shipped, world(b, ball, **later), d1).chaser == 2  # 3 better by margin - 0.05
    c = [robot(2, -1.0, 0, ball=ball), robot(3, -1.0 + margin + 0.05, 0, ball=ball)]
    assert decide(shipped, world(c, ball, **later), d1).chaser == 3  # better by margin + 0.05


def test_a_new_chaser_keeps_the_job_for_its_min_tenure(shipped):
    tenure = shipped.formation.chaser.min_tenure
    assert tenure > 0
    ball = (0.0, 0.0)
    d1 = decide(shipped, world([robot(2, -1.0, 0, ball=ball), robot(3, -1.5, 0, ball=ball)], ball))
    assert d1.chaser == 2 and d1.chaser_since == 600.0
    better = [robot(2, -1.0, 0, ball=ball), robot(3, -0.4, 0, ball=ball)]  # 3 better by 0.6 m
    soon = decide(shipped, world(better, ball, seconds_remaining=600.0 - tenure / 2), d1)
    assert soon.chaser == 2 and any("min_tenure" in n for n in soon.notes)
    assert soon.chaser_since == 600.0  # the same chaser: its time runs on
    late = decide(shipped, world(better, ball, seconds_remaining=600.0 - tenure - 0.1), soon)
    assert late.chaser == 3 and late.chaser_since == pytest.approx(600.0 - tenure - 0.1)
    # a chaser that may not chase gives the job up at once; a new half restarts the count
    fallen = [robot(2, -1.0, 0, ball=ball, fallen=True), robot(3, -0.4, 0, ball=ball)]
    assert decide(shipped, world(fallen, ball, seconds_remaining=599.9), d1).chaser == 3
    second_half = world(better, ball, half=2, seconds_remaining=600.0)
    early = dataclasses.replace(d1, chaser_since=100.0)  # the clock went up: a new half
    assert decide(shipped, second_half, early).chaser == 3


def test_a_chaser_at_the_ball_keeps_the_job_through_an_obstacle_penalty(shipped):
    # the duel at the ball: an opponent on the sonar costs the chaser obstacle_penalty (0.5 m)
    # where the chaser pays it (incumbent_obstacle, as published), which would hand the ball to
    # a teammate 0.15 m further away (the published rule does)
    keep = shipped.formation.chaser.keep_at_ball
    assert keep >= 0.3
    charged = with_chaser(shipped, incumbent_obstacle=True)
    ball = (0.0, 0.0)
    first = [robot(2, -0.2, 0, ball=ball), robot(3, -0.9, 0, ball=ball)]
    d1 = decide(charged, world(first, ball))
    assert d1.chaser == 2
    later = {"seconds_remaining": 590.0}  # past the chaser's min_tenure
    duel = [robot(2, -0.25, 0, ball=ball, obstacle_age=0.1), robot(3, -0.4, 0, ball=ball)]
    kept = decide(charged, world(duel, ball, **later), d1)
    assert kept.chaser == 2 and any("keep_at_ball" in n for n in kept.notes)
    published = with_chaser(shipped, incumbent_obstacle=True, keep_at_ball=0.0, hysteresis=0.15)
    assert decide(published, world(duel, ball, **later), d1).chaser == 3
    # a fallen chaser, or one that has left the ball, gives the job up as before
    fallen = [robot(2, -0.25, 0, ball=ball, fallen=True), robot(3, -0.4, 0, ball=ball)]
    assert decide(charged, world(fallen, ball, **later), d1).chaser == 3
    away = [robot(2, -(keep + 0.3), 0, ball=ball, obstacle_age=0.1), robot(3, -0.5, 0, ball=ball)]
    assert decide(charged, world(away, ball, **later), d1).chaser == 3


def test_desperation_rule_switches_the_kick_strategy(shipped):
    ball = (-0.5, 0.4)
    robots = team(3, ball)[:2] + [robot(3, -0.8, 0.4, ball=ball)]  # 3 at the ball: chooses a kick
    behind = decide(shipped, world(robots, ball, half=2, seconds_remaining=20, score=(0, 1)))
    assert behind.rules == ["desperation"] and behind.kick_strategy == "desperation"
    chaser = behind.robot(behind.chaser)
    assert chaser.number == 3 and chaser.kick.kick == "super"
    level = decide(shipped, world(robots, ball, half=2, seconds_remaining=20, score=(1, 1)))
    early = decide(shipped, world(robots, ball, half=2, seconds_remaining=40, score=(0, 1)))
    assert level.rules == [] == early.rules and level.kick_strategy == "default"


def test_the_team_ball_is_the_fresh_sighting_seen_from_nearest(shipped):
    """The keeper's view of a ball 4.5 m away (an error several times the chaser's) must not
    override the chaser's at its feet when both are equally fresh; an older near sighting
    beyond the window gives way to the freshest."""
    from engine.strategy.team_ball import team_ball

    window = shipped.formations["default"].team_ball_window
    keeper = robot(1, -4.2, 0.0, ball=(0.35, 0.25), ball_age=0.0)
    chaser = robot(2, 0.1, -0.1, ball=(0.3, 0.0), ball_age=0.0)
    assert team_ball([keeper, chaser], window) == (0.3, 0.0)
    older = robot(2, 0.1, -0.1, ball=(0.3, 0.0), ball_age=window + 0.2)
    assert team_ball([keeper, older], window) == (0.35, 0.25)
    within = robot(2, 0.1, -0.1, ball=(0.3, 0.0), ball_age=window - 0.2)
    assert team_ball([keeper, within], window) == (0.3, 0.0)
    penalised = robot(2, 0.1, -0.1, ball=(0.3, 0.0), penalised=True)
    assert team_ball([keeper, penalised], window) == (0.35, 0.25)
    assert team_ball([robot(3, 0.0, 0.0)], window) is None
    # a decision on a world without a team ball takes the near sighting: the chaser's kick is
    # planned from (0.3, 0.0), so it aims from there
    d = decide(shipped, world([keeper, chaser], None))
    assert d.robot(2).role == "chaser" and d.robot(2).target[:2] == (0.3, 0.0)


def kick_for(shipped, ball, opponents, strategy="default", kicker=None, **update):
    st = shipped.kick_strategies[strategy].model_copy(update=update)
    table = KickTable.build(st, shipped.kick_profiles)
    kicker = kicker or (ball[0] - 0.15, ball[1], 0.0)  # behind the ball, facing the goal
    return choose_kick(
        table, shipped.field, ball, np.array(opponents, float).reshape(-1, 2), kicker
    )


@pytest.mark.parametrize(
    "ball", [(1.0, 0.0), (4.0, 0.3), (-4.0, -1.0), (-3.0, 2.6), (0.0, -2.8), (4.3, -2.5)]
)
def test_the_kick_choice_without_reasons_is_the_same_choice(shipped, ball):
    """The simulator's strategies skip the reasons (and test only the regions a kick can reach
    from where the ball lies): the plan must not change, near the goals and sidelines too."""
    table = KickTable.build(shipped.kick_strategies["default"], shipped.kick_profiles)
    opponents = np.array([[ball[0] + 0.5, ball[1] + 0.1], [ball[0] - 0.3, ball[1] - 0.6]])
    kicker = (ball[0] - 0.15, ball[1], 0.0)
    plan, notes = choose_kick(table, shipped.field, ball, opponents, kicker)
    quiet, none = choose_kick(table, shipped.field, ball, opponents, kicker, explain=False)
    assert quiet == plan and none == []
    if ball == (4.0, 0.3):  # 0.5 m in front of the goal, beside a keeper on the line: a shot
        assert plan.goal
    # the plan's validity, by hand: its four landing points in the field or in the goal
    p = shipped.kick_profiles[plan.kick]
    if plan.fallback == "none":
        half_l, half_w = shipped.field.length / 2, shipped.field.width / 2
        m = shipped.kick_strategies["default"].margins
        for dh in (-p.heading_sd, p.heading_sd):
            for dd in (1 - p.distance_sd, 1 + p.distance_sd):
                h = plan.heading + dh
                x = ball[0] + p.distance * dd * math.cos(h)
                y = ball[1] + p.distance * dd * math.sin(h)
                in_field = (
                    abs(y) <= half_w - m.sideline
                    and -half_l < x < half_l
                    and math.hypot(x + half_l, y) >= m.own_goal
                )
                cross_y = ball[1] + (half_l - ball[0]) * math.tan(h)
                goal = x >= half_l and abs(cross_y) < shipped.field.goal_width / 2 - m.goal_post
                assert in_field or goal, (plan, x, y)


def test_slow_kick_refused_with_an_opponent_in_front_allowed_behind(shipped):
    ball = (1.0, 0.0)
    clear, _ = kick_for(shipped, ball, [])
    # medium_straight (2.4 m x 1.225 + 1.0 = 3.94 < 4.5) is the first kick that stays in
    # the field or scores from here; super and long overshoot or miss the posts
    assert clear.kick == "medium_straight" and shipped.kick_profiles[clear.kick].slow
    # the kicker stands 0.15 m behind the ball facing the goal
    front, notes = kick_for(shipped, ball, [(1.2, 0.0)])  # 0.2 m in front of the ball
    assert not shipped.kick_profiles[front.kick].slow
    assert any("medium_straight: slow kick refused" in n for n in notes)
    behind, _ = kick_for(shipped, ball, [(0.8, 0.02)])  # 0.2 m from the ball, behind
    assert behind.kick == "medium_straight" and behind.heading == pytest.approx(0.0)
    beside, _ = kick_for(shipped, ball, [(0.9, 0.2)])  # 0.22 m away, beside the robot
    assert not shipped.kick_profiles[beside.kick].slow


@pytest.mark.parametrize("twins", ["order", "turn"])
def test_twin_kicks_by_list_order_or_by_the_kickers_turn(shipped, twins):
    st = shipped.kick_strategies["default"].model_copy(
        update={"kicks": ["walk_kick_angled_left", "walk_kick_angled_right"], "twins": twins}
    )
    table = KickTable.build(st, shipped.kick_profiles)
    ball = (0.0, 0.0)  # the goal straight ahead: the ball goes at heading 0 either way
    for facing in (0.6, -0.6):
        plan, _ = choose_kick(table, shipped.field, ball, np.zeros((0, 2)), (-0.15, 0.0, facing))
        assert plan.heading == pytest.approx(0.0)
        # the left angled kick sends the ball 45 deg left of the robot: it must face -45 deg
        left = twins == "order" or facing < 0
        assert plan.kick == ("walk_kick_angled_left" if left else "walk_kick_angled_right")
        assert plan.robot_heading == pytest.approx(-math.pi / 4 if left else math.pi / 4)


def test_goal_counts_only_between_the_posts(shipped):
    plan, _ = kick_for(shipped, (2.5, 0.0), [])
    assert plan.goal and plan.kick == "super"  # straight at the goal
    # from the corner the posts are too narrow a target for the heading spread
    plan, _ = kick_for(shipped, (4.0, 2.2), [])
    assert not plan.goal


def test_blocked_kicks_fall_back_to_a_valid_blocked_one_then_the_default(shipped):
    ring = [(1.0 + 0.3 * math.cos(a), 0.3 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 12)]
    plan, notes = kick_for(shipped, (1.0, 0.0), ring, block="all")
    assert plan.fallback == "blocked" and plan.blocked
    # with only slow kicks blocked, a walk kick goes through the ring: straight at the goal
    plan, _ = kick_for(shipped, (1.0, 0.0), ring)
    assert shipped.kick_strategies["default"].block == "slow"  # kicks/default.yaml
    assert plan.fallback == "none" and not plan.blocked
    assert not shipped.kick_profiles[plan.kick].slow and plan.heading == pytest.approx(0.0)


def test_only_slow_kicks_are_blocked_by_an_opponent_on_the_path(shipped):
    """An opponent 0.4 m ahead of the ball, on the line to the goal centre (heading 0 from (1, 0))
    and outside the slow kicks' clearance: `block: all` turns every kick away from it; `block:
    slow` lets the first walk kick in the list go straight at the goal and the slow kicks
    still avoid it."""
    ball, opponent = (1.0, 0.0), [(1.4, 0.0)]
    plan_all = kick_for(shipped, ball, opponent, block="all")[0]
    assert abs(plan_all.heading) > 0.2  # away from the opponent, whatever the kick
    plan = kick_for(shipped, ball, opponent, block="slow")[0]
    listed = shipped.kick_strategies["default"].kicks
    first_walk = next(k for k in listed if not shipped.kick_profiles[k].slow)
    assert (plan.kick, plan.fallback) == (first_walk, "none")
    assert plan.heading == pytest.approx(0.0)
    # the slow kicks alone (a strategy listing only them) still turn away from it
    slow = [k for k in listed if shipped.kick_profiles[k].slow]
    only_slow = kick_for(shipped, ball, opponent, block="slow", kicks=slow)[0]
    assert shipped.kick_profiles[only_slow.kick].slow and abs(only_slow.heading) > 0.2


def test_goal_shadow_puts_the_defender_on_the_ball_goal_line(shipped):
    ball = (-2.0, 1.2)
    d = decide(shipped, world(team(5, ball), ball))
    cd = next(r for r in d.robots if r.role == "cautious_defender")
    gx = -4.5
    # collinear with the ball and the own goal centre (-4.5, 0)
    cross = (cd.target[0] - gx) * (ball[1] - 0) - (cd.target[1] - 0) * (ball[0] - gx)
    assert cross == pytest.approx(0.0, abs=1e-9)


def test_kickoff_set_play_pass_and_receiver_target(shipped):
    ball = (0.0, 0.0)
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, -0.3, 0.0, ball=ball),
        robot(3, -0.3, -1.2, ball=ball),
        robot(4, -2.0, 1.0, ball=ball),
    ]
    d = decide(shipped, world(robots, ball, state="set", kickoff="own"))
    assert d.area == "kickoff" and d.set_play == "diagonal_pass"
    p = d.pass_intention
    receiver_role = d.role_of(p.receiver)
    assert receiver_role == "forward" and p.passer == d.chaser == 2
    # 45 deg towards the receiver's side (y < 0 here) with the 1.5 m front walk kick
    assert p.target == pytest.approx((1.5 * math.cos(-math.pi / 4), 1.5 * math.sin(-math.pi / 4)))
    # in the set state everyone but the kicker waits in the own half
    assert all(r.target[0] <= 0 for r in d.robots)


def test_set_play_precondition_blocks_the_pass(shipped):
    ball = (0.0, 0.0)
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, -0.3, 0.0, ball=ball),
        robot(3, -2.0, -1.2, ball=ball),
    ]  # nobody near the centre line
    d = decide(shipped, world(robots, ball, state="set", kickoff="own"))
    assert d.set_play == "bury_deep"
    assert any("precondition" in n for n in d.notes)


def test_teammates_follow_the_announced_set_play_and_last_choice_is_preferred(shipped):
    ball = (0.0, 0.0)
    robots = [
        robot(1, -4.2, 0, ball=ball),
        robot(2, -0.3, 0.0, ball=ball),
        robot(3, -0.3, 1.2, ball=ball),
    ]
    w = world(robots, ball, state="set", kickoff="own")
    assert decide(shipped, w).set_play == "diagonal_pass"
    followed = decide(shipped, dataclasses.replace(w, announced_set_play="bury_deep"))
    assert followed.set_play == "bury_deep"
    base = decide(shipped, w, seed=3)
    again = decide(shipped, w, previous=base, seed=3)
    s0, s1 = base.set_play_scores["diagonal_pass"], again.set_play_scores["diagonal_pass"]
    assert s1 == pytest.approx(s0 * 1.1)


def test_decisions_are_deterministic_for_a_seed(shipped):
    ball = (0.0, 0.0)
    w = world(
        [robot(2, -0.3, 0, ball=ball), robot(3, -0.3, 1.2, ball=ball)],
        ball,
        state="set",
        kickoff="own",
    )
    assert decide(shipped, w, seed=7) == decide(shipped, w, seed=7)
    assert decide(shipped, w, seed=7).set_play_scores != decide(shipped, w, seed=8).set_play_scores


def test_min_max_walk_assignment():
    players = [(2, 0.0, 0.0), (3, 1.0, 0.0)]
    targets = [("a", 1.0, 2.0), ("b", 0.0, 2.0)]
    # by x: player 2 (x 0) takes b (x 0); min-max walk agrees (2.0 and 2.0 vs 2.24 and 2.24)
    assert assign(players, targets, "dominant_axis") == {2: "b", 3: "a"}
    assert assign(players, targets, "min_max_walk") == {2: "b", 3: "a"}
    players = [(2, 0.0, 3.0), (3, 0.5, -3.0)]
    targets = [("up", 0.2, 2.5), ("down", 0.3, -2.5)]
    assert assign(players, targets, "dominant_axis") == {2: "up", 3: "down"}
    targets = [("up", 0.6, 2.5), ("down", 0.1, -2.5)]
    assert assign(players, targets, "dominant_axis") == {2: "down", 3: "up"}  # sorted by x
    assert assign(players, targets, "min_max_walk") == {2: "up", 3: "down"}  # short walks


coords = st.floats(-4.5, 4.5, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.tuples(coords, coords), min_size=1, max_size=5),
    st.lists(st.tuples(coords, coords), min_size=5, max_size=5),
    st.sampled_from(["dominant_axis", "min_max_walk"]),
)
def test_assignment_is_one_to_one(player_xy, target_xy, method):
    players = [(i + 1, x, y) for i, (x, y) in enumerate(player_xy)]
    targets = [(f"r{i}", x, y) for i, (x, y) in enumerate(target_xy[: len(players)])]
    result = assign(players, targets, method)
    assert sorted(result) == [p[0] for p in players]
    assert sorted(result.values()) == sorted(t[0] for t in targets)


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.tuples(coords, st.floats(-2.9, 2.9), st.floats(-3.1, 3.1)), min_size=2, max_size=5),
    st.tuples(st.floats(-4, 4), st.floats(-2.5, 2.5)),
    st.randoms(use_true_random=False),
)
def test_pose_noise_below_the_hysteresis_never_flips_the_chaser(shipped, poses, ball, rnd):
    # bids change by at most ~2.4 x the position change (distance, bearing, downfield terms), so
    # noise of hysteresis / 6 per robot moves any two bids apart by less than the margin
    step = shipped.formation.chaser.hysteresis / 6
    robots = [robot(i + 2, x, y, th, ball=ball) for i, (x, y, th) in enumerate(poses)]
    robots = [r for r in robots if math.hypot(r.pose[0] - ball[0], r.pose[1] - ball[1]) > 0.5]
    if not robots:
        return
    d0 = decide(shipped, world(robots, ball))
    # bids within reach of the no-bid cap may legitimately drop out; the property is about
    # robots that keep bidding
    assume(d0.chaser is not None and d0.bids[d0.chaser] < shipped.formation.chaser.no_bid - 0.5)
    noisy = []
    for r in robots:
        a = rnd.uniform(0, 2 * math.pi)
        noisy.append(
            dataclasses.replace(
                r, pose=(r.pose[0] + step * math.cos(a), r.pose[1] + step * math.sin(a), r.pose[2])
            )
        )
    assert decide(shipped, world(noisy, ball), d0).chaser == d0.chaser


def test_role_hysteresis_keeps_roles_through_small_changes(shipped):
    ball = (0.0, 0.0)
    robots = [
        robot(2, -1.0, 0.0, ball=ball),
        robot(3, -1.6, 0.6, ball=ball),
        robot(4, -1.58, 0.4, ball=ball),
        robot(5, 1.0, 0.5, ball=ball),
    ]
    plain_cfg = with_formation(shipped, role_hysteresis=0.0)
    d0 = decide(plain_cfg, world(robots, ball))
    # robots 3 and 4 trade places along x by a few centimetres: sorted by x, their roles swap,
    # though the new assignment saves only 0.28 m of walking (by hand: 3.14 m against 2.86 m)
    moved = [robots[0], robot(3, -1.57, 0.6, ball=ball), robot(4, -1.61, 0.4, ball=ball), robots[3]]
    plain = decide(plain_cfg, world(moved, ball), d0)
    assert plain.role_of(3) == d0.role_of(4) and plain.role_of(4) == d0.role_of(3)
    sticky_cfg = with_formation(shipped, role_hysteresis=0.5)
    sticky = decide(sticky_cfg, world(moved, ball), d0)
    assert sticky.role_of(3) == d0.role_of(3) and sticky.role_of(4) == d0.role_of(4)
    # a clearly better assignment still wins: robot 4 now stands at the cautious defender's spot
    far = [robots[0], robot(3, -1.6, 1.4, ball=ball), robot(4, -3.4, 0.0, ball=ball), robots[3]]
    d = decide(sticky_cfg, world(far, ball), d0)
    assert d.role_of(4) == "cautious_defender" and d.role_of(3) == "defender"


def test_a_chaser_change_hands_the_new_chasers_role_to_the_old_chaser(shipped):
    # the forward (2) takes over from the fallen chaser (3) at the ball (1, 0), in midfield_up
    ball = (1.0, 0.0)
    prev = PreviousDecision(
        chaser=3,
        roles={1: "keeper", 2: "forward", 3: "chaser", 4: "defender", 5: "cautious_defender"},
        area="midfield_up",
        side=1,
    )

    def robots_with(x4):
        return [
            robot(1, -4.2, 0.0, ball=ball),
            robot(2, 0.8, -0.1, ball=ball),
            robot(3, 1.0, 0.25, ball=ball, fallen=True),
            robot(4, x4, 0.25, ball=ball),
            robot(5, -3.0, 0.3, ball=ball),
        ]

    # the defender (4) stands just ahead of the old chaser: sorted by x afresh, 4 would take the
    # forward's place (3.5, 0.7) and 3 the defender's (-0.8, 1.5); the handover walks 0.36 m
    # more (by hand: 2.54 + 2.36 against 2.19 + 2.34), within the 0.5 m role hysteresis
    d = decide(shipped, world(robots_with(1.2), ball), prev)
    assert d.chaser == 2
    assert {n: d.role_of(n) for n in (3, 4, 5)} == {
        3: "forward",
        4: "defender",
        5: "cautious_defender",
    }
    fresh = with_formation(shipped, role_hysteresis=0.0)
    d = decide(fresh, world(robots_with(1.2), ball), prev)
    assert (d.role_of(3), d.role_of(4)) == ("defender", "forward")
    # far ahead (x 2.4) the handover would walk 2.6 m more: the roles are matched afresh
    d = decide(shipped, world(robots_with(2.4), ball), prev)
    assert (d.role_of(3), d.role_of(4), d.role_of(5)) == (
        "defender",
        "forward",
        "cautious_defender",
    )


def test_strategy_rejects_unknown_formation(shipped):
    with pytest.raises(KeyError, match="known: default"):
        Strategy(shipped, "nope")


# -- CLI -----------------------------------------------------------------------------------


def test_villa_decide_table_and_json():
    r = CliRunner().invoke(cli, ["decide", str(REPO / "examples" / "world_kickoff.yaml")])
    assert r.exit_code == 0, r.output
    assert "set play diagonal_pass" in r.stdout and "pass: " in r.stdout
    r = CliRunner().invoke(
        cli, ["decide", str(REPO / "examples" / "world_midfield.yaml"), "--format", "json"]
    )
    out = json.loads(r.stdout)
    assert out["chaser"] == 3 and out["area"] == "midfield_up"
    assert {x["role"] for x in out["robots"]} >= {"keeper", "chaser", "defender"}


def test_villa_decide_bad_world_file(tmp_path):
    f = tmp_path / "w.yaml"
    f.write_text("ball: [0, 0]\nrobots:\n  - {number: 2, pose: [0, 0], falen: true}\n")
    r = CliRunner().invoke(cli, ["decide", str(f)])
    assert r.exit_code == 1
    assert "w.yaml:3:" in r.stderr and "robots[0].pose" in r.stderr
    assert "did you mean 'fallen'" in r.stderr


def test_static_formation_picture(shipped, tmp_path):
    out = tmp_path / "f.png"
    r = CliRunner().invoke(cli, ["simulate", "formation", "default", "--static", "--out", str(out)])
    assert r.exit_code == 0, r.output
    from PIL import Image

    img = Image.open(out)
    assert img.format == "PNG" and img.width > 1000
    # six ball positions, our kickoff and the desperation rule: eight rows of field panels
    from engine.pictures.field import BALL, FieldCanvas

    ph = FieldCanvas(shipped.field, 22.0).size[1]
    assert img.height == 46 + 8 * (ph + 16 + 6)
    # the ball is drawn on top of the chaser's ring in every panel: its colour is in the image
    colours = {c for _, c in img.convert("RGB").getcolors(1 << 20)}
    assert BALL in colours
    r = CliRunner().invoke(cli, ["simulate", "formation", "nope", "--static", "--out", str(out)])
    assert r.exit_code == 2 and "known: default" in r.output


@pytest.mark.parametrize("example", ["world_midfield", "world_pass", "world_kickoff"])
def test_a_decision_leaves_its_inputs_as_they_were(shipped, example):
    # the world and decision dataclasses are values by convention, not frozen (a frozen
    # dataclass's __init__ costs five times as much): nothing the strategy is given may change
    from engine.strategy.io import load_world

    w = load_world(REPO / "examples" / f"{example}.yaml", shipped)
    s = Strategy(shipped)
    first = s.decide(w, None, seed=3)
    seen, before = dataclasses.asdict(w), dataclasses.asdict(first)
    moved = dataclasses.replace(w, ball=(w.ball[0] + 0.4, w.ball[1]) if w.ball else (0.4, 0.0))
    second = s.decide(moved, first, seed=4)
    again = s.decide(w, first, seed=3)
    assert dataclasses.asdict(w) == seen and dataclasses.asdict(first) == before
    assert second is not first and again == s.decide(w, first, seed=3)
