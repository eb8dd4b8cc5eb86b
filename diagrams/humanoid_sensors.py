"""The humanoid's sensors and estimators as a run uses them: the options'
own (``humanoid_options.sensor_params_as_run``: ideal ones with
``sensor_noise`` off), sampled at the run's timing (``RunTiming``), for a
job of ``duration`` s: the ankle F/T sensors and their ZMP, the chest IMU
and its attitude estimator, and the DCM estimator that reads them."""

import math

import numpy as np
from pydrake.systems.primitives import MatrixGain

from zmpwalk.diagrams.humanoid_options import RunTiming, sensor_params_as_run
from zmpwalk.systems.sensors.attitude_estimator import AddImuAttitudeEstimator
from zmpwalk.systems.sensors.dcm_estimator import DcmEstimator
from zmpwalk.systems.sensors.ft_zmp import AddFootWrenchZmp


def AddHumanoidFootWrenchZmp(builder, parts, options, timing: RunTiming, duration):
    """The ankle F/T sensors of ``options`` as run (``sensor_params_as_run``)
    and their ZMP (``AddFootWrenchZmp``), sampled at ``timing``, for a job
    of ``duration`` s. Returns (sensor, zmp)."""
    ft, _ = sensor_params_as_run(options)
    return AddFootWrenchZmp(
        builder,
        parts.plant,
        parts.robot,
        ft,
        duration=duration,
        period=timing.period,
        offset=timing.sample_offset,
        seed=timing.ft_seed,
    )


def AddHumanoidImu(
    builder, parts, options, timing: RunTiming, duration, imu_acceleration_port=None
):
    """The chest IMU of ``options`` as run (``sensor_params_as_run``) and its
    attitude estimator (``AddImuAttitudeEstimator``), sampled at ``timing``,
    for a job of ``duration`` s. Returns the ImuAttitude."""
    _, imu = sensor_params_as_run(options)
    return AddImuAttitudeEstimator(
        builder,
        parts.plant,
        parts.robot.imu_frame,
        imu,
        options.attitude_estimator,
        imu_acceleration_port,
        duration,
        period=timing.period,
        imu_offset=timing.sample_offset,
        estimator_offset=timing.estimator_offset,
        integration_step=timing.plant_step,
        seed=timing.imu_seed,
    )


def AddHumanoidDcmEstimator(
    builder, parts, options, timing: RunTiming, com_height, zmp, imu, footholds_port
):
    """The DcmEstimator of ``options.dcm_estimator`` on the nominal robot's
    LIPM at ``com_height`` (m), reading the leg encoders (the plant's leg
    joint angles), the IMU's attitude ``imu`` (ImuAttitude), the F/T
    sensors' ``zmp`` (ZmpFromFootWrenches) and where the feet rest,
    ``footholds_port`` ([right x, y, left x, y]), updated with the attitude
    estimator. Returns the DcmEstimator."""
    plant, robot = parts.plant, parts.robot
    encoders = np.zeros((12, plant.num_multibody_states()))
    for row, joint in enumerate(robot.leg_joints):
        encoders[row, joint.position_start()] = 1.0
    legs = builder.AddNamedSystem("leg_encoders", MatrixGain(encoders))
    builder.Connect(plant.get_state_output_port(), legs.get_input_port())
    gravity = math.fabs(plant.gravity_field().gravity_vector()[2])
    estimator = builder.AddNamedSystem(
        "dcm_estimator",
        DcmEstimator(
            options.robot,
            com_height,
            gravity,
            options.dcm_estimator,
            period=timing.period,
            offset=timing.estimator_offset,
        ),
    )
    for output, name in (
        (legs.get_output_port(), "leg_angles"),
        (imu.estimator.get_roll_pitch_output_port(), "trunk_roll_pitch"),
        (zmp.get_foot_normal_forces_output_port(), "foot_normal_forces"),
        (footholds_port, "footholds"),
        (zmp.get_zmp_measured_output_port(), "zmp_measured"),
    ):
        builder.Connect(output, estimator.GetInputPort(name))
    return estimator
