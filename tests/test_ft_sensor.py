"""Tests of the ankle F/T sensor model (zmpwalk.systems.sensors.ft_sensor)."""

import dataclasses

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensor, FootWrenchSensorParams
from zmpwalk.systems.sensors.noise import white_noise_density, white_noise_std

REACTION = [
    SpatialForce([1.0, -2.0, 0.5], [10.0, -20.0, -300.0]),
    SpatialForce([0.0, 0.0, 0.0], [0.0, 0.0, -5000.0]),  # saturates
]


def _run(
    params,
    read_period,
    duration=2.0,
    read_offset=0.0,
    tabulated=None,
    *,
    period,
    offset=0.0,
    seed=0,
):
    """The two sensors' readings (n, 6) each, of a sensor sampled every
    ``period`` s from ``offset`` on with noise from ``seed``, read every
    ``read_period`` s from ``read_offset`` on, with the reaction forces
    REACTION; the noise drawn before the run up to ``tabulated`` s, if
    given."""
    builder = DiagramBuilder()
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(REACTION)))
    sensor = builder.AddSystem(
        FootWrenchSensor(
            {"right": 0, "left": 1},
            params,
            tabulated,
            period=period,
            offset=offset,
            seed=seed,
        )
    )
    builder.Connect(source.get_output_port(), sensor.get_reaction_forces_input_port())
    simulator = Simulator(builder.Build())
    context = sensor.GetMyContextFromRoot(simulator.get_context())
    samples = []
    for t in np.arange(read_offset, duration, read_period):
        simulator.AdvanceTo(t)
        samples.append([sensor.get_wrench_output_port(s).Eval(context) for s in SIDES])
    samples = np.array(samples)
    return samples[:, 0], samples[:, 1]


def test_foot_wrench_sensor_noise_bias_saturation_and_seed():
    """The sensor reads minus the reaction force, plus bias, plus noise of the
    std of its densities at its period (5%), saturated at the limits; same
    seed, same samples; the two sensors' noises are uncorrelated."""
    bias = [0.1, 0.2, 0.3, 1.0, 2.0, 3.0]
    period = 1e-3
    params = FootWrenchSensorParams(
        force_noise_density=white_noise_density(0.5, period),
        torque_noise_density=white_noise_density(0.05, period),
        bias_right=bias,
    )
    right, left = _run(params, period, period=period, seed=3)
    expected = -REACTION[0].get_coeffs() + bias
    std = np.array([0.05] * 3 + [0.5] * 3)
    np.testing.assert_allclose(right.mean(axis=0), expected, atol=4 * 0.5 / 40)
    np.testing.assert_allclose(right.std(axis=0), std, rtol=0.05)
    assert np.max(left[:, 5]) == params.force_limit  # 5000 N clipped at 2000
    assert abs(np.corrcoef(right[:, 5], left[:, 3])[0, 1]) < 0.1
    np.testing.assert_array_equal(_run(params, period, period=period, seed=3)[0], right)
    # The noise drawn before the run, for half of it (the rest drawn as it
    # comes): the same readings.
    tabulated = _run(params, period, tabulated=1.0, period=period, seed=3)
    np.testing.assert_array_equal(tabulated[0], right)
    assert not np.allclose(_run(params, period, period=period, seed=4)[0], right)


def test_noise_variance_is_that_of_the_sensors_own_sample():
    """Read every 1 ms or every 5 ms, a reading has the variance of one
    sample at the sensor's sample_period: its std is white_noise_std of the
    density at sample_period (5%), whatever the read period. A sample holds
    from its instant to the next (read 2 ms after an instant, the same
    values)."""
    density = 0.02  # N/sqrt(Hz)
    for sample_period in (1e-3, 5e-3):
        for period in (1e-3, 5e-3):
            params = FootWrenchSensorParams(
                sample_period=sample_period,
                force_noise_density=density,
                torque_noise_density=density,
            )
            right, _ = _run(params, period, duration=10.0, period=period)
            np.testing.assert_allclose(
                right.std(axis=0), white_noise_std(density, sample_period), rtol=0.05
            )
    params = FootWrenchSensorParams(force_noise_density=density)
    timing = dict(period=5e-3, offset=3e-3, seed=1)
    at_instants, _ = _run(params, 5e-3, duration=0.5, read_offset=3e-3, **timing)
    later, _ = _run(params, 5e-3, duration=0.5, read_offset=5e-3, **timing)
    n = min(len(at_instants), len(later))
    np.testing.assert_array_equal(later[:n], at_instants[:n])


def test_without_noise_the_reading_is_the_reaction_force():
    """Noise-free and within range, the reading at any time is exactly
    bias - the reaction force, for each side."""
    params = dataclasses.replace(
        FootWrenchSensorParams(), bias_left=[1.0, 0.0, 0.0, 0.0, 0.0, 2.0]
    )
    right, left = _run(params, 7e-4, duration=0.01, period=1e-3)
    np.testing.assert_array_equal(right, np.tile(-REACTION[0].get_coeffs(), (15, 1)))
    assert left[0, 0] == pytest.approx(1.0) and np.all(left[:, 5] == 2000.0)
