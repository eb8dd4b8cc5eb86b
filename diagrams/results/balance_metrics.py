"""What a static test measures (Kaynov Figs. 8 and 9), and its figure.

Beyond the walk's metrics (``humanoid_log``): the trunk pitch variation
during the excitation, measured from the mean pitch of the 0.5 s before it
(the attitude test's figure of merit), the measured ZMP's x range during it,
and how long the ZMP takes after it to settle within 5 mm of its final value
(the ZMP test's). For a step of the reference ZMP: how long the measured ZMP
takes to stay within 3 mm of the new reference, and how far it first moves
the other way (the non-minimum-phase undershoot), as ``zmp_step_figures``
measures them on the loop's linear model (``design_metrics``).
"""

from functools import partial

import numpy as np

from zmpwalk.diagrams.humanoid_loop import fell_first
from zmpwalk.diagrams.humanoid_options import stabilizer_on, standing_time
from zmpwalk.diagrams.results.humanoid_log import columns_and_metrics, design_metrics
from zmpwalk.diagrams.results.humanoid_plots import balance_figure
from zmpwalk.diagrams.results.painter import LazyFigures
from zmpwalk.diagrams.results.walk_result import WalkResult
from zmpwalk.systems.control.ankle_zmp_lqr import zmp_step_figures
from zmpwalk.systems.disturbance.push import push_force_columns, push_metrics

BASELINE_TIME = 0.5  # s before the excitation, the trunk pitch's baseline
SETTLED_ZMP = 5e-3  # m from the final ZMP x: settled
FINAL_ZMP_TIME = 0.3  # s at the end over which the final ZMP x is the mean


def _step_metrics(t, zmp_x, start, amplitude) -> dict:
    settle, undershoot = zmp_step_figures(t, zmp_x, amplitude, start)
    return {
        "amplitude_m": float(amplitude),
        "zmp_step_settle_time_s": settle,
        "zmp_step_undershoot_m": undershoot if (t >= start).any() else None,
        "zmp_step_final_error_m": float(zmp_x[-1] - amplitude),
    }


def balance_result(h, run) -> WalkResult:
    """The WalkResult of a static test's run (HumanoidRun) of the diagram
    ``h`` (HumanoidBalanceHandles)."""
    options = h.options
    columns, metrics = columns_and_metrics(h, run, standing_time(options))
    t = np.asarray(columns["t"])
    start, end = h.start, h.end
    pitch = np.asarray(columns["trunk_pitch"])
    before = (t >= start - BASELINE_TIME) & (t < start)
    during = (t >= start) & (t <= end)
    baseline = float(np.mean(pitch[before])) if before.any() else 0.0
    variation = np.abs(pitch[during] - baseline)
    zmp_x = np.asarray(columns["zmp_meas_x"])
    after = t > end
    final = float(np.mean(zmp_x[t > t[-1] - FINAL_ZMP_TIME])) if len(t) else 0.0
    outside = np.flatnonzero(after & (np.abs(zmp_x - final) > SETTLED_ZMP))
    settle = float(t[outside[-1]] - end) if outside.size else 0.0
    hip = columns.get("delta_right_hip_pitch", np.zeros(len(t)))
    excitation_deg = np.rad2deg(np.interp(t, *h.excitation))
    metrics.update(
        {
            "excite": options.excite,
            # The step test and none drive no joint: no angle.
            "amplitude_deg": None
            if options.excite in ("zmp-step", "none")
            else float(options.amplitude_deg),
            "frequency_hz": float(options.frequency_hz),
            "cycles": float(options.cycles),
            **stabilizer_on(options),
            "trunk_pitch_variation_deg": float(np.rad2deg(variation.max()))
            if variation.size
            else None,
            "zmp_x_range_m": [float(zmp_x[during].min()), float(zmp_x[during].max())]
            if during.any()
            else None,
            "zmp_settle_time_s": settle,
            "zmp_final_x_m": final,
        }
    )
    if options.excite == "zmp-step":
        metrics.update(_step_metrics(t, zmp_x, start, options.amplitude_m))
    metrics.update(push_metrics(options.pushes))
    columns.update(push_force_columns(options.pushes, t))
    # Standing has no step frequency: zmp_loop_sensitivity_step is None (the
    # walk reports it at its own).
    running = stabilizer_on(options)["zmp_control"]
    metrics.update(design_metrics(h.loop.design, running))
    stabilizer = "on" if options.stabilizer else "off"
    if options.excite == "none":
        title = f"standing, stabilizer {stabilizer}"
    elif options.excite == "zmp-step":
        title = (
            f"{options.amplitude_m * 100:g} cm step of the reference ZMP, "
            f"stabilizer {stabilizer}"
        )
    else:
        figure_number = 8 if options.excite == "ankle" else 9
        title = (
            f"Fig. {figure_number}: {options.amplitude_deg} deg {options.excite} "
            f"excitation at {options.frequency_hz} Hz, stabilizer {stabilizer}"
        )
    figure = partial(
        balance_figure,
        columns,
        options.excite,
        excitation_deg,
        np.rad2deg(hip),
        title,
        metrics["fall_time"],
        standing_time(options),
    )
    return WalkResult(
        columns,
        fell_first(metrics),
        LazyFigures({"balance.png": figure}),
        run.replay_html,
        options,
    )
