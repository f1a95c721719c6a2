"""Chaser bids (paper Section V-A; weights from spl-facts section 6). A bid is a cost in metres:
lower wins. Robots that may not chase (fallen, penalised, unheard, ball lost) bid `no_bid` and
are never elected; any other robot may be elected however far it is from the ball."""

from __future__ import annotations

import math

from ..config.formations import ChaserBid, Keeper
from ..geometry import wrap
from .world import RobotState, WorldSnapshot


def may_chase(robot: RobotState, bid: ChaserBid, keeper: Keeper) -> bool:
    if robot.fallen or robot.penalised or robot.last_heard > bid.not_heard_after:
        return False
    if robot.number == keeper.number and not keeper.may_chase:
        return False
    return robot.ball is not None and robot.ball_age <= bid.ball_lost_after


def chaser_bid(robot: RobotState, bid: ChaserBid, keeper: Keeper, incumbent: bool = False) -> float:
    """The robot's bid for the ball (m); `no_bid` for a robot that may not chase. A bid is not
    capped: a ball far from everyone still has its best bidder. `incumbent`: the robot is the
    current chaser (see `incumbent_downfield`)."""
    if not may_chase(robot, bid, keeper):
        return bid.no_bid
    return _cost(robot, bid, keeper, incumbent)


def _cost(robot: RobotState, bid: ChaserBid, keeper: Keeper, incumbent: bool) -> float:
    """The bid (m) of a robot that may chase."""
    x, y, theta = robot.pose
    bx, by = robot.ball  # type: ignore[misc]
    dx, dy = bx - x, by - y
    bearing = abs(wrap(math.atan2(dy, dx) - theta))
    downfield = min(max(x - bx, 0.0), bid.downfield_max)
    cost = (
        bid.distance_weight * math.hypot(dx, dy)
        + bid.bearing_weight * max(0.0, bearing - bid.bearing_dead_zone)
        + (downfield if bid.incumbent_downfield or not incumbent else 0.0)
    )
    if (
        robot.obstacle_age is not None
        and robot.obstacle_age <= bid.obstacle_memory
        and (bid.incumbent_obstacle or not incumbent)
    ):
        cost += bid.obstacle_penalty
    if robot.number == keeper.number:
        cost *= bid.keeper_multiplier
    return cost


def elect_chaser(
    world: WorldSnapshot,
    bid: ChaserBid,
    keeper: Keeper,
    previous_chaser: int | None,
    held: float | None = None,
) -> tuple[int | None, dict[int, float], str | None]:
    """The chaser (or None), every bid, and a note when hysteresis kept the previous chaser,
    which has held the job for `held` seconds (None: unknown)."""
    live = {
        r.number: _cost(r, bid, keeper, r.number == previous_chaser)
        for r in world.robots
        if may_chase(r, bid, keeper)
    }
    bids = {r.number: live.get(r.number, bid.no_bid) for r in world.robots}
    if not live:
        return None, bids, None
    best = min(live, key=lambda n: (live[n], n))
    if previous_chaser in live and previous_chaser != best and held is not None:
        if held < bid.min_tenure:
            return (
                previous_chaser,
                bids,
                f"chaser {previous_chaser} kept: chasing for {held:.2f} s, under "
                f"min_tenure {bid.min_tenure:.2f} s",
            )
    if previous_chaser in live and previous_chaser != best and bid.keep_at_ball > 0:
        r = next(r for r in world.robots if r.number == previous_chaser)
        near = math.hypot(r.ball[0] - r.pose[0], r.ball[1] - r.pose[1])  # type: ignore[index]
        if near <= bid.keep_at_ball:
            return (
                previous_chaser,
                bids,
                f"chaser {previous_chaser} kept: {near:.2f} m from the ball (keep_at_ball)",
            )
    if previous_chaser in live and previous_chaser != best:
        if live[best] > live[previous_chaser] - bid.hysteresis:
            return (
                previous_chaser,
                bids,
                (
                    f"chaser {previous_chaser} kept: {best} bids {live[best]:.2f} m, not "
                    f"{bid.hysteresis:.2f} m better than {live[previous_chaser]:.2f} m"
                ),
            )
    return best, bids, None
