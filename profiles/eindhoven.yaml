# yaml-language-server: $schema=../schema/profile.schema.json
# An example tournament profile: a shorter carpet and a brighter hall. `villa config use
# eindhoven` makes it active; `villa config diff base eindhoven` shows what it changes.
description: Eindhoven 2013, field B - the carpet is slow, the hall is bright
overrides:
  kicks/default.yaml:
    profiles:
      long_straight: {distance: 3.5}
      medium_straight: {distance: 2.1}
  detectors/default.yaml:
    colors:
      # a hall 20% brighter: Y and the chroma offsets (U - 128, V - 128) of the fitted orange
      # (104.8, 69.4, 188.6) grow by the gain 1.2
      orange: {mean: [125.8, 57.7, 200.7]}
