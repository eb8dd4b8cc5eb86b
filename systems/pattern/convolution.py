"""Kim's convolution-sum walking-pattern generator, and two improvements.

The cart-table ZMP equation u = x - x''/lambda^2 (Kim eq. 3, lambda^2 = g/z_c)
has the acausal, bounded solution x = h * u. Kim samples it at period T with
the symmetric kernel (eq. 20)

    h[n] = c r^|n|,  c = sinh(lambda T / 2),  r = exp(-lambda T),

the differences of the sampled step response (eq. 19) shifted half a sample
to be symmetric; its taps sum to cosh(lambda T / 2), not 1. Splitting the sum
at the present sample (eqs. 25-26) gives the two recursions

    x_past[n]   = r x_past[n-1]   + c r u[n-1]    (eq. 29 and the past of 34)
    x_future[n] = r x_future[n+1] + c u[n]        (eq. 31)

Paper errors, checked by tests/test_convolution.py: eq. 30 drops the factor r
in the past recursion (it prints h[0] u[n-1]), and eq. 34 prints h[1] u[n] in
the future recursion where eq. 31's h[0] u[n] is right.

Improvements:

* ``exact``: the sampled ZMP equation u[n] = x[n] - (x[n+1] - 2x[n] +
  x[n-1]) / (lambda T)^2, which is how the ZMP error is measured, has the
  exact Green's function tanh(mu/2) exp(-mu |n|) with cosh(mu) = 1 +
  (lambda T)^2 / 2. The same two recursions with this kernel and stationary
  end conditions solve it to floating-point precision; Kim's kernel sums to
  cosh(lambda T / 2) instead of 1, the bias behind his 0.018 mm.
* ``online-tail``: the online window of N samples drops the kernel mass
  S = c r^N / (1 - r) beyond the window (Kim's online error grows with the
  distance from the origin). The tail variant puts S back on the window with
  weights proportional to r^-j, which lie in the null space of the ZMP
  operator, so the correction adds no ZMP error inside the window.
"""

import sys

import numpy as np

from zmpwalk.systems.pattern.com_pattern import ComPattern
from zmpwalk.systems.pattern.planner_ports import ComSource

KERNELS = ("kim", "exact")


def step_response(t, t0, com_height, gravity=9.81):
    """Kim eq. 10: the bounded CoM (m) for a unit ZMP step at t0 (s)."""
    lam = np.sqrt(gravity / com_height)
    t = np.asarray(t, dtype=float)
    return np.where(
        t < t0, 0.5 * np.exp(lam * (t - t0)), 1.0 - 0.5 * np.exp(-lam * (t - t0))
    )


def kernel(kind: str, dt: float, com_height: float, gravity: float = 9.81):
    """The kernel h[n] = c r^|n| as (c, r, rate), rate = -ln(r) / dt (1/s)."""
    a = np.sqrt(gravity / com_height) * dt
    if kind == "kim":
        return np.sinh(0.5 * a), np.exp(-a), a / dt  # Kim eq. 20
    if kind == "exact":
        mu = np.arccosh(1.0 + 0.5 * a * a)
        return np.tanh(0.5 * mu), np.exp(-mu), mu / dt
    raise ValueError(f"kernel must be one of {KERNELS}, got '{kind}'")


# Filter steps (samples x axes) up to which the Python loop runs: a walk's
# pattern (a minute at 5 ms) filters in milliseconds, against the second
# that importing scipy.signal costs a process.
_LOOP_STEPS = 50_000


def _first_order_filter(u, b0, b1, a1, z0):
    """y[n] = b0 u[n] + z[n-1], z[n] = b1 u[n] - a1 y[n], from z[-1] = z0, per
    column of u (M, k): scipy.signal.lfilter([b0, b1], [1, a1], u, axis=0,
    zi=z0). Short inputs, while scipy.signal is not imported, run the same
    operations in the same order over Python floats (the same floats)."""
    u = np.asarray(u, dtype=float)
    if u.size > _LOOP_STEPS or "scipy.signal" in sys.modules:
        import scipy.signal

        zi = np.asarray(z0, dtype=float)[None, :]
        return scipy.signal.lfilter([b0, b1], [1.0, a1], u, axis=0, zi=zi)[0]
    return _filter_loop(u, b0, b1, a1, z0)


def _filter_loop(u, b0, b1, a1, z0):
    """_first_order_filter as a loop over Python floats."""
    y = np.empty_like(u)
    for j, column in enumerate(u.T.tolist()):
        z = float(z0[j])
        out = []
        for x in column:
            y_n = b0 * x + z
            z = b1 * x - a1 * y_n
            out.append(y_n)
        y[:, j] = out
    return y


def _steady_state(b0, b1, a1):
    """scipy.signal.lfilter_zi([b0, b1], [1, a1]): the z of a unit input held
    forever (I - A) z = B - A_1 b0, a 1 x 1 solve."""
    return (b1 - a1 * b0) / (1.0 + a1)


def past_term(u: np.ndarray, c: float, r: float) -> np.ndarray:
    """x_past[n] = sum_{k>=1} u[n-k] c r^k by eq. 29, standing still before
    n = 0 (u[n<0] = u[0])."""
    b0, b1, a1 = 0.0, c * r, -r
    return _first_order_filter(u, b0, b1, a1, _steady_state(b0, b1, a1) * u[0])


def future_term(u: np.ndarray, c: float, r: float, end=None) -> np.ndarray:
    """x_future[n] = sum_{k>=0} u[n+k] c r^k by eq. 31, run backwards from
    x_future[M-1] = ``end`` (default: standing still after the end)."""
    b0, b1, a1 = c, 0.0, -r
    reverse = u[::-1]
    if end is None:
        z0 = _steady_state(b0, b1, a1) * reverse[0]
    else:
        z0 = np.asarray(end) - c * u[-1]
    return _first_order_filter(reverse, b0, b1, a1, z0)[::-1]


def _pattern(t, u, x_future, x_past, c, rate, lambda_squared):
    x = x_past + x_future
    # Velocity of the split sum: x' = rate (x_future - x_past) with the
    # present sample shared equally (constant u gives x' = 0).
    v = rate * (x_future - x_past - c * u)
    a = lambda_squared * (x - u)  # The ZMP equation itself.
    return ComPattern(t, u, x, v, a)


def convolution_offline(t, zmp_ref, com_height, gravity=9.81, kind="kim"):
    """Kim's offline generator (eq. 34 corrected) or, with kind='exact', the
    exact solution of the sampled ZMP equation.

    Kim's form uses his end condition x[M] = u[M] (eq. 33); the exact form
    stands still at both ends. Linear in the number of samples.
    """
    c, r, rate = kernel(kind, t[1] - t[0], com_height, gravity)
    u = np.asarray(zmp_ref, dtype=float)
    x_past = past_term(u, c, r)
    end = u[-1] - x_past[-1] if kind == "kim" else None  # Kim eq. 33
    x_future = future_term(u, c, r, end)
    return _pattern(t, u, x_future, x_past, c, rate, gravity / com_height)


def window_weights(kind, preview_samples, dt, com_height, gravity=9.81, tail=False):
    """Weights of u[n], ..., u[n+N-1] in the online future term (N,)."""
    c, r, _ = kernel(kind, dt, com_height, gravity)
    j = np.arange(preview_samples)
    weights = c * r**j
    if tail:
        spread = r ** (j[-1] - j)  # Proportional to r^-j, largest at the end.
        weights += (c * r**preview_samples / (1.0 - r)) * spread / spread.sum()
    return weights


def online_error_floor(zmp_ref, dt, com_height, gravity, preview_samples):
    """Estimated floor of the mean ZMP error (m) of any linear, shift-invariant
    generator that sees u only up to n + N - 1.

    Its CoM error is d * u with d[j] = -h[j] for j >= N (it cannot see those
    samples), so the ZMP error is Q * du with the increments du of u and a
    weight sequence Q that must satisfy sum_k Q[k] r^-k (1 - r) = -1 with
    k <= N: hence sum |Q| >= r^N / (1 - r). Without cancellation between
    transitions the error integral is at least that times the ZMP path
    length.
    """
    _, r, _ = kernel("exact", dt, com_height, gravity)
    path = np.linalg.norm(np.diff(zmp_ref, axis=0), axis=1).sum()
    return r**preview_samples / (1.0 - r) * path / (len(zmp_ref) - 2)


def convolution_online(
    t, zmp_ref, com_height, gravity=9.81, preview_samples=320, kind="kim", tail=False
):
    """Kim's online generator (eq. 30 corrected): a future window of N samples
    plus the recursive past; the reference holds its last value past the end.
    With tail=True the dropped kernel mass is put back (see module doc)."""
    dt = t[1] - t[0]
    c, r, rate = kernel(kind, dt, com_height, gravity)
    u = np.asarray(zmp_ref, dtype=float)
    weights = window_weights(kind, preview_samples, dt, com_height, gravity, tail)
    x_past = past_term(u, c, r)
    import scipy.signal  # only here: it costs half a second to import

    padded = np.vstack([u, np.repeat(u[-1:], preview_samples, axis=0)])
    # The window sum is a correlation with the weights, one pass per axis.
    x_future = np.column_stack(
        [
            scipy.signal.correlate(padded[:, i], weights, mode="valid")[: len(u)]
            for i in range(u.shape[1])
        ]
    )
    return _pattern(t, u, x_future, x_past, c, rate, gravity / com_height)


class ConvolutionGenerator(ComSource):
    """Kim's online convolution-sum generator as a discrete system.

    Its state is the past term x_past[n]; the tick at t_n advances it to
    n + 1 with u[n]. Between ticks the outputs add the window sum over
    u[n..n+N-1] (read from the input), so at t_n they give x[n], x'[n] and
    x''[n], the samples of ``convolution_online``.

    .. pydrake_system::

        name: ConvolutionGenerator
        input_ports:
        - zmp_preview
        output_ports:
        - com
        - com_v
        - com_a

    ``zmp_preview`` is u[n], ..., u[n+N-1] with the x values first (2N, m),
    as ZmpReferenceSource gives it. ``com`` (m), ``com_v`` (m/s) and
    ``com_a`` (m/s^2) are [x, y, z] with z = z_c (its rates 0).

    Args:
        dt: sampling period T (s).
        com_height: z_c (m).
        preview_samples: window length N.
        initial_zmp: reference ZMP at t = 0 [x, y] (m); the robot has stood
            still above it before.
        gravity: (m/s^2).
        kind: ``kim`` or ``exact`` kernel.
        tail: put the kernel mass beyond the window back (online-tail).
    """

    def __init__(
        self,
        dt,
        com_height,
        preview_samples,
        initial_zmp,
        gravity=9.81,
        kind="kim",
        tail=False,
    ):
        super().__init__()
        self._c, self._r, self._rate = kernel(kind, dt, com_height, gravity)
        self._weights = window_weights(
            kind, preview_samples, dt, com_height, gravity, tail
        )
        self._preview_samples = preview_samples
        self._lambda_squared = gravity / com_height
        u0 = np.asarray(initial_zmp, dtype=float)
        self._state_index = self.DeclareDiscreteState(
            u0 * self._c * self._r / (1.0 - self._r)
        )
        self.DeclarePeriodicDiscreteUpdateEvent(dt, 0.0, self._Update)
        self._preview_port = self.DeclareVectorInputPort(
            "zmp_preview", 2 * preview_samples
        )
        prerequisites = {
            self.discrete_state_ticket(self._state_index),
            self._preview_port.ticket(),
        }
        self._DeclareComOutputPorts(com_height, self._CalcHorizontalCom, prerequisites)

    def get_zmp_preview_input_port(self):
        return self._preview_port

    def _terms(self, context):
        window = self._preview_port.Eval(context).reshape(2, self._preview_samples)
        x_past = context.get_discrete_state(self._state_index).get_value()
        return window[:, 0], x_past, window @ self._weights

    def _CalcHorizontalCom(self, context, order, xy):
        u, x_past, x_future = self._terms(context)
        if order == 0:
            xy[:] = x_past + x_future
        elif order == 1:
            xy[:] = self._rate * (x_future - x_past - self._c * u)
        else:
            xy[:] = self._lambda_squared * (x_past + x_future - u)

    def _Update(self, context, discrete_state):
        u = self._preview_port.Eval(context)[:: self._preview_samples]
        x_past = context.get_discrete_state(self._state_index).get_value()
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(
            self._r * x_past + self._c * self._r * u
        )
