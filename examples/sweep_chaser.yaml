# yaml-language-server: $schema=../schema/sweep.schema.json
# The chaser's hysteresis rules against the published bid: each cell puts one rule back as
# published. Every cell plays the same seeded games against the baseline (paired differences).
#   villa sweep examples/sweep_chaser.yaml --out out/chaser.jsonl
description: the shipped chaser rules, each against its published form, vs baselines/simple
games: 72
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - name: "incumbent_downfield: true"
    overrides:
      formations/default.yaml: {chaser: {incumbent_downfield: true}}
  - name: "incumbent_obstacle: true"
    overrides:
      formations/default.yaml: {chaser: {incumbent_obstacle: true}}
