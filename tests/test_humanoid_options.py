"""Tests of the options the humanoid's jobs share
(zmpwalk.diagrams.humanoid_options)."""

import dataclasses

import pytest
from pydrake.multibody.plant import MultibodyPlantConfig

from zmpwalk.diagrams.humanoid_balance import BalanceOptions
from zmpwalk.diagrams.humanoid_options import (
    HumanoidLoopOptions,
    options_as_run,
)
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.options import OptionsError, options_text
from zmpwalk.systems.sensors.imu_noise import ImuNoiseParams
from zmpwalk.systems.sensors.noise import white_noise_std


@pytest.mark.parametrize("schema", [HumanoidWalkOptions, BalanceOptions])
def test_options_as_run_seeds_the_sensors_and_sets_the_stabilizer(schema):
    """As run, both sensors carry the options' seed, the stabilizer's period,
    switches and attitude start time are those of the run; a second
    application changes nothing (same YAML text)."""
    options = schema(seed=7, zmp_control=False, attitude_control=True)
    run = options_as_run(options, 0.005)
    assert run.ft_sensor.seed == run.imu_noise.seed == 7
    params = run.stabilizer_params
    assert params.period == 0.005 and params.attitude_start_time == 4.0
    assert (params.zmp_control, params.attitude_control) == (False, True)
    assert type(run) is schema
    assert options_text(options_as_run(run, 0.005)) == options_text(run)


def test_sensor_noise_off_gives_ideal_sensors_with_the_same_ranges():
    """sensor_noise off: no F/T noise or bias, an IMU without noise, bias or
    drift (ImuNoiseParams' defaults), at the same periods and ranges; on:
    the F/T's 0.5 N per sample at 1 kHz (1e-12) and the default MEMS IMU's
    0.1 deg/s gyro noise per sample at 1 kHz and 0.5 deg/s bias."""
    noisy = options_as_run(HumanoidLoopOptions(), 0.005)
    ideal = options_as_run(HumanoidLoopOptions(sensor_noise=False), 0.005)
    ft = noisy.ft_sensor
    assert white_noise_std(ft.force_noise_density, 1e-3) == pytest.approx(0.5, 1e-12)
    assert white_noise_std(ft.torque_noise_density, 1e-3) == pytest.approx(0.05)
    gyro_std = white_noise_std(noisy.imu_noise.gyro_noise_density, 1e-3)
    assert gyro_std == pytest.approx(0.1 * 3.14159265 / 180)
    assert noisy.imu_noise.gyro_bias[0] == pytest.approx(0.5 * 3.14159265 / 180)
    assert ideal.ft_sensor.force_noise_density == 0
    assert ideal.ft_sensor.torque_noise_density == 0
    assert ideal.ft_sensor.bias_right == ideal.ft_sensor.bias_left == [0.0] * 6
    assert ideal.ft_sensor.force_limit == noisy.ft_sensor.force_limit
    timing = {f: getattr(ideal.imu_noise, f) for f in ("period", "offset")}
    expected = dataclasses.replace(
        ImuNoiseParams(), **timing, integration_step=ideal.imu_noise.integration_step
    )
    assert options_text(ideal.imu_noise) == options_text(expected)


@pytest.mark.parametrize("step", [1e-3, 2.5e-3])
def test_sensors_sample_between_plant_steps_before_the_tick(step):
    """As run at a 5 ms control period, the F/T sensors and the IMU deliver
    every 5 ms half a plant step before the tick, the IMU integrating at the
    plant's step, and the estimator reads them a quarter step before it."""
    options = HumanoidLoopOptions(plant=MultibodyPlantConfig(time_step=step))
    run = options_as_run(options, 0.005)
    for params in (run.ft_sensor, run.imu_noise, run.attitude_estimator):
        assert params.period == 0.005
    assert (
        run.ft_sensor.offset
        == run.imu_noise.offset
        == pytest.approx(0.005 - step / 2, abs=1e-15)
    )
    assert run.imu_noise.integration_step == step
    assert run.attitude_estimator.offset == pytest.approx(0.005 - step / 4, abs=1e-15)


def test_a_control_period_off_the_plant_steps_is_refused():
    """A control period that is not a multiple of the plant's step (5 ms on
    a 2 ms plant) raises OptionsError."""
    options = HumanoidLoopOptions(plant=MultibodyPlantConfig(time_step=2e-3))
    with pytest.raises(OptionsError, match="multiple"):
        options_as_run(options, 0.005)
