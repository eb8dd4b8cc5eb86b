"""A study's figures, read at a glance.

- ``survival.png``: a survival map of two parameters, each cell the fraction
  of its runs that survived (``survival_map``);
- ``margins.png``: the margin against one parameter, a curve per value of the
  others (``margin_curves``); an open triangle is a margin at least the
  search's high end, a cross none at all;
- ``distributions.png``: the distributions of metrics over a random sample,
  with its fall rate (``metric_distributions``);
- ``push_map.png``: a push map's polar panels with the theory limits
  (``push_map_plot``).
"""

import numpy as np

from zmpwalk.diagrams.results.folders import save_figure
from zmpwalk.diagrams.studies.push_map_plot import (
    DIRECTION,
    is_push_map,
    push_map_figure,
)

MARGIN_COLUMNS = ("parameter", "margin", "bounded", "low", "high", "runs")


def _label(value) -> str:
    return f"{value:.4g}" if isinstance(value, float) else str(value)


def survival_map(table, x: str, y: str, title: str = ""):
    """The fraction of runs that survived at each (x, y) of ``table``."""
    import matplotlib.pyplot as plt

    cells = table.groupby([y, x], sort=True)["survived"].agg(["mean", "size"])
    xs = sorted(table[x].dropna().unique())
    ys = sorted(table[y].dropna().unique())
    image = np.full((len(ys), len(xs)), np.nan)
    figure, ax = plt.subplots(figsize=(1.2 + 0.8 * len(xs), 1.2 + 0.6 * len(ys)))
    for (vy, vx), (mean, size) in cells.iterrows():
        i, j = ys.index(vy), xs.index(vx)
        image[i, j] = mean
        text = f"{mean:.0%}" if size > 1 else ("ok" if mean else "fell")
        ax.text(j, i, text, ha="center", va="center", fontsize=8)
    shown = ax.imshow(image, cmap="RdYlGn", vmin=0.0, vmax=1.0, origin="lower")
    ax.set_xticks(range(len(xs)), [_label(v) for v in xs], rotation=45)
    ax.set_yticks(range(len(ys)), [_label(v) for v in ys])
    ax.set(xlabel=x, ylabel=y, title=title or "survival")
    figure.colorbar(shown, ax=ax, label="fraction survived")
    figure.tight_layout()
    return figure


def margin_curves(margins, x: str, title: str = "", scale: float = 1.0, unit=""):
    """``margin`` (times ``scale``) against ``x``, a curve per value of the
    other columns of ``margins`` (study_run's margins table) that vary."""
    import matplotlib.pyplot as plt

    others = [  # the columns that vary, a curve per value
        c
        for c in margins.columns
        if c not in (x, *MARGIN_COLUMNS) and margins[c].nunique(dropna=False) > 1
    ]
    figure, ax = plt.subplots(figsize=(7, 4))
    # A switch or a name on the x axis: its values as ticks, points unjoined.
    categories = None
    if margins[x].dtype == bool or not np.issubdtype(margins[x].dtype, np.number):
        categories = sorted(margins[x].unique(), key=str)
        margins = margins.assign(**{x: margins[x].map(categories.index)})
        ax.set_xticks(range(len(categories)), [_label(v) for v in categories])
    groups = margins.groupby(others, sort=False) if others else [((), margins)]
    for name, group in groups:
        group = group.sort_values(x)
        name = name if isinstance(name, tuple) else (name,)
        label = ", ".join(f"{c} = {_label(v)}" for c, v in zip(others, name))
        values = group["margin"].astype(float).fillna(0.0) * scale
        style = "o" if categories else "o-"
        (line,) = ax.plot(group[x], values, style, ms=9, label=label or None)
        open_end = ~group["bounded"].astype(bool)
        ax.plot(
            group[x][open_end],
            values[open_end],
            "^",
            mfc="none",
            ms=11,
            color=line.get_color(),
        )
        none = group["margin"].isna()
        ax.plot(group[x][none], values[none], "x", ms=10, color=line.get_color())
    parameter = margins["parameter"].iloc[0] if len(margins) else ""
    ax.set(
        xlabel=x,
        ylabel=f"largest surviving {parameter}{unit}",
        title=title or "margins",
    )
    if others:
        ax.legend(fontsize=8)
    figure.tight_layout()
    return figure


def metric_distributions(table, metrics, title: str = ""):
    """Histograms of ``metrics`` over the runs of ``table`` that did not
    fall, titled with the fall rate."""
    import matplotlib.pyplot as plt

    metrics = [m for m in metrics if m in table.columns]
    figure, axes = plt.subplots(
        1, max(1, len(metrics)), figsize=(4 * max(1, len(metrics)), 3.2)
    )
    axes = np.atleast_1d(axes)
    ok = table[table["status"] == "ok"]
    for ax, metric in zip(axes, metrics):
        values = ok[metric].dropna().astype(float)
        ax.hist(values, bins=max(5, min(30, len(values) // 3)))
        ax.set(xlabel=metric, ylabel="runs")
        if len(values):
            ax.axvline(values.median(), color="k", ls=":", lw=1)
    fell = float((table["status"] == "fell").mean()) if len(table) else 0.0
    errors = int(table["status"].str.startswith("error").sum())
    figure.suptitle(
        f"{title}: {len(table)} runs, fall rate {fell:.0%}"
        + (f", {errors} errors" if errors else "")
    )
    figure.tight_layout()
    return figure


def _push_map(study, margins):
    """The push map of a push-map study, with the capture limits of its
    robot for its push's duration."""
    from zmpwalk.models.capture_limits import DeriveCaptureLimits

    options = study.job.options
    duration = options.pushes[0].duration
    limits = DeriveCaptureLimits(options.robot, push_duration=duration)
    return push_map_figure(margins, duration, limits, study.name)


def save_study_plots(out, study, points, table, margins) -> dict:
    """Makes the figures the study calls for, writes them into ``out`` and
    returns name -> Figure: margin curves for a margin search, else a
    survival map of the first two grid parameters with several values (or
    ``plots.survival``), and distributions for a random sample."""
    figures = {}
    plots = study.plots
    axes = [p for p, v in points.axes.items() if len(v) > 1]
    if margins is not None and len(margins):
        x = plots.margin or (axes[0] if axes else None)
        if x is not None:
            figures["margins.png"] = margin_curves(margins, x, study.name)
        if is_push_map(study) and DIRECTION in margins:
            figures["push_map.png"] = _push_map(study, margins)
    elif len(table):
        pair = plots.survival or axes[:2]
        if len(pair) == 2:
            figures["survival.png"] = survival_map(table, pair[0], pair[1], study.name)
        if study.parameters.random is not None and study.parameters.random.count:
            figures["distributions.png"] = metric_distributions(
                table, plots.distributions, study.name
            )
    for name, figure in figures.items():
        save_figure(figure, out / name)
    return figures
