# yaml-language-server: $schema=../schema/detectors.schema.json
# The 2013 team's ball statistics (the same as detectors/default.yaml) for the shared 2009 camera
# log (../shared/data/nao2009): an 86 mm ball, the Nao V3 camera (fx = fy = 385.54 px at 320x240,
# about 45 x 35 deg), and colour classes fitted to that log by scripts/calibrate_nao2009.py
# (`villa calibrate-colors` on masks from every 8th frame: each labelled region weighs the same,
# outliers trimmed).
ball_diameter: 0.086
camera: {name: top, fov: [45.07deg, 34.58deg], height: 0.49, pitch: 3deg}

colors:
  orange:
    model: gaussian
    mean: [125.4, 90.98, 175.82]
    covariance: [[184.283, -21.376, 0.882], [-21.376, 21.101, -8.315], [0.882, -8.315, 12.306]]
    max_mahalanobis: 3.0
  green:
    model: gaussian
    mean: [92.62, 120.63, 122.5]
    covariance: [[865.469, 0.444, 27.673], [0.444, 20.547, 12.099], [27.673, 12.099, 23.851]]
    max_mahalanobis: 3.0
  white:
    model: gaussian
    mean: [172.82, 118.94, 128.53]
    covariance: [[196.316, -7.828, -5.076], [-7.828, 11.148, -1.978], [-5.076, -1.978, 10.872]]
    max_mahalanobis: 3.0

ball:
  color: orange
  threshold: 0.3
  velocity: {min_dt: 0.1, max_dt: 0.5}  # a real log: irregular steps, so >= 0.1 s
  chroma_tolerance: 3.0   # sd, the colour classes' own cut-off, on chroma alone
  # the 2009 camera darkens towards its corners (as for auto_gain, left off): dim carpet there
  # is no shadow; with the search on, 100 regions of 200 upscaled frames passed as "in shadow"
  shadow_search: false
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
    - {name: world_height,               mean: 0.0, sd: 0.26}
    - {name: distance_discrepancy,       mean: 0.0, sd: 0.4,  one_sided: below}
    - {name: width_distance_excess,      mean: 0.0, sd: 0.4,  one_sided: below}   # no pose: beyond the distance its row allows (assumed sd: the discrepancy's)
    - {name: field_distance,             mean: 0.0, sd: 0.1,  sd_per_distance: 0.2, one_sided: below}
    - {name: velocity,                   mean: 0.0, sd: 3.0,  one_sided: below}  # m/s; position noise adds (velocity:)
