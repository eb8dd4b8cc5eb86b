# Sixteen four-step walks, one per sensor noise seed: the scaling benchmark
# of benchmarks/study_scaling.py (one worker against two).
job:
  command: walk
  log: false
parameters:
  grid:
    seed: !Range {start: 0, stop: 15, step: 1}
    scenario.steps: [4]
