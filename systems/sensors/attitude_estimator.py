"""Trunk attitude from the chest IMU: a complementary filter for roll and
pitch, and `AddImuAttitudeEstimator`, which wires Drake's gyroscope and
accelerometer through the noise model (systems/sensors/imu_noise.py) into it.

Kaynov, Souères, Pierro and Balaguer, "A practical decoupled stabilizer for
joint-position controlled humanoid robots", Sec. V: "The 3-axis Gyro and
Accelerometer provide the measurements of the angular position and angular
velocity of the upper body (trunk) ... in the frontal and sagittal planes (Roll
and Pitch)". The paper gives no estimator; `AttitudeEstimator` is the explicit
complementary filter of Mahony, Hamel and Pflimlin, "Nonlinear complementary
filters on the special orthogonal group" (IEEE TAC 2008), reduced to the
gravity direction, with a gyro-bias integrator and a static alignment at
start-up.

Filter. Let v = R_SW e_z be world "up" in the IMU frame S. The gyro measures
w_m = w_WS_S + b + noise; the accelerometer the specific force f = R_SW (a_WS -
g_W), which is g v at rest, so v_a = f / |f| measures v up to a_WS / g. With
e = v_a x v_hat,

    v_hat' = v_hat x (w_m - b_hat + kp e),      b_hat' = -ki e.

Per small-angle axis the error obeys s^2 + kp s + ki: a constant gyro bias is
removed, gyro noise is low-passed, and an acceleration disturbance d = a / g
(rad) leaks through (kp s + ki) / (s^2 + kp s + ki), about kp / w above the
corner. Walking has ~1 m/s^2 (d ~ 5.8 deg) at 0.6-1.3 Hz, so kp = 0.1 rad/s
leaks ~0.15 deg at 0.6 Hz; ki = kp^2 / 4 makes it critically damped. A bias
loop this slow (tens of seconds) cannot learn a turn-on bias of ~0.5 deg/s in
time (without help the synthetic walk's error is ~2 deg RMS), hence the
alignment: for `alignment_time` (after `alignment_delay`, while a robot put
down settles) the robot is assumed still, b_hat is the mean gyro reading
and the tilt follows the accelerometer faster (gain 1 / (n period) at
sample n, a running mean, until it falls to `alignment_kp`).
Roll and pitch are those of Drake's RollPitchYaw of R_WS (R = Rz Ry Rx):
roll = atan2(v_y, v_z), pitch = atan2(-v_x, sqrt(v_y^2 + v_z^2)); yaw is not
observed. An accelerometer bias b_a tilts the estimate by b_a / g directly
(0.2 deg is 34 mm/s^2): it must be calibrated, the filter cannot see it.
"""

import dataclasses
import math

import numpy as np
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import Adder, Gain
from pydrake.systems.sensors import Accelerometer, Gyroscope

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.sensors.imu_noise import AddImuNoise, ImuNoise


@dataclasses.dataclass
class AttitudeEstimatorParams:
    """Args:
    kp: rad/s, accelerometer correction gain: the corner of the tilt
        low-pass. Walking accelerations leak as about kp / w of a / g.
    ki: 1/s^2, gyro-bias integrator gain; kp^2 / 4 is critically damped.
    alignment_time: s, static alignment over the first samples after the
        estimator starts or its state is reset (the robot must stand still):
        gyro bias = mean gyro reading, tilt corrected with gain 1 / (n
        period) at sample n, then alignment_kp. 0 skips it, starting from
        the first accelerometer sample and initial_gyro_bias.
    alignment_kp: rad/s, accelerometer correction gain while aligning.
    alignment_delay: s after the start before the alignment begins; until
        then the output is the accelerometer's tilt and the gyro is not
        averaged. A robot put down on its feet sways for a while (the
        humanoid at its bushing mode, ~2 Hz, for ~1.5 s): the mean gyro
        reading over a window is then the mean sway rate (theta(T) -
        theta(0)) / T, not the bias, and that error integrates into a drift
        of the estimate once the alignment ends.
    initial_gyro_bias: rad/s, 3 values, used when alignment_time is 0.
    accel_gate: m/s^2, corrections are skipped while the specific force's
        norm differs from gravity by more (foot impacts).

    When it updates is the run's (``AttitudeEstimator``'s period and offset).
    """

    kp: float = 0.1
    ki: float = 0.0025
    alignment_time: float = 1.0
    alignment_kp: float = 5.0
    alignment_delay: float = 0.0
    initial_gyro_bias: list[float] = dataclasses.field(
        default_factory=lambda: [0.0] * 3
    )
    accel_gate: float = 3.0


class AttitudeEstimator(LeafSystem):
    """Roll and pitch of the IMU frame from gyro and accelerometer (see the
    module docstring for the filter and its gains).

    .. pydrake_system::

        name: AttitudeEstimator
        input_ports:
        - gyro
        - accelerometer
        output_ports:
        - roll_pitch
        - angular_velocity
        - gyro_bias

    gyro: rad/s in S. accelerometer: m/s^2 in S. roll_pitch: [roll, pitch],
    rad. angular_velocity: bias-corrected gyro, rad/s in S. gyro_bias: the
    estimate, rad/s. The outputs lag the inputs by one update.

    Args:
        params: AttitudeEstimatorParams.
        gravity: m/s^2, the magnitude of gravity, for the accelerometer gate
            (AddImuAttitudeEstimator takes it from the plant).
        period: s, the update period (the IMU's).
        offset: s, the first update's time (after the IMU's sample it reads).
    """

    def __init__(self, params=None, gravity=GRAVITY, *, period, offset):
        super().__init__()
        p = params or AttitudeEstimatorParams()
        self._p = p
        self._period = period
        self._gravity = float(gravity)
        self._alignment_samples = round(p.alignment_time / period)
        self._alignment_delay = p.alignment_delay - 0.5 * period
        self._gyro_port = self.DeclareVectorInputPort("gyro", 3)
        self._accel_port = self.DeclareVectorInputPort("accelerometer", 3)
        self._attitude_group = self.DeclareDiscreteState(2)
        self._rate_group = self.DeclareDiscreteState(3)
        # [v_hat (3), sum of gyro (3), alignment samples, started]
        filter_state = np.zeros(8)
        filter_state[2] = 1.0
        self._filter_group = self.DeclareDiscreteState(filter_state)
        self._bias_group = self.DeclareDiscreteState(
            np.array(p.initial_gyro_bias, dtype=float)
        )
        self._roll_pitch_port = self.DeclareStateOutputPort(
            "roll_pitch", self._attitude_group
        )
        self._rate_port = self.DeclareStateOutputPort(
            "angular_velocity", self._rate_group
        )
        self._bias_port = self.DeclareStateOutputPort("gyro_bias", self._bias_group)
        self.DeclarePeriodicDiscreteUpdateEvent(period, offset, self._update)

    def get_gyro_input_port(self):
        return self._gyro_port

    def get_accelerometer_input_port(self):
        return self._accel_port

    def get_roll_pitch_output_port(self):
        return self._roll_pitch_port

    def get_angular_velocity_output_port(self):
        return self._rate_port

    def get_gyro_bias_output_port(self):
        return self._bias_port

    def _update(self, context, discrete_state):
        p = self._p
        x = discrete_state.get_mutable_value(self._filter_group)
        b = discrete_state.get_mutable_value(self._bias_group)
        # Python floats: numpy's scalars would cost more than the arithmetic.
        wx, wy, wz = self._gyro_port.Eval(context).tolist()
        fx, fy, fz = self._accel_port.Eval(context).tolist()
        vx, vy, vz, sx, sy, sz, n, started = x.tolist()
        bx, by, bz = b.tolist()
        norm_f = math.sqrt(fx * fx + fy * fy + fz * fz)
        if context.get_time() < self._alignment_delay:
            # Not started (x[7] stays 0): the accelerometer's tilt.
            if norm_f > 0.0:
                vx, vy, vz = fx / norm_f, fy / norm_f, fz / norm_f
            x[:3] = (vx, vy, vz)
            self._output(discrete_state, (vx, vy, vz), (wx - bx, wy - by, wz - bz))
            return
        aligning = n < self._alignment_samples
        if aligning:
            sx, sy, sz, n = sx + wx, sy + wy, sz + wz, n + 1.0
            bx, by, bz = sx / n, sy / n, sz / n
        if started == 0.0:  # first sample: start level with the accelerometer
            started = 1.0
            if norm_f > 0.0:
                vx, vy, vz = fx / norm_f, fy / norm_f, fz / norm_f
        else:
            ex = ey = ez = 0.0
            if norm_f > 0.0 and abs(norm_f - self._gravity) < p.accel_gate:
                ax, ay, az = fx / norm_f, fy / norm_f, fz / norm_f
                ex, ey, ez = ay * vz - az * vy, az * vx - ax * vz, ax * vy - ay * vx
            dt = self._period
            # 1/n: a running mean of the first samples, then alignment_kp.
            kp = max(p.alignment_kp, 1.0 / (n * dt)) if aligning else p.kp
            ki_dt = 0.0 if aligning else p.ki * dt
            ux = (wx - bx) + kp * ex
            uy = (wy - by) + kp * ey
            uz = (wz - bz) + kp * ez
            bx, by, bz = bx - ki_dt * ex, by - ki_dt * ey, bz - ki_dt * ez
            vx, vy, vz = (
                vx + dt * (vy * uz - vz * uy),
                vy + dt * (vz * ux - vx * uz),
                vz + dt * (vx * uy - vy * ux),
            )
            norm_v = math.sqrt(vx * vx + vy * vy + vz * vz)
            vx, vy, vz = vx / norm_v, vy / norm_v, vz / norm_v
        x[:] = (vx, vy, vz, sx, sy, sz, n, started)
        b[:] = (bx, by, bz)
        self._output(discrete_state, (vx, vy, vz), (wx - bx, wy - by, wz - bz))

    def _output(self, discrete_state, v, rate):
        """Writes the roll and pitch of the gravity direction ``v`` and the
        bias-corrected ``rate``."""
        vx, vy, vz = v
        discrete_state.get_mutable_value(self._attitude_group)[:] = (
            math.atan2(vy, vz),
            math.atan2(-vx, math.sqrt(vy * vy + vz * vz)),
        )
        discrete_state.get_mutable_value(self._rate_group)[:] = rate


@dataclasses.dataclass
class ImuAttitude:
    """What AddImuAttitudeEstimator made."""

    gyroscope: Gyroscope
    accelerometer: Accelerometer
    noise: ImuNoise
    estimator: AttitudeEstimator


def AddImuAttitudeEstimator(
    builder,
    plant,
    imu_frame,
    noise_params=None,
    estimator_params=None,
    expected_acceleration_port=None,
    duration=None,
    *,
    period,
    imu_offset,
    estimator_offset,
    integration_step,
    seed,
):
    """Adds Drake's Gyroscope and Accelerometer at `imu_frame` (a frame fixed to
    a body, e.g. HumanoidHandles.imu_frame), the IMU's noise model
    (``imu_noise.AddImuNoise``: the signals integrated at the plant's step,
    ImuNoise) and AttitudeEstimator, wired to `plant`'s body pose, velocity
    and acceleration ports. Systems are named "imu_gyroscope",
    "imu_accelerometer", "imu_noise" and "attitude_estimator". Both deliver
    every ``period`` s; give the estimator an offset after the noise
    model's: it then reads each IMU sample as soon as it is taken.

    Args:
        expected_acceleration_port: an output port of the IMU's planned
            translational acceleration a_WS (m/s^2, world axes), or None. It
            is subtracted from the accelerometer's signal ("imu_planned_motion")
            before the IMU averages it, so the motion the pattern plans does
            not leak into the tilt estimate (``AttitudeEstimator``: a / g
            leaks through at kp / w). The subtraction is in the sensor's
            axes, which equal the world's while the IMU stays level and
            faces +x, as it does in the pattern; what leaks is then only the
            unplanned acceleration.
        duration: s, how long the IMU runs (``ImuNoise``; None if it is
            noise-free).
        period: s, the IMU's output period and the estimator's update period.
        imu_offset: s, the IMU's first sample (``ImuNoise``'s offset).
        estimator_offset: s, the estimator's first update.
        integration_step: s, the step the IMU integrates the ideal signals
            at (``ImuNoise``).
        seed: int, the IMU's noise seed.
    """
    body = imu_frame.body()
    X_BS = imu_frame.GetFixedPoseInBodyFrame()
    g_W = plant.gravity_field().gravity_vector()
    gyroscope = builder.AddNamedSystem("imu_gyroscope", Gyroscope(body, X_BS))
    accelerometer = builder.AddNamedSystem(
        "imu_accelerometer", Accelerometer(body, X_BS, g_W)
    )
    estimator = builder.AddNamedSystem(
        "attitude_estimator",
        AttitudeEstimator(
            estimator_params,
            gravity=np.linalg.norm(g_W),
            period=period,
            offset=estimator_offset,
        ),
    )
    for sensor in (gyroscope, accelerometer):
        builder.Connect(
            plant.get_body_poses_output_port(), sensor.get_body_poses_input_port()
        )
        builder.Connect(
            plant.get_body_spatial_velocities_output_port(),
            sensor.get_body_velocities_input_port(),
        )
    builder.Connect(
        plant.get_body_spatial_accelerations_output_port(),
        accelerometer.get_body_accelerations_input_port(),
    )
    specific_force = accelerometer.get_measurement_output_port()
    if expected_acceleration_port is not None:
        planned = builder.AddNamedSystem("imu_planned_motion", Adder(2, 3))
        negate = builder.AddNamedSystem("imu_planned_acceleration", Gain(-1.0, 3))
        builder.Connect(expected_acceleration_port, negate.get_input_port())
        builder.Connect(specific_force, planned.get_input_port(0))
        builder.Connect(negate.get_output_port(), planned.get_input_port(1))
        specific_force = planned.get_output_port()
    noise = AddImuNoise(
        builder,
        gyroscope.get_measurement_output_port(),
        specific_force,
        noise_params,
        duration,
        period=period,
        offset=imu_offset,
        integration_step=integration_step,
        seed=seed,
    )
    builder.Connect(noise.get_gyro_output_port(), estimator.get_gyro_input_port())
    builder.Connect(
        noise.get_accelerometer_output_port(), estimator.get_accelerometer_input_port()
    )
    return ImuAttitude(gyroscope, accelerometer, noise, estimator)
