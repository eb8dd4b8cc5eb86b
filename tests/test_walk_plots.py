"""The shared walk figure marks and planar10's figure
(zmpwalk.diagrams.results.walk_plots), on a synthetic log."""

import numpy as np
from matplotlib.figure import Figure

from zmpwalk.diagrams.results.walk_plots import (
    planar_walk_figure,
    shade_double_supports,
)
from zmpwalk.systems.pattern.generators import reference_of
from zmpwalk.systems.planning.contact_schedule import DOUBLE
from zmpwalk.systems.planning.scenario import load_scenario


def _schedule(scenario):
    """The contact schedule (an LPM scenario's double support from its
    planner)."""
    return reference_of(scenario).schedule


def test_double_supports_are_shaded_and_labelled_once():
    """One band per double-support phase, spanning it exactly; a single
    legend entry for all of them."""
    schedule = _schedule(load_scenario("kim-three-steps"))
    ax = Figure().subplots()
    shade_double_supports(ax, schedule)
    doubles = [(p.t_start, p.t_end) for p in schedule.phases if p.kind == DOUBLE]
    bands = [patch.get_x() for patch in ax.patches]
    assert len(bands) == len(doubles) > 0
    np.testing.assert_allclose(bands, [start for start, _ in doubles], atol=1e-12)
    handles, labels = ax.get_legend_handles_labels()
    assert labels == ["double support"]


def test_planar_walk_figure_marks_a_fall_and_the_support_interval():
    """planar10's figure: "FELL at t = ..." and a fall line in both panels,
    the support interval and the double supports in the legends."""
    scenario = load_scenario("shibuya-table3-lpm")
    t = np.arange(0.0, 6.0, 0.005)
    columns = {
        "t": t,
        "com_ref_vx": np.zeros(len(t)),
        "com_vx": np.zeros(len(t)),
        "in_contact": np.ones(len(t)),
        "support_min_x": np.full(len(t), -0.1),
        "support_max_x": np.full(len(t), 0.1),
        "zmp_ref_x": np.zeros(len(t)),
        "zmp_meas_x": np.zeros(len(t)),
    }
    figure = planar_walk_figure(
        scenario, "lpm", columns, _schedule(scenario), fall_time=5.5
    )
    top, bottom = figure.axes
    assert "FELL at t = 5.50 s" in top.get_title()
    for ax in (top, bottom):
        assert any(
            len(ln.get_xdata()) == 2 and np.allclose(ln.get_xdata(), [5.5, 5.5])
            for ln in ax.get_lines()
        )
        labels = [text.get_text() for text in ax.get_legend().get_texts()]
        assert "fall" in labels and "double support" in labels
    labels = [text.get_text() for text in bottom.get_legend().get_texts()]
    assert any(label.startswith("support interval") for label in labels)
