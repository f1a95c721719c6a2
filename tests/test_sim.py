"""The match simulator: physics, rules, perception, messages, determinism, batches, CLI."""

import hashlib
import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from engine.config.tree import config_hash
from engine.sim import perception, referee, walking
from engine.sim.batch import mean_ci, play_batch, summarize
from engine.sim.game import Game
from engine.sim.physics import Physics
from engine.sim.teams import Robot
from engine.sim.walking import outside_circle
from engine.strategy import RobotDecision
from villa_cli.main import cli


def short_game(shipped, baseline, seed=0, minutes=0.25, home=None, away=None, **kw):
    return Game(home or shipped, away or baseline, seed=seed, minutes=minutes, **kw)


def test_same_seed_same_log_other_seed_other_log(baseline, shipped):
    texts = []
    for s in (3, 3, 4):
        g = short_game(shipped, baseline, seed=s)
        g.run()
        texts.append(hashlib.sha256(g.log_text().encode()).hexdigest())
    assert texts[0] == texts[1] != texts[2]


def test_log_header_records_config_hashes_and_seed(baseline, shipped):
    g = short_game(shipped, baseline, seed=5)
    g.run()
    head = json.loads(g.log_text().splitlines()[0])
    assert head["type"] == "header" and head["seed"] == 5
    assert head["home"]["hash"] == config_hash(shipped) != head["away"]["hash"]


def test_a_free_ball_rolls_the_kick_distance(shipped):
    sim = shipped.sim
    for distance in (1.5, 3.95, 8.0):
        ph = Physics(shipped.field, sim, 1)
        ph.place_ball(-4.4, 0.0) if distance > 5 else ph.place_ball(-2.0, 0.0)
        x0 = ph.ball_xy()[0]
        control = 1.0 / sim.game.control_rate
        ph.ball.velocity = (ph.kick_speed(distance, control), 0.0)
        every = round(sim.game.physics_rate / sim.game.control_rate)
        for k in range(1, 3000):  # as in the game: launched right after a tick's roll
            ph.step(1.0 / sim.game.physics_rate)
            if k % every == 0:
                ph.roll(control)
        assert ph.ball_xy()[0] - x0 == pytest.approx(distance, rel=0.01)


def test_ball_bounces_off_a_goal_post(shipped):
    ph = Physics(shipped.field, shipped.sim, 1)
    post_y = shipped.field.goal_width / 2
    ph.place_ball(4.0, post_y)
    ph.ball.velocity = (2.0, 0.0)
    for _ in range(100):
        ph.step(0.01)
    assert ph.ball.velocity.x < 0  # came back off the post at (4.5, 0.8)


def test_fast_step_and_batched_poses_match_pymunks_own(shipped):
    """The direct chipmunk step, the batched pose read and the batched walk commands are
    pymunk's public step, per-body accessors and setters, bit for bit: robots walking into each
    other and the ball for 3 s."""
    spaces = [Physics(shipped.field, shipped.sim, 2) for _ in range(2)]
    spaces[1]._step_c = None  # the public `Space.step`
    for k, ph in enumerate(spaces):
        for i, key in enumerate(ph.robots):
            ph.place_robot(key, 0.5 * i - 1.0, 0.1 * (i % 2), 0.3 * i)
            v = (0.25 if i % 2 else -0.25, 0.05 * i)
            if k == 0:
                ph.drive(key, *v, 0.3 * i)
            else:
                ph.robots[key].velocity, ph.robots[key].angle = v, 0.3 * i
        ph.apply_drives()
        ph.place_ball(-0.2, 0.05)
        ph.step(0.01, 300)
    fast, public = spaces
    accessors = {k: (b.position.x, b.position.y, b.angle) for k, b in public.robots.items()}
    assert fast.poses() == public.poses() == accessors
    assert fast.ball_xy() == public.ball_xy() and fast.touches == public.touches > 0
    assert len({p[:2] for p in accessors.values()}) == 4  # they moved apart, none parked


def test_opponent_sightings_are_forgotten_after_the_memory_and_kept_while_refreshed():
    r = Robot("home", 2)
    r.seen_opponents = {"a": (0.0, (1.0, 0.0)), "b": (0.5, (2.0, 0.0)), "d": (1.1, (4.0, 0.0))}
    r.forget_sightings(0.9, 1.0)  # all within 1 s
    assert set(r.seen_opponents) == {"a", "b", "d"}
    r.forget_sightings(1.2, 1.0)  # a is 1.2 s old
    assert set(r.seen_opponents) == {"b", "d"}
    r.forget_sightings(1.55, 1.0)  # b is 1.05 s old, d 0.45 s
    assert set(r.seen_opponents) == {"d"}
    r.seen_opponents["c"] = (1.6, (3.0, 0.0))
    r.seen_opponents["d"] = (1.9, (4.1, 0.0))  # seen again: refreshed
    r.forget_sightings(2.65, 1.0)  # c is 1.05 s old, d 0.75 s
    assert r.seen_opponents == {"d": (1.9, (4.1, 0.0))}
    r.forget_sightings(3.0, 1.0)
    assert r.seen_opponents == {}


def test_fused_sightings_keep_the_most_accurate_and_one_opponent_per_robot():
    # sightings (x, y, sd), the most accurate first, as `perception.sightings` passes them
    near = (1.0, 0.0, 0.06)
    far = [(1.45, 0.1, 0.2), (0.6, -0.35, 0.2)]  # the same opponent, 0.46 and 0.53 m off
    assert perception.fuse([near, *far], 0.4, 3.0) == [(1.0, 0.0)]
    # by the radius alone each far sighting is a second (and third) opponent
    assert len(perception.fuse([near, *far], 0.4, 0.0)) == 3
    # two opponents 0.8 m apart, each seen well, stay two; the far sighting between them joins
    # the first within its gate and makes no third
    two = [(0.0, 0.0, 0.06), (0.8, 0.0, 0.07), (0.4, 0.3, 0.2)]
    assert perception.fuse(two, 0.4, 3.0) == [(0.0, 0.0), (0.8, 0.0)]


def test_the_team_places_an_opponent_at_the_chasers_feet_where_the_chaser_sees_it(
    baseline, shipped
):
    """The keeper and a defender 3 m away see an opponent beside the chaser with three times
    the chaser's error; the team's obstacle is the chaser's sighting (the error of a sighting
    from 0.34 m), and far sightings of the same robot make no second opponent."""
    g = short_game(shipped, baseline)
    team = g.teams["home"]
    team.side, g.teams["away"].side = 1.0, -1.0
    p = g.sim.perception.model_copy(update={"miss_rate": 0.0})
    g.sim = g.sim.model_copy(update={"perception": p})
    poses = {k: (0.0, 90.0 + 5 * i, 0.0) for i, k in enumerate(g.physics.robots)}  # out of view
    poses[("home", 1)] = (-4.2, 0.0, 0.0)
    poses[("home", 2)] = (-1.6, 1.0, 0.0)
    poses[("home", 3)] = (-3.5, -1.0, 0.0)
    opponent = (-1.3, 1.15)
    poses[("away", 2)] = (*opponent, math.pi)
    robots = [team.robots[n] for n in (1, 2, 3)]
    errors, counts = [], []
    for i in range(500):
        g.t = 0.1 * i
        perception.look(g, robots, poses, (-1.45, 1.0))
        seen = perception.sightings(g, robots)
        counts.append(len(seen))
        errors.append(min(math.dist(q, opponent) for q in seen))
    d_chaser = math.dist(poses[("home", 2)][:2], opponent)
    sd = p.robot_noise + p.robot_noise_per_m * d_chaser  # per axis
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    assert rms == pytest.approx(sd * math.sqrt(2), rel=0.15)
    assert sum(c > 1 for c in counts) <= 0.02 * len(counts)


def test_an_old_near_sighting_gives_way_to_a_fresh_far_one(baseline, shipped):
    # an opponent may have walked (at our walk's speed) since it was seen: a sighting's error is
    # its noise plus that walk, so a near one 0.9 s old (0.06 + 0.9 x 0.25 m) loses to a fresh
    # far one (0.2 m), and one 0.2 s old (0.11 m) wins
    g = short_game(shipped, baseline)
    g.t = 1.0
    speed = max(p.forward_speed for p in g.profiles.values())
    assert speed == 0.25  # sim/default.yaml and the built-in profile
    far, near = Robot("home", 1), Robot("home", 2)
    far.seen_opponents = {("away", 2): (1.0, (0.5, 0.5), 0.2)}
    near.seen_opponents = {("away", 2): (0.1, (0.3, 0.4), 0.06)}
    assert perception.sightings(g, [near, far]) == [(0.5, 0.5)]
    near.seen_opponents = {("away", 2): (0.8, (0.3, 0.4), 0.06)}
    assert perception.sightings(g, [far, near]) == [(0.3, 0.4)]


def test_goal_between_the_posts_and_out_of_bounds_rules(baseline, shipped):
    g = short_game(shipped, baseline)
    g.teams["home"].side, g.teams["away"].side = 1.0, -1.0
    g.physics.touches_at_kickoff = 0
    g.kickoff_at = 0.0
    g.physics.place_ball(4.6, 0.3)  # past the line, between the posts
    referee.referee(g)
    assert g.teams["home"].stats.goals == 1 and g.physics.ball_xy() == (0.0, 0.0)
    g.physics.place_ball(4.6, 1.2)  # past the line, outside the posts
    g.physics.last_touch = ("home", 2)  # the attackers kicked it out
    referee.referee(g)
    assert g.teams["home"].stats.goals == 1
    assert g.physics.ball_xy() == pytest.approx((4.5 - 1.8, 0.0))  # defenders' penalty cross
    g.physics.place_ball(1.0, 3.1)  # over the sideline, home touched it last
    referee.referee(g)
    assert g.physics.ball_xy() == pytest.approx((0.0, 3.0 - 0.3))  # 1 m back, 0.3 m inside


@pytest.mark.parametrize("home_is_shipped", [True, False])
def test_a_kickoff_places_every_robot_of_both_teams_on_the_field(
    baseline, shipped, home_is_shipped
):
    """Both teams' set-state decisions see where the kickoff placed them: the baseline has
    fewer roles than robots, and its spare robot stays where its team believes it stands
    (before, the second team decided on poses read before its placement and left a robot
    100 m off the field for the first half)."""
    home, away = (shipped, baseline) if home_is_shipped else (baseline, shipped)
    for kicking in ("home", "away"):
        g = Game(home, away, seed=2, minutes=0.25)
        g.teams["home"].side, g.teams["away"].side = 1.0, -1.0
        referee.kickoff(g, kicking)
        hl, hw = g.field.length / 2, g.field.width / 2
        for name, team in g.teams.items():
            for n in team.robots:
                x, y, _ = g.physics.pose((name, n))
                assert abs(x) <= hl and abs(y) <= hw, (kicking, name, n, x, y)
                assert x * team.side <= 0.0  # in the own half
        # and the set decisions were taken on those placements: each robot's target is where
        # it stands (the simulator places robots on their set-state targets)
        for name, team in g.teams.items():
            for n, r in team.robots.items():
                tx, ty = team.to_world(*r.decision.target[:2])
                x, y, _ = g.physics.pose((name, n))
                assert math.hypot(tx - x, ty - y) < 0.2, (kicking, name, n)


@pytest.mark.parametrize("seed", [0, 1, 3])
def test_the_defending_team_keeps_out_of_the_centre_circle_until_the_ball_is_in_play(
    baseline, shipped, seed
):
    """SPL rules: after a kickoff the defending team stays outside the centre circle until the
    ball is touched (a kick counts) or 10 s have passed, so the kicking team touches it first.
    Before, the defenders walked in at once, and a kickoff's kick did not count as a touch."""
    radius = shipped.field.center_circle_diameter / 2  # 0.75 m (spl-facts 4)
    g = Game(shipped, baseline, seed=seed, minutes=1.0)
    kickoffs, closest, first = 0, math.inf, []
    pending_before = False
    for _ in g.play():
        pending = referee.kickoff_pending(g)
        kicking = next(n for n, t in g.teams.items() if t.kickoff == "own")
        if pending and not pending_before:
            kickoffs += 1
        if pending:
            for (team, _n), (x, y, _) in g.poses().items():
                if team != kicking and abs(y) < 10:  # robots on the field
                    closest = min(closest, math.hypot(x, y))
        elif pending_before:
            assert g.physics.last_touch is not None
            first.append((kicking, g.physics.last_touch[0]))
        pending_before = pending
    assert kickoffs >= 2  # one for each half
    # a robot's centre may be pushed a few cm in by a contact; its body (0.12 m) stays outside
    assert closest > radius - shipped.sim.robot.radius / 2
    assert first and all(kicker == toucher for kicker, toucher in first), first


def test_a_waiting_robot_walks_around_the_centre_circle():
    r = 0.75
    # at the edge, walking in: only the part along the circle is left
    assert outside_circle(r, 0.0, -0.2, 0.1, r) == pytest.approx((0.0, 0.1))
    assert outside_circle(0.0, -r, 0.05, 0.2, r) == pytest.approx((0.05, 0.0))
    # walking outwards, or away from the edge: unchanged
    assert outside_circle(r, 0.0, 0.2, 0.1, r) == (0.2, 0.1)
    assert outside_circle(2.0, 0.0, -0.2, 0.0, r) == (-0.2, 0.0)


def test_robots_walk_around_a_robot_ahead_and_the_chaser_straight_into_the_duel(baseline, shipped):
    """Sonar avoidance bends the walk of a robot with another 0.4 m ahead on its path; without
    avoidance, and for the chaser within `chaser_avoids_beyond` of the ball, it walks straight."""
    g = short_game(shipped, baseline)
    for i, key in enumerate(g.physics.robots):  # everyone else along the far touchline
        g.physics.place_robot(key, -4.0 + 0.8 * i, -2.9, 0.0)
    me = ("home", 3)
    g.physics.place_robot(me, 0.0, 0.0, 0.0)
    g.physics.place_robot(("away", 3), 0.4, 0.0, 0.0)
    team, r, prof = g.teams["home"], g.teams["home"].robots[3], g.profiles["home"]
    assert prof.avoid_distance == 0.5 and prof.chaser_avoids_beyond == 1.0  # sim/default.yaml

    def sideways(role: str, ball: tuple[float, float], profile) -> float:
        """The walk's sideways velocity (m/s) after one control tick towards (2, 0)."""
        r.decision, r.velocity, r.ball_estimate = (
            RobotDecision(3, role, (2.0, 0.0, 0.0)),
            (0, 0),
            ball,
        )
        walking.walk(g, team, r, me, profile, 0.1, g.poses()[me], ball)
        return r.velocity[1]

    far, near = (3.0, 2.0), (0.9, 0.0)  # the ball far away; 0.9 m ahead, behind the robot
    assert abs(sideways("defender", far, prof)) > 1e-3
    assert sideways("defender", far, prof.model_copy(update={"avoid_distance": 0.0})) == 0.0
    assert sideways("chaser", near, prof) == 0.0
    assert (
        abs(sideways("chaser", near, prof.model_copy(update={"chaser_avoids_beyond": 0.5}))) > 1e-3
    )


def test_the_summary_reports_the_closest_two_targets_of_any_decision(baseline, shipped):
    """Every team decision of a game is recorded; the least distance between two robots'
    targets over them, computed here with numpy, is what the summary reports (m), and it keeps
    the issue's 0.3 m (a robot's width) for both teams."""
    seen: dict[str, list] = {"home": [], "away": []}

    class Recorded(Game):
        def decide(self, team, state="playing", messages=True, look=True):
            super().decide(team, state, messages, look)
            if team.previous is not None:
                pts = [r.target[:2] for r in team.previous.robots if r.role != "unavailable"]
                seen[team.name].append(np.array(pts))

    res = Recorded(shipped, baseline, seed=2, minutes=0.5).run()
    for name in ("home", "away"):
        gaps = [
            np.linalg.norm(p[:, None] - p[None, :], axis=-1)[np.triu_indices(len(p), 1)].min()
            for p in seen[name]
            if len(p) > 1
        ]
        assert len(gaps) > 100
        assert res[name]["closest_targets_m"] == pytest.approx(min(gaps), abs=5e-4)
        assert min(gaps) >= 0.3 - 1e-9


def test_game_state_feeds_score_and_time_to_the_strategy(baseline, shipped):
    g = short_game(shipped, baseline)
    g.half, g.t = 2, 2 * g.half_seconds - 20.0
    g.teams["away"].stats.goals = 1
    info = referee.game_info(g, g.teams["home"], "playing")
    assert info.score == (0, 1) and info.seconds_remaining == pytest.approx(20.0)
    assert info.half == 2


def test_perception_sees_only_in_range_and_view(baseline, shipped):
    g = short_game(shipped, baseline)
    team = g.teams["home"]
    team.side = 1.0
    robots = [team.robots[1], team.robots[2]]
    poses = {k: (0.0, 90.0 + i, 0.0) for i, k in enumerate(g.physics.robots)}  # all far away
    poses[("home", 1)] = (0.0, 0.0, 0.0)  # facing the ball 2 m ahead
    poses[("home", 2)] = (0.0, 0.0, math.pi)  # facing away from it
    g.sim = g.sim.model_copy(
        update={"perception": g.sim.perception.model_copy(update={"miss_rate": 0.0})}
    )
    perception.look(g, robots, poses, (2.0, 0.0))
    assert robots[0].ball_estimate == pytest.approx((2.0, 0.0), abs=0.5)
    assert robots[1].ball_estimate is None


@pytest.mark.parametrize("tau", [0.0, 1.0])
def test_a_ball_filter_makes_consecutive_ball_errors_alike(baseline, shipped, tau):
    # a robot 3 m from the ball looks 1000 times, 0.05 s apart: the errors of consecutive looks
    # correlate by exp(-0.05 / tau) (0 without a filter), their sd is the per-look sd either way
    g = short_game(shipped, baseline)
    team = g.teams["home"]
    team.side = 1.0
    p = g.sim.perception.model_copy(update={"miss_rate": 0.0, "ball_filter_time": tau})
    g.sim = g.sim.model_copy(update={"perception": p})
    poses = {k: (0.0, 90.0 + i, 0.0) for i, k in enumerate(g.physics.robots)}
    poses[("home", 1)] = (0.0, 0.0, 0.0)
    errors = []
    for i in range(1000):
        g.t = 0.05 * i
        perception.look(g, [team.robots[1]], poses, (3.0, 0.0))
        errors.append(team.robots[1].ball_estimate[0] - 3.0)
    sd = p.ball_noise + 3.0 * p.ball_noise_per_m
    mean = sum(errors) / len(errors)
    var = sum((e - mean) ** 2 for e in errors) / len(errors)
    lag1 = sum((a - mean) * (b - mean) for a, b in zip(errors, errors[1:])) / len(errors) / var
    assert lag1 == pytest.approx(math.exp(-0.05 / tau) if tau else 0.0, abs=0.1)
    if not tau:  # a filtered series wanders slowly: its sample sd converges slower
        assert math.sqrt(var) == pytest.approx(sd, rel=0.15)


def test_each_teams_bodies_come_from_its_own_robot_profile(baseline, shipped):
    """A team's robot profile sets its bodies' footprint, mass, bounce and friction in the
    physics, not only its walking: a heavier, wider away team with a bouncier body."""
    robot = shipped.sim.robot.model_copy(
        update={"radius": 0.2, "mass": 7.0, "elasticity": 0.6, "friction": 0.9}
    )
    sim = shipped.sim.model_copy(update={"robot": robot})
    away = type(shipped)(**{**shipped.__dict__, "sims": {"default": sim}})
    g = short_game(shipped, baseline, away=away)
    home_body, away_body = g.physics.robots[("home", 1)], g.physics.robots[("away", 1)]
    (h,), (a,) = home_body.shapes, away_body.shapes
    assert (h.radius, home_body.mass, h.elasticity, h.friction) == (0.12, 5.3, 0.1, 0.5)
    assert (a.radius, away_body.mass, a.elasticity, a.friction) == (0.2, 7.0, 0.6, 0.9)
    assert g.profiles["away"].radius == 0.2  # walking uses the same profile


def test_without_wireless_every_robot_decides_alone(baseline, shipped):
    sim = shipped.sim.model_copy(
        update={"wireless": shipped.sim.wireless.model_copy(update={"enabled": False})}
    )
    home = type(shipped)(**{**shipped.__dict__, "sims": {"default": sim}})
    g = short_game(shipped, baseline, home=home, away=home, minutes=0.25, seed=1)
    g.run()
    states = [e for e in g.events if e["type"] == "state"]
    most = max(sum(1 for row in e["home"] if row[3] == "chaser") for e in states)
    assert most >= 2  # several robots chase at once
    g = short_game(shipped, baseline, minutes=0.25, seed=1)
    g.run()
    states = [e for e in g.events if e["type"] == "state"]
    assert max(sum(1 for row in e["home"] if row[3] == "chaser") for e in states) == 1


def test_penalties_take_robots_out_and_bring_them_back(baseline, shipped):
    sim = shipped.sim.model_copy(
        update={
            "faults": shipped.sim.faults.model_copy(
                update={"penalty_rate": 30.0, "penalty_time": 5.0, "failure_rate": 0.0}
            )
        }
    )
    home = type(shipped)(**{**shipped.__dict__, "sims": {"default": sim}})
    g = short_game(shipped, baseline, home=home, minutes=0.5, seed=2)
    result = g.run()
    kinds = [e["type"] for e in g.events]
    assert kinds.count("penalty") >= 3 and "returns" in kinds
    assert result["home"]["refill_s"] is not None and result["home"]["refill_s"] < 5.0
    outs = [
        sum(1 for row in e["home"] if row[3] == "out") for e in g.events if e["type"] == "state"
    ]
    assert max(outs) >= 1  # team size changed during the game


@pytest.mark.slow  # starts a process pool
def test_batch_results_do_not_depend_on_jobs_and_sides_alternate(baseline, shipped):
    a = play_batch(shipped, baseline, 4, seed=9, jobs=1, minutes=0.1)
    b = play_batch(shipped, baseline, 4, seed=9, jobs=2, minutes=0.1)
    assert [(r.seed, r.us, r.them) for r in a] == [(r.seed, r.us, r.them) for r in b]
    assert [r.us_home for r in a] == [True, False, True, False]
    s = summarize(a)
    assert s["wins"] + s["draws"] + s["losses"] == 4
    assert s["metrics"]["goals for"]["n"] == 4


def test_a_batch_says_which_team_is_better_only_where_its_interval_excludes_zero():
    from engine.sim.batch import GameRecord

    def batch(scores):
        keys = ("shots", "passes", "passes_completed", "passes_intercepted", "possession")
        keys += ("role_switches_per_min", "refill_s", "penalties", "falls")
        return [
            GameRecord(
                i,
                i,
                i % 2 == 0,
                {"goals": g, **dict.fromkeys(keys, 0)},
                {"goals": a, **dict.fromkeys(keys, 0)},
                np.zeros((1, 1)),
            )
            for i, (g, a) in enumerate(scores)
        ]

    wins = summarize(batch([(2, 0), (1, 0), (3, 1), (1, 1)]))
    gd = wins["metrics"]["goal difference"]
    # by hand: differences 2, 1, 2, 0: mean 1.25, sd 0.9574, t(3) = 3.1824
    assert gd["mean"] == 1.25 and gd["ci95"] == pytest.approx(3.1824 * 0.9574 / 2, rel=1e-3)
    assert wins["verdict"].startswith("not distinguishable")  # 1.25 - 1.52 < 0
    clear = summarize(batch([(2, 0), (1, 0), (3, 1), (2, 1), (2, 0), (1, 0)]))
    assert clear["verdict"].startswith("better than the opponent")
    worse = summarize(batch([(0, 2), (0, 1), (1, 3), (1, 2), (0, 2), (0, 1)]))
    assert worse["verdict"].startswith("worse than the opponent")
    assert "ended level" in summarize(batch([(0, 0), (1, 1)]))["verdict"]
    assert summarize(batch([(5, 0)]))["verdict"].startswith("one game")


def test_mean_ci_uses_students_t():
    m, ci = mean_ci([1.0, 2.0, 3.0])
    assert m == 2.0 and ci == pytest.approx(4.3027 * 1.0 / math.sqrt(3), rel=1e-4)
    assert mean_ci([5.0]) == (5.0, 0.0)
    from engine.sim.batch import share_interval, t975

    # published two-sided 95% quantiles (t tables): beyond 30 degrees of freedom too
    for df, q in ((1, 12.7062), (10, 2.2281), (31, 2.0395), (40, 2.0211), (120, 1.9799)):
        assert t975(df) == pytest.approx(q, abs=1e-4)
    assert share_interval(0.41, 1.77) == (0.0, 1.0)
    assert share_interval(0.5, 0.1) == pytest.approx((0.4, 0.6))


def test_cli_simulate_game_log_gif_and_replay(tmp_path):
    log, gif, again = tmp_path / "g.jsonl", tmp_path / "g.gif", tmp_path / "r.gif"
    r = CliRunner().invoke(
        cli,
        [
            "simulate",
            "game",
            "--minutes",
            "0.2",
            "--seed",
            "1",
            "--log",
            str(log),
            "--gif",
            str(gif),
        ],
    )
    assert r.exit_code == 0, r.output
    assert "home" in r.stdout and "possession" in r.stdout
    from PIL import Image

    assert Image.open(gif).n_frames > 5
    r = CliRunner().invoke(cli, ["replay", str(log), "--gif", str(again)])
    assert r.exit_code == 0 and again.read_bytes() == gif.read_bytes()
    (tmp_path / "bad.jsonl").write_text("{}\n")
    r = CliRunner().invoke(cli, ["replay", str(tmp_path / "bad.jsonl"), "--gif", str(again)])
    assert r.exit_code == 1 and "not a villa game log" in r.stderr


def test_cli_simulate_formation_batch(tmp_path):
    pic = tmp_path / "heat.png"
    r = CliRunner().invoke(
        cli,
        [
            "simulate",
            "formation",
            "default",
            "--games",
            "2",
            "--minutes",
            "0.2",
            "--picture",
            str(pic),
            "--format",
            "json",
        ],
    )
    assert r.exit_code == 0, r.output
    out = json.loads(r.stdout[r.stdout.index("{") :])
    assert out["games"] == 2 and len(out["results"]) == 2
    assert pic.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    diffs = [g["us"]["goals"] - g["them"]["goals"] for g in out["results"]]
    assert out["metrics"]["goal difference"]["mean"] == sum(diffs) / 2
    assert out["verdict"].split(":")[0] in (
        "better than the opponent",
        "worse than the opponent",
        "not distinguishable from the opponent",
    )
    r = CliRunner().invoke(
        cli, ["simulate", "formation", "default", "--games", "1", "--vs", str(tmp_path)]
    )
    assert r.exit_code == 1 and "no formation 'default'" in r.stderr


def test_replay_names_a_broken_event_and_draws_a_log_cut_mid_line(tmp_path):
    log = tmp_path / "g.jsonl"
    r = CliRunner().invoke(cli, ["simulate", "game", "--minutes", "0.1", "--log", str(log)])
    assert r.exit_code == 0, r.output
    lines = log.read_text().splitlines(keepends=True)
    broken = tmp_path / "broken.jsonl"
    state = next(i for i, ln in enumerate(lines) if '"type":"state"' in ln)
    broken.write_text("".join(lines[:state] + [lines[state].replace('"t":', '"time":')]))
    r = CliRunner().invoke(cli, ["replay", str(broken), "--gif", str(tmp_path / "b.gif")])
    assert r.exit_code == 1 and "Traceback" not in r.output
    assert f"broken.jsonl:{state + 1}: a 'state' event without 't'" in r.stderr
    cut = tmp_path / "cut.jsonl"  # a game stopped while its log was written
    cut.write_text("".join(lines[:-1]) + lines[-1][: len(lines[-1]) // 2])
    r = CliRunner().invoke(cli, ["replay", str(cut), "--gif", str(tmp_path / "c.gif")])
    assert r.exit_code == 0 and (tmp_path / "c.gif").exists()
    assert f"cut.jsonl:{len(lines)}: the last line is cut off (left out)" in r.stderr
