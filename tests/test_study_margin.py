"""The margin search (zmpwalk.diagrams.studies.margin) against a known
survival threshold."""

import math

import pytest

from zmpwalk.diagrams.studies.margin import Bisection, Margin

THRESHOLD = 0.0371  # the fake job survives up to here


def _search(low, high, tolerance, probes=1):
    """Drives a Bisection with the fake verdicts; returns it and the rounds
    (the values it asked for at once)."""
    search, rounds = Bisection(low, high, tolerance, probes), []
    while not search.done:
        values = search.next_values()
        assert values, "a search that is not done has values to run"
        rounds.append(values)
        for v in values:
            search.record(v, v <= THRESHOLD)
    return search, rounds


@pytest.mark.parametrize("probes, iterations", [(1, 5), (2, 3), (3, 2)])
def test_search_ends_on_the_grid_point_below_the_threshold(probes, iterations):
    """With the tolerance (high - low) / (probes + 1)^iterations the rounds
    split [0, 0.12] into that many equal cells; the margin is the grid point
    at or below the threshold (1e-15), the bracket one cell wide, and each
    round runs ``probes`` values after the two ends."""
    cell = 0.12 / (probes + 1) ** iterations
    search, rounds = _search(0.0, 0.12, cell, probes)
    m = search.result
    assert m.bounded
    assert m.value == pytest.approx(math.floor(THRESHOLD / cell) * cell, abs=1e-15)
    assert m.high - m.low == pytest.approx(cell, abs=1e-15)
    assert [len(r) for r in rounds] == [2] + [probes] * iterations
    assert search.runs == search.max_runs == 2 + probes * iterations


def test_bracket_ends():
    """A failing low end gives no margin, a surviving high end an open one,
    each after the two end runs; printed as a table shows them."""
    none, _ = _search(0.05, 0.1, 0.001)
    assert none.result == Margin(None, low=None, high=0.05)
    assert none.runs == 2 < none.max_runs
    open_end, _ = _search(0.0, 0.03, 0.001)
    assert open_end.result == Margin(0.03, bounded=False, low=0.03)
    assert str(open_end.result) == ">= 0.03"
    assert str(Margin(None)) == "None"
    assert str(Margin(0.0370370370)) == "0.03704"


def test_no_values_while_a_round_is_out():
    """The next round waits for every verdict of the current one."""
    search = Bisection(0.0, 1.0, 0.1, probes=2)
    low, high = search.next_values()
    assert search.next_values() == []
    search.record(low, True)
    assert search.next_values() == []
    search.record(high, False)
    assert search.next_values() == pytest.approx([1 / 3, 2 / 3], abs=1e-15)
