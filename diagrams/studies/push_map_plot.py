"""The push map's figure: the largest surviving impulse by direction, one
polar panel per controller (case), a curve per push time, with the capture
limits theory gives (``models/capture_limits.py``) drawn in.

A study is a push map when its margin searches ``pushes[0].force`` and a grid
parameter is ``pushes[0].direction_deg`` (``is_push_map``).
"""

import numpy as np

FORCE, DIRECTION, TIME = "pushes[0].force", "pushes[0].direction_deg", "pushes[0].time"


def is_push_map(study) -> bool:
    return study.margin is not None and study.margin.parameter == FORCE


def rectangle_limit(heading, forward, backward, lateral):
    """N s, the standing limit along ``heading`` (rad) of a robot whose
    limits along the axes are ``forward``, ``backward`` and ``lateral``: the
    DCM leaves the rectangular support through the nearer edge, so the
    impulse along a heading is the smaller of the axes' over the cosines."""
    c, s = np.cos(heading), np.abs(np.sin(heading))
    along = np.where(c >= 0.0, forward, backward) / np.maximum(np.abs(c), 1e-9)
    return np.minimum(along, lateral / np.maximum(s, 1e-9))


def push_map_figure(margins, duration, limits=None, title=""):
    """Polar panels of the surviving impulse (the margin force times the
    push ``duration``, N s) against the push's direction, one per case, a
    curve per push time; ``limits`` (CaptureLimits) adds the standing limit
    and the one-step limit (forward and backward) of theory."""
    import matplotlib.pyplot as plt

    cases = list(dict.fromkeys(margins["case"])) if "case" in margins else [""]
    fig, axes = plt.subplots(
        1,
        len(cases),
        subplot_kw={"projection": "polar"},
        figsize=(4.2 * len(cases), 4.6),
        squeeze=False,
    )
    times = sorted(margins[TIME].unique()) if TIME in margins else [None]
    colors = plt.cm.viridis(np.linspace(0.0, 0.9, len(times)))
    heading = np.linspace(0.0, 2.0 * np.pi, 361)
    top = 0.0
    for ax, case in zip(axes[0], cases):
        rows = margins[margins["case"] == case] if case else margins
        for time, color in zip(times, colors):
            curve = rows[rows[TIME] == time] if time is not None else rows
            curve = curve.sort_values(DIRECTION)
            angles = np.radians(curve[DIRECTION].to_numpy(float))
            impulse = curve["margin"].astype(float).fillna(0.0).to_numpy() * duration
            top = max(top, impulse.max(initial=0.0))
            label = f"push at {time:.2f} s" if time is not None else None
            ax.plot(
                np.append(angles, angles[:1]),
                np.append(impulse, impulse[:1]),
                "o-",
                color=color,
                markersize=3,
                label=label,
            )
        if limits is not None:
            standing = [limits.limit(d).impulse for d in ("forward", "backward")]
            lateral = limits.limit("lateral").impulse
            theory = rectangle_limit(heading, *standing, lateral)
            one = [limits.limit(d, 1).impulse for d in ("forward", "backward")]
            stepping = rectangle_limit(heading, *one, lateral)
            top = max(top, stepping.max(initial=0.0))
            ax.plot(heading, theory, "k-", lw=1.2, label="theory: standing")
            ax.plot(heading, stepping, "k--", lw=1.0, label="theory: one step")
        ax.set_title(case or title, pad=14)
        ax.set_theta_zero_location("N")  # forward (+x) up, +y to the left
        ax.set_theta_direction(1)
    for ax in axes[0]:
        ax.set_ylim(0.0, 1.05 * top if top > 0 else 1.0)
    axes[0][-1].legend(loc="upper left", bbox_to_anchor=(1.05, 1.0), fontsize=8)
    fig.suptitle(f"{title}: largest surviving impulse (N s) by direction")
    fig.tight_layout()
    return fig
