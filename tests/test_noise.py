"""The seeded noise source of the sensor models."""

import numpy as np
import pytest

from zmpwalk.systems.sensors.noise import (
    CounterGaussian,
    SampleIndex,
    white_noise_density,
    white_noise_std,
)


def test_counter_gaussian_is_a_seeded_pure_function():
    """Sample k depends only on (seed, stream, k): repeatable in any order,
    different for another seed, stream or k; the samples are standard normal
    (mean within 0.05, std within 3%) and uncorrelated from one k to the next."""
    a, b = CounterGaussian(7, 1, 12), CounterGaussian(7, 1, 12)
    np.testing.assert_array_equal(a.draw(5), b.draw(5))
    first = a.draw(3)
    a.draw(100)
    np.testing.assert_array_equal(a.draw(3), first)
    assert not np.allclose(CounterGaussian(8, 1, 12).draw(3), first)
    assert not np.allclose(CounterGaussian(7, 2, 12).draw(3), first)
    samples = np.array([a.draw(k) for k in range(3000)])
    assert abs(samples.mean()) < 0.05
    assert samples.std() == pytest.approx(1.0, rel=0.03)
    lag1 = np.corrcoef(samples[:-1].ravel(), samples[1:].ravel())[0, 1]
    assert abs(lag1) < 0.05


def test_draw_range_is_the_samples_stacked():
    """draw_range(first, end) is draw(first), ..., draw(end - 1) stacked."""
    a, b = CounterGaussian(3, 2, 9), CounterGaussian(3, 2, 9)
    expected = np.array([b.draw(k) for k in range(10, 15)])
    np.testing.assert_array_equal(a.draw_range(10, 15), expected)


def test_white_noise_variance_scales_with_one_over_the_period():
    """white_noise_std(n, T) = n / sqrt(2 T) (the Nyquist bandwidth 1 / (2 T)),
    white_noise_density inverts it (1e-12), and the closed form's
    consequence holds: the mean of 5 samples at 1 ms (40,000 such means) has the
    std of one sample at 5 ms (1%)."""
    density = 0.02
    for period in (1e-3, 5e-3, 2.5e-3):
        std = white_noise_std(density, period)
        assert std == pytest.approx(density / np.sqrt(2.0 * period), rel=1e-12)
        assert white_noise_density(std, period) == pytest.approx(density, rel=1e-12)
    fast = CounterGaussian(1, 9, 5)
    means = np.array(
        [white_noise_std(density, 1e-3) * fast.draw(k).mean() for k in range(40_000)]
    )
    assert means.std() == pytest.approx(white_noise_std(density, 5e-3), rel=0.01)


def test_sample_index_counts_samples_from_the_offset():
    """Sample 0 before the offset, k >= 1 from offset + (k - 1) period on;
    a time a rounding error before an instant counts as the instant."""
    index = SampleIndex(0.005, 0.0045)
    assert [index(t) for t in (0.0, 0.0044, 0.0045, 0.0094, 0.0095)] == [0, 0, 1, 1, 2]
    # 0.0045 + 1143 * 0.005 is not 5.7195 in floating point.
    assert index(5.7195) == index(0.0045 + 1143 * 0.005) == 1144
    assert index(np.nextafter(5.7195, 0.0)) == 1144
