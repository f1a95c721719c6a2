# yaml-language-server: $schema=../schema/set_plays.schema.json
# Kickoff: a diagonal pass with the front walk kick, 45 deg towards a teammate within 0.5 m of the
# centre line (mirrored to the side the receiver is on); the receiver walks to where it will land.
description: Diagonal pass to a teammate waiting within 0.5 m of the centre line
trigger: own_kickoff
preconditions:
  - who: teammate          # the kicker is not counted
    region: {x: {min: -0.5, max: 0.5}}
participants:
  - role: chaser
    action: {kick: walk_kick_front, heading: 45deg, pass_to: forward}
scoring: {base: 1.0, random_sd: 0.05, blocked_kick_penalty: 0.5, blocked_receiver_penalty: 0.5,
          block_radius: 0.5, repeat_preference: 1.1}
