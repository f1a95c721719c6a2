# yaml-language-server: $schema=../schema/tune.schema.json
# Can the 2013 team's numbers beat the baseline? Ten numbers of the shipped strategy tuned by
# CMA-ES on their games against baselines/simple: the slow-kick clearance, the landing block,
# the kick-planning range, the pass receiver's open margin, and the defender's, supporter's and
# forward's offsets from the ball (README, "Does the 2013 team beat a trivial opponent?").
#   villa tune examples/tune_formation.yaml --out out/tune_formation --budget 720   # ~20 min
description: formation offsets and kick constants vs baselines/simple
opponent: {root: baselines/simple}
minutes: 5
seed: 11
population: 10
objective: {metric: goal difference, games: 12}
parameters:
  - {name: clearance, file: kicks/default.yaml, path: strategies.default.slow_kick_clearance, min: 0.1, max: 1.5}
  - {name: landing_block, file: kicks/default.yaml, path: strategies.default.landing_block_radius, min: 0.2, max: 1.0}
  - {name: planning_range, file: formations/default.yaml, path: kick_planning_range, min: 0.3, max: 1.5}
  - {name: defender_x, file: formations/default.yaml, path: roles.defender.offset.0, min: -3.0, max: -0.5}
  - {name: defender_y, file: formations/default.yaml, path: roles.defender.offset.1, min: 0.0, max: 2.0}
  - {name: supporter_x, file: formations/default.yaml, path: roles.supporter.offset.0, min: -1.5, max: 1.0}
  - {name: supporter_y, file: formations/default.yaml, path: roles.supporter.offset.1, min: 0.0, max: 1.5}
  - {name: forward_x, file: formations/default.yaml, path: roles.forward.offset.0, min: 0.5, max: 3.5}
  - {name: forward_y, file: formations/default.yaml, path: roles.forward.offset.1, min: 0.0, max: 1.5}
  - {name: open_margin, file: kicks/default.yaml, path: strategies.default.passing.open_margin, min: 0.0, max: 1.5}
