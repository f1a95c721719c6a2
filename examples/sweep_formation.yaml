# yaml-language-server: $schema=../schema/sweep.schema.json
# Does the 2013 formation's shape matter? The shipped team with the baseline's formation (three
# roles near the ball at fixed offsets) and with the supporter first in every area's order, on
# the same seeded games against baselines/simple as the shipped formation.
#   villa sweep examples/sweep_formation.yaml --out out/formation.jsonl   # ~2 min
description: the 2013 formation against the baseline's formation and a supporter-first order, vs baselines/simple
games: 24
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - name: baseline formation
    overrides:
      formations/default.yaml:
        roles:
          b_defender: {offset: [-2.0, 0.0], x_clamp: {min: -3.5, max: -1.0}, y_rule: fixed, goal_shadow: true}
          b_striker:  {offset: [1.5, 0.8],  x_clamp: {min: -1.0, max: 3.5}}
          b_midfield: {offset: [-0.8, -0.8], x_clamp: {min: -2.5, max: 2.0}, y_rule: follow_ball}
        areas:
          - {name: anywhere, roles: [b_defender, b_striker, b_midfield]}
  - name: supporter first
    overrides:
      formations/default.yaml:
        areas:
          - {name: attack,      ball_x: {min: 2.25},  roles: [supporter, defender, cautious_defender]}
          - {name: midfield_up, ball_x: {min: 0.5},   roles: [supporter, defender, forward]}
          - {name: midfield,    ball_x: {min: -1.0},  roles: [supporter, defender, cautious_defender]}
          - {name: defence,     ball_x: {min: -3.0},  roles: [cautious_defender, supporter, defender]}
          - {name: anywhere,                          roles: [cautious_defender, supporter, defender]}
