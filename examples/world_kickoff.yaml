# yaml-language-server: $schema=../schema/world.schema.json
# Our kickoff in the set state: the kickoff set plays are scored from where everyone stands.
ball: [0, 0]
robots:
  - {number: 1, pose: [-4.2, 0.0, 0], ball: [0, 0]}
  - {number: 2, pose: [-0.3, 0.0, 0], ball: [0, 0]}
  - {number: 3, pose: [-0.3, 1.2, 0], ball: [0, 0]}
  - {number: 4, pose: [-2.0, -1.0, 0], ball: [0, 0]}
  - {number: 5, pose: [-2.5, 1.5, 0], ball: [0, 0]}
opponents: [[1.0, 0.0], [1.0, -1.5], [2.5, 1.0]]
game: {state: set, kickoff: own, half: 1, seconds_remaining: 600}
