# A Monte Carlo of the ten-step walk: 100 runs, each with its own sensor
# noise seed (0 to 99) and its own trunk CoM error, forward 2 cm +- 1 cm and
# lateral 0 +- 5 mm (Gaussian). The table gives the fall rate and the
# distributions of the walking RMS ZMP error and the support margin.
job:
  command: walk
  log: false
parameters:
  random:
    count: 100
    seed: 11
    distributions:
      com_offset[0]: !Gaussian {mean: 0.02, stddev: 0.01}
      com_offset[1]: !Gaussian {mean: 0.0, stddev: 0.005}
plots:
  distributions:
    - rms_zmp_error_walking_m
    - max_zmp_error_walking_m
    - min_support_margin_m
    - max_trunk_pitch_deg
