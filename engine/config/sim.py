"""Simulation settings (`sim/`): the robot profile, the ball, perception, wireless, game flow and
faults for the 2D match simulator."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from .base import ConfigModel
from .quantities import Angle, Duration, Length, Number, described
from .references import Ref
from .scene import RGB

WALK_LIMIT = 3.0  # m/s


class RobotProfile(ConfigModel):
    """How a simulated Nao moves."""

    radius: Length = described(
        "Footprint radius (a Nao is about 0.3 x 0.2 m)", "m", default=0.12, gt=0
    )
    mass: Number = described("Mass", "kg", default=5.3, gt=0)
    elasticity: Number = described(
        "Bounce of the body (the physics engine multiplies both bodies' values: ball on robot "
        "0.5 x 0.1)",
        "0..1",
        default=0.1,
        ge=0,
        le=1,
    )
    friction: Number = described(
        "Surface friction of the body (multiplied with the other body's)",
        "coefficient",
        default=0.5,
        ge=0,
        le=2,
    )
    # the upper bounds are far above any Nao's (about 0.5 m/s at best): what lies beyond is a
    # unit mistake (mm/s), not an experiment
    forward_speed: Number = described(
        "Top walking speed forwards", "m/s", default=0.25, gt=0, le=WALK_LIMIT
    )
    backward_speed: Number = described(
        "Top walking speed backwards", "m/s", default=0.12, gt=0, le=WALK_LIMIT
    )
    side_speed: Number = described(
        "Top walking speed sideways", "m/s", default=0.12, gt=0, le=WALK_LIMIT
    )
    turn_rate: Number = described("Top turning rate", "rad/s", default=1.2, gt=0, le=20)
    acceleration: Number = described("Walking acceleration", "m/s^2", default=0.5, gt=0, le=20)
    kick_reach: Length = described(
        "The ball must be this close to the front of the robot to be kicked",
        "m",
        default=0.12,
        gt=0,
    )
    kick_alignment: Angle = described(
        "Heading error allowed when a kick starts", "rad", default=0.2, gt=0
    )
    approach_tolerance: Length = described(
        "The chaser starts a kick within this distance of its spot behind the ball",
        "m",
        default=0.08,
        gt=0,
    )
    ball_margin: Length = described(
        "Gap between the robot's footprint and the ball at its kicking spot",
        "m",
        default=0.02,
        ge=0,
    )
    walk_around: tuple[Length, Length] = described(
        "A chaser in front of the ball (within `walk_around_within`) first walks to this point: "
        "(behind the ball, beside it)",
        "m, m",
        default=(0.3, 0.35),
    )
    walk_around_within: Length = described(
        "A chaser this close to the ball, in front of it, walks around it first",
        "m",
        default=0.6,
        ge=0,
    )
    in_front_margin: Length = described(
        "A chaser counts as in front of the ball (and walks around it) unless it stands at least "
        "this far behind the ball along the kick's heading",
        "m",
        default=0.05,
        ge=0,
    )
    face_within: Length = described(
        "Within this distance of its target a robot turns to the "
        "target heading, farther away it faces where it walks",
        "m",
        default=0.4,
        ge=0,
    )
    slow_down: Number = described(
        "Walking speed is at most this x the distance to the target", "1/s", default=1.5, gt=0
    )
    servo_error: Length = described(
        "A chaser whose ball estimate is within this of the ball walks to the ball itself (it "
        "tracks the ball visually at close range)",
        "m",
        default=0.5,
        ge=0,
    )
    avoid_distance: Length = described(
        "Robots within this distance ahead on the walking path are walked around (sonar "
        "obstacle avoidance; 0: none)",
        "m",
        default=0.0,
        ge=0,
    )
    chaser_avoids_beyond: Length = described(
        "The chaser avoids robots only while it is farther than this from the ball; nearer, it "
        "walks straight into the duel",
        "m",
        default=1.0,
        ge=0,
    )
    avoid_corridor: tuple[Length, Length] = described(
        "Robots count as ahead on the walking path up to this far beyond `avoid_distance` and "
        "this far to either side of the path",
        "m, m",
        default=(0.3, 0.35),
    )
    getup_time: Duration = described(
        "Time a fallen robot needs to stand up", "s", default=5.0, ge=0
    )


class BallProfile(ConfigModel):
    rolling_deceleration: Number = described(
        "Constant deceleration of a rolling ball", "m/s^2", default=0.4, gt=0
    )
    elasticity: Number = described(
        "Bounce off posts, walls and robots (posts and walls take the same value)",
        "0..1",
        default=0.5,
        ge=0,
        le=1,
    )
    friction: Number = described(
        "Surface friction of the ball (multiplied with the other body's)",
        "coefficient",
        default=0.2,
        ge=0,
        le=2,
    )
    wall_friction: Number = described(
        "Surface friction of the walls, goal posts and nets", "coefficient", default=0.3, ge=0, le=2
    )


class Perception(ConfigModel):
    """What a robot sees: the abstract perception model. Robots look just before each team
    decision."""

    ball_range: Length = described("The ball is seen up to this distance", "m", default=5.0, gt=0)
    robot_range: Length = described("Robots are seen up to this distance", "m", default=3.5, gt=0)
    field_of_view: Angle = described(
        "Full angle seen with the head scanning", "rad", default=3.1416, gt=0, le=6.2832
    )
    miss_rate: Number = described(
        "Chance of missing the ball when it is in view, per look",
        "probability",
        default=0.1,
        ge=0,
        le=1,
    )
    ball_noise: Length = described(
        "Ball position noise: sd = this + ball_noise_per_m x distance", "m", default=0.03, ge=0
    )
    ball_noise_per_m: Number = described(
        "Growth of the ball noise with distance", "m per m", default=0.05, ge=0
    )
    ball_filter_time: Duration = described(
        "Correlation time of a robot's ball error: its ball model (a filter over looks, as in "
        "every SPL code base) makes the errors of consecutive looks alike, an Ornstein-Uhlenbeck "
        "error of the same sd; 0: every look's error independent",
        "s",
        default=0.0,
        ge=0,
    )
    pose_noise: Length = described(
        "Self-localisation noise (sd of x and y)", "m", default=0.05, ge=0
    )
    pose_bias: Length = described(
        "Slowly drifting self-localisation error: sd of an Ornstein-Uhlenbeck offset of x and y "
        "(0: none)",
        "m",
        default=0.0,
        ge=0,
    )
    pose_bias_time: Duration = described(
        "Correlation time of the drifting error", "s", default=3.0, gt=0
    )
    heading_noise: Angle = described(
        "Self-localisation heading noise (sd)", "rad", default=0.05, ge=0
    )
    robot_noise: Length = described(
        "Robot sighting noise: sd = this + robot_noise_per_m x distance", "m", default=0.05, ge=0
    )
    robot_noise_per_m: Number = described(
        "Growth of the robot sighting noise with distance", "m per m", default=0.05, ge=0
    )
    obstacle_range: Length = described(
        "A robot seen this close, within obstacle_angle of "
        "straight ahead, is an obstacle (the bid's penalty)",
        "m",
        default=0.5,
        ge=0,
    )
    obstacle_angle: Angle = described(
        "Half-angle ahead in which obstacles count", "rad", default=0.7854, ge=0, le=3.1416
    )
    fuse_radius: Length = described(
        "Sightings of opponents closer than this are one opponent", "m", default=0.4, ge=0
    )
    fuse_gate: Number = described(
        "Sightings of opponents are also one opponent when closer than this many sds of their "
        "difference (each sighting's sd: its noise, plus the faster team's forward walking speed "
        "times its age; 0: fuse_radius alone)",
        "sds",
        default=3.0,
        ge=0,
    )
    opponent_memory: Duration = described(
        "Opponents seen this recently are in the world", "s", default=1.0, ge=0
    )


class Wireless(ConfigModel):
    enabled: bool = Field(
        default=True,
        description="False: no team messages at all (as in the 2013 game against SPQR)",
    )
    drop_rate: Number = described(
        "Chance a team message is lost", "probability", default=0.05, ge=0, le=1
    )


class GameFlow(ConfigModel):
    half_minutes: Number = described("Length of a half", "min", default=10.0, gt=0)
    players: int = Field(default=5, ge=1, le=11, description="Robots per team")
    physics_rate: Number = described(
        "Physics steps per second", "Hz", default=100.0, ge=20, le=1000
    )
    control_rate: Number = described(
        "Walking control updates per second", "Hz", default=10.0, gt=0, le=200
    )
    kickoff_set_play_time: Duration = described(
        "Own-kickoff set play lasts until the ball is played or this long", "s", default=10.0, gt=0
    )


class Referee(ConfigModel):
    """Where the referee puts the ball back (simplified SPL rules)."""

    out_back: Length = described(
        "A ball over a sideline goes back this far towards the goal of "
        "the team that touched it last",
        "m",
        default=1.0,
        ge=0,
    )
    out_inside: Length = described("... and this far inside the line", "m", default=0.3, ge=0)


class Faults(ConfigModel):
    """Penalties, hardware failures and falls take robots out, so team size changes in a game."""

    penalty_rate: Number = described("Penalties per robot per minute", "1/min", default=0.05, ge=0)
    penalty_time: Duration = described("Time a penalised robot is out", "s", default=30.0, ge=0)
    failure_rate: Number = described(
        "Hardware failures per robot per minute", "1/min", default=0.01, ge=0
    )
    failure_time: Duration = described(
        "Time a failed robot is out (it stops sending messages)", "s", default=90.0, ge=0
    )
    fall_rate: Number = described(
        "Falls per second of robot-robot contact", "1/s", default=0.1, ge=0
    )


class VisionSettings(ConfigModel):
    """`--perception vision`: what each robot's camera sees, rendered and scored by its team's
    detector config."""

    rate: Number = described("Camera looks per second per robot", "Hz", default=5.0, gt=0, le=30)
    size: tuple[int, int] = Field(default=(320, 240), description="Camera image size (W, H) [px]")
    camera: Literal["top", "bottom", "alternate"] = Field(
        default="alternate",
        description="Which camera each look uses ('alternate': top, bottom, top, ...)",
    )
    head_yaw_amplitude: Angle = described(
        "Head scan: HeadYaw swings +- this", "rad", default=0.9, ge=0, le=2.08
    )
    head_scan_period: Duration = described(
        "Head scan: time for one full swing", "s", default=3.0, gt=0
    )
    head_pitch: Angle = described(
        "HeadPitch during the scan", "rad", default=0.25, ge=-0.67, le=0.51
    )
    venue: Annotated[str, Ref("venues", "venue")] = Field(
        default="clean", description="Venue from `venues/`: hall colours and off-field clutter"
    )
    jerseys: dict[str, RGB] = Field(
        default_factory=lambda: {"home": (0, 60, 200), "away": (220, 20, 40)},
        description="Jersey colours (RGB) of the home and away team",
    )
    jersey_classes: dict[str, str] = Field(
        default_factory=lambda: {"home": "blue", "away": "red"},
        description="Detector colour class of each team's jersey (a team looks for the other's)",
    )


class SimConfig(ConfigModel):
    """One file under `sim/`."""

    robot: RobotProfile = Field(default_factory=RobotProfile, description="Robot profile")
    ball: BallProfile = Field(default_factory=BallProfile, description="Ball")
    perception: Perception = Field(default_factory=Perception, description="Perception model")
    wireless: Wireless = Field(default_factory=Wireless, description="Team messages")
    game: GameFlow = Field(default_factory=GameFlow, description="Game flow")
    referee: Referee = Field(default_factory=Referee, description="Ball out of play")
    faults: Faults = Field(default_factory=Faults, description="Penalties, failures and falls")
    vision: VisionSettings = Field(
        default_factory=VisionSettings,
        description="Rendered-camera perception (--perception vision)",
    )
