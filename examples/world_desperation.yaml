# yaml-language-server: $schema=../schema/world.schema.json
# Behind 0:1 with 20 s left in the second half: the desperation rule switches the kick strategy.
ball: [-0.5, 0.4]
robots:
  - {number: 1, pose: [-4.2, 0.0, 0], ball: [-0.5, 0.4]}
  - {number: 2, pose: [-0.9, 0.3, 0], ball: [-0.5, 0.4]}
  - {number: 3, pose: [1.0, -1.0, 0], ball: [-0.5, 0.4]}
opponents: [[0.1, 0.5]]
game: {state: playing, half: 2, seconds_remaining: 20s, score: [0, 1]}
