"""Tests of the attitude estimator (zmpwalk.systems.sensors.attitude_estimator),
fed through the IMU noise model."""

import numpy as np
import pytest
from hrp2_leg_ik import leg_ik
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import PrismaticJoint, RotationalInertia, SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Demultiplexer,
    LogVectorOutput,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, walking_posture
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.sensors.attitude_estimator import (
    AddImuAttitudeEstimator,
    AttitudeEstimator,
    AttitudeEstimatorParams,
)
from zmpwalk.systems.sensors.imu_noise import (
    AddImuNoise,
    ImuNoiseParams,
    TypicalMemsImuNoise,
)

PERIOD = 1e-3  # s, the readings' step: the IMU's integration step
PERIODS = [1e-3, 5e-3]  # s, IMU and estimator periods (5 ms: the walk's)
STAND = 2.0  # s of standing still before the synthetic walk


def _smooth_step(t, t0, duration):
    s = np.clip((t - t0) / duration, 0.0, 1.0)
    return s**3 * (10 - 15 * s + 6 * s**2)


def _walk_positions(t):
    """Synthetic walk of the IMU point: still until STAND, then (over 1 s) a
    6.5 cm lateral sway at half the 0.8 s step rate, a forward speed ramping
    to 0.3 m/s with a 1.6 cm ripple at the step rate, 3 mm of bounce, and
    +-1 deg roll and pitch about a fixed (0.5, -0.8) deg tilt. Peak
    horizontal accelerations are ~1.3 m/s^2. Returns [x, y, z, roll, pitch]."""
    w = np.pi / 0.8
    s = _smooth_step(t, STAND, 1.0)
    tau = np.clip(t - STAND, 0.0, None)
    ramp = np.where(tau < 2, tau**3 / 4 - tau**4 / 16, tau - 1.0)  # 0 -> 1 m/s
    phase = w * (t - STAND)
    return np.array(
        [
            0.016 * s * np.sin(2 * phase) + 0.3 * ramp,
            0.065 * s * np.sin(phase),
            0.003 * s * np.sin(2 * phase + 0.5),
            np.deg2rad(0.5 + s * np.sin(phase + 0.3)),
            np.deg2rad(-0.8 + s * np.sin(2 * phase + 1.0)),
        ]
    )


def _ideal_imu(t, positions, h=1e-4):
    """Ideal gyro [w_WS_S] and accelerometer [R_SW (a - g_W)] readings along
    `positions(t)` (yaw 0), from central differences. Returns (6, n) and the
    true [roll, pitch] (2, n)."""
    p, p_plus, p_minus = positions(t), positions(t + h), positions(t - h)
    a_W = (p_plus[:3] - 2 * p[:3] + p_minus[:3]) / h**2
    roll, pitch = p[3], p[4]
    roll_dot, pitch_dot = (p_plus[3:] - p_minus[3:]) / (2 * h)
    # RollPitchYaw with yaw 0: w_S = [r', p' cos r, -p' sin r].
    w_S = np.array([roll_dot, pitch_dot * np.cos(roll), -pitch_dot * np.sin(roll)])
    f_W = a_W + np.array([[0.0], [0.0], [GRAVITY]])
    # R_SW = (Ry(p) Rx(r))^T, applied column by column.
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    f_S = np.array(
        [
            cp * f_W[0] - sp * f_W[2],
            sr * sp * f_W[0] + cr * f_W[1] + sr * cp * f_W[2],
            cr * sp * f_W[0] - sr * f_W[1] + cr * cp * f_W[2],
        ]
    )
    return np.vstack([w_S, f_S]), np.array([roll, pitch])


def _timing(period, seed=0):
    """AddImuAttitudeEstimator's timing at ``period`` (s) as the humanoid's
    runs time it (``humanoid_options.run_timing``): the IMU integrates at
    PERIOD and delivers half an integration step before each tick, the
    estimator reads it a quarter step before it; the noise from ``seed``."""
    return dict(
        period=period,
        imu_offset=period - 0.5 * PERIOD,
        estimator_offset=period - 0.25 * PERIOD,
        integration_step=PERIOD,
        seed=seed,
    )


def _run_estimator(
    readings, times, noise_params, estimator_params, period=PERIOD, seed=0
):
    """Feeds ideal readings (6, n) at `times` (every PERIOD) through the IMU
    (``AddImuNoise``, its noise from ``seed``) and AttitudeEstimator, both
    at ``period`` (``_timing``); returns the [roll, pitch] logged every
    ``period`` (m, 2)."""
    timing = _timing(period, seed)
    builder = DiagramBuilder()
    source = builder.AddSystem(
        TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, readings))
    )
    demux = builder.AddSystem(Demultiplexer([3, 3]))
    builder.Connect(source.get_output_port(), demux.get_input_port())
    noise = AddImuNoise(
        builder,
        demux.get_output_port(0),
        demux.get_output_port(1),
        noise_params,
        times[-1],
        period=period,
        offset=timing["imu_offset"],
        integration_step=PERIOD,
        seed=seed,
    )
    estimator = builder.AddSystem(
        AttitudeEstimator(
            estimator_params, period=period, offset=timing["estimator_offset"]
        )
    )
    builder.Connect(noise.get_gyro_output_port(), estimator.get_gyro_input_port())
    builder.Connect(
        noise.get_accelerometer_output_port(), estimator.get_accelerometer_input_port()
    )
    attitude = LogVectorOutput(estimator.get_roll_pitch_output_port(), builder, period)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(times[-1])
    return attitude.FindLog(simulator.get_context()).data().T


def _truth_at_logs(truth, period):
    """The truth (2, n) at PERIOD, at the instants the estimate logged every
    ``period`` refers to (the k >= 1 logs): the middle of the IMU sample it
    last read, whose integration steps are the n = period / PERIOD before
    the log, the latest a step before it. Returns (m - 1, 2)."""
    n = round(period / PERIOD)
    logs = (truth.shape[1] - 1) // n + 1
    return truth.T[n * np.arange(1, logs) - (n + 1) // 2]


def _errors_deg(estimate, truth, period=PERIOD):
    """Estimate logged at the ticks k >= 1 against the truth it refers to."""
    reference = _truth_at_logs(truth, period)
    return np.rad2deg(estimate[1 : 1 + len(reference)] - reference)


def test_synthetic_angular_velocity_matches_drake():
    """The test's closed-form w_S for roll-pitch motion equals Drake's
    RollPitchYaw.CalcAngularVelocityInChildFromRpyDt (1e-6 rad/s)."""
    t = np.array([2.7, 3.9, 5.3])
    readings, _ = _ideal_imu(t, _walk_positions)
    h = 1e-4
    for k, tk in enumerate(t):
        rpy = np.append(_walk_positions(tk)[3:], 0.0)
        rpy_dot = np.append(
            (_walk_positions(tk + h)[3:] - _walk_positions(tk - h)[3:]) / (2 * h), 0.0
        )
        w = RollPitchYaw(rpy).CalcAngularVelocityInChildFromRpyDt(rpy_dot)
        np.testing.assert_allclose(readings[:3, k], w, atol=1e-6)


@pytest.mark.parametrize("period", PERIODS)
def test_acceleration_leak_matches_transfer_function(period):
    """Ideal sensors, no tilt, a lateral acceleration a sin(w t): the roll
    error is the linearized filter's (kp s + ki) / (s^2 + kp s + ki) acting on
    atan(a sin(w t) / g), amplitude within 5% (least-squares fit of the last
    5 s, gains kp = 1 rad/s, ki = 0.25 1/s^2 so that 20 s is steady state),
    at 1 kHz and at the walk's 5 ms."""
    a, w, duration = 1.0, 4.0, 20.0
    params = AttitudeEstimatorParams(kp=1.0, ki=0.25, alignment_time=0.0)
    times = np.arange(0.0, duration + PERIOD / 2, PERIOD)

    def positions(t):
        zero = np.zeros_like(t)
        return np.array([zero, -a / w**2 * np.sin(w * t), zero, zero, zero])

    readings, truth = _ideal_imu(times, positions)
    estimate = _run_estimator(readings, times, ImuNoiseParams(), params, period)
    error = _errors_deg(estimate, truth, period)[:, 0]
    t = period * np.arange(1, 1 + len(error))
    last = t > duration - 5.0
    basis = np.stack([np.sin(w * t), np.cos(w * t), np.ones_like(t)], axis=1)
    coefficients = np.linalg.lstsq(basis[last], error[last], rcond=None)[0]
    s = 1j * w
    H = (params.kp * s + params.ki) / (s**2 + params.kp * s + params.ki)
    expected = np.rad2deg(abs(H) * np.arctan(a / GRAVITY))
    assert np.hypot(*coefficients[:2]) == pytest.approx(expected, rel=0.05)


@pytest.fixture(scope="module")
def synthetic_walk():
    times = np.arange(0.0, STAND + 10.0 + PERIOD / 2, PERIOD)
    readings, truth = _ideal_imu(times, _walk_positions)
    return times, readings, truth


@pytest.mark.parametrize("period", PERIODS)
def test_walking_motion_with_noise_and_bias(synthetic_walk, record_property, period):
    """Synthetic walk (~1.3 m/s^2 horizontal, +-1 deg tilts, a start to 0.3 m/s)
    after 2 s of standing, through a typical MEMS IMU (0.1 deg/s gyro noise
    per sample at 1 kHz, 0.3-0.5 deg/s gyro biases, drift; 0.08 m/s^2
    accelerometer noise per sample at 1 kHz), delivering and estimating at
    1 kHz or at the walk's 5 ms: the default estimator's roll and pitch
    errors are each < 0.2 deg RMS over the walk and standing. Without the
    alignment (bias unknown) they are not."""
    times, readings, truth = synthetic_walk
    assert np.max(np.abs(readings[3:5])) > 1.0  # m/s^2: walking-like
    estimate = _run_estimator(
        readings, times, TypicalMemsImuNoise(), AttitudeEstimatorParams(), period, 5
    )
    error = _errors_deg(estimate, truth, period)
    rms = np.sqrt(np.mean(error**2, axis=0))
    walking = period * np.arange(1, 1 + len(error)) > STAND
    rms_walk = np.sqrt(np.mean(error[walking] ** 2, axis=0))
    record_property("attitude_rms_deg", rms.tolist())
    print(f"\nattitude error RMS roll, pitch: {rms} deg (walking {rms_walk})")
    assert np.all(rms < 0.2) and np.all(rms_walk < 0.2)

    unaligned = AttitudeEstimatorParams(alignment_time=0.0)
    estimate = _run_estimator(
        readings, times, TypicalMemsImuNoise(), unaligned, period, 5
    )
    error = _errors_deg(estimate, truth, period)
    rms_unaligned = np.sqrt(np.mean(error**2, axis=0))
    print(f"without alignment: {rms_unaligned} deg")
    assert np.max(rms_unaligned) > 0.2


def test_same_seed_same_estimate(synthetic_walk):
    """The whole chain is repeatable: same seed, identical estimates; another
    seed, different ones (first 3 s of the synthetic walk)."""
    times, readings, _ = synthetic_walk
    n = 3001
    runs = [
        _run_estimator(
            readings[:, :n],
            times[:n],
            TypicalMemsImuNoise(),
            AttitudeEstimatorParams(),
            seed=seed,
        )
        for seed in (1, 1, 2)
    ]
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.allclose(runs[0], runs[2])


@pytest.mark.parametrize("period", PERIODS)
def test_standing_tilted_humanoid(record_property, period):
    """Drake's Gyroscope and Accelerometer on the humanoid's chest IMU frame
    (AddImuAttitudeEstimator), the pelvis tilted 2 deg in roll and 3 deg in
    pitch with both feet flat, typical MEMS noise and gyro bias, the IMU and
    the estimator at 1 kHz or at the walk's 5 ms: after the robot settles
    (0.5 s; the estimator is then restarted), the roll and pitch errors over
    3 s are < 0.2 deg RMS and the gyro bias is learnt to 0.02 deg/s."""
    parts = MakeHumanoidPlant("humanoid", time_step=PERIOD)
    builder, plant, robot = parts.builder, parts.plant, parts.robot
    _, X_level = walking_posture("humanoid")
    X_WPelvis = RigidTransform(
        RollPitchYaw(np.deg2rad([2.0, 3.0, 0.0])), X_level.translation()
    )
    q = np.concatenate(
        [
            leg_ik(X_WPelvis.inverse() @ RigidTransform([0.0, y, 0.0]), side)
            for side, y in zip(SIDES, (-0.095, 0.095))
        ]
    )
    hold = builder.AddNamedSystem(
        "posture", ConstantVectorSource(np.concatenate([q, np.zeros(12)]))
    )
    builder.Connect(
        hold.get_output_port(), plant.get_desired_state_input_port(robot.model_instance)
    )
    imu = AddImuAttitudeEstimator(
        builder,
        plant,
        robot.imu_frame,
        TypicalMemsImuNoise(),
        AttitudeEstimatorParams(),
        duration=3.5,
        **_timing(period, seed=3),
    )
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    context = plant.GetMyMutableContextFromRoot(root)
    SetHumanoidPosture(plant, context, robot, q, X_WPelvis)
    simulator.AdvanceTo(0.5)
    estimator_context = imu.estimator.GetMyMutableContextFromRoot(root)
    imu.estimator.SetDefaultContext(estimator_context)  # restart: align again
    errors = []
    for t in np.arange(0.51, 3.5, 0.01):
        simulator.AdvanceTo(t)
        R_WS = robot.imu_frame.CalcRotationMatrixInWorld(context)
        truth = RollPitchYaw(R_WS).vector()[:2]
        estimate = imu.estimator.get_roll_pitch_output_port().Eval(estimator_context)
        errors.append(np.rad2deg(estimate - truth))
    rms = np.sqrt(np.mean(np.array(errors) ** 2, axis=0))
    record_property("standing_attitude_rms_deg", rms.tolist())
    print(f"\nstanding tilted: attitude error RMS {rms} deg")
    assert np.rad2deg(truth) == pytest.approx([2.0, 3.0], abs=0.1)
    assert np.all(rms < 0.2)
    bias = imu.estimator.get_gyro_bias_output_port().Eval(estimator_context)
    true_bias = imu.noise.get_gyro_bias(imu.noise.GetMyContextFromRoot(root))
    np.testing.assert_allclose(np.rad2deg(bias), np.rad2deg(true_bias), atol=0.02)


def _sled_attitude(acceleration, compensate, params, duration):
    """A level IMU on a sled (a body on a prismatic x joint of a discrete
    plant, ideal sensors) pushed by a force that ramps its acceleration
    smoothly from 0 to ``acceleration`` (m/s^2) over 1 s after 1 s at rest:
    Drake's accelerometer reads the specific force [a, 0, g]. With
    ``compensate`` the planned acceleration [a, 0, 0] is given to
    AddImuAttitudeEstimator. Returns the final [roll, pitch] estimate (rad)
    and the largest |pitch| on the way."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(PERIOD))
    mass = 10.0
    sled = plant.AddRigidBody(
        "sled",
        SpatialInertia.MakeFromCentralInertia(
            mass, [0.0, 0.0, 0.0], RotationalInertia(0.1, 0.1, 0.1)
        ),
    )
    joint = plant.AddJoint(
        PrismaticJoint("rail", plant.world_frame(), sled.body_frame(), [1.0, 0.0, 0.0])
    )
    plant.AddJointActuator("push", joint)
    plant.Finalize()
    times = np.arange(0.0, duration + 0.5, 0.01)
    a = acceleration * _smooth_step(times, 1.0, 1.0)
    push = builder.AddSystem(
        TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, mass * a[None, :]))
    )
    builder.Connect(push.get_output_port(), plant.get_actuation_input_port())
    expected = None
    if compensate:
        planned = np.vstack([a, 0 * a, 0 * a])
        expected = builder.AddSystem(
            TrajectorySource(PiecewisePolynomial.FirstOrderHold(times, planned))
        ).get_output_port()
    # Ideal, every plant step from the start.
    imu = AddImuAttitudeEstimator(
        builder,
        plant,
        sled.body_frame(),
        ImuNoiseParams(),
        params,
        expected,
        period=PERIOD,
        imu_offset=0.0,
        estimator_offset=0.0,
        integration_step=PERIOD,
        seed=0,
    )
    log = LogVectorOutput(imu.estimator.get_roll_pitch_output_port(), builder, 0.01)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(duration)
    estimate = log.FindLog(simulator.get_context()).data()
    return estimate[:, -1], np.max(np.abs(estimate[1]))


def test_planned_acceleration_is_taken_out_of_the_accelerometer():
    """A level IMU in uniform horizontal acceleration a = 2 m/s^2 (zero
    gyro, specific force [a, 0, g]): without compensation the filter
    mistakes the acceleration for a tilt and settles at pitch -atan(a / g)
    (to 1e-4 rad after 11 s: its double pole at kp / 2 = 1 rad/s); given
    the planned acceleration it ends level (1e-6 rad). On the way it tilts
    at most by the reading's lag: the noise model holds each sample one
    period T, so while the acceleration ramps the reading trails the plan
    by up to T max|a'| (the smoothstep's max|a'| = 1.875 a per second), a
    tilt of at most T max|a'| / g = 3.8e-4 rad, 1/500 of the uncompensated."""
    params = AttitudeEstimatorParams(kp=2.0, ki=1.0, alignment_time=0.5)
    a, duration = 2.0, 13.0
    final, _ = _sled_attitude(a, False, params, duration)
    np.testing.assert_allclose(final, [0.0, -np.arctan(a / GRAVITY)], atol=1e-4)
    final, largest = _sled_attitude(a, True, params, duration)
    np.testing.assert_allclose(final, [0.0, 0.0], atol=1e-6)
    assert largest < PERIOD * 1.875 * a / GRAVITY
