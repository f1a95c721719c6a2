# Gaussian fitness detectors, the 2013 team's tuned values (spl-facts section 5), SI units.
# fitness = prod_i exp(-0.5 z_i^2), z_i = (x_i - mean_i) / sd_i; one_sided features are not
# penalised beyond the mean on that side (paper III-A). sd_per_distance: sd = max(sd, k x distance).
# Velocity is in m/s: the 2013 values, 0.1 m and 0.1 x distance per frame at 30 fps, times 30.
#
# Colour classes are Gaussians (or boxes) in YUV code values (BT.601, 0..255). The values here are
# starting points for a hall; fit your own with `villa calibrate-colors`.
camera:
  name: top
  fov: [60.97deg, 47.64deg]
  height: 0.523
  pitch: 1.2deg

colors:
  orange:
    model: gaussian
    mean: [147, 45, 205]
    covariance: [[900, 0, 0], [0, 250, 0], [0, 0, 250]]
    max_mahalanobis: 3.0
  green:
    model: gaussian
    mean: [100, 95, 86]
    covariance: [[600, 0, 0], [0, 80, 0], [0, 0, 80]]
    max_mahalanobis: 3.0
  white: {model: box, y: [180, 255], u: [108, 148], v: [108, 148]}
  blue:
    model: gaussian
    mean: [58, 208, 87]
    covariance: [[500, 0, 0], [0, 200, 0], [0, 0, 200]]
    max_mahalanobis: 3.0
  red:
    model: gaussian
    mean: [82, 104, 212]
    covariance: [[500, 0, 0], [0, 200, 0], [0, 0, 200]]
    max_mahalanobis: 3.0

ball:
  color: orange
  threshold: 0.3
  prefilter: {min_width: 2, min_height: 2, min_color_fraction: 0.25}
  features:
    - {name: orange_fraction,            mean: 1.0, sd: 0.5,  one_sided: above}
    - {name: below_green_white_fraction, mean: 1.0, sd: 0.4,  one_sided: above}
    - {name: circle_deviation,           mean: 0.0, sd: 0.3,  one_sided: below}
    - {name: world_height,               mean: 0.0, sd: 0.26}                     # m
    - {name: distance_discrepancy,       mean: 0.0, sd: 0.4,  one_sided: below}
    - {name: field_distance,             mean: 0.0, sd: 0.1,  sd_per_distance: 0.2, one_sided: below}
    - {name: velocity,                   mean: 0.0, sd: 3.0,  sd_per_distance: 3.0, one_sided: below}  # m/s

robot:
  color: blue
  threshold: 0.3
  features:   # the paper's eight; the 2013 code's two extra are listed but disabled
    - {name: width_over_height,              mean: 1.0,  sd: 0.5,  one_sided: above}
    - {name: height_over_width,              mean: 1.0,  sd: 0.75, one_sided: above}
    - {name: kinematic_over_width_distance,  mean: 1.0,  sd: 0.7}
    - {name: kinematic_over_height_distance, mean: 1.0,  sd: 0.7}
    - {name: jersey_fraction,                mean: 1.0,  sd: 0.6,  one_sided: above}
    - {name: below_green_white_fraction,     mean: 0.4,  sd: 0.3}
    - {name: robot_color_fraction,           mean: 1.0,  sd: 0.6,  one_sided: above}
    - {name: chest_height,                   mean: 0.38, sd: 0.1}                 # m
    - {name: torso_feet_discrepancy,         mean: 0.0,  sd: 0.3,  enabled: false}
    - {name: white_fraction,                 mean: 0.3,  sd: 0.3,  enabled: false}

penalty_cross:
  color: white
  threshold: 0.4   # the 2013 code's cut-off (the paper says 0.3)
  features:
    - {name: octant_green_fraction, mean: 1.0, sd: 0.2, one_sided: above}  # each of 8 windows
    - {name: cross_distance,        mean: 0.0, sd: 1.0, one_sided: below}  # m
    - {name: world_width,           mean: 0.1, sd: 0.1}                    # m
    - {name: world_height,          mean: 0.1, sd: 0.1}                    # m
