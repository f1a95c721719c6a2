# yaml-language-server: $schema=../schema/sweep.schema.json
# Does a ball filter's memory (each robot's ball error carried from look to look) calm the role
# switching? The shipped match (independent looks) against correlation times of 0.5 s and 1.5 s.
#   villa sweep examples/sweep_ball_filter.yaml --out out/ball_filter.jsonl --format json
description: ball error correlation time against role switches and goals, vs baselines/simple
games: 24
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - {name: filter 0.5, overrides: {sim/default.yaml: {perception: {ball_filter_time: 0.5}}}}
  - {name: filter 1.5, overrides: {sim/default.yaml: {perception: {ball_filter_time: 1.5}}}}
