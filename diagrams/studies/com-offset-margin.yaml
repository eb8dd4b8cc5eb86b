# The largest forward trunk CoM offset that Kaynov's ten-step walk survives
# (no fall, every step completed), with and without the stabilizer: the
# robustness margin of benchmarks/humanoid_walk.py, searched up to 24 cm (12
# cm survives with the stabilizer). Two probes per round on
# two workers; a bracket of 2 mm.
job:
  command: walk
  robot: humanoid
  scenario: kaynov-ten-steps
  log: false
parameters:
  grid:
    stabilizer: [true, false]
margin:
  parameter: com_offset[0]
  low: 0.0
  high: 0.24
  tolerance: 0.002
  probes: 2
