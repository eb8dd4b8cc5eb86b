"""Tests of the IMU noise model (zmpwalk.systems.sensors.imu_noise)."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.sensors.imu_noise import (
    _IMU_NOISE_STREAM,
    AddImuNoise,
    ImuNoiseParams,
)
from zmpwalk.systems.sensors.noise import (
    CounterGaussian,
    white_noise_density,
    white_noise_std,
)

STEP = 1e-3  # s, the integration step (the plant's)
# The IMU delivering every 5 ms half an integration step before each tick,
# as in a humanoid run.
EVERY_5_MS = dict(period=5e-3, offset=4.5e-3)


def _run(
    params, signals, duration=2.0, noise_duration=None, *, period, offset=0.0, seed=0
):
    """The IMU's samples for the ideal signals ``signals`` (a
    PiecewisePolynomial of 6 rows: [w (rad/s); f (m/s^2)]), delivered every
    ``period`` s from ``offset`` on (integrated at STEP, the noise from
    ``seed``), logged at its period: (log times, gyro (n, 3), accelerometer
    (n, 3)). The log at k period shows the last sample before it; the first
    two rows, before any signal is averaged, are left out."""
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(signals))
    demux = builder.AddSystem(Demultiplexer([3, 3]))
    builder.Connect(source.get_output_port(), demux.get_input_port())
    noise = AddImuNoise(
        builder,
        demux.get_output_port(0),
        demux.get_output_port(1),
        params,
        duration if noise_duration is None else noise_duration,
        period=period,
        offset=offset,
        integration_step=STEP,
        seed=seed,
    )
    logs = [
        LogVectorOutput(port, builder, period)
        for port in (
            noise.get_gyro_output_port(),
            noise.get_accelerometer_output_port(),
        )
    ]
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(duration)
    root = simulator.get_context()
    times = logs[0].FindLog(root).sample_times()[2:]
    return times, *(log.FindLog(root).data().T[2:] for log in logs)


def _still(times=(0.0, 20.0)):
    still = np.array([[0.0] * 2] * 5 + [[GRAVITY] * 2])
    return PiecewisePolynomial.FirstOrderHold(list(times), still)


def test_imu_noise_statistics_and_seed():
    """ImuNoise adds the given bias and white noise of the std of its
    densities at its period (5%), the bias random walk steps by sigma_b
    sqrt(period) per sample (5%), and the same seed gives the same samples,
    another seed others."""
    params = ImuNoiseParams(
        gyro_noise_density=white_noise_density(0.01, 1e-3),
        gyro_bias=[0.1, -0.2, 0.3],
        gyro_bias_random_walk=0.0,
        accel_noise_density=white_noise_density(0.2, 1e-3),
        accel_bias=[0.05, 0.0, -0.05],
    )
    _, gyro, accel = _run(params, _still(), period=1e-3, seed=11)
    np.testing.assert_allclose(
        gyro.mean(axis=0), params.gyro_bias, atol=4 * 0.01 / np.sqrt(2000)
    )
    np.testing.assert_allclose(gyro.std(axis=0), 0.01, rtol=0.05)
    np.testing.assert_allclose(
        accel.mean(axis=0), np.array(params.accel_bias) + [0, 0, GRAVITY], atol=0.02
    )
    np.testing.assert_allclose(accel.std(axis=0), 0.2, rtol=0.05)
    np.testing.assert_array_equal(_run(params, _still(), period=1e-3, seed=11)[1], gyro)
    assert not np.allclose(_run(params, _still(), period=1e-3, seed=12)[1], gyro)

    walk = dataclasses.replace(
        params, gyro_noise_density=0.0, gyro_bias_random_walk=0.01
    )
    steps = np.diff(_run(walk, _still(), period=1e-3, seed=11)[1], axis=0)
    assert steps.std() == pytest.approx(0.01 * np.sqrt(1e-3), rel=0.05)


def test_a_sample_is_the_mean_of_the_signal_over_its_period():
    """Noise-free, the sample at t_k (5 ms period, offset 4.5 ms) is the mean
    of the ideal signal at the five integration steps before it, t_k - 4.5
    ms, ..., t_k - 0.5 ms (1e-12), for a quadratic signal: the continuous
    signal at the integration instants, averaged here by hand."""
    params = ImuNoiseParams()
    times = np.arange(0.0, 1.0 + STEP / 2, STEP)
    coefficients = np.array([1.0, -2.0, 0.5, 3.0, 0.0, 1.0])
    signal = np.outer(coefficients, times**2) + np.array(
        [[0.0], [0.1], [0.0], [0.0], [0.0], [GRAVITY]]
    )
    log_times, gyro, accel = _run(
        params, PiecewisePolynomial.FirstOrderHold(times, signal), 0.9, **EVERY_5_MS
    )
    for t, row in zip(log_times, np.hstack([gyro, accel])):
        last_step = round((t - 0.5e-3) / STEP - 0.5)  # the step before t_k
        expected = signal[:, last_step - 4 : last_step + 1].mean(axis=1)
        np.testing.assert_allclose(row, expected, atol=1e-12)


def test_noise_density_gives_the_same_angle_random_walk_at_any_period():
    """The same gyro noise density read every 1 ms and every 5 ms: the
    samples' variance scales with 1 / period (std = white_noise_std at each
    period, 5%), and the integral of the gyro over 1 s (an angle random
    walk) has the same std at both periods, density sqrt(T / 2) (10%, 100
    one-second windows)."""
    density = 0.02  # rad/s/sqrt(Hz)
    integrals = []
    for period in (1e-3, 5e-3):
        params = ImuNoiseParams(gyro_noise_density=density)
        _, gyro, _ = _run(
            params,
            _still((0.0, 101.0)),
            duration=100.0 + 3 * period,
            period=period,
            seed=2,
        )
        np.testing.assert_allclose(
            gyro.std(axis=0), white_noise_std(density, period), rtol=0.05
        )
        per_second = round(1.0 / period)
        windows = gyro[: 100 * per_second].reshape(100, per_second, 3)
        integrals.append(windows.sum(axis=1) * period)
    for integral in integrals:
        assert integral.std() == pytest.approx(density * np.sqrt(0.5), rel=0.1)


def test_samples_are_the_mean_of_the_internal_samples_drawn_by_step():
    """Still, with white noise and a bias random walk, sample k (5 ms,
    offset 4.5 ms) is the mean over the five 1 ms steps j it covers of
    gyro w + b_j + sigma_g n_j (b_j+1 = b_j + sigma_b sqrt(h) n'_j from the
    turn-on bias) and f + sigma_a n''_j, the normals of step j drawn from
    the seed by j: the definition, step by step, to 1e-12."""
    params = ImuNoiseParams(
        gyro_noise_density=white_noise_density(0.01, 1e-3),
        gyro_bias=[0.1, -0.2, 0.3],
        gyro_bias_random_walk=0.05,
        accel_noise_density=white_noise_density(0.2, 1e-3),
    )
    seed, period = 3, EVERY_5_MS["period"]
    times, gyro, accel = _run(params, _still(), duration=0.2, **EVERY_5_MS, seed=seed)
    gaussian = CounterGaussian(seed, _IMU_NOISE_STREAM, 9)
    sigma_g = white_noise_std(params.gyro_noise_density, STEP)
    sigma_a = white_noise_std(params.accel_noise_density, STEP)
    sigma_b = params.gyro_bias_random_walk * np.sqrt(STEP)
    bias = np.array(params.gyro_bias)
    expected_gyro, expected_accel = [], []
    for k in range(int(round(times[-1] / period))):
        g, a = np.zeros(3), np.zeros(3)
        for j in range(5 * k, 5 * k + 5):
            n = gaussian.draw(j)
            g += bias + sigma_g * n[:3]
            a += np.array([0.0, 0.0, GRAVITY]) + sigma_a * n[3:6]
            bias = bias + sigma_b * n[6:]
        expected_gyro.append(g / 5)
        expected_accel.append(a / 5)
    # The log at m periods shows the sample taken at offset + (m - 1) period,
    # which covers the steps 5 (m - 1) ... 5 m - 1: the mean at index m - 1.
    rows = np.round(times / period).astype(int) - 1
    np.testing.assert_allclose(gyro, np.array(expected_gyro)[rows], rtol=0, atol=1e-12)
    np.testing.assert_allclose(
        accel, np.array(expected_accel)[rows], rtol=0, atol=1e-12
    )


def test_noise_is_drawn_for_the_duration():
    """A noisy IMU needs the run's duration (ValueError without it); its
    noise is drawn up to then and one sample more (the same samples as a
    longer run's), and past that its readings are NaN, not held."""
    params = ImuNoiseParams(gyro_noise_density=white_noise_density(0.01, 1e-3))
    timing = dict(**EVERY_5_MS, seed=4)
    builder = DiagramBuilder()
    source = builder.AddSystem(TrajectorySource(_still()))
    demux = builder.AddSystem(Demultiplexer([3, 3]))
    builder.Connect(source.get_output_port(), demux.get_input_port())
    with pytest.raises(ValueError, match="duration"):
        AddImuNoise(
            builder,
            demux.get_output_port(0),
            demux.get_output_port(1),
            params,
            integration_step=STEP,
            **timing,
        )
    times, gyro, _ = _run(params, _still(), duration=0.5, noise_duration=0.2, **timing)
    _, longer, _ = _run(params, _still(), duration=0.5, **timing)
    drawn = times <= 0.2 + 5e-3 + 1e-9
    np.testing.assert_array_equal(gyro[drawn], longer[drawn])
    assert np.all(np.isnan(gyro[times > 0.2 + 2 * 5e-3 + 1e-9]))
