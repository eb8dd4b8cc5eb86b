"""Kim's convolution-sum generator checked against the ZMP equation
u = x - x''/lambda^2 (Kim eq. 3), its step response (eq. 10) and the
discrete Green's function."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from zmpwalk.systems.pattern import convolution
from zmpwalk.systems.pattern.com_pattern import zmp_error
from zmpwalk.systems.pattern.convolution import (
    ConvolutionGenerator,
    convolution_offline,
    convolution_online,
    future_term,
    kernel,
    past_term,
)
from zmpwalk.systems.planning.scenario import load_scenario, parse_scenario
from zmpwalk.systems.planning.zmp_reference import ZmpReference, ZmpReferenceSource

Z, G, T = 0.814, 9.81, 0.005
LAM = np.sqrt(G / Z)


def step_response(t, t0):
    return convolution.step_response(t, t0, Z, G)


def kim_reference(dt=T, **changes):
    s = load_scenario("kim-three-steps")
    for k, v in changes.items():
        setattr(s, k, v)
    s.dt = dt
    r = ZmpReference.FromScenario(s)
    t = r.sample_times(dt)
    return s, t, r.Evaluate(t)


def test_eq10_solves_the_zmp_equation():
    """Eq. 10 is continuous with its derivative at t0 (eqs. 11-12) and its
    ZMP, by the ODE, is the unit step (eq. 13)."""
    t0, eps = 0.3, 1e-6
    for t in (0.1, 0.29, 0.31, 0.6):
        x = step_response(np.array([t - eps, t, t + eps]), t0)
        xdd = (x[0] - 2 * x[1] + x[2]) / eps**2
        assert x[1] - xdd / LAM**2 == pytest.approx(float(t >= t0), abs=1e-4)
    left, right = step_response(np.array([t0 - 1e-12, t0]), t0)
    assert left == pytest.approx(0.5) and right == pytest.approx(0.5)


def test_discrete_step_response_equals_eq10():
    """Kim's kernel comes from differences of the sampled step response
    (eq. 19) shifted half a sample (eq. 20), so convolving a sampled unit step
    gives eq. 10 with the step half a sample before its first sample: exactly
    before the step, and offset by cosh(lambda T / 2) - 1 after it (the centre
    tap is not a step-response difference)."""
    t = T * np.arange(2000)
    u = np.zeros((2000, 1))
    u[1000:] = 1.0
    c, r, _ = kernel("kim", T, Z, G)
    x = (past_term(u, c, r) + future_term(u, c, r))[:, 0]
    expected = step_response(t, t[1000] - 0.5 * T)
    offset = np.where(t >= t[1000], np.cosh(0.5 * LAM * T) - 1.0, 0.0)
    np.testing.assert_allclose(x, expected + offset, atol=1e-12)


@pytest.mark.parametrize("kind", ["kim", "exact"])
def test_impulse_response_symmetric_and_normalised(kind):
    """h[n] = h[-n] (eq. 21), h[n+1] = r h[n] (eq. 22); Kim's kernel sums to
    cosh(lambda T / 2) = 1 + O((lambda T)^2), the exact kernel to 1."""
    n = np.arange(-3000, 3001)
    c, r, _ = kernel(kind, T, Z, G)
    h = c * r ** np.abs(n)
    np.testing.assert_array_equal(h, h[::-1])
    np.testing.assert_allclose(h[3001:] / h[3000:-1], r)
    a = LAM * T
    if kind == "kim":
        assert c == pytest.approx(0.5 * (np.exp(a) - 1) * np.exp(-a / 2), rel=1e-14)
        assert h.sum() == pytest.approx(np.cosh(a / 2), rel=1e-12)
        assert abs(h.sum() - 1) < a**2 / 8 * 1.01
    else:
        assert h.sum() == pytest.approx(1.0, abs=1e-12)


def test_exact_kernel_is_the_discrete_greens_function():
    """The exact kernel applied to the sampled ZMP operator gives a unit
    impulse: L h = delta with L x = x - second_difference(x) / (lambda T)^2."""
    n = np.arange(-2000, 2001)
    c, r, _ = kernel("exact", T, Z, G)
    h = c * r ** np.abs(n)
    lh = h[1:-1] - (h[2:] - 2 * h[1:-1] + h[:-2]) / (LAM * T) ** 2
    delta = np.zeros_like(lh)
    delta[1999] = 1.0
    np.testing.assert_allclose(lh, delta, atol=1e-12)


def test_printed_recursions_are_wrong():
    """Eq. 30 (past: h[0] u[n-1]) and eq. 34 (future: h[1] u[n]) as printed
    do not reproduce the convolution sum of their own definitions (eq. 26);
    the corrected recursions do."""
    _, t, u = kim_reference()
    u = u[:, :1]
    c, r, _ = kernel("kim", T, Z, G)
    n = np.arange(len(u))
    h = c * r ** np.abs(n[:, None] - n[None, :])
    direct = h @ u  # sum_k u[k] h[n-k], with zero reference before t = 0
    # The reference starts at 0, so the stationary start equals zero history.
    # The matrix sum stops at the data's end: x_future[M-1] = c u[M-1].
    corrected = past_term(u, c, r) + future_term(u, c, r, end=c * u[-1])
    assert np.abs(corrected - direct).max() < 1e-12
    printed_past = np.zeros_like(u)
    for k in range(1, len(u)):
        printed_past[k] = r * printed_past[k - 1] + c * u[k - 1]  # eq. 30
    printed_future = np.zeros_like(u)
    for k in range(len(u) - 2, -1, -1):
        printed_future[k] = r * printed_future[k + 1] + c * r * u[k]  # eq. 34
    assert np.abs(printed_past - past_term(u, c, r)).max() > 1e-4
    assert np.abs(printed_future - future_term(u, c, r, np.zeros(1))).max() > 1e-4


def test_recursions_equal_scipy_lfilter_bit_for_bit():
    """The first-order filter of past_term and future_term, as the loop over
    Python floats that short inputs run, gives exactly the floats of
    scipy.signal.lfilter with lfilter_zi's stationary start (the filter of
    long inputs), on a random 2-axis reference: the past filter, the future
    one, and the future one from a given end value; and so do past_term and
    future_term."""
    import scipy.signal

    c, r, _ = kernel("kim", T, Z, G)
    u = np.cumsum(np.random.default_rng(3).normal(0.0, 1e-2, (500, 2)), axis=0)
    rev = u[::-1]
    end = np.array([0.3, -0.1])
    cases = [  # (b, input, the initial state)
        ([0.0, c * r], u, scipy.signal.lfilter_zi([0.0, c * r], [1.0, -r]) * u[0]),
        ([c, 0.0], rev, scipy.signal.lfilter_zi([c], [1.0, -r]) * rev[0]),
        ([c, 0.0], rev, end - c * u[-1]),
    ]
    expected = []
    for (b0, b1), x, zi in cases:
        y = scipy.signal.lfilter([b0, b1], [1.0, -r], x, axis=0, zi=zi[None, :])[0]
        np.testing.assert_array_equal(convolution._filter_loop(x, b0, b1, -r, zi), y)
        expected.append(y)
    np.testing.assert_array_equal(past_term(u, c, r), expected[0])
    np.testing.assert_array_equal(future_term(u, c, r), expected[1][::-1])
    np.testing.assert_array_equal(future_term(u, c, r, end), expected[2][::-1])


def test_kim_comparison_reproduced():
    """Kim's Fig. 4 numbers and ordering on kim-three-steps: offline <=
    0.03 mm (paper 0.018), online N = 320 <= 2 mm (paper 1.351)."""
    s, t, u = kim_reference()
    offline = zmp_error(convolution_offline(t, u, Z, G), Z, G).mean()
    online = zmp_error(convolution_online(t, u, Z, G, 320), Z, G).mean()
    assert offline <= 0.03e-3
    assert online <= 2e-3
    assert offline < online


def tail_floor(t, u, com_height, preview_samples):
    """Estimated floor of the mean ZMP error of any linear online generator
    that sees N samples ahead (see convolution.online_error_floor)."""
    from zmpwalk.systems.pattern.convolution import online_error_floor

    return online_error_floor(u, t[1] - t[0], com_height, G, preview_samples)


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"com_height": 0.5},
        {"com_height": 1.0},
        {"dt": 0.001},
        {"dt": 0.01},
        {"dt": 0.002, "com_height": 0.6},
    ],
)
def test_exact_and_tail_bounds(changes):
    """convolution-exact <= 0.005 mm mean ZMP error, at the floating-point
    floor; online-tail <= 0.25 mm, within 5% of the floor of any linear
    online generator, and five times better than Kim's online
    form, with Kim's window of 1.6 s at z_c = 0.814 m kept at the same number
    of time constants sqrt(z_c / g) for other heights."""
    dt = changes.pop("dt", T)
    s, t, u = kim_reference(dt, **changes)
    z = s.com_height
    n = int(round(1.6 * np.sqrt(z / 0.814) / dt))
    exact = zmp_error(convolution_offline(t, u, z, G, kind="exact"), z, G)
    assert exact.mean() <= 0.005e-3 and exact.max() < 1e-8
    tail = zmp_error(convolution_online(t, u, z, G, n, kind="exact", tail=True), z, G)
    kim = zmp_error(convolution_online(t, u, z, G, n, kind="kim"), z, G)
    assert tail.mean() <= 0.25e-3
    assert tail.mean() < 0.2 * kim.mean()
    assert tail.mean() <= 1.05 * tail_floor(t, u, z, n)


def irregular_scenario(lengths, turn_deg, **timing):
    """Footsteps along a left turn with the given step lengths (m), feet
    0.1 m either side of the path, right foot first."""
    heading, position, lines = 0.0, np.zeros(2), []
    side = -1.0
    for length in lengths:
        heading += np.radians(turn_deg)
        position = position + length * np.array([np.cos(heading), np.sin(heading)])
        foot = position + side * 0.1 * np.array([-np.sin(heading), np.cos(heading)])
        lines.append(f"  - [{foot[0]:.5f}, {foot[1]:.5f}]")
        side = -side
    fields = {
        "single_support": 0.7,
        "double_support": 0.1,
        "initial_stand": 1.0,
        "final_stand": 1.5,
        "dt": 0.005,
        **timing,
    }
    text = (
        "name: irregular\ncom_height: 0.8\nfoot_separation: 0.2\nfirst_swing: right\n"
    )
    text += "".join(f"{k}: {v}\n" for k, v in fields.items())
    return parse_scenario(text + "footsteps:\n" + "\n".join(lines) + "\n")


@pytest.mark.parametrize(
    "scenario",
    [
        irregular_scenario([0.1, 0.35, 0.15, 0.4, 0.05, 0.3, 0.0], 12),
        irregular_scenario(
            [0.2, 0.2, 0.3, 0.1, 0.25, 0.0],
            -15,
            single_support=0.53,
            double_support=0.21,
            initial_stand=0.37,
            dt=0.004,
        ),
        irregular_scenario(
            [0.3, -0.1, 0.2, 0.2, 0.0],
            10,
            single_support=1.1,
            double_support=0.04,
            dt=0.002,
        ),
    ],
)
def test_exact_and_tail_on_irregular_footsteps(scenario):
    """Turns, short, long and backward steps, uneven timing: exact stays at
    the floor; online-tail within 5% of the floor of any linear online
    generator with the same window, and five times better than Kim's."""
    s = scenario
    r = ZmpReference.FromScenario(s)
    t = r.sample_times(s.dt)
    u = r.Evaluate(t)
    z, g = s.com_height, s.gravity
    e = zmp_error(convolution_offline(t, u, z, g, "exact"), z, g)
    assert e.max() < 1e-8
    n = int(round(1.6 / s.dt))
    tail = zmp_error(convolution_online(t, u, z, g, n, kind="exact", tail=True), z, g)
    kim = zmp_error(convolution_online(t, u, z, g, n, kind="kim"), z, g)
    assert tail.mean() <= 1.05 * tail_floor(t, u, z, n)
    assert tail.mean() < 0.2 * kim.mean()


def test_exact_converges_to_the_continuous_solution():
    """The sampled-equation solution approaches the continuous CoM of the
    piecewise-linear ZMP at O(T^2): the continuous solution is the limit of
    finer sampling."""
    s, _, _ = kim_reference()
    r = ZmpReference.FromScenario(s)
    fine = 0.0005
    tf = r.sample_times(fine)
    reference = convolution_offline(tf, r.Evaluate(tf), Z, G, kind="exact")
    errors = []
    for dt in (0.01, 0.005):
        t = r.sample_times(dt)
        x = convolution_offline(t, r.Evaluate(t), Z, G, kind="exact").com
        stride = int(round(dt / fine))
        errors.append(np.abs(x - reference.com[::stride][: len(x)]).max())
    assert errors[1] < errors[0] / 3.5  # second order: ratio ~4


def test_online_converges_to_offline():
    """As N grows the online form tends to the offline one, the gap falling
    like r^N."""
    _, t, u = kim_reference()
    off = convolution_offline(t, u, Z, G, kind="exact").com
    gaps = [
        np.abs(convolution_online(t, u, Z, G, n, kind="exact").com - off).max()
        for n in (100, 200, 400, 800)
    ]
    assert all(b < a for a, b in zip(gaps, gaps[1:]))
    assert gaps[-1] < 1e-6


def test_velocity_and_acceleration_are_consistent():
    """com_a is the ZMP equation's acceleration and matches the central second
    difference; com_v matches the central first difference to O(T^2)."""
    _, t, u = kim_reference()
    p = convolution_offline(t, u, Z, G, kind="exact")
    second = (p.com[2:] - 2 * p.com[1:-1] + p.com[:-2]) / T**2
    np.testing.assert_allclose(p.com_a[1:-1], second, atol=1e-6)
    first = (p.com[2:] - p.com[:-2]) / (2 * T)
    np.testing.assert_allclose(p.com_v[1:-1], first, atol=5e-5)


@pytest.mark.parametrize("tail", [False, True])
def test_leaf_system_equals_numpy(tail):
    """ConvolutionGenerator in a Simulator, fed by ZmpReferenceSource, gives
    the numpy online pattern at every sample."""
    s, t, u = kim_reference()
    kind = "exact" if tail else "kim"
    n = 320
    reference = ZmpReference.FromScenario(s)
    builder = DiagramBuilder()
    source = builder.AddNamedSystem(
        "zmp_reference", ZmpReferenceSource(reference, T, n)
    )
    generator = builder.AddNamedSystem(
        "convolution", ConvolutionGenerator(T, Z, n, u[0], G, kind=kind, tail=tail)
    )
    builder.Connect(
        source.get_zmp_preview_output_port(), generator.get_zmp_preview_input_port()
    )
    logs = [
        LogVectorOutput(port, builder, publish_period=T)
        for port in (
            generator.get_com_output_port(),
            generator.get_com_v_output_port(),
            generator.get_com_a_output_port(),
        )
    ]
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(t[-1])
    expected = convolution_online(t, u, Z, G, n, kind=kind, tail=tail)
    context = simulator.get_context()
    for log, value in zip(logs, (expected.com, expected.com_v, expected.com_a)):
        data = log.FindLog(context).data().T
        np.testing.assert_allclose(data[: len(t), :2], value, atol=1e-12)
    # [x, y, z]: the CoM at the constant height z_c, its z rates zero.
    data = [log.FindLog(context).data()[2] for log in logs]
    np.testing.assert_array_equal(data[0], Z)
    np.testing.assert_array_equal(data[1:], 0.0)
