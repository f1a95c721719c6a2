# yaml-language-server: $schema=schema/team.schema.json
# Which named configs the team plays with. Swap these (or use profiles) between games.
name: villa
number: 0
formation: default
detector: default
sim: default
