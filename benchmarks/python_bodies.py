"""What the humanoid walk's Python callbacks cost, and what its structure
costs without them: the default walk (kaynov-ten-steps, the replay off)
against its plant alone, in lockstep (``bench_walks._lockstep``, the
totals of two rounds), with the bodies of its five Python systems'
callbacks

- as they are (``walk``);
- each reduced to evaluating its input ports (``inputs only``): what the
  sensors must read from the plant and from the C++ systems upstream of
  them, without their arithmetic;
- each returning at once (``nothing``): the structure alone.

With the bodies reduced, the stabilizer corrects nothing and the robot
walks its pattern open-loop. The walk's plant alone replays the references
of a first run of the real walk. Prints a markdown table.

    python benchmarks/python_bodies.py
"""

import contextlib
import dataclasses

from zmpwalk.benchmarks import bench_walks
from zmpwalk.diagrams.humanoid_loop import humanoid_simulator
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions, MakeHumanoidWalkDiagram
from zmpwalk.systems.control.stabilizer_joints import StabilizerJointCorrections
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.sensors.attitude_estimator import AttitudeEstimator
from zmpwalk.systems.sensors.fall_detector import FallDetector
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensor
from zmpwalk.systems.sensors.ft_zmp import ZmpFromFootWrenches

# Each Python system of the walk and the method its event or output calls.
CALLBACKS = (
    (FootWrenchSensor, "_calc"),
    (ZmpFromFootWrenches, "_sample"),
    (AttitudeEstimator, "_update"),
    (StabilizerJointCorrections, "_Update"),
    (FallDetector, "_check"),
)
ROUNDS = 2


def _inputs_only(system, context, *_):
    for i in range(system.num_input_ports()):
        port = system.get_input_port(i)
        if port.HasValue(context):
            port.Eval(context)


def _nothing(*_):
    pass


@contextlib.contextmanager
def _bodies(body):
    """Within the block, the systems built call ``body`` (None: their own)."""
    saved = [getattr(cls, name) for cls, name in CALLBACKS]
    try:
        if body is not None:
            for cls, name in CALLBACKS:
                setattr(cls, name, body)
        yield
    finally:
        for (cls, name), method in zip(CALLBACKS, saved):
            setattr(cls, name, method)


def main():
    scenario = load_scenario(bench_walks.SCENARIO)
    options = dataclasses.replace(HumanoidWalkOptions(), record=False, quiet=True)
    variants = {"walk": None, "inputs only": _inputs_only, "nothing": _nothing}
    walks = {}
    for name, body in variants.items():
        with _bodies(body):
            walks[name] = MakeHumanoidWalkDiagram(scenario, options)
    h = walks["walk"]
    trajectory = bench_walks.humanoid_references(h)
    rounds = []
    for _ in range(ROUNDS):
        simulators = {"plant alone": bench_walks._humanoid_replay(h, trajectory)[0]}
        simulators.update({n: humanoid_simulator(w) for n, w in walks.items()})
        rounds.append(bench_walks._lockstep(simulators, h.duration))
    total = {n: bench_walks._total([r[n] for r in rounds]) for n in rounds[0]}
    plant = total["plant alone"]["cpu_s"] / total["plant alone"]["simulated_s"]
    print("| Python callbacks' bodies | CPU ms per simulated s | plant alone / this |")
    print("|---|---:|---:|")
    for name, timing in total.items():
        per_second = timing["cpu_s"] / timing["simulated_s"]
        print(f"| {name} | {1e3 * per_second:.1f} | {plant / per_second:.3f} |")


if __name__ == "__main__":
    main()
