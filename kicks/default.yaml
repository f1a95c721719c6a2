# yaml-language-server: $schema=../schema/kicks.schema.json
# Kick profiles and strategies, the 2013 team's table (spl-facts section 6), in SI units.
# distance_sd is relative (x (1 +- 0.225) gives the landing-point test's near and far points).
# heading_sd is not in the reference table; 10 deg is a starting value to tune on the carpet.
profiles:
  short_straight:   {distance: 1.5,  time: 2.0,  slow: true}
  medium_straight:  {distance: 2.4,  time: 2.0,  slow: true}
  long_straight:    {distance: 3.95, time: 2.0,  slow: true}
  super:            {distance: 8.0,  time: 5.6,  slow: true}
  walk_kick_front:  {distance: 1.5,  time: 250ms}
  walk_kick_angled_left:  {distance: 1.0, heading: 45deg,  time: 250ms}
  walk_kick_angled_right: {distance: 1.0, heading: -45deg, time: 250ms}
  walk_kick_side_left:    {distance: 0.5, heading: 90deg,  time: 250ms}
  walk_kick_side_right:   {distance: 0.5, heading: -90deg, time: 250ms}
  dribble:          {distance: 0.25, time: 500ms}

strategies:
  default:
    kicks: [super, long_straight, medium_straight, walk_kick_front, walk_kick_angled_left,
            walk_kick_angled_right, short_straight, walk_kick_side_left, walk_kick_side_right]
    default_kick: dribble
    margins: {sideline: 0.7, own_goal: 1.5, goal_post: 0.22}
    slow_kick_clearance: 0.25
    clearance_overrides: {super: 0.5}
    ignore_behind: 60deg
    landing_block_radius: 0.65
    # where an opponent's body meets the ball: footprint radius 0.12 + ball radius 0.0325 m (0.3,
    # assumed before, let the keeper alone block 81% of the shots whose landing points all score)
    path_block_width: 0.15
    # only slow kicks are blocked: the paper's reason for the rule is opponents walking into the
    # path while a slow kick executes; a walk kick (0.25 s) at an opponent keeps the duel going,
    # where turning to a free direction loses it (README, "Only slow kicks blocked"; the 2013
    # code blocks every kick: `block: all`, the published_2013 profile)
    block: slow
    # villa's reading of "preferred passing to teammates" (paper V-A): an unblocked shot first,
    # then a pass to an open teammate ahead, then the first valid kick
    order: [shot, pass, kick]
    # directions nearest the goal first: the published rule (kicks first) kicks the ball 4 m
    # backwards from in front of the goal when the keeper blocks the straight kick
    search: direction
    passing:
      kicks: [long_straight, medium_straight, walk_kick_front, walk_kick_angled_left,
              walk_kick_angled_right, short_straight]
      min_gain: 0.5         # the receiver stands at least this far upfield of the ball (assumed)
      lead: 0.75            # also aim this far ahead of it (assumed)
      receive_radius: 0.6   # the landing within this of the aim point (assumed)
      open_margin: 0.5      # the receiver this much nearer the landing than any opponent (assumed)
  desperation:
    # behind with under 30 s left: only the longest kick, slow kicks always allowed
    kicks: [super]
    default_kick: super
    slow_kicks_always: true
