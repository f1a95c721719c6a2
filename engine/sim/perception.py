"""Perception in the simulator: what each robot believes (its pose, the ball, robots in view) from
the abstract noise-and-misses model or its rendered cameras, and the state it sends its team.
Parameters: `sim.perception` (and `sim.vision` for rendered cameras)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ..geometry import to_robot_frame
from ..strategy import RobotState
from .teams import Robot, Team

if TYPE_CHECKING:
    from .game import Game


def fuse(points: list, radius: float = 0.4, gate: float = 0.0) -> list:
    """One estimate (x, y) per cluster of sightings (x, y, sd), the most accurate first (pass
    them so): several robots seeing the same opponent give one obstacle, the position of the
    sighting with the smallest error. Two sightings are one opponent when closer than `radius`
    (m) or than `gate` sds of their difference (the gate of a team's obstacle model, so that two
    far, noisy sightings of one robot do not make a second)."""
    kept: list = []
    r2, g2 = radius * radius, gate * gate
    for px, py, sd in points:
        for qx, qy, qsd in kept:
            d2 = (px - qx) ** 2 + (py - qy) ** 2
            if d2 <= r2 or d2 <= g2 * (sd * sd + qsd * qsd):
                break
        else:
            kept.append((px, py, sd))
    return [(x, y) for x, y, _ in kept]


def look(
    game: Game, robots: list[Robot], poses: dict, ball: tuple[float, float], objects: bool = True
) -> None:
    """These robots look once, vectorised over observers and observed robots: their own
    pose, and (the abstract model; `objects` False in vision mode) the ball and robots in
    view (obstacles, opponent sightings), in team frames."""
    if not robots:
        return
    p, rng, t = game.sim.perception, game.rng, game.t
    n = len(robots)
    me = np.array([poses[(r.team, r.number)] for r in robots])  # (n, 3)
    side = np.array([game.teams[r.team].side for r in robots])
    est = me + rng.normal(0.0, 1.0, (n, 3)) * (p.pose_noise, p.pose_noise, p.heading_noise)
    if p.pose_bias > 0:  # slowly drifting localisation error (Ornstein-Uhlenbeck)
        bias = np.array([r.pose_bias for r in robots])
        dt = np.array([t - r.bias_at for r in robots])[:, None]
        keep = np.exp(-dt / p.pose_bias_time)
        bias = bias * keep + rng.normal(0.0, 1.0, (n, 2)) * p.pose_bias * np.sqrt(1.0 - keep * keep)
        est[:, :2] += bias
        for i, r in enumerate(robots):
            r.pose_bias, r.bias_at = (float(bias[i, 0]), float(bias[i, 1])), t
    if not objects:
        for i, r in enumerate(robots):
            sg = side[i]
            r.pose_estimate = (
                sg * est[i, 0],
                sg * est[i, 1],
                est[i, 2] if sg > 0 else est[i, 2] + math.pi,
            )
        return
    _see(game, robots, poses, ball, me, side, est)


def _see(game: Game, robots: list[Robot], poses: dict, ball, me, side, est) -> None:
    """The abstract model's sightings: the ball and robots within range and field of view,
    with noise and misses, and sonar obstacles, recorded in each robot's team frame."""
    p, rng, t = game.sim.perception, game.rng, game.t
    n = len(robots)
    half_fov = p.field_of_view / 2
    teams = game.teams
    okeys = [k for k in poses if teams[k[0]].robots[k[1]].out_until <= t]
    # what can be seen: the ball (column 0) and every robot on the field, one geometry for all
    obj = np.array([ball, *(poses[k][:2] for k in okeys)])
    rx, ry = obj[None, :, 0] - me[:, None, 0], obj[None, :, 1] - me[:, None, 1]
    dist = np.hypot(rx, ry)
    off = np.abs((np.arctan2(ry, rx) - me[:, None, 2] + math.pi) % (2 * math.pi) - math.pi)
    d = dist[:, 0]
    seen_ball = (
        (d <= p.ball_range) & (off[:, 0] <= half_fov) & (rng.random(n) >= p.miss_rate)
    ).tolist()
    sd = p.ball_noise + p.ball_noise_per_m * d
    z = rng.normal(0.0, 1.0, (n, 2))
    if p.ball_filter_time > 0:
        z = _filtered(robots, z, t, p.ball_filter_time)
    bxy = (side[:, None] * (obj[0] + z * sd[:, None])).tolist()
    od, ob, opos = dist[:, 1:], off[:, 1:], obj[1:]
    visible = (od <= p.robot_range) & (ob <= half_fov) & (od > 1e-6)
    near = (visible & (od < p.obstacle_range) & (ob < p.obstacle_angle)).any(axis=1).tolist()
    oside = np.array([teams[k[0]].side for k in okeys])
    opponent = side[:, None] != oside[None, :]
    # every pair draws its noise (the draws do not depend on who sees whom); only the pairs
    # that see an opponent use it
    zx, zy = rng.normal(0.0, 1.0, (2, *od.shape))
    seen = visible & opponent
    seen_i, seen_j = np.nonzero(seen)
    sd_o = p.robot_noise + p.robot_noise_per_m * od  # (n, M), as every pair's draws
    sg = side[:, None]
    ox = (sg * (opos[:, 0] + zx * sd_o))[seen].tolist()
    oy = (sg * (opos[:, 1] + zy * sd_o))[seen].tolist()
    osd = sd_o[seen].tolist()
    est_l, side_l = est.tolist(), side.tolist()
    for i, r in enumerate(robots):
        ex, ey, eth = est_l[i]
        sg = side_l[i]
        r.pose_estimate = (sg * ex, sg * ey, eth if sg > 0 else eth + math.pi)
        if seen_ball[i]:
            r.ball_estimate = (bxy[i][0], bxy[i][1])
            r.ball_seen_at = t
        if near[i]:
            r.obstacle_seen_at = t
    for i, j, x, y, e in zip(seen_i.tolist(), seen_j.tolist(), ox, oy, osd):
        robots[i].seen_opponents[okeys[j]] = (t, (x, y), e)
    for r in robots:
        r.forget_sightings(t, p.opponent_memory)


def _filtered(robots: list[Robot], z: np.ndarray, t: float, tau: float) -> np.ndarray:
    """Each robot's ball error (in sds) an Ornstein-Uhlenbeck step on from its last look: this
    look's draws z (n, 2) enter by sqrt(1 - k^2), k = exp(-dt / tau); the sd stays the same."""
    prev = np.array([r.ball_error for r in robots])
    keep = np.exp(-np.array([t - r.ball_error_at for r in robots]) / tau)[:, None]
    out = prev * keep + z * np.sqrt(1.0 - keep * keep)
    for r, e in zip(robots, out.tolist()):
        r.ball_error, r.ball_error_at = (e[0], e[1]), t
    return out


def vision_looks(game: Game, tick: int, every: int) -> None:
    """Robots whose turn it is look through their cameras (staggered over ticks)."""
    poses, ball = game.poses(), game.physics.ball_xy()
    p = game.sim.perception
    obstacle_range = p.obstacle_range
    field_robots = {
        k: v for k, v in poses.items() if game.teams[k[0]].robots[k[1]].out_until <= game.t
    }
    for name, team in game.teams.items():
        for r in team.robots.values():
            key = (name, r.number)
            if key not in field_robots or (tick + r.number) % every:
                continue
            pose = poses[key]
            prev, dt = None, None
            if r.last_selection is not None and r.last_look is not None:
                prev, dt = to_robot_frame(pose, r.last_selection), game.t - r.last_look
            assert game.vision is not None  # vision looks only in a vision game
            look = game.vision.look(name, key, pose, game.t, ball, field_robots, game.rng, prev, dt)
            r.last_look = game.t
            r.last_selection = look.ball
            if look.ball is not None:
                r.ball_estimate = team.to_team(*look.ball)
                r.ball_seen_at = game.t
                r.ball_false = look.false
            for i, q in enumerate(look.opponents):
                dq = math.hypot(q[0] - pose[0], q[1] - pose[1])
                sd = p.robot_noise + p.robot_noise_per_m * dq
                r.seen_opponents[("vision", i)] = (game.t, team.to_team(*q), sd)
                if dq < obstacle_range:
                    r.obstacle_seen_at = game.t
            r.forget_sightings(game.t, p.opponent_memory)
            if game.log_enabled:
                game.event(
                    "look",
                    team=name,
                    robot=r.number,
                    camera=look.camera,
                    head=list(look.head),
                    pose=[round(v, 3) for v in pose],
                    ball=[round(ball[0], 3), round(ball[1], 3)],
                    robots=[
                        [k[0], k[1], round(v[0], 3), round(v[1], 3), round(v[2], 3)]
                        for k, v in sorted(field_robots.items())
                        if k != key
                    ],
                    cands=look.candidates,
                    found=look.correct,
                    false=look.false,
                )


def sightings(game: Game, robots: list[Robot]) -> list:
    """Opponent sightings of these robots fused into one per cluster, the most accurate first."""
    p = game.sim.perception
    # an older sighting is off by as much as the opponent may have walked since (at the faster
    # team's walking speed)
    speed, t = max(x.forward_speed for x in game.profiles.values()), game.t
    pts = sorted(
        (
            (q[0], q[1], sd + speed * (t - ts))
            for r in robots
            for ts, q, sd in r.seen_opponents.values()
        ),
        key=lambda v: (v[2], v[0], v[1]),
    )
    return fuse(pts, p.fuse_radius, p.fuse_gate)


def robot_state(game: Game, team: Team, r: Robot) -> RobotState:
    return RobotState(
        number=r.number,
        pose=r.pose_estimate,
        fallen=r.fallen_until > game.t,
        penalised=r.out_until > game.t and r.out_kind == "penalty",
        ball=r.ball_estimate,
        ball_age=max(0.0, game.t - r.ball_seen_at),
        last_heard=0.0,
        obstacle_age=None if r.obstacle_seen_at is None else game.t - r.obstacle_seen_at,
    )
