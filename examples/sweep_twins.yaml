# yaml-language-server: $schema=../schema/sweep.schema.json
# Twin kicks (the left and right angled or side walk kicks send the ball alike): the listed
# order (shipped, as published) against the kicker's smaller turn. Paired, the same seeded games.
#   villa sweep examples/sweep_twins.yaml --out out/twins.jsonl
description: twin kicks by list order (shipped) and by the kicker's turn, vs baselines/simple
games: 48
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - name: "twins: turn"
    overrides:
      kicks/default.yaml: {strategies: {default: {twins: turn}}}
