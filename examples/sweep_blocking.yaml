# yaml-language-server: $schema=../schema/sweep.schema.json
# The kick rules that look at opponents: the shipped `block: slow` (only slow kicks blocked by an
# opponent on the path or near the landing) against the 2013 code's `block: all`, no kick blocked
# at all, and slow kicks never refused. The same seeded games against the baseline (paired).
#   villa sweep examples/sweep_blocking.yaml --out out/blocking.jsonl
description: the shipped kick blocking against the 2013 rule and none, vs baselines/simple
games: 72
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - name: "every kick blocked (block: all)"
    overrides:
      kicks/default.yaml: {strategies: {default: {block: all}}}
  - name: no kick blocked
    overrides:
      kicks/default.yaml: {strategies: {default: {path_block_width: 0, landing_block_radius: 0}}}
  - name: slow kicks never refused
    overrides:
      kicks/default.yaml: {strategies: {default: {slow_kicks_always: true}}}
