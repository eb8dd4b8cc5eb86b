"""Tests of the walk benchmarks (zmpwalk.diagrams.bench_walks)."""

import pytest

from zmpwalk.diagrams.bench_walks import planar_walk_against_plant
from zmpwalk.diagrams.planar_walk import PlanarWalkOptions, simulate_planar_walk
from zmpwalk.systems.planning.scenario import load_scenario

SCENARIO = "shibuya-table4-stop"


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
