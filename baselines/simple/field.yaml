# yaml-language-server: $schema=../../schema/field.schema.json
# SPL field, RoboCup 2013 (spl-facts section 4). Metres. Lines measured between line centres.
# These names (and half_length, half_width, goal_half_width, penalty_cross_x, penalty_area_x,
# center_circle_radius, ball_radius) may be used in length expressions anywhere in the config.
length: 9.0
width: 6.0
line_width: 0.05
border_strip: 0.7
penalty_area_depth: 0.6
penalty_area_width: 2.2
penalty_cross_distance: 1.8     # 1.3 from 2014
penalty_cross_size: 0.1
center_circle_diameter: 1.5
goal_width: 1.6                 # between post centres
goal_post_diameter: 0.1
goal_height: 0.8
goal_depth: 0.5
ball_diameter: 0.065            # orange street-hockey ball
ball_mass: 0.055                # kg
