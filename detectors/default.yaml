# yaml-language-server: $schema=../schema/detectors.schema.json
# Gaussian fitness detectors, the 2013 team's tuned values (spl-facts section 5), SI units.
# fitness = prod_i exp(-0.5 z_i^2), z_i = (x_i - mean_i) / sd_i; one_sided features are not
# penalised beyond the mean on that side (paper III-A). sd_per_distance: sd = max(sd, k x distance).
# Velocity is in m/s: the 2013 values, 0.1 m and 0.1 x distance per frame at 30 fps, times 30.
#
# Colour classes are Gaussians in YUV code values (BT.601, 0..255), fitted to villa's rendered hall
# by scripts/calibrate_render.py (`villa calibrate-colors` on the renderer's exact masks). For a
# real hall fit your own with `villa calibrate-colors` (detectors/nao2009.yaml is such a fit).
camera:
  name: top
  fov: [60.97deg, 47.64deg]
  height: 0.523
  pitch: 1.2deg

colors:
  orange:
    model: gaussian
    mean: [104.83, 69.4, 188.55]
    covariance: [[244.082, -136.82, 134.154], [-136.82, 78.899, -75.736], [134.154, -75.736, 81.752]]
    max_mahalanobis: 3.0
  green:
    model: gaussian
    mean: [100.42, 94.12, 85.23]
    covariance: [[47.484, -15.991, -18.717], [-15.991, 9.437, 6.105], [-18.717, 6.105, 12.349]]
    max_mahalanobis: 3.0
  white:
    model: gaussian
    mean: [173.84, 128.0, 127.99]
    covariance: [[1331.408, -1.43, -0.877], [-1.43, 4.291, 0.153], [-0.877, 0.153, 4.572]]
    max_mahalanobis: 3.0
  blue:
    model: gaussian
    mean: [39.5, 182.36, 100.46]
    covariance: [[9.259, 4.732, -5.394], [4.732, 12.98, -3.755], [-5.394, -3.755, 5.869]]
    max_mahalanobis: 3.0
  red:
    model: gaussian
    mean: [56.61, 111.54, 196.4]
    covariance: [[16.716, -5.14, 12.914], [-5.14, 5.578, -3.904], [12.914, -3.904, 21.878]]
    max_mahalanobis: 3.0

auto_gain: {reference: green}  # follow the hall's brightness frame by frame

ball:
  color: orange
  threshold: 0.3
  chroma_tolerance: 3.0   # sd, the colour classes' own cut-off, on chroma alone
  velocity: {min_dt: 0.03}  # a 30 fps camera: consecutive frames (timed exactly)
  prefilter: {min_width: 2, min_height: 2, min_color_fraction: 0.25}
  # the 2012 sequential detector (paper ref. [2]): binary checks in order, no velocity; the
  # cut-offs are assumed (plausible hand-set values of that time), each says why
  checks:
    - {feature: orange_fraction, min: 0.5, source: "assumed: half the inscribed square orange"}
    - {feature: below_green_white_fraction, min: 0.3, source: "assumed: some field below"}
    - {feature: distance_discrepancy, max: 0.25, source: "assumed: width vs kinematic distance within a factor 1.67"}
    - {feature: world_height, min: -0.1, max: 0.05, source: "assumed: on the ground, a ball radius above at most"}
  features:
    - {name: orange_fraction,            mean: 1.0, sd: 0.5,  one_sided: above}
    - {name: below_green_white_fraction, mean: 1.0, sd: 0.4,  one_sided: above}
    - {name: circle_deviation,           mean: 0.0, sd: 0.3,  one_sided: below}
    - {name: above_field_boundary,       mean: 0.0, sd: 0.3,  one_sided: below}   # share of the ball's height (assumed sd)
    - {name: world_height,               mean: 0.0, sd: 0.26}                     # m
    - {name: distance_discrepancy,       mean: 0.0, sd: 0.4,  one_sided: below}
    - {name: width_distance_excess,      mean: 0.0, sd: 0.4,  one_sided: below}   # no pose: beyond the distance its row allows (assumed sd: the discrepancy's)
    - {name: field_distance,             mean: 0.0, sd: 0.1,  sd_per_distance: 0.2, one_sided: below}
    - {name: velocity,                   mean: 0.0, sd: 3.0,  one_sided: below}  # m/s; position noise adds (velocity:)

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
