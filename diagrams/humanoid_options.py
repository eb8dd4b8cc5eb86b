"""The options the humanoid's jobs share (the walk's HumanoidWalkOptions
and the balance test's BalanceOptions build on HumanoidLoopOptions), and
the settings they imply: the standing time, and the options as a run uses
them (``options_as_run``), which is what a run writes to options.yaml.

A run stands first for the attitude estimator's ``alignment_delay`` (3 s,
the start-up) and ``alignment_time`` (1 s, the IMU's static alignment):
``standing_time``. The simulation puts the robot down with undeflected
bushings and contact springs and it sways at its bushing mode (~2 Hz,
damping ~0.2) for about 1.5 s; the static alignment, which takes the mean
gyro reading as the bias, needs it still (during the sway the mean is the
mean sway rate, about 0.1 deg/s over 1 s, which then integrates into a drift
of the attitude estimate). The attitude loop starts when the alignment ends.
"""

import dataclasses

from pydrake.multibody.plant import MultibodyPlantConfig

from zmpwalk.systems.control.stabilizer import StabilizerParams
from zmpwalk.systems.disturbance.push import Push
from zmpwalk.systems.sensors.attitude_estimator import AttitudeEstimatorParams
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensorParams
from zmpwalk.systems.sensors.imu_noise import ImuNoiseParams, TypicalMemsImuNoise

# rad/s, the attitude filter's accelerometer gain. An acceleration a of the
# chest leaks into the estimate as about (kp / w) a / g: in the 0.1 Hz ankle
# test the chest moves +-4.7 cm (a / g = 0.11 deg), and the estimator's
# default 0.1 leaked 0.017 deg, in the walk about 0.15 deg; 0.02 leaks a
# fifth. The gyro bias comes from the static alignment, so the slower bias
# loop (ki = kp^2 / 4, a time constant of ~100 s) only follows its drift.
ESTIMATOR_KP = 0.02


@dataclasses.dataclass
class HumanoidLoopOptions:
    """What the humanoid's jobs share (HumanoidWalkOptions, BalanceOptions).

    Args:
        stabilizer: bool, master switch of Kaynov's stabilizer.
        zmp_control: bool, its ankle ZMP loop.
        attitude_control: bool, its hip attitude loop.
        com_offset: [dx, dy] m, shift of the trunk CoM from what the pattern
            and the stabilizer assume (model error).
        payload: kg, point mass at the trunk CoM (model error).
        pushes: Push list, horizontal forces on the trunk at its CoM
            (``systems/disturbance/push.py``); none by default.
        sensor_noise: bool; on, the sensors of ``ft_sensor`` and
            ``imu_noise``; off, ideal ones (no noise, no bias) at the same
            periods and ranges (``options_as_run``).
        seed: int, the noise seed of both sensors (it replaces theirs).
        record: bool, record the Meshcat replay.
        quiet: bool, no progress line.
        plant: MultibodyPlantConfig of the discrete plant (time_step s,
            contact approximation).
        ft_sensor: FootWrenchSensorParams of the ankle F/T sensors.
        imu_noise: ImuNoiseParams of the chest IMU (a MEMS IMU,
            TypicalMemsImuNoise).
        attitude_estimator: AttitudeEstimatorParams; its alignment_delay and
            alignment_time make ``standing_time`` (module docstring).
        stabilizer_params: StabilizerParams of both loops; its period, its
            two switches and its attitude_start_time are set from the control
            period, ``zmp_control``, ``attitude_control`` and
            ``standing_time``.
    """

    stabilizer: bool = True
    zmp_control: bool = True
    attitude_control: bool = True
    com_offset: list[float] = dataclasses.field(default_factory=lambda: [0.02, 0.0])
    payload: float = 0.0
    pushes: list[Push] = dataclasses.field(default_factory=list)
    sensor_noise: bool = True
    seed: int = 0
    record: bool = True
    quiet: bool = True
    plant: MultibodyPlantConfig = dataclasses.field(
        default_factory=lambda: MultibodyPlantConfig(time_step=1e-3)
    )
    ft_sensor: FootWrenchSensorParams = dataclasses.field(
        default_factory=lambda: FootWrenchSensorParams(
            force_noise_std=0.5, torque_noise_std=0.05
        )
    )
    imu_noise: ImuNoiseParams = dataclasses.field(default_factory=TypicalMemsImuNoise)
    attitude_estimator: AttitudeEstimatorParams = dataclasses.field(
        default_factory=lambda: AttitudeEstimatorParams(
            kp=ESTIMATOR_KP,
            ki=ESTIMATOR_KP**2 / 4,
            alignment_time=1.0,
            alignment_delay=3.0,
        )
    )
    stabilizer_params: StabilizerParams = dataclasses.field(
        default_factory=StabilizerParams
    )


def standing_time(options: HumanoidLoopOptions) -> float:
    """s of standing before the attitude loop (and a balance excitation)
    starts: the start-up sway, then the IMU alignment."""
    estimator = options.attitude_estimator
    return estimator.alignment_delay + estimator.alignment_time


def stabilizer_on(options: HumanoidLoopOptions) -> dict:
    """The switches as they run: a loop is on only with the stabilizer."""
    return {
        "stabilizer": bool(options.stabilizer),
        "zmp_control": bool(options.stabilizer and options.zmp_control),
        "attitude_control": bool(options.stabilizer and options.attitude_control),
    }


def options_as_run(options: HumanoidLoopOptions, period: float):
    """``options`` (of any subclass) as a run at the control ``period`` (s)
    uses them: the sensors seeded with ``seed`` and ideal when
    ``sensor_noise`` is off; the stabilizer's period, switches and
    attitude_start_time set. Applying it twice changes nothing."""
    ft = dataclasses.replace(options.ft_sensor, seed=options.seed)
    imu = dataclasses.replace(options.imu_noise, seed=options.seed)
    if not options.sensor_noise:
        ft = dataclasses.replace(
            ft,
            force_noise_std=0.0,
            torque_noise_std=0.0,
            bias_right=[0.0] * 6,
            bias_left=[0.0] * 6,
        )
        imu = dataclasses.replace(
            imu,
            gyro_noise_std=0.0,
            gyro_bias=[0.0] * 3,
            gyro_bias_random_walk=0.0,
            accel_noise_std=0.0,
            accel_bias=[0.0] * 3,
        )
    stabilizer = dataclasses.replace(
        options.stabilizer_params,
        period=period,
        zmp_control=bool(options.zmp_control),
        attitude_control=bool(options.attitude_control),
        attitude_start_time=standing_time(options),
    )
    return dataclasses.replace(
        options, ft_sensor=ft, imu_noise=imu, stabilizer_params=stabilizer
    )
