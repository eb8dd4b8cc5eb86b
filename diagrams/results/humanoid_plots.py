"""Figures of the humanoid jobs: Kaynov Figs. 11-12 (walk) and 8-9 (balance).

The IMU's attitude estimate is drawn only from the end of its static
alignment on (``estimate_from``): before it, the estimate is the filter
settling on sensor noise (+-2 deg), which the stabilizer does not use and
which would set the axis scale against the walk's ~0.1 deg.
"""

import numpy as np

from zmpwalk.diagrams.results.walk_plots import (
    fall_title,
    legend_outside,
    mark_fall,
    shade_double_supports,
    shade_support,
    stacked_axes,
)

ALIGNMENT_COLOR = "tab:orange"


def _zmp_panel(ax, t, columns, axis):
    valid = np.asarray(columns["zmp_valid"]) > 0.5
    shade_support(
        ax,
        t,
        columns[f"support_min_{axis}"],
        columns[f"support_max_{axis}"],
        f"support polygon, {axis} extent\n(soles carrying weight)",
    )
    ax.plot(t, columns[f"zmp_ref_{axis}"], "k--", lw=1.0, label="reference ZMP")
    ax.plot(
        t,
        np.where(valid, columns[f"zmp_meas_{axis}"], np.nan),
        lw=0.8,
        label="measured ZMP (ankle F/T)",
    )
    ax.plot(t, columns[f"com_{axis}"], lw=0.8, label="CoM")
    ax.set_ylabel(f"{axis} (m)")


def _attitude_panel(ax, t, columns, name, estimate_from):
    """True trunk angle throughout, the IMU estimate after its alignment."""
    ax.axvspan(
        0.0,
        estimate_from,
        color=ALIGNMENT_COLOR,
        alpha=0.08,
        lw=0,
        label="start-up and IMU alignment\n(estimate not used)",
    )
    ax.plot(t, np.rad2deg(columns[f"trunk_{name}"]), lw=0.8, label="true")
    after = t >= estimate_from
    ax.plot(
        t[after],
        np.rad2deg(np.asarray(columns[f"trunk_{name}_est"])[after]),
        lw=0.8,
        label="IMU estimate",
    )
    ax.set_ylabel(f"trunk {name} (deg)")


def walk_figure(columns, schedule, title, fall_time=None, estimate_from=0.0):
    """Fig. 11 (reference and measured ZMP in the support polygon, x and y)
    and Fig. 12 (trunk roll and pitch) of one walk; double supports shaded,
    a fall marked. ``estimate_from``: s, the end of the IMU alignment."""
    t = np.asarray(columns["t"])
    figure, axes = stacked_axes(11, 10, 4)
    for ax, axis in zip(axes[:2], ("x", "y")):
        shade_double_supports(ax, schedule)
        _zmp_panel(ax, t, columns, axis)
    for ax, name in zip(axes[2:], ("roll", "pitch")):
        shade_double_supports(ax, schedule)
        _attitude_panel(ax, t, columns, name, estimate_from)
    axes[0].set_title(
        fall_title(
            f"{title}: ZMP (Kaynov Fig. 11), trunk attitude (Fig. 12)", fall_time
        )
    )
    axes[-1].set_xlabel("t (s)")
    mark_fall(axes, fall_time)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    return figure


def balance_figure(
    columns, excite, excitation_deg, hip_deg, title, fall_time=None, estimate_from=0.0
):
    """Fig. 8 (excitation, hip correction, trunk pitch) or Fig. 9 (ZMP);
    a fall marked. ``estimate_from``: s, the end of the IMU alignment."""
    t = np.asarray(columns["t"])
    figure, axes = stacked_axes(11, 8, 3)
    axes[0].plot(t, excitation_deg, label=f"{excite} pitch excitation")
    axes[0].plot(t, hip_deg, label="hip pitch correction\n(stabilizer)")
    axes[0].set_ylabel("angle (deg)")
    axes[0].set_title(fall_title(title, fall_time))
    _attitude_panel(axes[1], t, columns, "pitch", estimate_from)
    _zmp_panel(axes[2], t, columns, "x")
    axes[2].set_xlabel("t (s)")
    mark_fall(axes, fall_time)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        legend_outside(ax)
    return figure
