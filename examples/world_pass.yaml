# yaml-language-server: $schema=../schema/world.schema.json
# Open play: the ball on our right wing, too far for a shot; a teammate stands open upfield.
# The chaser passes (kicks/default.yaml: order [shot, pass, kick]) and the receiver walks to the
# landing point. `previous` carries the last decision (chaser and role hysteresis, kick commitment).
ball: [-1.0, -1.8]
robots:
  - {number: 1, pose: [-4.2, 0.0, 0], ball: [-1.0, -1.8]}
  - {number: 2, pose: [-1.15, -1.8, 0], ball: [-1.0, -1.8]}
  - {number: 3, pose: [0.9, -0.3, 180deg], ball: [-1.0, -1.8]}
  - {number: 4, pose: [-3.0, 0.5, 0], ball: [-1.0, -1.8]}
opponents: [[3.0, 2.0]]
game: {state: playing, half: 1, seconds_remaining: 300, score: [0, 0]}
previous: {chaser: 2, roles: {1: keeper, 2: chaser, 3: forward, 4: cautious_defender}, area: defence}
