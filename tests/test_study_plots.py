"""A study's figures (zmpwalk.diagrams.studies.study_plots) drawn from small tables
whose cells are counted by hand."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from zmpwalk.diagrams.studies.study_plots import (  # noqa: E402
    margin_curves,
    metric_distributions,
    survival_map,
)


def test_survival_map_is_the_fraction_surviving_per_cell():
    """Cells of two seeds each: (x=1, y=a) 2 of 2 survive, (2, a) 1 of 2,
    (1, b) 0 of 2, and (2, b) has no run (left blank); x and y sorted."""
    table = pd.DataFrame(
        {
            "x": [2, 2, 1, 1, 1, 1],
            "y": ["a", "a", "a", "a", "b", "b"],
            "survived": [True, False, True, True, False, False],
        }
    )
    figure = survival_map(table, "x", "y")
    image = figure.axes[0].images[0].get_array()
    np.testing.assert_array_equal(np.ma.filled(image, -1.0), [[1.0, 0.5], [0.0, -1.0]])
    texts = sorted(t.get_text() for t in figure.axes[0].texts)
    assert texts == ["0%", "100%", "50%"]
    plt.close(figure)


def test_margin_curves_one_per_other_value():
    """A curve per value of the other column that varies, its points the
    margins times the scale; an open end is marked at the search's high end,
    a missing margin drawn at 0 with a cross."""
    margins = pd.DataFrame(
        {
            "t": [1.0, 2.0, 1.0, 2.0],
            "stabilizer": [True, True, False, False],
            "steps": [4, 4, 4, 4],  # the same for all: no curve of its own
            "parameter": ["f"] * 4,
            "margin": [100.0, 400.0, 20.0, None],
            "bounded": [True, False, True, True],
            "low": [100.0, 400.0, 20.0, None],
            "high": [110.0, None, 30.0, 0.0],
            "runs": [8, 2, 8, 2],
        }
    )
    figure = margin_curves(margins, "t", scale=0.1)
    ax = figure.axes[0]
    curves = [line for line in ax.lines if line.get_linestyle() == "-"]
    assert [c.get_label() for c in curves] == [
        "stabilizer = True",
        "stabilizer = False",
    ]
    np.testing.assert_allclose(curves[0].get_ydata(), [10.0, 40.0], atol=1e-12)
    np.testing.assert_allclose(curves[1].get_ydata(), [2.0, 0.0], atol=1e-12)
    opened = [m for m in ax.lines if m.get_marker() == "^" and len(m.get_xdata())]
    assert [list(m.get_xdata()) for m in opened] == [[2.0]]
    crosses = [m for m in ax.lines if m.get_marker() == "x" and len(m.get_xdata())]
    assert [list(m.get_ydata()) for m in crosses] == [[0.0]]
    plt.close(figure)


def test_distributions_title_the_fall_rate():
    """Five runs, one fell, one failed: a fall rate of 1/5 = 20% and one
    error in the title; the histogram holds the three ok runs."""
    table = pd.DataFrame(
        {
            "status": ["ok", "ok", "fell", "ok", "error: RuntimeError: x"],
            "e": [0.01, 0.02, 0.5, 0.03, None],
        }
    )
    figure = metric_distributions(table, ["e", "absent"], "mc")
    assert figure._suptitle.get_text() == "mc: 5 runs, fall rate 20%, 1 errors"
    (ax,) = figure.axes
    counts = [p.get_height() for p in ax.patches]
    assert sum(counts) == 3
    plt.close(figure)


def test_margin_against_a_switch_is_points_on_named_ticks():
    """Against a switch (the stabilizer off and on) the margins are two
    unjoined points at ticks named False and True."""
    margins = pd.DataFrame(
        {
            "stabilizer": [True, False],
            "parameter": ["f"] * 2,
            "margin": [0.18, 0.10],
            "bounded": [True, True],
            "low": [0.18, 0.10],
            "high": [0.19, 0.11],
            "runs": [8, 8],
        }
    )
    figure = margin_curves(margins, "stabilizer")
    ax = figure.axes[0]
    (points,) = [m for m in ax.lines if m.get_marker() == "o"]
    assert points.get_linestyle() == "None"
    np.testing.assert_allclose(points.get_xdata(), [0, 1])
    np.testing.assert_allclose(points.get_ydata(), [0.10, 0.18])
    assert [t.get_text() for t in ax.get_xticklabels()] == ["False", "True"]
    plt.close(figure)
