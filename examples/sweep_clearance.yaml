# yaml-language-server: $schema=../schema/sweep.schema.json
# A sweep: the shipped config, the same without wireless, and the slow-kick clearance crossed
# with the chaser's keep_at_ball. Every cell plays the same seeded games against the baseline.
#   villa sweep examples/sweep_clearance.yaml --out out/sweep.jsonl --picture out/sweep.png
description: slow-kick clearance x keeping the duel at the ball, against baselines/simple
games: 8
minutes: 2
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - {name: no wireless, profile: no_wireless}
cross:
  clearance:
    - {name: "0.25"}
    - name: "1.0"
      overrides:
        kicks/default.yaml: {strategies: {default: {slow_kick_clearance: 1.0}}}
  keep_at_ball:
    - {name: "0.5"}
    - name: "0"
      overrides:
        formations/default.yaml: {chaser: {keep_at_ball: 0}}
