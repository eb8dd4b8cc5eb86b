"""The chest IMU's noise model: Drake's Gyroscope and Accelerometer give ideal
readings; `ImuNoise` delivers them at the IMU's output period as a MEMS IMU
would (`TypicalMemsImuNoise`): each sample is the mean of the signal over the
period, with bias, bias drift, white noise and saturation. The attitude
filter that reads them is systems/sensors/attitude_estimator.py.

A MEMS IMU samples internally faster than it delivers and averages (or
integrates: delta angles, delta velocities) down to its output rate. Here the
averaging is exact and runs no Python in the simulation: Drake's
``DiscreteTimeIntegrator`` integrates the ideal signals at the plant's step
(``AddImuNoise``), and `ImuNoise`, a diagram of Drake's primitives,
differences the integrals once per output period. The internal samples are
the integration steps: each carries its own bias and white noise at the
integration step's std, drawn by the step's index (the same draws whatever
the output period), and an output sample is their mean. That mean has the
variance of one sample at the output period (``noise.white_noise_std``).
The noise does not depend on the signal, so its samples are drawn before
the run, up to the run's duration (``imu_noise_table``), and added from a
table.
"""

import dataclasses
import functools
import math

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    Demultiplexer,
    DiscreteTimeIntegrator,
    MatrixGain,
    Multiplexer,
    Saturation,
    TrajectorySource,
    ZeroOrderHold,
)
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.sensors.noise import (
    CounterGaussian,
    white_noise_density,
    white_noise_std,
)

_IMU_NOISE_STREAM = 2  # Philox key word separating the IMU noise from the F/T's


@dataclasses.dataclass
class ImuNoiseParams:
    """Noise, bias and range of the gyro and accelerometer, per axis. When
    the IMU delivers, the step it integrates at and its noise's seed are
    the run's (``ImuNoise``'s period, offset, integration_step and seed).

    Args:
        gyro_noise_density: rad/s/sqrt(Hz), white noise; a sample's std is
            ``noise.white_noise_std`` of it at the output period.
        gyro_bias: rad/s, 3 turn-on biases (the random walk starts here).
        gyro_bias_random_walk: rad/s/sqrt(s), bias drift; after T seconds its
            std is gyro_bias_random_walk sqrt(T).
        gyro_limit: rad/s, saturation.
        accel_noise_density: m/s^2/sqrt(Hz), white noise.
        accel_bias: m/s^2, 3 constant biases.
        accel_limit: m/s^2, saturation.
    """

    gyro_noise_density: float = 0.0
    gyro_bias: list[float] = dataclasses.field(default_factory=lambda: [0.0] * 3)
    gyro_bias_random_walk: float = 0.0
    gyro_limit: float = math.radians(300.0)
    accel_noise_density: float = 0.0
    accel_bias: list[float] = dataclasses.field(default_factory=lambda: [0.0] * 3)
    accel_limit: float = 8 * GRAVITY


def TypicalMemsImuNoise():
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
    )


@dataclasses.dataclass
class ImuNoiseTable:
    """The IMU's noise, sample by sample, drawn before a run.

    Args:
        times: s, (n,) the sample instants t_k = offset + k period.
        noise: (n, 6) what sample k adds to the signals' means over its
            period: [gyro bias b_k + white noise + the bias walk's mean over
            the period (3); accelerometer bias + white noise (3)].
        bias_after: rad/s, (n, 3) the gyro's (true) bias after sample k:
            b_k+1, the bias of the next internal sample.
    """

    times: np.ndarray
    noise: np.ndarray
    bias_after: np.ndarray


def has_random_noise(params) -> bool:
    """Whether ``params`` (ImuNoiseParams) draw any white noise or bias
    walk (biases alone are not random)."""
    return (
        params.gyro_noise_density > 0.0
        or params.gyro_bias_random_walk > 0.0
        or params.accel_noise_density > 0.0
    )


def imu_noise_table(
    params, duration, *, period, offset, integration_step, seed
) -> ImuNoiseTable:
    """The noise of the samples of ``params`` (ImuNoiseParams) delivered
    every ``period`` s from ``offset`` s on, up to ``duration`` (s) and one
    more, by the definition (ImuNoise): sample k covers the m = period / h
    integration steps j = k m, ..., k m + m - 1 (h the ``integration_step``,
    s) and adds mean_j(b_j + sigma_g n_j) and mean_j(b_a + sigma_a n''_j),
    with b_j+1 = b_j + sigma_b sqrt(h) n'_j from the turn-on bias, the
    normals of step j drawn from ``seed`` by j. A sample at t = 0 with an
    offset of 0 covers no step and adds nothing.

    Raises ValueError unless the period is a whole number of integration
    steps and the first sample covers none or a whole period of them.
    """
    p, h = params, integration_step
    m = round(period / h)
    if m < 1 or not math.isclose(m * h, period, rel_tol=1e-9):
        raise ValueError(
            f"ImuNoise period: {period} s is not a whole number of"
            f" integration steps ({h} s)"
        )
    first_steps = math.ceil(offset / h - 1e-6)
    if first_steps not in (0, m):
        raise ValueError(
            f"ImuNoise offset: the first sample at {offset} s covers"
            f" {first_steps} integration steps, neither 0 nor a period's {m}"
        )
    # The instants as the simulator computes them, offset + k period, one
    # past the duration (a sample at its very end is not lost to rounding).
    count = max(1, math.floor((duration - offset) / period) + 2)
    times = offset + np.arange(count) * period
    skip = 1 if first_steps == 0 else 0  # the sample at t = 0 covers no step
    n = len(times) - skip
    walk_std = p.gyro_bias_random_walk * math.sqrt(h)
    stds = np.array(
        [white_noise_std(p.gyro_noise_density, h)] * 3
        + [white_noise_std(p.accel_noise_density, h)] * 3
        + [walk_std] * 3
    )
    if has_random_noise(p):
        gaussian = CounterGaussian(seed, _IMU_NOISE_STREAM, 9)
        normals = gaussian.draw_range(0, n * m).reshape(n, m, 9)
        white, walk, total = np.moveaxis((_mean_weights(m) @ normals) * stds, 1, 0)
    else:
        white = walk = total = np.zeros((n, 9))
    # b_k: the turn-on bias plus the walk's increments of the samples before.
    bias = np.cumsum(np.vstack([p.gyro_bias, total[:, 6:]]), axis=0)
    noise = np.zeros((len(times), 6))
    noise[skip:, :3] = bias[:-1] + white[:, :3] + walk[:, 6:]
    noise[skip:, 3:] = np.asarray(p.accel_bias, dtype=float) + white[:, 3:6]
    bias_after = np.vstack([bias[:skip], bias[1:]])
    return ImuNoiseTable(times, noise, bias_after)


class ImuNoise(Diagram):
    """Delivers the IMU's samples from the integrals of the ideal gyro and
    accelerometer signals: sample k at t_k is the mean over the integration
    steps j since the previous sample of the internal samples, gyro_k =
    clip(mean_j(w_j + b_j + sigma_g n_j)), b_{j+1} = b_j + sigma_b sqrt(h)
    n'_j, accelerometer_k = clip(mean_j(f_j + b_a + sigma_a n''_j)): the
    signals' means are the integrals' increments over the period, sigma are
    the white-noise stds at the integration step h, and the normals n_j are
    drawn by the step's index j = t_j / h.

    A diagram of Drake's primitives: the integrals sampled at t_k and at
    t_k-1 (two zero-order holds in a row), their difference over the period,
    plus the noise of sample k (``imu_noise_table``, from a zero-order-hold
    trajectory), saturated.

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

    Args:
        params: ImuNoiseParams.
        duration: s, how long the IMU runs: its noise is drawn up to then
            (past it the readings are NaN). None for a noise-free IMU (biases
            only), which runs for any time.
        period: s, the output period of both sensors (each sample is the
            mean of the signal over the period before it; a humanoid run's
            control period: ``humanoid_options.run_timing``).
        offset: s, the first sample's time; sample k >= 1 at offset + (k -
            1) period.
        integration_step: s, the step h at which the ideal signals are
            integrated for the means (the plant's step: the signals are
            constant over it).
        seed: int, fixes all the noise; same seed, same samples.
    """

    def __init__(
        self, params=None, duration=None, *, period, offset, integration_step, seed
    ):
        super().__init__()
        p = params or ImuNoiseParams()
        noisy = has_random_noise(p)
        if noisy and duration is None:
            raise ValueError("ImuNoise: a noisy IMU needs the run's duration")
        # Noise-free, two samples give the biases (held for ever after).
        horizon = offset + period if duration is None else duration
        self._table = imu_noise_table(
            p,
            horizon,
            period=period,
            offset=offset,
            integration_step=integration_step,
            seed=seed,
        )
        self._period = period
        self._turn_on_bias = np.array(p.gyro_bias, dtype=float)
        builder = DiagramBuilder()
        integrals = builder.AddNamedSystem("integrals", Multiplexer([3, 3]))
        sampled, previous = (
            builder.AddNamedSystem(name, ZeroOrderHold(period, 6, offset))
            for name in ("integrals_at_sample", "integrals_at_previous_sample")
        )
        both = builder.AddNamedSystem("both_samples", Multiplexer([6, 6]))
        eye = np.eye(6) / period
        mean = builder.AddNamedSystem(
            "mean_over_period", MatrixGain(np.hstack([eye, -eye]))
        )
        noise = builder.AddNamedSystem(
            "noise_table", TrajectorySource(self._noise_trajectory(noisy))
        )
        reading = builder.AddNamedSystem("mean_plus_noise", Adder(2, 6))
        limits = np.repeat([p.gyro_limit, p.accel_limit], 3)
        saturation = builder.AddNamedSystem("saturation", Saturation(-limits, limits))
        split = builder.AddNamedSystem("gyro_accelerometer", Demultiplexer([3, 3]))
        for output, input in (
            (integrals.get_output_port(), sampled.get_input_port()),
            (sampled.get_output_port(), previous.get_input_port()),
            (sampled.get_output_port(), both.get_input_port(0)),
            (previous.get_output_port(), both.get_input_port(1)),
            (both.get_output_port(), mean.get_input_port()),
            (mean.get_output_port(), reading.get_input_port(0)),
            (noise.get_output_port(), reading.get_input_port(1)),
            (reading.get_output_port(), saturation.get_input_port()),
            (saturation.get_output_port(), split.get_input_port()),
        ):
            builder.Connect(output, input)
        names = ("angular_velocity_integral", "specific_force_integral")
        for i, name in enumerate(names):
            builder.ExportInput(integrals.get_input_port(i), name)
        for i, name in enumerate(("gyro", "accelerometer")):
            builder.ExportOutput(split.get_output_port(i), name)
        builder.BuildInto(self)

    def _noise_trajectory(self, noisy):
        """The table as a zero-order hold: zeros before the first sample,
        then each sample's noise from its instant on; NaN a period past the
        last, or, noise-free, the biases for ever."""
        times, noise = self._table.times, self._table.noise
        end = times[-1] + self._period
        tail = np.full((2, 6), np.nan) if noisy else np.vstack([noise[-1]] * 2)
        times = np.concatenate([[0.0], times, [end, end + self._period]])
        values = np.vstack([np.zeros(6), noise, tail])
        start = 1 if times[1] == 0.0 else 0  # a sample at t = 0
        return PiecewisePolynomial.ZeroOrderHold(times[start:], values[start:].T)

    def get_angular_velocity_integral_input_port(self):
        return self.GetInputPort("angular_velocity_integral")

    def get_specific_force_integral_input_port(self):
        return self.GetInputPort("specific_force_integral")

    def get_gyro_output_port(self):
        return self.GetOutputPort("gyro")

    def get_accelerometer_output_port(self):
        return self.GetOutputPort("accelerometer")

    def get_gyro_bias(self, context):
        """rad/s, the sensor's current (true) gyro bias, for tests: the
        turn-on bias before the first sample, then the bias after the last
        sample at or before the context's time."""
        table = self._table
        k = np.searchsorted(table.times, context.get_time(), side="right") - 1
        return (table.bias_after[k] if k >= 0 else self._turn_on_bias).copy()


@functools.cache
def _mean_weights(m):
    """(3, m) weights of m internal samples n_j: row 0 their mean, row 1 the
    mean over j of the sum of n_i for i < j (a random walk's mean over the
    samples, from its value at the first), row 2 their sum."""
    j = np.arange(m)
    return np.stack([np.full(m, 1.0 / m), (m - 1 - j) / m, np.ones(m)])


def AddImuNoise(
    builder,
    angular_velocity_port,
    specific_force_port,
    params=None,
    duration=None,
    *,
    period,
    offset,
    integration_step,
    seed,
):
    """Adds ImuNoise ("imu_noise", running for ``duration`` s: None if it is
    noise-free; delivering every ``period`` s from ``offset`` s on, its
    noise from ``seed``) fed the integrals of the ideal
    ``angular_velocity_port`` (rad/s) and ``specific_force_port`` (m/s^2),
    each integrated by a DiscreteTimeIntegrator at ``integration_step`` (s)
    ("imu_angular_velocity_integral", "imu_specific_force_integral").
    Returns the ImuNoise."""
    noise = builder.AddNamedSystem(
        "imu_noise",
        ImuNoise(
            params,
            duration,
            period=period,
            offset=offset,
            integration_step=integration_step,
            seed=seed,
        ),
    )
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
            name, DiscreteTimeIntegrator(3, integration_step)
        )
        builder.Connect(port, integrator.get_input_port())
        builder.Connect(integrator.get_output_port(), target)
    return noise
