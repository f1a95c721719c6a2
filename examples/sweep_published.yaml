# yaml-language-server: $schema=../schema/sweep.schema.json
# The shipped strategy against the 2013 team's published rules (profiles/published_2013.yaml:
# villa's assumed additions off), both against the baseline on the same seeds.
#   villa sweep examples/sweep_published.yaml --out out/published.jsonl --format json
description: shipped strategy vs the published 2013 rules, vs baselines/simple
games: 24
minutes: 5
seed: 1
opponent: {root: baselines/simple}
reference: shipped
cells:
  - {name: shipped}
  - {name: published 2013, profile: published_2013}
