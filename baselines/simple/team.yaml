# yaml-language-server: $schema=../../schema/team.schema.json
# A simple baseline opponent for `villa simulate`: fixed support places, walk kicks only,
# no set plays, no score or time rules. Play against it with --vs baselines/simple (the default).
name: baseline
formation: default
detector: null
sim: null
