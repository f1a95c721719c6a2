# yaml-language-server: $schema=../../../schema/formations.schema.json
description: Baseline - a keeper, a defender and two supporters at fixed offsets, walk kicks only
kick_strategy: simple
roles:
  defender:  {offset: [-2.0, 0.0], x_clamp: {min: -3.5, max: -1.0}, y_rule: fixed, goal_shadow: true}
  striker:   {offset: [1.5, 0.8],  x_clamp: {min: -1.0, max: 3.5}}
  midfield:  {offset: [-0.8, -0.8], x_clamp: {min: -2.5, max: 2.0}, y_rule: follow_ball}
areas:
  - {name: anywhere, roles: [defender, striker, midfield]}
kickoff_roles: [defender, striker, midfield]
