"""The ``pattern`` and ``compare`` jobs: CoM patterns, their ZMP error, plots."""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from zmpwalk.diagrams.results.folders import (
    save_figure,
    significant,
    staged_folder,
    write_csv,
    write_json,
    write_table_csv,
)
from zmpwalk.systems.pattern.com_pattern import cart_table_zmp
from zmpwalk.systems.pattern.generators import METHODS, PatternRun, generate_pattern
from zmpwalk.systems.planning.scenario import Scenario


def pattern_columns(run: PatternRun) -> dict:
    p = run.pattern
    return {
        "t": p.t,
        "zmp_ref_x": p.zmp_ref[:, 0],
        "zmp_ref_y": p.zmp_ref[:, 1],
        "com_x": p.com[:, 0],
        "com_y": p.com[:, 1],
        "com_vx": p.com_v[:, 0],
        "com_vy": p.com_v[:, 1],
        "com_ax": p.com_a[:, 0],
        "com_ay": p.com_a[:, 1],
    }


def run_pattern(scenario: Scenario, method: str, preview_s: float, out: Path) -> dict:
    """Writes pattern.csv, metrics.json and pattern.png into the folder
    ``out`` (replacing it whole); returns the metrics."""
    run = generate_pattern(scenario, method, preview_s)
    metrics = {"scenario": scenario.name, **run.metrics(), "preview_s": preview_s}
    figure = _pattern_figure(scenario, run)
    with staged_folder(out) as stage:
        write_csv(stage / "pattern.csv", pattern_columns(run))
        save_figure(figure, stage / "pattern.png")
        write_json(stage / "metrics.json", metrics)
    return metrics


def run_compare(scenario: Scenario, preview_s: float, out: Path) -> list[dict]:
    """Every method on one scenario: compare.csv and compare.png in the
    folder ``out`` (replacing it whole); returns the table's rows."""
    runs = [generate_pattern(scenario, m, preview_s) for m in METHODS]
    rows = [{"scenario": scenario.name, **r.metrics()} for r in runs]
    figure = _compare_figure(scenario, runs)
    with staged_folder(out) as stage:
        write_table_csv(stage / "compare.csv", rows)
        save_figure(figure, stage / "compare.png")
    return rows


def format_table(rows: list[dict]) -> str:
    """The compare table, four significant digits (the exact generator's
    error is 1e-10 mm, the preview controller's 80 mm)."""
    lines = [f"{'method':<26}{'mean error':>14}{'max error':>14}{'time':>12}"]
    for r in rows:
        lines.append(
            f"{r['method']:<26}{significant(r['mean_zmp_error_m'] * 1e3):>11} mm"
            f"{significant(r['max_zmp_error_m'] * 1e3):>11} mm"
            f"{significant(r['generation_time_s'] * 1e3):>9} ms"
        )
    return "\n".join(lines)


def _pattern_figure(scenario: Scenario, run: PatternRun):
    p = run.pattern
    zmp = cart_table_zmp(p.com, p.dt, scenario.com_height, scenario.gravity)
    figure, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, (ax, axis) in enumerate(zip(axes, "xy")):
        ax.plot(p.t, p.zmp_ref[:, i], "k:", label="reference ZMP")
        ax.plot(p.t, p.com[:, i], label="CoM")
        ax.plot(p.t[1:-1], zmp[:, i], "--", label="resulting ZMP")
        ax.set_ylabel(f"{axis} (m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper left")
    axes[0].set_title(
        f"{scenario.name}: {run.method}, mean ZMP error "
        f"{run.zmp_error_m.mean() * 1e3:.4g} mm"
    )
    axes[1].set_xlabel("t (s)")
    figure.tight_layout()
    return figure


def _compare_figure(scenario: Scenario, runs: list[PatternRun]):
    """Kim's Fig. 4, extended: ZMP error over time per method."""
    figure, ax = plt.subplots(figsize=(9, 5))
    for run in runs:
        error = np.maximum(run.zmp_error_m, 1e-15) * 1e3
        ax.semilogy(run.pattern.t[1:-1], error, label=run.method, lw=0.9)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("ZMP error (mm)")
    ax.set_ylim(1e-10, None)
    ax.set_title(f"{scenario.name}: ZMP error of the cart-table CoM (Kim's Fig. 4)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    figure.tight_layout()
    return figure
