# yaml-language-server: $schema=../schema/world.schema.json
# A world snapshot for `villa decide`: five robots, the ball in the opponent half, two opponents.
# Field frame: +x towards the opponent goal, +y left; metres and radians (units like 30deg work).
ball: [0.8, -0.6]
robots:
  - {number: 1, pose: [-4.2, 0.0, 0], ball: [0.8, -0.6], ball_age: 0.4}
  - {number: 2, pose: [-2.5, 1.0, 0], ball: [0.8, -0.6], ball_age: 0.2}
  - {number: 3, pose: [0.2, -0.3, -20deg], ball: [0.8, -0.6], ball_age: 0.1}
  - {number: 4, pose: [1.5, 1.2, 180deg], ball: [0.8, -0.6], ball_age: 0.3}
  - {number: 5, pose: [-1.0, -2.0, 45deg], ball: [0.8, -0.6], ball_age: 1.5, fallen: true}
opponents: [[1.1, -0.7], [3.5, 0.5]]
game: {state: playing, half: 1, seconds_remaining: 420, score: [0, 0]}
