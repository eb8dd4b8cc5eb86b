"""The push map's figure and its theory curve."""

import math

import numpy as np
import pandas as pd
import pytest

from zmpwalk.diagrams.studies.push_map_plot import push_map_figure, rectangle_limit


def test_rectangle_limit_is_the_nearer_edge():
    """Along the axes the limit is the axis' own; at 45 deg with equal
    limits it is sqrt(2) times one (the corner is farther); backward uses
    the backward limit."""
    forward, backward, lateral = 28.6, 20.0, 39.3
    assert rectangle_limit(0.0, forward, backward, lateral) == pytest.approx(forward)
    assert rectangle_limit(math.pi, forward, backward, lateral) == pytest.approx(
        backward
    )
    assert rectangle_limit(math.pi / 2, forward, backward, lateral) == pytest.approx(
        lateral
    )
    assert rectangle_limit(math.pi / 4, 10.0, 10.0, 10.0) == pytest.approx(
        10.0 * math.sqrt(2)
    )


def test_push_map_figure_has_a_panel_per_case():
    """One polar panel per case, a curve per push time, the impulse the
    margin force times the duration."""
    rows = [
        {
            "case": case,
            "pushes[0].direction_deg": d,
            "pushes[0].time": t,
            "margin": 150.0,
        }
        for case in ("stabilizer", "stepping")
        for d in (0, 90, 180, 270)
        for t in (6.6, 7.0)
    ]
    fig = push_map_figure(pd.DataFrame(rows), 0.1, None, "test")
    polar = [ax for ax in fig.axes if ax.name == "polar"]
    assert len(polar) == 2
    assert len(polar[0].lines) == 2
    np.testing.assert_allclose(polar[0].lines[0].get_ydata(), 15.0)
