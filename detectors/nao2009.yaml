# The 2013 team's ball statistics (the same as detectors/default.yaml) for the shared 2009 camera
# log (../shared/data/nao2009): an 86 mm ball, the Nao V3 camera (fx = fy = 385.54 px at 320x240,
# about 45 x 35 deg), and colour classes fitted to that log by scripts/calibrate_nao2009.py
# (`villa calibrate-colors` on masks from every 8th frame).
ball_diameter: 0.086
camera: {name: top, fov: [45.07deg, 34.58deg], height: 0.49, pitch: 3deg}

colors:
  orange:
    model: gaussian
    mean: [128.88, 88.86, 177.41]
    covariance: [[176.861, -14.444, -3.834], [-14.444, 17.064, -4.702], [-3.834, -4.702, 9.812]]
    max_mahalanobis: 3.0
  green:
    model: gaussian
    mean: [85.32, 117.43, 119.12]
    covariance: [[344.243, -20.107, 11.962], [-20.107, 17.348, 6.297], [11.962, 6.297, 14.179]]
    max_mahalanobis: 3.0
  white:
    model: gaussian
    mean: [180.55, 119.1, 129.32]
    covariance: [[212.781, -5.338, -0.86], [-5.338, 7.422, -1.227], [-0.86, -1.227, 5.534]]
    max_mahalanobis: 3.0

ball:
  color: orange
  threshold: 0.3
  velocity: {min_dt: 0.1, max_dt: 0.5}  # a real log: irregular steps, so >= 0.1 s
  chroma_tolerance: 3.0   # sd, the colour classes' own cut-off, on chroma alone
  prefilter: {min_width: 2, min_height: 2, min_color_fraction: 0.25}
  features:
    - {name: orange_fraction,            mean: 1.0, sd: 0.5,  one_sided: above}
    - {name: below_green_white_fraction, mean: 1.0, sd: 0.4,  one_sided: above}
    - {name: circle_deviation,           mean: 0.0, sd: 0.3,  one_sided: below}
    - {name: world_height,               mean: 0.0, sd: 0.26}
    - {name: distance_discrepancy,       mean: 0.0, sd: 0.4,  one_sided: below}
    - {name: field_distance,             mean: 0.0, sd: 0.1,  sd_per_distance: 0.2, one_sided: below}
    - {name: velocity,                   mean: 0.0, sd: 3.0,  one_sided: below}  # m/s; position noise adds (velocity:)
