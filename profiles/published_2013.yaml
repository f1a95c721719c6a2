# yaml-language-server: $schema=../schema/profile.schema.json
# The strategy exactly as the 2013 team's public code has it (spl-facts section 6): the shipped
# tree's assumed additions switched off. `villa decide world.yaml --profile published_2013`
# decides by the published rules; `villa simulate formation default --profile published_2013`
# plays them.
description: the 2013 team's published strategy rules, without villa's assumed additions
overrides:
  formations/default.yaml:
    area_hysteresis: 0      # the ball's x picks the area, nothing kept
    side_hysteresis: 0      # the ball's y picks the side, nothing kept
    role_hysteresis: 0      # roles by target x matched to robots by x, every decision afresh
    chaser:
      hysteresis: 0.15           # m another robot's bid must beat the chaser's by
      incumbent_downfield: true  # the downfield cost for every robot, the chaser too
      incumbent_obstacle: true   # the obstacle penalty for every robot, the chaser too
      keep_at_ball: 0            # a chaser at the ball keeps it only by the 0.15 m hysteresis
      min_tenure: 0s
  kicks/default.yaml:
    strategies:
      default:
        order: [kick]       # the first valid unblocked kick in the listed order (no passing)
        search: kick        # kicks first, each from the goal direction outwards
        block: all          # an opponent on the path or near the landing blocks every kick
