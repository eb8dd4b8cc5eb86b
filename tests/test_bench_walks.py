"""Tests of the walk benchmarks (zmpwalk.benchmarks.bench_walks)."""

import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus, LeafSystem

from zmpwalk.benchmarks.bench_walks import _lockstep, planar_walk_against_plant
from zmpwalk.diagrams.planar_walk import PlanarWalkOptions, simulate_planar_walk
from zmpwalk.systems.planning.scenario import load_scenario

SCENARIO = "shibuya-table4-stop"


@pytest.mark.slow
def test_planar_plant_alone_walks_the_walk():
    """On Drake's implicit PD, planar10's walk plays its joint pattern back
    open-loop, so the plant alone replaying that pattern from the same
    posture walks the walk's distance (1e-6 m) over the walk's simulated
    time."""
    options = PlanarWalkOptions(servo="pd", record=False)
    bench = planar_walk_against_plant(options, scenario_name=SCENARIO, repeats=1)
    walk = simulate_planar_walk(load_scenario(SCENARIO), options)
    assert bench["simulated_s"] == walk.metrics["simulated_s"]
    assert bench["replay_distance_m"] == pytest.approx(
        walk.metrics["distance_traveled_m"], abs=1e-6
    )


class _EndsAt(LeafSystem):
    """Ends the simulation at ``end`` s (a periodic check every 10 ms)."""

    def __init__(self, end):
        super().__init__()
        self.DeclarePeriodicPublishEvent(0.01, 0.0, self._check)
        self._end = end

    def _check(self, context):
        if context.get_time() >= self._end - 1e-9:
            return EventStatus.ReachedTermination(self, "ended")
        return EventStatus.DidNothing()


def test_lockstep_runs_each_simulator_to_the_end_or_its_termination():
    """Every simulator reaches the end time, but one that ends early stops
    at its termination and is advanced no more; each gets its own time."""
    simulators = {}
    for name, end in (("runs", 10.0), ("ends", 0.3)):
        simulator = Simulator(_EndsAt(end))
        simulator.Initialize()
        simulators[name] = simulator
    timings = _lockstep(simulators, 1.1)
    assert timings["runs"]["simulated_s"] == pytest.approx(1.1)
    assert timings["ends"]["simulated_s"] == pytest.approx(0.3)
    for timing in timings.values():
        assert timing["wall_s"] > 0.0 and timing["cpu_s"] > 0.0
