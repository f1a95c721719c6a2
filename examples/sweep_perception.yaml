# yaml-language-server: $schema=../schema/sweep.schema.json
# Do the abstract perception's accurate looks make the defences too strong? The shipped match
# against one where every robot of both teams sees less and less well at once: a drifting
# localisation error of 0.3 m, a 90 deg view instead of 180, balls within 4 m instead of 5, and
# 20% of looks missing the ball instead of 10% (each value assumed, like the shipped ones).
#   villa sweep examples/sweep_perception.yaml --out out/perception.jsonl
description: a less accurate perception for both teams against goals, vs baselines/simple
games: 24
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - name: less accurate perception
    overrides:
      sim/default.yaml:
        perception: {pose_bias: 0.3, field_of_view: 90deg, ball_range: 4.0, miss_rate: 0.2}
