"""Tests of the options the humanoid's jobs share
(zmpwalk.diagrams.humanoid_options): what a run derives from them
(run_timing), the sensors as run (sensor_params_as_run) and the loops that
run (stabilizer_on)."""

import pytest
from pydrake.multibody.plant import MultibodyPlantConfig

from zmpwalk.diagrams.humanoid_balance import BalanceOptions
from zmpwalk.diagrams.humanoid_options import (
    HumanoidLoopOptions,
    run_timing,
    sensor_params_as_run,
    stabilizer_on,
)
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.options import OptionsError, options_text
from zmpwalk.systems.sensors.imu_noise import ImuNoiseParams
from zmpwalk.systems.sensors.noise import white_noise_std


@pytest.mark.parametrize("schema", [HumanoidWalkOptions, BalanceOptions])
def test_run_timing_seeds_the_sensors_and_starts_the_attitude_loop(schema):
    """Both sensors draw from the options' seed, both loops run at the
    control period, and the attitude loop starts after standing_time (the
    estimator's 2 s delay plus its 2 s alignment: 4 s); deriving leaves the
    options as given."""
    options = schema(seed=7, zmp_control=False, attitude_control=True)
    before = options_text(options)
    timing = run_timing(options, 0.005)
    assert timing.ft_seed == timing.imu_seed == 7
    assert timing.period == 0.005 and timing.attitude_start_time == 4.0
    assert options_text(options) == before


@pytest.mark.parametrize(
    "stabilizer, zmp, attitude, expected",
    [
        (True, True, True, (True, True)),
        (True, False, True, (False, True)),
        (False, True, True, (False, False)),
    ],
)
def test_a_loop_runs_only_with_the_stabilizer(stabilizer, zmp, attitude, expected):
    """stabilizer_on: the master switch turns both loops off."""
    options = HumanoidLoopOptions(
        stabilizer=stabilizer, zmp_control=zmp, attitude_control=attitude
    )
    on = stabilizer_on(options)
    assert (on["zmp_control"], on["attitude_control"]) == expected


def test_sensor_noise_off_gives_ideal_sensors_with_the_same_ranges():
    """sensor_noise off: no F/T noise or bias, an IMU without noise, bias or
    drift (ImuNoiseParams' defaults); on: the F/T's 0.5 N per sample at
    1 kHz (1e-12) and the default MEMS IMU's 0.1 deg/s gyro noise per sample
    at 1 kHz and 0.5 deg/s bias."""
    ft, imu = sensor_params_as_run(HumanoidLoopOptions())
    ideal_ft, ideal_imu = sensor_params_as_run(HumanoidLoopOptions(sensor_noise=False))
    assert white_noise_std(ft.force_noise_density, 1e-3) == pytest.approx(0.5, 1e-12)
    assert white_noise_std(ft.torque_noise_density, 1e-3) == pytest.approx(0.05)
    gyro_std = white_noise_std(imu.gyro_noise_density, 1e-3)
    assert gyro_std == pytest.approx(0.1 * 3.14159265 / 180)
    assert imu.gyro_bias[0] == pytest.approx(0.5 * 3.14159265 / 180)
    assert ideal_ft.force_noise_density == ideal_ft.torque_noise_density == 0
    assert ideal_ft.bias_right == ideal_ft.bias_left == [0.0] * 6
    assert ideal_ft.force_limit == ft.force_limit
    assert options_text(ideal_imu) == options_text(ImuNoiseParams())


@pytest.mark.parametrize("step", [1e-3, 2.5e-3])
def test_sensors_sample_between_plant_steps_before_the_tick(step):
    """At a 5 ms control period, the F/T sensors and the IMU deliver every
    5 ms half a plant step before the tick, the IMU integrating at the
    plant's step, and the estimator reads them a quarter step before it."""
    options = HumanoidLoopOptions(plant=MultibodyPlantConfig(time_step=step))
    timing = run_timing(options, 0.005)
    assert timing.sample_offset == pytest.approx(0.005 - step / 2, abs=1e-15)
    assert timing.plant_step == step
    assert timing.estimator_offset == pytest.approx(0.005 - step / 4, abs=1e-15)


def test_a_control_period_off_the_plant_steps_is_refused():
    """A control period that is not a multiple of the plant's step (5 ms on
    a 2 ms plant) raises OptionsError."""
    options = HumanoidLoopOptions(plant=MultibodyPlantConfig(time_step=2e-3))
    with pytest.raises(OptionsError, match="multiple"):
        run_timing(options, 0.005)
