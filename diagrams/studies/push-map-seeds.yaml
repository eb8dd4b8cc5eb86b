# The push map's check over noise seeds: four directions (forward, left,
# backward, right) at two push times (early and late in the left foot's
# single support), each controller, sensor noise seeds 0, 1 and 2; the same
# walk and push as push-map, a coarser search (5 N s).
job:
  command: walk
  final_tolerance: 0.15
  options:
    pushes:
      - {time: 6.6, force: 0.0, direction_deg: 0.0, duration: 0.1}
  log: false
parameters:
  grid:
    scenario.steps: [4]
    seed: [0, 1, 2]
    pushes[0].direction_deg: [0, 90, 180, 270]
    pushes[0].time: [6.7333333, 7.1333333]
  cases:
    no-stabilizer: {stabilizer: false}
    stabilizer: {stabilizer: true, step_adjustment: false}
    stepping: {stabilizer: true, step_adjustment: true}
margin:
  parameter: pushes[0].force
  low: 0.0
  high: 400.0
  tolerance: 50.0
plots:
  margin: pushes[0].direction_deg
