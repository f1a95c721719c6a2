"""Team strategy (paper Section V): chaser bids, roles, set plays and kick choice."""

from .decide import Strategy, decide
from .world import (
    Decision,
    GameInfo,
    KickPlan,
    PassIntention,
    PreviousDecision,
    RobotDecision,
    RobotState,
    WorldSnapshot,
)

__all__ = [
    "Strategy",
    "decide",
    "Decision",
    "GameInfo",
    "KickPlan",
    "PassIntention",
    "PreviousDecision",
    "RobotDecision",
    "RobotState",
    "WorldSnapshot",
]
