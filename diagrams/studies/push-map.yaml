# Push map: the largest push on the trunk (0.1 s, so the impulse is the
# force x 0.1 s) that a four-step walk survives and walks on from (it ends
# with its CoM within 15 cm of the plan's), by direction (eight, 45 deg
# apart, from +x toward +y) and by where in the gait it lands (six push
# times over the third step's cycle: 0.7 s of single support on the left
# foot, then 0.1 s of double support; the walk steps after 1 s of standing
# plus the 4 s start-up), for three controllers: no stabilizer, the
# stabilizer, and the stabilizer with online step adjustment. About 860
# walks: the push map of docs/results.md, not a first example.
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
    pushes[0].direction_deg: !Range {start: 0, stop: 315, step: 45}
    pushes[0].time: !Range {start: 6.6, stop: 7.2666667, num: 6}
  cases:
    no-stabilizer: {stabilizer: false}
    stabilizer: {stabilizer: true, step_adjustment: false}
    stepping: {stabilizer: true, step_adjustment: true}
margin:
  parameter: pushes[0].force
  low: 0.0
  high: 400.0
  tolerance: 25.0
plots:
  margin: pushes[0].direction_deg
