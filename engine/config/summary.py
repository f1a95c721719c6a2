"""A short plain-data summary of what a config tree configures."""

from __future__ import annotations

from .tree import TeamConfig


def summarize(config: TeamConfig) -> dict:
    f = config.field
    form = config.formation
    return {
        "root": str(config.root),
        "team": config.team.name,
        "field": {"length_m": f.length, "width_m": f.width, "ball_diameter_m": f.ball_diameter},
        "formation": {
            "name": config.team.formation,
            "roles": list(form.roles),
            "areas": [{"name": a.name, "roles": a.roles} for a in form.areas],
            "rules": [r.name for r in form.rules],
            "kick_strategy": form.kick_strategy,
            "set_plays": form.set_plays,
        },
        "formations": sorted(config.formations),
        "kicks": {
            n: {"distance_m": k.distance, "time_s": k.time, "slow": k.slow}
            for n, k in config.kick_profiles.items()
        },
        "kick_strategies": {n: s.kicks for n, s in config.kick_strategies.items()},
        "set_plays": {n: s.trigger for n, s in config.set_plays.items()},
        "detectors": {
            name: {
                obj: len([x for x in getattr(d, obj).features if x.enabled])
                for obj in ("ball", "robot", "penalty_cross")
                if getattr(d, obj) is not None
            }
            for name, d in config.detectors.items()
        },
        "detector": config.team.detector,
    }
