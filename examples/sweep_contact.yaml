# yaml-language-server: $schema=../schema/sweep.schema.json
# Do the contact constants at the ball decide the duel? The ball's surface friction against
# robots (0.2 shipped, assumed) and the falls of robots in contact (0.1 a second, assumed),
# changed for the whole match, on the same seeded games against baselines/simple.
#   villa sweep examples/sweep_contact.yaml --out out/contact.jsonl   # ~3 min
description: the ball's friction and the falls in contact, both teams, vs baselines/simple
games: 24
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - {name: "ball friction 0", overrides: {sim/default.yaml: {ball: {friction: 0.0}}}}
  - {name: "ball friction 0.6", overrides: {sim/default.yaml: {ball: {friction: 0.6}}}}
  - {name: "fall_rate 0.3", overrides: {sim/default.yaml: {faults: {fall_rate: 0.3}}}}
