# The ZMP loop's LQR weight study on the ten-step walk (noise on, 2 cm trunk
# CoM error): each case changes one field of the default StabilizerParams.
job:
  command: walk
  log: false
parameters:
  cases:
    default: {}
    measurement_noise = 0.003: {stabilizer_params.measurement_noise: 0.003}
    measurement_noise = 0.01: {stabilizer_params.measurement_noise: 0.01}
    measurement_noise = 0.03: {stabilizer_params.measurement_noise: 0.03}
    measurement_noise = 0.3: {stabilizer_params.measurement_noise: 0.3}
    measurement_noise = 1: {stabilizer_params.measurement_noise: 1.0}
    disturbance_noise = 3e-10: {stabilizer_params.disturbance_noise: 3.0e-10}
    disturbance_noise = 3e-8: {stabilizer_params.disturbance_noise: 3.0e-8}
    disturbance_noise = 3e-7: {stabilizer_params.disturbance_noise: 3.0e-7}
    command_weight = 1: {stabilizer_params.command_weight: 1.0}
    command_weight = 100: {stabilizer_params.command_weight: 100.0}
