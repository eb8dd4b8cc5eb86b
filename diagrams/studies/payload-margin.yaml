# The largest trunk payload (a point mass at the trunk CoM) that the
# ten-step walk survives without the default 2 cm CoM offset, with and
# without the stabilizer (benchmarks/humanoid_walk.py). A bracket of 0.5 kg.
job:
  command: walk
  options:
    com_offset: [0.0, 0.0]
  log: false
parameters:
  grid:
    stabilizer: [true, false]
margin:
  parameter: payload
  low: 0.0
  high: 40.0
  tolerance: 0.5
  probes: 2
