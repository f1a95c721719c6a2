# yaml-language-server: $schema=../schema/scene.schema.json
# Two equal balls side by side in front of a standing robot (the paper's Fig. 3 baseline),
# with a robot, a penalty cross in view and orange clutter beyond the border.
description: Table 1 baseline - two equal balls side by side
camera:
  robot_pose: [1.0, 0.0, 0]
  camera: top
  joints: {HeadPitch: 0.35}
  size: [640, 480]
objects:
  - {kind: ball, name: left,  position: [2.2, 0.15], label: true}
  - {kind: ball, name: right, position: [2.2, -0.15]}
  - {kind: robot, name: opponent, position: [3.6, 0.8], heading: 3.14}
  - {kind: soccer_ball, name: decoy, position: [3.0, -0.9]}
  - {kind: box, name: orange shirt, position: [6.0, 1.5], size: [0.3, 0.4, 0.6], colour: [255, 110, 20]}
  - {kind: box, name: maroon pot, position: [5.8, -1.8], size: [0.4, 0.4, 0.5], colour: [110, 20, 40]}
