# yaml-language-server: $schema=../schema/scene.schema.json
# A ball in the shadow of something beside the field (half the light), with its contact shadow on
# the carpet, and an orange box in full light beyond the border: what `shadow_search` is for.
description: a ball in shadow
camera:
  robot_pose: [1.0, 0.0, 0]
  camera: top
  joints: {HeadPitch: 0.35}
  size: [640, 480]
variation: {contact_shadow: 0.4}   # assumed: a hall lit from above
shadows:
  - {position: [2.4, -0.5], radius: 0.45, strength: 0.5, softness: 0.15}
objects:
  - {kind: ball, name: shaded, position: [2.4, -0.5], label: true}
  - {kind: box, name: orange shirt, position: [6.0, 1.5], size: [0.3, 0.4, 0.6], colour: [255, 110, 20]}
