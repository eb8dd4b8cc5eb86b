# The standing limit: the largest forward push on the trunk (0.1 s, so the
# impulse is fx x 0.1 s) that the humanoid survives standing still
# (balance --excite none), with the full stabilizer and without it, to set
# against the capture limit `zmpwalk robot humanoid` prints
# (models/capture_limits.py). The push lands at 6 s, 1 s after the
# attitude loop has levelled the trunk. The hips are limited as the walk's
# (0.01 rad): the static tests' 0.15 rad, for Kaynov's attitude test, lets
# the hip loop turn the trunk against the recovery (20.0 N s against 20.6).
job:
  command: balance
  options:
    excite: none
    stabilizer_params: {hip_limit: 0.01}
    pushes:
      - {time: 6.0, fx: 0.0, fy: 0.0, duration: 0.1}
  log: true
parameters:
  grid:
    stabilizer: [true, false]
margin:
  parameter: pushes[0].fx
  low: 0.0
  high: 400.0
  tolerance: 5.0
  probes: 1
