"""Tests of the humanoid's static tests (zmpwalk.diagrams.humanoid_balance)."""

import numpy as np
import pytest
import scipy.signal

from zmpwalk.diagrams.humanoid_balance import (
    CONTROL_PERIOD,
    FOOT_SEPARATION,
    BalanceOptions,
    MakeHumanoidBalanceDiagram,
    balance_excitation,
    excitation_start,
    resolved_balance_options,
    simulate_balance,
)
from zmpwalk.diagrams.humanoid_options import standing_time
from zmpwalk.diagrams.options import OptionsError
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.models.robot_file import LEG_ROLES
from zmpwalk.systems.control.ankle_zmp_lqr import ZmpLoopFigures
from zmpwalk.systems.control.stabilizer import DesignDecoupledStabilizer
from zmpwalk.systems.control.stabilizer_params import resolved_stabilizer_params


@pytest.mark.parametrize(
    "excite, zmp, attitude",
    [
        ("ankle", False, True),
        ("hip", True, False),
        ("zmp-step", True, False),
        ("none", True, True),
    ],
)
def test_each_test_runs_the_loop_it_exercises(excite, zmp, attitude):
    """By default the ankle test runs the attitude loop only, the hip test
    and the ZMP step the ZMP loop only, standing still (none) both; a
    switch given explicitly is kept; an unknown excitation, a frequency of
    0 and a ZMP step that is not forward within the sole's toe (0.12 m)
    are refused."""
    resolved = resolved_balance_options(BalanceOptions(excite=excite))
    assert (resolved.zmp_control, resolved.attitude_control) == (zmp, attitude)
    kept = resolved_balance_options(BalanceOptions(excite=excite, zmp_control=True))
    assert kept.zmp_control is True
    with pytest.raises(
        OptionsError, match="field 'excite': must be 'ankle', 'hip', 'zmp-"
    ):
        resolved_balance_options(BalanceOptions(excite="knee"))
    with pytest.raises(OptionsError, match="field 'frequency_hz': must be positive"):
        resolved_balance_options(BalanceOptions(frequency_hz=0.0))
    for step in (0.0, -0.01, 0.12):
        with pytest.raises(
            OptionsError, match="field 'amplitude_m': must be between 0 and"
        ):
            resolved_balance_options(
                BalanceOptions(excite="zmp-step", amplitude_m=step)
            )


def test_excitation_is_the_ramped_sinusoid_on_both_excited_joints():
    """The excitation drives both ankle pitch joints (and no other) with
    A w(t) sin(2 pi f (t - start)): w = 1 between the ramps (closed form
    within 1e-12 rad), 0 before the start and after the end, and the joint
    velocities are its rate (central differences of the closed form within
    1e-9 rad/s away from the ramps' corners)."""
    options = BalanceOptions(excite="ankle", amplitude_deg=4.0, frequency_hz=0.2)
    period = 0.005
    trajectory, angle, times = balance_excitation(options, period)
    start = excitation_start(options)
    end = start + options.cycles / options.frequency_hz
    ramp = min(options.ramp_time, 0.25 / options.frequency_hz)
    A, w = np.deg2rad(4.0), 2 * np.pi * 0.2
    middle = (times > start + ramp) & (times < end - ramp)
    np.testing.assert_allclose(
        angle[middle], A * np.sin(w * (times[middle] - start)), atol=1e-12
    )
    assert np.all(angle[(times < start) | (times > end)] == 0.0)
    rows = [6 * k + LEG_ROLES.index("ankle_pitch") for k in range(2)]
    t = times[middle][5:-5]
    values = np.column_stack([trajectory.value(tk).ravel() for tk in t])
    for i in range(12):
        expected = A * np.sin(w * (t - start)) if i in rows else 0.0
        np.testing.assert_allclose(values[i], expected, atol=1e-12)
        rate = A * w * np.cos(w * (t - start)) if i in rows else 0.0
        # np.gradient's central difference: O((w period)^2) of the rate.
        np.testing.assert_allclose(values[12 + i], rate, atol=A * w**3 * period**2)


def test_balance_diagram_names_its_systems_and_exports_its_ports():
    """The balance diagram is named after its excitation, holds the posture,
    the excitation and their adder as named systems, exports the loop's
    ports, and runs for the standing time, the level time, the cycles and
    the settling time."""
    options = BalanceOptions(excite="hip", cycles=1.0, frequency_hz=0.5)
    h = MakeHumanoidBalanceDiagram(options)
    assert h.diagram.get_name() == "humanoid_balance_hip"
    names = {system.get_name() for system in h.diagram.GetSystems()}
    for name in ("posture", "excitation", "pattern_adder", "zmp_reference"):
        assert name in names
    for port in ("zmp_ref", "zmp_measured", "trunk_roll_pitch", "desired_state"):
        assert h.diagram.HasOutputPort(port), port
    expected = standing_time(options) + options.level_time + 1.0 / 0.5 + 1.0
    assert h.duration == pytest.approx(expected, abs=1e-12)
    assert h.options.zmp_control and not h.options.attitude_control


def _first_order_lag_peak(amplitude_deg, frequency_hz, cycles, ramp_time, bandwidth):
    """deg, the peak of s / (s + bandwidth) applied to the balance job's
    excitation A w(t) sin(2 pi f t) (half-cosine envelope w over
    min(ramp_time, a quarter period) at both ends): the trunk pitch of a pure
    rate law on a rigid robot with a perfect attitude estimate."""
    duration = cycles / frequency_hz
    t = np.arange(0.0, duration + 1.0, 1e-4)
    ramp = min(ramp_time, 0.25 / frequency_hz)
    edge = np.clip(np.minimum(t, duration - t) / ramp, 0.0, 1.0)
    d = (
        amplitude_deg
        * 0.5
        * (1 - np.cos(np.pi * edge))
        * np.sin(2 * np.pi * frequency_hz * t)
    )
    d[t > duration] = 0.0
    _, y, _ = scipy.signal.lsim(([1.0, 0.0], [1.0, bandwidth]), d, t)
    return float(np.max(np.abs(y)))


@pytest.mark.slow
def test_balance_ankle_excitation():
    """The attitude test (Fig. 8), short: a 2 deg ankle excitation at 0.25 Hz
    (quasi-static) for half a period, noise off: the job runs, logs and
    draws Fig. 8; the hip correction cancels the excitation (peak 2 deg
    within 10%), and the trunk pitch variation is the first-order rate law's
    lag s / (s + omega_a) of the excitation (closed form, lsim) within 0.02
    deg (the rest: the filter's accelerometer leak, the 6 ms of sensing and
    control period, the bushings). The target test (5 deg, 0.1 Hz) is in
    test_stabilizer."""
    options = BalanceOptions(
        excite="ankle",
        amplitude_deg=2.0,
        frequency_hz=0.25,
        cycles=0.5,
        settle_time=0.3,
        record=False,
        sensor_noise=False,
    )
    result = simulate_balance(options)
    m = result.metrics
    predicted = _first_order_lag_peak(
        2.0, 0.25, 0.5, 2.5, m["attitude_loop_bandwidth_rad_s"]
    )
    print(
        f"\nankle 2 deg 0.25 Hz: trunk pitch variation "
        f"{m['trunk_pitch_variation_deg']:.4f} deg, first-order lag {predicted:.4f}"
    )
    assert not m["fell"]
    assert m["attitude_control"] and not m["zmp_control"]
    assert m["trunk_pitch_variation_deg"] == pytest.approx(predicted, abs=0.02)
    # From its level-trunk value before the excitation; it also takes up the
    # bushings' extra deflection as the CoM moves ahead (~0.1 deg).
    t = np.asarray(result.columns["t"])
    hip = np.rad2deg(result.columns["delta_right_hip_pitch"])
    start = standing_time(options) + options.level_time
    before = hip[np.searchsorted(t, start - 0.05)]
    assert np.max(np.abs(hip - before)) == pytest.approx(2.0, rel=0.1)
    assert "balance.png" in result.figures


@pytest.mark.slow
def test_zmp_step_moves_the_measured_zmp_to_the_reference():
    """A 3 cm forward step of the reference ZMP while standing (noise off,
    the ZMP loop only), held 3 s: the reference steps at the excitation's
    start (0 before, 3 cm from it on, y at 0; exactly); the measured ZMP
    first moves back (the zeros' undershoot, > 2 cm: 5.4 cm measured), with
    the ZMP kept inside the support polygon (6.6 cm measured), then stays
    within 3 mm of the step from <= 0.5 s after it (0.38 s measured) and
    ends there (mean of the last 0.5 s). The metrics report the step's
    figures and the loop's linear-model figures as run (no step frequency
    while standing)."""
    options = BalanceOptions(
        excite="zmp-step",
        amplitude_m=0.03,
        cycles=0.3,
        settle_time=0.5,
        record=False,
        sensor_noise=False,
    )
    result = simulate_balance(options)
    m, columns = result.metrics, result.columns
    for name in (
        "zmp_step_settle_time_s",
        "zmp_step_undershoot_m",
        "zmp_step_final_error_m",
        "zmp_loop_sensitivity_dc",
        "zmp_loop_sensitivity_peak",
        "zmp_loop_step_settle_time_s",
    ):
        assert name in m, name
    assert not m["fell"] and m["zmp_control"] and not m["attitude_control"]
    assert m["amplitude_m"] == 0.03 and m["amplitude_deg"] is None
    t = np.asarray(columns["t"])
    start = excitation_start(options)
    reference = np.asarray(columns["zmp_ref_x"])
    np.testing.assert_array_equal(reference[t < start - 1e-9], 0.0)
    np.testing.assert_array_equal(reference[t > start + 1e-9], 0.03)
    np.testing.assert_array_equal(columns["zmp_ref_y"], 0.0)
    zmp = np.asarray(columns["zmp_meas_x"])
    final = float(np.mean(zmp[t > t[-1] - 0.5]))
    print(
        f"\nZMP step 3 cm: undershoot {m['zmp_step_undershoot_m'] * 1e3:.1f} mm, "
        f"final {final * 1e3:.1f} mm, margin "
        f"{m['min_support_margin_standing_m'] * 1e3:.1f} mm"
    )
    assert m["zmp_step_undershoot_m"] > 0.02
    assert m["min_support_margin_standing_m"] > 0.0
    assert m["zmp_step_settle_time_s"] <= 0.5
    assert abs(final - 0.03) < 0.003
    params = resolved_stabilizer_params(result.options.stabilizer_params, "humanoid")
    figures = DeriveRobotFigures("humanoid", foot_separation=FOOT_SEPARATION)
    design = DesignDecoupledStabilizer(params, figures, period=CONTROL_PERIOD)
    for name, value in ZmpLoopFigures(design.zmp_loop).items():
        assert m[name] == value, name


@pytest.mark.slow
@pytest.mark.parametrize("fy, falls", [(50.0, False), (400.0, True)])
def test_a_push_on_the_trunk(fy, falls):
    """A lateral push on the trunk held 0.1 s while standing with the
    stabilizer: 5 N s (a capture point shift dv / omega of about 2.5 cm for
    the 58 kg robot at 0.81 m) is survived, 40 N s (about 20 cm, beyond the
    feet) topples it. The log's push force integrates to the impulse (to one
    5 ms sample of the force) and the metrics report it, while standing."""
    from zmpwalk.systems.disturbance.push import Push

    # A short ZMP step (0.5 s of it) after the start-up, then 2 s standing:
    # time for a toppling robot to fall (its fall ends the run).
    step = dict(excite="zmp-step", amplitude_m=0.01, cycles=0.5, frequency_hz=1.0)
    times = dict(settle_time=2.0, level_time=0.2, ramp_time=0.1)
    push = Push(time=4.5, fx=0.0, fy=fy, duration=0.1)
    options = BalanceOptions(**step, **times, record=False, pushes=[push])
    result = simulate_balance(options)
    m, c = result.metrics, result.columns
    assert m["fell"] is falls
    assert m["push_impulse_Ns"] == pytest.approx(fy * 0.1, abs=1e-12)
    assert (m["push_phase"], m["push_step"]) == ("stand", None)
    dt = np.diff(c["t"])[0]
    impulse = np.sum(c["push_force_y"]) * dt
    assert impulse == pytest.approx(fy * 0.1, abs=fy * dt)
    assert np.all(np.asarray(c["push_force_x"]) == 0.0)


def test_standing_still_lasts_until_rest_after_the_last_push():
    """excite none drives no joint and ends REST_TIME after the last push
    (after the start without one)."""
    from zmpwalk.diagrams.humanoid_balance import REST_TIME, excitation_end
    from zmpwalk.systems.disturbance.push import Push

    still = BalanceOptions(excite="none")
    assert excitation_end(still) == excitation_start(still) + REST_TIME
    pushes = [Push(time=6.0, fx=100.0), Push(time=7.0, fy=50.0, duration=0.2)]
    pushed = BalanceOptions(excite="none", pushes=pushes)
    assert excitation_end(pushed) == pytest.approx(7.2 + REST_TIME)
    _, angle, _ = balance_excitation(pushed, 0.005)
    assert np.all(angle == 0.0)


@pytest.mark.slow
def test_standing_still_a_push_is_survived_and_the_robot_comes_to_rest():
    """Standing still with the full stabilizer, a 15 N s forward push (about
    half the capture limit, 28.6 N s) is survived: the DCM estimate follows
    the push, and the CoM is at rest (< 1 cm/s) 3 s after it."""
    from zmpwalk.systems.disturbance.push import Push

    push = Push(time=6.0, fx=150.0, duration=0.1)
    result = simulate_balance(
        BalanceOptions(excite="none", pushes=[push], record=False, quiet=True)
    )
    m, c = result.metrics, result.columns
    assert not m["fell"] and m["final_com_speed_mps"] < 0.01
    t = np.asarray(c["t"])
    after = (t > 6.1) & (t < 6.5)
    dcm = np.asarray(c["dcm_x"])[after]
    assert dcm.max() > 0.05  # the push moved the DCM 5 cm or more
    estimate = np.asarray(c["dcm_x_est"])[after]
    assert np.sqrt(np.mean((estimate - dcm) ** 2)) < 0.25 * dcm.max()
