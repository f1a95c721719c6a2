# yaml-language-server: $schema=../schema/formations.schema.json
# The 2013 team's formation (spl-facts section 6), converted to metres and radians.
description: UT Austin Villa 2013 roles, field areas and desperation rule
kick_strategy: default
decision_rate: 6          # role decisions per second
kick_planning_range: 0.6  # the chaser chooses its kick on the final approach
team_ball_window: 0.5     # s: of sightings this fresh, the team's ball is the one seen from nearest
assignment: dominant_axis # roles sorted by target x matched to robots sorted by x
# m the ball must leave an area by before it changes (assumed): an area change that changes the
# roles switches one robot's role, 2.3 a minute of the 13.3 with 0.3 m
area_hysteresis: 0.6
side_hysteresis: 0.3      # m beyond y = 0 before ball_side roles change sides (assumed)
role_hysteresis: 0.5      # m of total walk a new assignment must save (assumed)
min_separation: 0.5       # m between any two robots' targets (a Nao is about 0.3 m wide)
kickoff: {own_half_margin: 0.25, behind_ball: 0.15, circle_margin: 0.1}

chaser:
  distance_weight: 1.0
  bearing_dead_zone: 30deg
  bearing_weight: 0.54 / pi  # 3 mm per degree, in metres per radian
  downfield_max: 0.8
  obstacle_penalty: 0.5
  obstacle_memory: 250ms
  keeper_multiplier: 1.5
  no_bid: 6.0
  ball_lost_after: 3s
  not_heard_after: 5s
  # a chaser keeps the job unless another bids this much better; 0.15 m is the published
  # value, doubled (assumed): each chaser change switches two roles, 10.4 a minute of the 13.3
  # with 0.15 m; with area_hysteresis 0.6, 11.7 (24 games, seed 1), the goals unchanged
  hysteresis: 0.3
  # a chaser circling the ball to line up its kick is not charged for standing downfield of it:
  # 45% of chaser changes handed the ball to a teammate behind it mid-manoeuvre (assumed; true
  # is the published rule)
  incumbent_downfield: false
  # a chaser whose sonar sees the opponent it duels with keeps its bid: the obstacle penalty
  # handed the ball to a teammate who walked into the same duel, a third of all chaser changes
  # (assumed; true is the published rule)
  incumbent_obstacle: false
  # a chaser in a duel at the ball keeps it: the obstacle penalty would hand the ball to a
  # teammate who walks into the same duel (assumed; off in the published rule)
  keep_at_ball: 0.5
  # a new chaser keeps the job a second: a quarter of the changes went back within 1 s, each
  # switching two roles twice (assumed; off in the published rule)
  min_tenure: 1s

keeper:
  number: 1
  home: [-half_length + 0.3, 0]
  goal_shadow: true

roles:
  defender:          {offset: [-1.8, 1.5],  x_clamp: {min: -3.0, max: -0.6}}
  supporter:         {offset: [-0.35, 0.65], x_clamp: {min: -1.5, max: 3.5}}
  midfield:          {offset: [2.0, 0.7],   x_clamp: {min: -2.0, max: 1.0}}
  forward:           {offset: [3.0, 0.7],   x_clamp: {min: 0.0, max: 3.5}}
  cautious_defender: {offset: [-5.0, 0.4],  x_clamp: {min: -3.5, max: -2.0}, goal_shadow: true}

areas:   # first match wins
  - {name: attack,      ball_x: {min: 2.25},  roles: [defender, supporter, cautious_defender]}
  - {name: midfield_up, ball_x: {min: 0.5},   roles: [defender, forward, cautious_defender]}
  - {name: midfield,    ball_x: {min: -1.0},  roles: [defender, forward, cautious_defender]}
  - {name: defence,     ball_x: {min: -3.0},  roles: [cautious_defender, forward, defender]}
  - {name: anywhere,                          roles: [cautious_defender, forward, supporter]}

kickoff_roles: [forward, defender, supporter]

rules:
  - name: desperation
    when: {score_diff_max: -1, seconds_remaining_max: 30s, half: 2, state: playing}
    then: {kick_strategy: desperation}

set_plays: [diagonal_pass, bury_deep]
