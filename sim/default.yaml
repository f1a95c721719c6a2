# The 2D match simulator's settings. Metres, seconds, radians (units like 250ms and 30deg work).
robot:            # a Nao H25 walking on carpet
  radius: 0.12
  mass: 5.3       # kg
  forward_speed: 0.25   # m/s
  backward_speed: 0.12
  side_speed: 0.12
  turn_rate: 1.2        # rad/s
  acceleration: 0.5     # m/s^2
  kick_reach: 0.12
  kick_alignment: 0.2
  avoid_distance: 0.5   # walk around robots ahead (sonar obstacle avoidance; assumed range)
  getup_time: 5s
ball:
  rolling_deceleration: 0.4   # m/s^2: a ball kicked at 2.5 m/s rolls about 8 m
  elasticity: 0.5
perception:
  ball_range: 5.0
  robot_range: 3.5
  field_of_view: 180deg       # with the head scanning
  miss_rate: 0.1
  ball_noise: 0.03
  ball_noise_per_m: 0.05
  pose_noise: 0.05
  heading_noise: 0.05
  opponent_memory: 1s
wireless:
  enabled: true
  drop_rate: 0.05
game:
  half_minutes: 10
  players: 5
  physics_rate: 100           # Hz
  control_rate: 10            # Hz
  kickoff_set_play_time: 10s
faults:
  penalty_rate: 0.05          # per robot per minute
  penalty_time: 30s
  failure_rate: 0.01
  failure_time: 90s
  fall_rate: 0.1              # per second of robot-robot contact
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
