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
      orange: {mean: [160, 48, 200]}
