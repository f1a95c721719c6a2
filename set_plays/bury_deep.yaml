# yaml-language-server: $schema=../schema/set_plays.schema.json
# Kickoff: a long kick 30 deg off the goal direction, deep into the opponent half.
description: Long kick 30 deg off the goal direction ("bury deep")
trigger: own_kickoff
participants:
  - role: chaser
    action: {kick: long_straight, heading: 30deg}
scoring: {base: 0.9, random_sd: 0.05, blocked_kick_penalty: 0.5, block_radius: 0.5,
          repeat_preference: 1.1}
