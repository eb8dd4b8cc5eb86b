"""Figures of the walks (matplotlib): the marks every walk figure shares
(double supports, the support polygon, a fall) and planar10's figure.

The figures are ``matplotlib.figure.Figure`` objects made without pyplot, so
a run leaves no open pyplot figure behind and picks no GUI backend.
matplotlib is imported when a figure is made, not with this module: a job
names its figure's recipe (``painter.LazyFigures``) without paying the 0.3 s
import, which a Painter's process has already paid.
"""

import numpy as np

from zmpwalk.systems.planning.contact_schedule import DOUBLE

# Fixed margins (inches) around the axes: the y labels, the title, the x
# label, and the legends on the right (``legend_outside``). A layout engine
# would fit them, at the cost of a second draw of the figure (0.13 s of a
# walk's 0.42 s savefig).
MARGINS_IN = dict(left=0.8, top=0.4, bottom=0.55, right=2.05)
AXES_GAP_IN = 0.2

DOUBLE_SUPPORT_COLOR = "0.87"
SUPPORT_COLOR = "tab:green"
FALL_COLOR = "tab:red"


def stacked_axes(width, height, rows):
    """A Figure (``width`` x ``height`` in) and its ``rows`` axes stacked
    with a shared x axis, inside the fixed MARGINS_IN."""
    from matplotlib.figure import Figure

    figure = Figure(figsize=(width, height))
    m = MARGINS_IN
    figure.subplots_adjust(
        left=m["left"] / width,
        right=1.0 - m["right"] / width,
        top=1.0 - m["top"] / height,
        bottom=m["bottom"] / height,
        hspace=AXES_GAP_IN * rows / (height - m["top"] - m["bottom"]),
    )
    return figure, figure.subplots(rows, 1, sharex=True)


def shade_double_supports(ax, schedule, label="double support"):
    """Shades the double-support phases of ``schedule`` (a ContactSchedule);
    the first band carries ``label`` for the legend."""
    for phase in schedule.phases:
        if phase.kind == DOUBLE:
            ax.axvspan(
                phase.t_start,
                phase.t_end,
                color=DOUBLE_SUPPORT_COLOR,
                lw=0,
                label=label,
            )
            label = None


def shade_support(ax, t, low, high, label):
    """The extent [low, high] of the support polygon over time (NaN where
    no foot carries weight)."""
    ax.fill_between(t, low, high, color=SUPPORT_COLOR, alpha=0.18, lw=0, label=label)


def mark_fall(axes, fall_time):
    """A vertical line at the fall on every axis; no-op if ``fall_time`` is
    None."""
    if fall_time is None:
        return
    for ax in axes:
        ax.axvline(fall_time, color=FALL_COLOR, lw=1.5, label="fall")


def fall_title(title: str, fall_time) -> str:
    if fall_time is None:
        return title
    return f"{title}: FELL at t = {fall_time:.2f} s"


def legend_outside(ax):
    """The legend to the right of the axes, where it hides no data."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)


def planar_walk_figure(scenario, planner, columns, schedule, fall_time=None):
    """Shibuya's Figs. 10-13: the CoG velocity, and the ZMP, reference
    against measured, inside the support interval; double supports shaded,
    a fall marked."""
    t = np.asarray(columns["t"])
    figure, (top, bottom) = stacked_axes(11, 6.5, 2)
    shade_double_supports(top, schedule)
    top.plot(t, columns["com_ref_vx"], "k:", label="planned CoG")
    top.plot(t, columns["com_vx"], label="simulated CoG")
    top.set_ylabel("CoG velocity x (m/s)")
    top.set_title(
        fall_title(f"{scenario.name}: planar10, planner {planner}", fall_time)
    )
    shade_double_supports(bottom, schedule)
    contact = np.asarray(columns["in_contact"]) > 0.5
    shade_support(
        bottom,
        t,
        np.where(contact, columns["support_min_x"], np.nan),
        np.where(contact, columns["support_max_x"], np.nan),
        "support interval\n(soles on the ground)",
    )
    bottom.plot(t, columns["zmp_ref_x"], "k:", label="reference ZMP")
    bottom.plot(
        t, np.where(contact, columns["zmp_meas_x"], np.nan), label="measured ZMP"
    )
    bottom.set_ylabel("ZMP x (m)")
    bottom.set_xlabel("t (s)")
    mark_fall((top, bottom), fall_time)
    for ax in (top, bottom):
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    return figure
