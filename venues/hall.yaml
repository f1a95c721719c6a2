# yaml-language-server: $schema=../schema/venues.schema.json
# A competition hall: the next field's carpet all around (so a ball there stands on green), a
# stray orange ball on the next field 2.5 m behind each goal, a child in an orange shirt, maroon flower
# pots (the paper's examples). Only the distance outside the carpet tells the stray ball apart.
description: Busy hall - a ball on the next field, an orange shirt, maroon pots
venue:
  floor: [40, 140, 40]          # the neighbouring field's carpet
  wall_distance: 4.0
objects:
  - {kind: ball, name: next field ball, position: [7.7, 0.4]}
  - {kind: ball, name: next field ball 2, position: [-7.6, -1.2]}
  - {kind: box, name: orange shirt, position: [2.0, 4.6], size: [0.3, 0.3, 0.7], colour: [255, 110, 0]}
  - {kind: box, name: maroon pot, position: [-2.5, -4.7], size: [0.4, 0.4, 0.5], colour: [110, 20, 40]}
  - {kind: box, name: maroon pot 2, position: [6.8, -2.6], size: [0.4, 0.4, 0.5], colour: [110, 20, 40]}
