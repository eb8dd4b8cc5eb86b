"""Walk metrics that can fail: ZMP tracking over the walking window, support
margins, and the standing parts on their own.

A metric computed over the whole run is diluted by the standing (half of
kaynov-ten-steps), where the ZMP sits still under the CoM; and "the ZMP is
inside the support polygon" is true almost by construction, since the centre
of pressure of one-sided contact forces cannot leave the hull of the loaded
feet. So tracking is measured over the walking window (first lift-off to
last touchdown, from the contact schedule), and support as a margin: the
signed distance of the measured ZMP to the polygon's edge (negative outside,
``models.contact.support_margin``), whose minimum and 5th percentile say how
close the walk came to tipping. How far the robot walked is measured at its
feet (``feet_distance``), not at its CoM.
"""

import numpy as np


def rms(values):
    """The root mean square of ``values``, None if there are none."""
    return float(np.sqrt(np.mean(values**2))) if values.size else None


def _max(values):
    return float(np.max(values)) if values.size else None


def zmp_tracking_metrics(zmp, zmp_ref, valid, window, suffix="walking") -> dict:
    """RMS and largest error of the measured ZMP against its reference over
    the samples ``window & valid``, Euclidean and per axis (m).

    Args:
        zmp, zmp_ref: (M, 2) or (M,) for a sagittal robot (x only).
        valid: (M,) bool, samples with a measured ZMP.
        window: (M,) bool, the samples to count.
        suffix: names the window in the metric names.
    """
    zmp = np.atleast_2d(np.asarray(zmp, dtype=float).T).T
    zmp_ref = np.atleast_2d(np.asarray(zmp_ref, dtype=float).T).T
    rows = np.asarray(valid, bool) & np.asarray(window, bool)
    error = zmp[rows] - zmp_ref[rows]
    out = {
        f"rms_zmp_error_{suffix}_m": rms(np.linalg.norm(error, axis=1)),
        f"max_zmp_error_{suffix}_m": _max(np.linalg.norm(error, axis=1)),
    }
    for i, axis in enumerate("xy"[: error.shape[1]]):
        out[f"rms_zmp_error_{suffix}_{axis}_m"] = rms(error[:, i])
        out[f"max_zmp_error_{suffix}_{axis}_m"] = _max(np.abs(error[:, i]))
    return out


def support_margin_metrics(margin, window, suffix="") -> dict:
    """Minimum and 5th percentile of the signed support margin (m) over the
    samples of ``window`` that have one (a loaded foot and a valid ZMP)."""
    margin = np.asarray(margin, dtype=float)
    values = margin[np.asarray(window, bool) & ~np.isnan(margin)]
    tail = f"_{suffix}" if suffix else ""
    return {
        f"min_support_margin{tail}_m": float(values.min()) if values.size else None,
        f"p05_support_margin{tail}_m": percentile(values, 5) if values.size else None,
    }


def percentile(values, percent) -> float:
    """``np.percentile(values, percent)`` (linear interpolation, its
    default), the same number, of a non-empty 1-D array without NaN. Not
    np.percentile itself, which imports numpy.ma on its first call (0.08 s
    of a walk's post-run work, numpy 2.4)."""
    values = np.asarray(values, dtype=float)
    n = len(values)
    v = (n - 1) * (percent / 100)
    below = min(int(np.floor(v)), n - 1)
    above = min(below + 1, n - 1)
    a, b = np.partition(values, [below, above])[[below, above]]
    gamma = v - below if below < n - 1 else 0.0
    # numpy's lerp: from the nearer end, so that gamma = 1 gives b exactly.
    return float(a + (b - a) * gamma if gamma < 0.5 else b - (b - a) * (1 - gamma))


def accel_jumps(t, acceleration, switch_times, span=0.02) -> np.ndarray:
    """|a(t_s+) - a(t_s-)| at each switch time t_s, from a sampled
    acceleration: the means over ``span`` (s) after and before the switch
    (a simulated CoM's acceleration is noisy sample to sample; a jump of the
    planned one stands out of the mean difference)."""
    t = np.asarray(t, dtype=float)
    a = np.asarray(acceleration, dtype=float)
    jumps = []
    for ts in switch_times:
        after = (t >= ts) & (t < ts + span)
        before = (t < ts) & (t >= ts - span)
        if after.any() and before.any():
            jumps.append(abs(a[after].mean() - a[before].mean()))
    return np.array(jumps)


def feet_distance(plant, robot, state) -> float:
    """m, how far the robot walked: the forward displacement of its feet's
    midpoint from the first row of ``state`` (plant states, one per row) to
    the last. A fall ends the run where it is detected, with the CoM already
    well on its way down; the feet stay where the robot stood.

    Args:
        plant: the robot's plant.
        robot: its handles; ``robot.sole`` maps each side to the body the
            ground pushes on.
    """
    if not len(state):
        return 0.0
    context = plant.CreateDefaultContext()
    x = []
    for row in (state[0], state[-1]):
        plant.SetPositionsAndVelocities(context, row)
        x.append(
            np.mean(
                [
                    sole.EvalPoseInWorld(context).translation()[0]
                    for sole in robot.sole.values()
                ]
            )
        )
    return float(x[1] - x[0])
