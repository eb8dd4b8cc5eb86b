"""The humanoid's figures (zmpwalk.diagrams.results.humanoid_plots), on a synthetic
log: what a reader must see at a glance is there."""

import numpy as np
import pytest

from zmpwalk.diagrams.results.humanoid_plots import balance_figure, walk_figure
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.planning.zmp_reference import ZmpReference

ALIGNMENT_END = 4.0  # s


@pytest.fixture(scope="module")
def schedule():
    return ZmpReference.FromScenario(load_scenario("kaynov-ten-steps")).schedule


def _columns(duration):
    """A log whose IMU estimate is +-2 deg noise before ALIGNMENT_END and
    the true +-0.1 deg attitude after it, as in a real walk."""
    t = np.arange(0.0, duration, 0.005)
    rng = np.random.default_rng(0)
    true = np.deg2rad(0.1) * np.sin(2 * np.pi * t)
    noise = np.deg2rad(2.0) * rng.uniform(-1.0, 1.0, len(t))
    estimate = np.where(t < ALIGNMENT_END, noise, true)
    columns = {"t": t, "zmp_valid": np.ones(len(t))}
    for axis in "xy":
        for name in ("zmp_ref", "zmp_meas", "com"):
            columns[f"{name}_{axis}"] = 0.01 * np.sin(t)
        columns[f"support_min_{axis}"] = np.full(len(t), -0.1)
        columns[f"support_max_{axis}"] = np.full(len(t), 0.1)
    for name in ("roll", "pitch"):
        columns[f"trunk_{name}"] = true
        columns[f"trunk_{name}_est"] = estimate
    return columns


def _legend(ax):
    return [text.get_text() for text in ax.get_legend().get_texts()]


def _has_vertical_line_at(ax, x):
    return any(
        len(line.get_xdata()) == 2 and np.allclose(line.get_xdata(), [x, x])
        for line in ax.get_lines()
    )


def test_walk_figure_marks_a_fall(schedule):
    """A fall: "FELL at t = ..." in the title and a vertical line at the fall
    time in every panel, in the legend; the ZMP panels show the support
    polygon and every panel explains the double-support shading."""
    figure = walk_figure(_columns(9.75), schedule, "walk", 9.75, ALIGNMENT_END)
    axes = figure.axes
    assert len(axes) == 4
    assert "FELL at t = 9.75 s" in axes[0].get_title()
    for ax in axes:
        assert _has_vertical_line_at(ax, 9.75)
        assert "fall" in _legend(ax) and "double support" in _legend(ax)
    for ax in axes[:2]:
        assert any(label.startswith("support polygon") for label in _legend(ax))


def test_walk_figure_without_a_fall(schedule):
    """No fall: no FELL in the title and no fall line."""
    figure = walk_figure(_columns(15.0), schedule, "walk", None, ALIGNMENT_END)
    assert "FELL" not in figure.axes[0].get_title()
    assert all("fall" not in _legend(ax) for ax in figure.axes)


def test_attitude_axes_are_scaled_to_the_walk(schedule):
    """The +-2 deg of the estimate before the alignment ends does not set
    the attitude axes: they hold the +-0.1 deg walk within +-0.2 deg."""
    figure = walk_figure(_columns(15.0), schedule, "walk", None, ALIGNMENT_END)
    for ax in figure.axes[2:]:
        low, high = ax.get_ylim()
        assert -0.2 < low < -0.1 + 1e-9 and 0.1 - 1e-9 < high < 0.2


def test_balance_figure_scales_attitude_and_marks_a_fall():
    """The balance figure too: trunk pitch scaled to the test, a fall
    marked in every panel."""
    columns = _columns(12.0)
    zeros = np.zeros(len(columns["t"]))
    figure = balance_figure(columns, "ankle", zeros, zeros, "Fig. 8", 11.0, 4.0)
    low, high = figure.axes[1].get_ylim()
    assert -0.2 < low and high < 0.2
    assert "FELL at t = 11.00 s" in figure.axes[0].get_title()
    assert all(_has_vertical_line_at(ax, 11.0) for ax in figure.axes)
