# yaml-language-server: $schema=../schema/sim.schema.json
# The 2D match simulator's settings. Metres, seconds, radians (units like 250ms and 30deg work).
# Sources: "assumed" marks a value chosen for the model, not measured; README "The simulator's
# modelling constants" lists every one and which of them decide the shipped team's results.
robot:            # a Nao H25 walking on carpet (this team's robots; each team has its own)
  radius: 0.12          # a circle for a Nao's footprint of about 0.3 x 0.2 m (assumed)
  mass: 5.3             # kg: a V5 is 5.305 kg (spl-facts 2)
  elasticity: 0.1       # bounce off the body, multiplied with the other body's (assumed)
  friction: 0.5         # surface friction, multiplied with the other body's (assumed)
  forward_speed: 0.25   # m/s (assumed: a 2013-era walk)
  backward_speed: 0.12  # (assumed)
  side_speed: 0.12      # (assumed)
  turn_rate: 1.2        # rad/s (assumed)
  acceleration: 0.5     # m/s^2 (assumed)
  kick_reach: 0.12      # (assumed)
  kick_alignment: 0.2   # rad (assumed)
  approach_tolerance: 0.08   # m from the kicking spot (assumed)
  ball_margin: 0.02          # (assumed)
  walk_around: [0.3, 0.35]   # (assumed)
  walk_around_within: 0.6    # (assumed)
  in_front_margin: 0.05      # (assumed)
  face_within: 0.4           # (assumed)
  slow_down: 1.5             # 1/s (assumed)
  servo_error: 0.5           # (assumed)
  avoid_distance: 0.5   # walk around robots ahead (sonar obstacle avoidance; assumed range)
  avoid_corridor: [0.3, 0.35]  # beyond it and to either side of the path (assumed)
  chaser_avoids_beyond: 1.0  # the chaser walks straight into the duel nearer the ball (assumed)
  getup_time: 5s        # (assumed: a get-up motion and re-localisation)
ball:
  rolling_deceleration: 0.4   # m/s^2: a ball kicked at 2.5 m/s rolls about 8 m (assumed)
  elasticity: 0.5             # posts and walls take the same (assumed)
  friction: 0.2               # (assumed)
  wall_friction: 0.3          # walls, goal posts and nets (assumed)
perception:
  ball_range: 5.0             # (assumed)
  robot_range: 3.5            # (assumed)
  field_of_view: 180deg       # with the head scanning (assumed)
  miss_rate: 0.1              # (assumed)
  ball_noise: 0.03            # (assumed)
  ball_noise_per_m: 0.05      # (assumed)
  ball_filter_time: 0         # a ball filter's memory of past looks, off: independent looks (assumed)
  pose_noise: 0.05            # (assumed)
  pose_bias: 0                # drifting localisation error, off (assumed)
  pose_bias_time: 3s
  heading_noise: 0.05         # (assumed)
  robot_noise: 0.05           # (assumed)
  robot_noise_per_m: 0.05     # (assumed)
  obstacle_range: 0.5         # (assumed: sonar range of interest)
  obstacle_angle: 45deg       # (assumed)
  fuse_radius: 0.4            # (assumed)
  fuse_gate: 3                # sds of two sightings' difference (assumed: a 3-sd gate)
  opponent_memory: 1s         # (assumed)
wireless:
  enabled: true
  drop_rate: 0.05             # (assumed)
game:
  half_minutes: 10            # SPL 2013 rules
  players: 5                  # SPL 2013 rules (paper V-A)
  physics_rate: 100           # Hz
  control_rate: 10            # Hz
  kickoff_set_play_time: 10s  # SPL 2013 rules: the ball is free 10 s after the kickoff
referee:
  out_back: 1.0               # simplified SPL rules (README)
  out_inside: 0.3
faults:
  penalty_rate: 0.05          # per robot per minute (assumed)
  penalty_time: 30s           # SPL 2013 rules
  failure_rate: 0.01          # (assumed)
  failure_time: 90s           # (assumed)
  fall_rate: 0.1              # per second of robot-robot contact (assumed)
vision:                       # --perception vision: rendered cameras and the team's detector
  rate: 5                     # looks per second per robot
  size: [320, 240]
  camera: alternate           # top, bottom, top, ...
  head_yaw_amplitude: 0.9     # rad: the head scans +- 52 deg
  head_scan_period: 3s
  head_pitch: 0.25
  venue: clean                # from venues/
  jerseys: {home: [0, 60, 200], away: [220, 20, 40]}
  jersey_classes: {home: blue, away: red}
