"""Tests of the walk metrics that can fail (zmpwalk.diagrams.results.walk_metrics),
on synthetic signals with known answers."""

import numpy as np
import pytest

from zmpwalk.diagrams.results.walk_metrics import (
    accel_jumps,
    feet_distance,
    percentile,
    support_margin_metrics,
    zmp_tracking_metrics,
)
from zmpwalk.models.planar10 import (
    MakePlanar10Plant,
    SetPlanar10Posture,
    standing_posture,
)


def test_tracking_counts_the_window_and_valid_samples_only():
    """A constant 3 mm x error inside the window and a 50 mm one outside:
    the walking RMS and max are 3 mm, the standing ones 50 mm; invalid
    samples (no measured ZMP) count in neither. A sagittal (x only) signal
    gives only the x variants and the Euclidean ones, equal."""
    t = np.arange(100)
    window = (t >= 20) & (t < 60)
    zmp_ref = np.zeros(100)
    zmp = np.where(window, 0.003, 0.05)
    valid = t % 10 != 0
    zmp[~valid] = 1.0  # garbage where nothing is measured
    walking = zmp_tracking_metrics(zmp, zmp_ref, valid, window, "walking")
    standing = zmp_tracking_metrics(zmp, zmp_ref, valid, ~window, "standing")
    assert walking == pytest.approx(
        {
            "rms_zmp_error_walking_m": 0.003,
            "max_zmp_error_walking_m": 0.003,
            "rms_zmp_error_walking_x_m": 0.003,
            "max_zmp_error_walking_x_m": 0.003,
        },
        abs=1e-15,
    )
    assert standing["rms_zmp_error_standing_m"] == pytest.approx(0.05, abs=1e-15)
    assert standing["max_zmp_error_standing_x_m"] == pytest.approx(0.05, abs=1e-15)


def test_tracking_in_the_plane_is_euclidean():
    """[3, 4] mm errors: 5 mm Euclidean, 3 and 4 mm per axis; an alternating
    sign leaves the RMS unchanged."""
    sign = np.where(np.arange(10) % 2, 1.0, -1.0)[:, None]
    error = sign * np.array([[0.003, 0.004]])
    m = zmp_tracking_metrics(
        error, np.zeros((10, 2)), np.ones(10, bool), np.ones(10, bool)
    )
    assert m["rms_zmp_error_walking_m"] == pytest.approx(0.005, abs=1e-15)
    assert m["rms_zmp_error_walking_x_m"] == pytest.approx(0.003, abs=1e-15)
    assert m["max_zmp_error_walking_y_m"] == pytest.approx(0.004, abs=1e-15)


def test_empty_window_gives_none():
    """No sample in the window: None, not NaN or a crash."""
    m = zmp_tracking_metrics(
        np.zeros(5), np.zeros(5), np.ones(5, bool), np.zeros(5, bool)
    )
    assert set(m.values()) == {None}
    s = support_margin_metrics(np.zeros(5), np.zeros(5, bool))
    assert s == {"min_support_margin_m": None, "p05_support_margin_m": None}


def test_margin_minimum_and_fifth_percentile():
    """Margins 1..100 mm with NaNs (no loaded foot) mixed in: the minimum is
    1 mm, the 5th percentile numpy's linear 5.95 mm; the NaNs are skipped."""
    margin = np.concatenate([np.arange(1, 101) * 1e-3, [np.nan] * 7])
    m = support_margin_metrics(margin, np.ones(len(margin), bool), "standing")
    assert m["min_support_margin_standing_m"] == pytest.approx(1e-3, abs=1e-15)
    assert m["p05_support_margin_standing_m"] == pytest.approx(5.95e-3, abs=1e-12)


def test_accel_jumps_find_a_step_in_noise():
    """A 2 m/s^2 step of the acceleration at t = 0.5 s under +-0.1 m/s^2
    alternating noise, sampled at 5 ms: the means over 20 ms (four samples)
    either side cancel the noise, so the jump is 2 (1e-12); a switch with no
    step gives 0, one outside the samples is skipped."""
    t = np.arange(0.0, 1.0, 5e-3)
    noise = 0.1 * np.where(np.arange(len(t)) % 2, 1.0, -1.0)
    a = np.where(t >= 0.5, 2.0, 0.0) + noise
    jumps = accel_jumps(t, a, [0.5, 0.25, 2.0])
    assert len(jumps) == 2
    assert jumps[0] == pytest.approx(2.0, abs=1e-12)
    assert jumps[1] < 1e-12


def test_feet_distance_is_the_feet_midpoint_not_the_com():
    """planar10 with its feet moved by 0.3 and 0.1 m and its trunk pitched
    far forward (as in a fall): the distance is the feet midpoint's 0.2 m,
    whatever the waist and trunk did."""
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    context = plant.CreateDefaultContext()
    states = []
    for left, right, waist, pitch in ((0.0, 0.0, 0.0, 0.0), (0.3, 0.1, 0.35, -0.3)):
        posture = standing_posture(0.5, left, right, waist_x=waist, base_pitch=pitch)
        SetPlanar10Posture(plant, context, robot, posture)
        states.append(plant.GetPositionsAndVelocities(context))
    assert feet_distance(plant, robot, np.array(states)) == pytest.approx(
        0.2, abs=1e-12
    )
    assert feet_distance(plant, robot, np.empty((0, 18))) == 0.0


def test_tracking_of_a_sinusoidal_error_and_a_sagittal_robot():
    """An error A sin(2 pi t / P) over whole periods has RMS A / sqrt(2) and
    largest |error| A (sampled at its peaks; to 1e-12 m); a sagittal robot's
    (M,) ZMP gives the x figures only; an empty window gives None."""
    t = np.arange(0.0, 2.0, 1e-3)
    A = 0.01
    error = A * np.sin(2 * np.pi * t / 0.5)
    everywhere = np.ones(len(t), bool)
    m = zmp_tracking_metrics(error, np.zeros(len(t)), everywhere, everywhere, "all")
    assert set(m) == {
        "rms_zmp_error_all_m",
        "max_zmp_error_all_m",
        "rms_zmp_error_all_x_m",
        "max_zmp_error_all_x_m",
    }
    assert m["rms_zmp_error_all_x_m"] == pytest.approx(A / np.sqrt(2), abs=1e-12)
    assert m["rms_zmp_error_all_m"] == pytest.approx(A / np.sqrt(2), abs=1e-12)
    assert m["max_zmp_error_all_x_m"] == pytest.approx(A, abs=1e-12)
    none = zmp_tracking_metrics(error, 0 * error, everywhere, ~everywhere, "all")
    assert all(value is None for value in none.values())


def test_accel_jumps_of_a_piecewise_linear_acceleration():
    """An acceleration with jumps of 2 and -0.5 m/s^2 at 1 s and 2 s on top of
    a slope of 3 m/s^3 and a +-0.1 m/s^2 alternating sample noise: the jumps
    are the mean after minus the mean before over ``span``, i.e. the jump
    plus the slope times the span (the means are a span apart), the noise
    cancelling over an even number of samples (to 1e-9 m/s^2). A switch
    with no samples on one side gives no jump."""
    dt, span = 1e-3, 0.02
    t = dt * np.arange(3000) + dt / 2  # no sample on a switch
    slope = 3.0
    a = slope * t + 2.0 * (t >= 1.0) - 0.5 * (t >= 2.0)
    a += 0.1 * (-1.0) ** np.arange(len(t))
    jumps = accel_jumps(t, a, [1.0, 2.0, 5.0], span)
    np.testing.assert_allclose(
        jumps, [2.0 + slope * span, 0.5 - slope * span], atol=1e-9
    )


def test_percentile_is_numpys_number():
    """The same float as np.percentile's linear default, ends and ties
    included, on arrays of one to 20,000 samples."""
    rng = np.random.default_rng(3)
    for n in [*range(1, 40), 999, 1000, 3141, 20_000]:
        values = rng.normal(size=n)
        for x in (values, np.round(values, 1)):
            for q in (0.0, 0.1, 5.0, 12.5, 50.0, 95.0, 100.0):
                assert percentile(x, q) == float(np.percentile(x, q)), (n, q)
