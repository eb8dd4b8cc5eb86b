"""Benchmark of a study's scaling on Dask: the built-in ``walk-scaling``
study (sixteen four-step walks, one per sensor noise seed) on a local cluster
of one worker, then of two, each into a new folder; prints the wall times
(the whole ``run_study``, the cluster's start included), their ratio, the
machine's load average after each, and whether the two tables agree.

    python benchmarks/study_scaling.py [--out DIR] [--study NAME]
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

from zmpwalk.diagrams.studies.study_file import load_study
from zmpwalk.diagrams.studies.study_run import run_study

# Columns that differ between two runs of the same point: the wall times and
# which worker ran it.
RUN_COLUMNS = ("run_time_s", "worker", "realtime_factor", "wall_time_s")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", help="folder of the two studies (default: temporary)")
    parser.add_argument("--study", default="walk-scaling")
    args = parser.parse_args()
    out = Path(args.out or tempfile.mkdtemp(prefix="zmpwalk-scaling-"))
    study = load_study(args.study)
    times, tables, load = {}, {}, {}
    for workers in (1, 2):
        start = time.perf_counter()
        result = run_study(study, out / f"workers-{workers}", workers=workers)
        times[workers] = time.perf_counter() - start
        # The machine's load over the last 5 minutes: other work slows both.
        load[workers] = os.getloadavg()[1]
        tables[workers] = result.table
        assert result.reused == 0, "each study runs in a new folder"
    same = [c for c in tables[1].columns if c not in RUN_COLUMNS]
    agree = tables[1][same].equals(tables[2][same])
    runs = len(tables[1])
    busy = {w: float(tables[w]["run_time_s"].sum()) for w in times}
    print(f"## Scaling of `{study.name}`: {runs} runs on a local Dask cluster\n")
    print(
        "| workers | wall time (s) | sum of run times (s) | ratio to 1 worker "
        "| load average (5 min) |"
    )
    print("|---|---|---|---|---|")
    for w in times:
        print(
            f"| {w} | {times[w]:.1f} | {busy[w]:.1f} | {times[w] / times[1]:.2f} "
            f"| {load[w]:.1f} |"
        )
    print(f"\ntables agree (every column but {', '.join(RUN_COLUMNS)}): {agree}")
    print(f"results in {out}")


if __name__ == "__main__":
    main()
