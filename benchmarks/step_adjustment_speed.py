"""Speed of the humanoid walk with online step adjustment against without,
side by side: kaynov-ten-steps (the default walk, replay off) with the
adjuster off and on, and on with a 150 N push toward -y at 8.5 s (the
adjuster engaged, the whole-body IK re-solved while it is), advanced in
lockstep (``bench_walks._lockstep``) so the host's drifting speed is the
same for all. Prints a markdown table for docs/performance.md.

    python benchmarks/step_adjustment_speed.py [REPEATS]   (default 2)
"""

import dataclasses
import sys

from zmpwalk.benchmarks.bench_walks import SCENARIO, _lockstep, _total
from zmpwalk.diagrams.humanoid_loop import humanoid_simulator
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions, MakeHumanoidWalkDiagram
from zmpwalk.systems.disturbance.push import Push
from zmpwalk.systems.planning.scenario import load_scenario

VARIANTS = {
    "off": {},
    "on": {"step_adjustment": True},
    "on, pushed 150 N toward -y at 8.5 s": {
        "step_adjustment": True,
        "pushes": [Push(time=8.5, fy=-150.0, duration=0.1)],
    },
}


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    base = HumanoidWalkOptions(record=False)
    scenario = load_scenario(SCENARIO)
    diagrams = {
        name: MakeHumanoidWalkDiagram(scenario, dataclasses.replace(base, **fields))
        for name, fields in VARIANTS.items()
    }
    rounds = []
    for _ in range(repeats):
        simulators = {name: humanoid_simulator(h) for name, h in diagrams.items()}
        end = max(h.duration for h in diagrams.values())
        rounds.append(_lockstep(simulators, end))
    total = {name: _total([r[name] for r in rounds]) for name in diagrams}
    off = total["off"]["simulated_s"] / total["off"]["wall_s"]
    print(
        f"| step adjustment ({repeats} runs each, in lockstep) | simulated | "
        "realtime (wall) | realtime (CPU) | speed against off |"
    )
    print("|---|---:|---:|---:|---:|")
    for name, t in total.items():
        wall = t["simulated_s"] / t["wall_s"]
        print(
            f"| {name} | {t['simulated_s'] / repeats:.2f} s | {wall:.2f}x "
            f"| {t['simulated_s'] / t['cpu_s']:.2f}x | {wall / off:.2f} |"
        )


if __name__ == "__main__":
    main()
