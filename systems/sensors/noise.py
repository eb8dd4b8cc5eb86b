"""Seeded sensor noise: reproducible by seed, with no hidden global state,
and the white-noise level of a sensor sampled at a given period.

Drake's RandomSource seeds each instance from a process-wide counter (pydrake
1.51 has no per-instance seed), so the sensors draw from a counter-based
generator instead: sample k of (seed, stream) is the same whatever the order
of calls, contexts or systems.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import ValueProducer


def white_noise_std(density, period):
    """Per-sample std of white noise of one-sided density ``density`` (unit
    per sqrt(Hz)) read at ``period`` (s) through the Nyquist bandwidth B =
    1 / (2 period): density sqrt(B).

    Its variance density^2 / (2 period) scales with 1 / period: the mean of
    n samples of period h, which a sensor delivering every n h averages, has
    the variance of one sample of period n h. The integral of the noise
    therefore grows as density sqrt(T / 2) whatever the period (an angle
    random walk for a gyro).
    """
    return float(density) / math.sqrt(2.0 * period)


def white_noise_density(std, period):
    """The density (unit per sqrt(Hz)) of white noise whose samples at
    ``period`` (s) have std ``std``: the inverse of white_noise_std."""
    return float(std) * math.sqrt(2.0 * period)


def sample_offset(period, plant_step):
    """s, the first sample time of a sensor delivering every ``period`` (s)
    to a controller ticking at multiples of it: half a plant step (s) before
    the tick, between two plant steps, so that the sample reads the last
    step's outputs however the event times round."""
    return period - 0.5 * plant_step


class SampleIndex:
    """The sample a time falls in, for a sensor sampled every ``period`` (s)
    from ``offset`` (s) on: 0 before the offset (the start), k >= 1 from
    offset + (k - 1) period on. A time within a millionth of a period before
    a sample instant counts as the instant (the simulator's event times
    carry rounding)."""

    def __init__(self, period, offset=0.0):
        self.period, self.offset = float(period), float(offset)

    def __call__(self, t) -> int:
        n = (t - self.offset) / self.period + 1e-6
        return 0 if n < 0.0 else math.floor(n) + 1


class CounterGaussian:
    """Standard normal vectors as a pure function of (seed, stream, sample index).

    Philox keyed by (seed, stream) is set to counter (0, index, 0, 0) before
    each draw, so sample k is the same whatever the order of calls, contexts or
    systems, and nothing needs carrying from one step to the next. An instance
    is scratch (its generator state is overwritten on every draw); systems keep
    theirs in a cache entry (`DeclareGaussianScratch`).
    """

    def __init__(self, seed, stream, size):
        self.size = size
        self._bit_generator = np.random.Philox(key=[int(seed), int(stream)])
        self._generator = np.random.Generator(self._bit_generator)
        self._state = self._bit_generator.state
        self._counter = self._state["state"]["counter"]

    def draw(self, index):
        """The `size` standard normals of sample `index` (a non-negative int)."""
        self._counter[:] = (0, index, 0, 0)
        self._state["buffer_pos"] = 4  # empty buffer: start at the counter
        self._state["has_uint32"] = 0
        self._bit_generator.state = self._state
        return self._generator.standard_normal(self.size)

    def draw_range(self, first, end):
        """The samples first, ..., end - 1 (end > first) as the rows of an
        (end - first, size) array."""
        return np.array([self.draw(k) for k in range(first, end)])


def DeclareGaussianScratch(system, seed, stream, size):
    """A cache entry holding `system`'s CounterGaussian (one per context)."""
    return system.DeclareCacheEntry(
        "gaussian_scratch",
        ValueProducer(
            allocate=lambda: AbstractValue.Make(CounterGaussian(seed, stream, size)),
            calc=lambda context, value: None,
        ),
        {system.nothing_ticket()},
    )
