# Push recovery: the largest forward push on the trunk (0.1 s, so the
# impulse is fx x 0.1 s) that a four-step walk survives, against where in
# the gait it lands: eight push times over the third step's cycle (0.7 s of
# single support, then 0.1 s of double support; the walk starts stepping
# after 1 s of standing plus the 4 s start-up), with and without the
# stabilizer. metrics.json gives each push's push_gait_phase.
job:
  command: walk
  options:
    pushes:
      - {time: 6.6, fx: 0.0, fy: 0.0, duration: 0.1}
  log: false
parameters:
  grid:
    scenario.steps: [4]
    stabilizer: [true, false]
    pushes[0].time: !Range {start: 6.6, stop: 7.3, num: 8}
margin:
  parameter: pushes[0].fx
  low: 0.0
  high: 400.0
  tolerance: 10.0
plots:
  margin: pushes[0].time
