"""The chest IMU's noise model: Drake's Gyroscope and Accelerometer give ideal
readings; `ImuNoise` delivers them at the IMU's output period as a MEMS IMU
would (`TypicalMemsImuNoise`): each sample is the mean of the signal over the
period, with bias, bias drift, white noise and saturation. The attitude
filter that reads them is systems/sensors/attitude_estimator.py.

A MEMS IMU samples internally faster than it delivers and averages (or
integrates: delta angles, delta velocities) down to its output rate. Here the
averaging is exact and costs no Python at the plant's rate: Drake's
``DiscreteTimeIntegrator`` integrates the ideal signals at the plant's step
(``AddImuNoise``), and `ImuNoise` differences the integrals once per output
period. The internal samples are the integration steps: each carries its
own bias and white noise at the integration step's std, drawn by the
step's index (the same draws whatever the output period), and an output
sample is their mean. That mean has the variance of one sample at the
output period (``noise.white_noise_std``).
"""

import dataclasses
import functools
import math

import numpy as np
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import DiscreteTimeIntegrator

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.sensors.noise import (
    DeclareGaussianScratch,
    white_noise_density,
    white_noise_std,
)

_IMU_NOISE_STREAM = 2  # Philox key word separating the IMU noise from the F/T's


@dataclasses.dataclass
class ImuNoiseParams:
    """Noise, bias and range of the gyro and accelerometer, per axis.

    Args:
        period: s, output period of both sensors (each sample is the mean
            of the signal over the period before it).
        offset: s, the first sample's time; sample k >= 1 at offset + (k -
            1) period.
        integration_step: s, the step at which the ideal signals are
            integrated for the means (the plant's step: the signals are
            constant over it).
        gyro_noise_density: rad/s/sqrt(Hz), white noise; a sample's std is
            ``noise.white_noise_std`` of it at ``period``.
        gyro_bias: rad/s, 3 turn-on biases (the random walk starts here).
        gyro_bias_random_walk: rad/s/sqrt(s), bias drift; after T seconds its
            std is gyro_bias_random_walk sqrt(T).
        gyro_limit: rad/s, saturation.
        accel_noise_density: m/s^2/sqrt(Hz), white noise.
        accel_bias: m/s^2, 3 constant biases.
        accel_limit: m/s^2, saturation.
        seed: fixes all the noise; same seed, same samples.
    """

    period: float = 1e-3
    offset: float = 0.0
    integration_step: float = 1e-3
    gyro_noise_density: float = 0.0
    gyro_bias: list[float] = dataclasses.field(default_factory=lambda: [0.0] * 3)
    gyro_bias_random_walk: float = 0.0
    gyro_limit: float = math.radians(300.0)
    accel_noise_density: float = 0.0
    accel_bias: list[float] = dataclasses.field(default_factory=lambda: [0.0] * 3)
    accel_limit: float = 8 * GRAVITY
    seed: int = 0


def TypicalMemsImuNoise(seed=0):
    """A consumer-grade MEMS IMU, gyro uncalibrated, accelerometer
    calibrated: gyro 0.0045 deg/s/sqrt(Hz) (0.1 deg/s per sample at 1 kHz)
    with turn-on biases of ~0.5 deg/s and a 1e-3 deg/s/sqrt(s) drift;
    accelerometer 0.0036 m/s^2/sqrt(Hz), about 360 ug/sqrt(Hz) (0.08 m/s^2
    per sample at 1 kHz)."""
    return ImuNoiseParams(
        gyro_noise_density=white_noise_density(math.radians(0.1), 1e-3),
        gyro_bias=np.deg2rad([0.5, -0.4, 0.3]).tolist(),
        gyro_bias_random_walk=math.radians(1e-3),
        accel_noise_density=white_noise_density(0.08, 1e-3),
        seed=seed,
    )


class ImuNoise(LeafSystem):
    """Delivers the IMU's samples from the integrals of the ideal gyro and
    accelerometer signals: sample k at t_k is the mean over the integration
    steps j since the previous sample of the internal samples, gyro_k =
    clip(mean_j(w_j + b_j + sigma_g n_j)), b_{j+1} = b_j + sigma_b sqrt(h)
    n'_j, accelerometer_k = clip(mean_j(f_j + b_a + sigma_a n''_j)): the
    signals' means are the integrals' increments over the time they cover,
    sigma are the white-noise stds at the integration step h, and the
    normals n_j are drawn by the step's index j = t_j / h.

    .. pydrake_system::

        name: ImuNoise
        input_ports:
        - angular_velocity_integral
        - specific_force_integral
        output_ports:
        - gyro
        - accelerometer

    angular_velocity_integral: the integral of w_WS_S (Gyroscope), rad.
    specific_force_integral: the integral of R_SW (a_WS - g_W)
    (Accelerometer), m/s. Outputs (rad/s, m/s^2) hold the last sample, zeros
    before the first.
    """

    def __init__(self, params=None):
        super().__init__()
        p = params or ImuNoiseParams()
        h = p.integration_step
        self._integration_step = h
        walk_std = p.gyro_bias_random_walk * math.sqrt(h)
        self._stds = np.array(
            [white_noise_std(p.gyro_noise_density, h)] * 3
            + [white_noise_std(p.accel_noise_density, h)] * 3
            + [walk_std] * 3
        )
        self._accel_bias = np.array(p.accel_bias, dtype=float)
        self._limits = (p.gyro_limit, p.accel_limit)
        self._has_noise = bool(np.any(self._stds > 0.0))
        self._angular_velocity_port = self.DeclareVectorInputPort(
            "angular_velocity_integral", 3
        )
        self._specific_force_port = self.DeclareVectorInputPort(
            "specific_force_integral", 3
        )
        self._gyro_group = self.DeclareDiscreteState(3)
        self._accel_group = self.DeclareDiscreteState(3)
        self._bias_group = self.DeclareDiscreteState(np.array(p.gyro_bias, float))
        # [the two integrals at the last sample (6), the time they cover]
        self._last_group = self.DeclareDiscreteState(7)
        self._gyro_port = self.DeclareStateOutputPort("gyro", self._gyro_group)
        self._accel_port = self.DeclareStateOutputPort(
            "accelerometer", self._accel_group
        )
        self._gaussian = DeclareGaussianScratch(self, p.seed, _IMU_NOISE_STREAM, 9)
        self.DeclarePeriodicDiscreteUpdateEvent(p.period, p.offset, self._sample)

    def get_angular_velocity_integral_input_port(self):
        return self._angular_velocity_port

    def get_specific_force_integral_input_port(self):
        return self._specific_force_port

    def get_gyro_output_port(self):
        return self._gyro_port

    def get_accelerometer_output_port(self):
        return self._accel_port

    def get_gyro_bias(self, context):
        """rad/s, the sensor's current (true) gyro bias, for tests."""
        return context.get_discrete_state(self._bias_group).CopyToVector()

    def _sample(self, context, discrete_state):
        t = context.get_time()
        last = discrete_state.get_mutable_vector(self._last_group).get_mutable_value()
        # The integrals hold the integration steps before t (the integrators
        # update at t too, after this reads them).
        h = self._integration_step
        covered = h * math.ceil(t / h - 1e-6)
        last_covered = last[6]
        elapsed = covered - last_covered
        if elapsed <= 0.0:  # a sample at the start: no signal averaged yet
            return
        gyro = discrete_state.get_mutable_vector(self._gyro_group).get_mutable_value()
        accel = discrete_state.get_mutable_vector(self._accel_group).get_mutable_value()
        bias = discrete_state.get_mutable_vector(self._bias_group).get_mutable_value()
        w_integral = self._angular_velocity_port.Eval(context)
        f_integral = self._specific_force_port.Eval(context)
        np.subtract(w_integral, last[:3], out=gyro)
        np.subtract(f_integral, last[3:6], out=accel)
        gyro /= elapsed
        accel /= elapsed
        last[:3], last[3:6], last[6] = w_integral, f_integral, covered
        accel += self._accel_bias
        if self._has_noise:
            # The internal samples j of the steps covered, each with its own
            # bias b_j = b_first + the walk's increments before j; their mean
            # noise and bias are added to the means (one product:
            # ``_mean_weights``).
            first, end = round(last_covered / h), round(covered / h)
            normals = self._gaussian.Eval(context).draw_range(first, end)
            white, walk, total = (_mean_weights(end - first) @ normals) * self._stds
            gyro += bias + white[:3] + walk[6:]
            accel += white[3:6]
            bias += total[6:]
        else:
            gyro += bias
        # np.minimum/maximum: np.clip costs several us on 3 entries.
        gyro_limit, accel_limit = self._limits
        np.minimum(gyro, gyro_limit, out=gyro)
        np.maximum(gyro, -gyro_limit, out=gyro)
        np.minimum(accel, accel_limit, out=accel)
        np.maximum(accel, -accel_limit, out=accel)


@functools.cache
def _mean_weights(m):
    """(3, m) weights of m internal samples n_j: row 0 their mean, row 1 the
    mean over j of the sum of n_i for i < j (a random walk's mean over the
    samples, from its value at the first), row 2 their sum."""
    j = np.arange(m)
    return np.stack([np.full(m, 1.0 / m), (m - 1 - j) / m, np.ones(m)])


def AddImuNoise(builder, angular_velocity_port, specific_force_port, params=None):
    """Adds ImuNoise ("imu_noise") fed the integrals of the ideal
    ``angular_velocity_port`` (rad/s) and ``specific_force_port`` (m/s^2),
    each integrated by a DiscreteTimeIntegrator at the params'
    integration_step ("imu_angular_velocity_integral",
    "imu_specific_force_integral"). Returns the ImuNoise."""
    params = params or ImuNoiseParams()
    noise = builder.AddNamedSystem("imu_noise", ImuNoise(params))
    for name, port, target in (
        (
            "imu_angular_velocity_integral",
            angular_velocity_port,
            noise.get_angular_velocity_integral_input_port(),
        ),
        (
            "imu_specific_force_integral",
            specific_force_port,
            noise.get_specific_force_integral_input_port(),
        ),
    ):
        integrator = builder.AddNamedSystem(
            name, DiscreteTimeIntegrator(3, params.integration_step)
        )
        builder.Connect(port, integrator.get_input_port())
        builder.Connect(integrator.get_output_port(), target)
    return noise
