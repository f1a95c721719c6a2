# yaml-language-server: $schema=../schema/tune.schema.json
# Tuning two numbers by their effect on games: the slow-kick clearance (how near an opponent may
# be before slow kicks are refused) and the defender's distance behind the ball.
#   villa tune examples/tune_clearance.yaml --out out/tune --budget 96
description: slow-kick clearance and the defender's offset, against baselines/simple
opponent: {root: baselines/simple}
minutes: 2
seed: 1
population: 6
objective: {metric: goal difference, games: 4}
parameters:
  - {name: clearance, file: kicks/default.yaml, path: strategies.default.slow_kick_clearance,
     min: 0.1, max: 1.5}
  - {name: defender_x, file: formations/default.yaml, path: roles.defender.offset.0,
     min: -3.0, max: -1.0}
