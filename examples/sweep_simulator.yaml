# yaml-language-server: $schema=../schema/sweep.schema.json
# Which simulator settings change how often goals fall: the shipped config against the baseline
# with one perception, fault, walking or body setting changed for the match (robot: for our team
# only).
#   villa sweep examples/sweep_simulator.yaml --out out/sweep_simulator.jsonl
description: perception, falls and walking speed against goal rates
games: 12
minutes: 3
seed: 2
cells:
  - {name: shipped}
  - {name: ball_range 3, overrides: {sim/default.yaml: {perception: {ball_range: 3.0}}}}
  - {name: fov 90, overrides: {sim/default.yaml: {perception: {field_of_view: 90deg}}}}
  - {name: miss 0.4, overrides: {sim/default.yaml: {perception: {miss_rate: 0.4}}}}
  - {name: pose_bias 0.3, overrides: {sim/default.yaml: {perception: {pose_bias: 0.3}}}}
  - {name: no falls, overrides: {sim/default.yaml: {faults: {fall_rate: 0.0}}}}
  - {name: speed 0.35, overrides: {sim/default.yaml: {robot: {forward_speed: 0.35}}}}
  - {name: bouncy robots 0.6, overrides: {sim/default.yaml: {robot: {elasticity: 0.6}}}}
