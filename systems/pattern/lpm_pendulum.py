"""The pendulums of Shibuya's walk in closed form (eqs. 4-16).

Shibuya, Suzuki and Ohnishi, "Trajectory Planning of Biped Robot Using Linear
Pendulum Mode for Double Support Phase". Sagittal plane, x forward, z up; the
CoG moves on the line z = z_s (``com_height``, h_s); S is the stride between
the ankles of consecutive supports.

- Single support, LIPM (eqs. 4-7): x'' = w_s^2 (x - p_s) about the stance ankle
  p_s, w_s = sqrt(g / z_s). The CoG goes from -alpha S/2 to +alpha S/2 about
  the ankle in T (eq. 13); the ZMP is the ankle.
- Double support, LPM (eqs. 8-11): the CoG hangs from P_d, h_d above it,
  x'' = -w_d^2 (x - x_Pd) with w_d = sqrt(g / h_d). P_d is where the line from
  the back ankle through the CoG at the switch meets the line from the front
  ankle through the CoG at the next switch (Sec. IV): midway between the feet
  and h_d = z_s (1 - alpha) / alpha above the CoG (eq. 14). So |x / z|, hence
  the CoG acceleration, is the same on both sides of each switch; the ZMP
  (eq. 15) slides from the back ankle to the front one. The CoG goes from
  -(1 - alpha) S/2 to +(1 - alpha) S/2 about P_d in T_d (eq. 12), and by
  symmetry leaves at the speed it came with.

Printed equations corrected here (the others check out):
  - eq. 11: w_d = sqrt(g / z_d) is imaginary for z_d < 0; w_d = sqrt(-g / z_d)
    = sqrt(g / h_d), the real frequency that eqs. 9-10 use with e^{j w_d t}.
  - eq. 12: 'arccos^{-1}' is arccos. Its weights are right: cos(w_d T_d) is the
    cosine between the phase vectors (x, x' / w_d) at both ends, which are
    equally long (eq. 17); times w_d above and below it is the printed ratio.
    Valid for w_d T_d <= pi.
  - eq. 16: the second intercept (x2 z4 - x2 z4) is (x2 z4 - x4 z2).
  - eq. 15 holds with O_W under P_d (midway between the feet); in general
    x_z = x_Pd + (x_c - x_Pd) (h_s + h_d) / h_d.
"""

import numpy as np

from zmpwalk.models.contact import GRAVITY


def lipm_state(x0, xd0, omega_s, t):
    """LIPM CoG (x, x', x'') at t from (x0, xd0), x from the ankle (eqs. 5-6)."""
    c, s = np.cosh(omega_s * t), np.sinh(omega_s * t)
    x = x0 * c + xd0 / omega_s * s
    return x, x0 * omega_s * s + xd0 * c, omega_s**2 * x


def lpm_state(x0, xd0, omega_d, t):
    """LPM CoG (x, x', x'') at t from (x0, xd0), x from P_d (eqs. 9-10, real)."""
    c, s = np.cos(omega_d * t), np.sin(omega_d * t)
    x = x0 * c + xd0 / omega_d * s
    return x, -x0 * omega_d * s + xd0 * c, -(omega_d**2) * x


def pendulum_height(alpha, h_s):
    """h_d (m), P_d above the CoG (eq. 14)."""
    return (1.0 - alpha) / alpha * h_s


def double_support_time(x0, xd0, x1, xd1, omega_d):
    """T_d (s) of the LPM from (x0, xd0) to (x1, xd1), corrected eq. 12."""
    ratio = (omega_d * x0 * x1 + xd0 * xd1 / omega_d) / (
        omega_d * x0**2 + xd0**2 / omega_d
    )
    return np.arccos(np.clip(ratio, -1.0, 1.0)) / omega_d


def integrated_double_support(x0, xd0, x1, h_d, gravity=GRAVITY, t_max=20.0):
    """Eq. 8 integrated numerically, a check of the closed form of eq. 12.

    The LPM pendulum x'' = (g / z_d) x, z_d = -h_d (x from P_d), runs from
    (x0, xd0) until x rises through x1 (solve_ivp, DOP853, rtol 1e-12, atol
    1e-14). Returns (T_d (s), x' at x1 (m/s)); raises ValueError if x1 is not
    reached within ``t_max`` (s).
    """
    # Only here: scipy.integrate costs 0.3 s to import, and the planners use
    # the closed form.
    from scipy.integrate import solve_ivp

    def arrive(t, y):
        return y[0] - x1

    arrive.terminal, arrive.direction = True, 1.0
    result = solve_ivp(
        lambda t, y: [y[1], gravity / -h_d * y[0]],
        (0.0, t_max),
        [x0, xd0],
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
        events=arrive,
    )
    if not len(result.t_events[0]):
        raise ValueError(f"the pendulum does not reach x = {x1} m in {t_max} s")
    return float(result.t_events[0][0]), float(result.y_events[0][0][1])


def periodic_speed(half_length, omega_s, duration):
    """CoG speed (m/s) at both ends of a LIPM single support that goes from
    -half_length to +half_length about the ankle in ``duration`` (eqs. 5-6)."""
    return omega_s * half_length / np.tanh(0.5 * omega_s * duration)


def periodic_double_support_time(
    alpha, stride, single_support, com_height, gravity=GRAVITY
):
    """T_d (s) against alpha in the periodic gait (Fig. 8), eqs. 12-14."""
    alpha = np.asarray(alpha, dtype=float)
    omega_d = np.sqrt(gravity / pendulum_height(alpha, com_height))
    x1 = 0.5 * (1.0 - alpha) * stride
    speed = periodic_speed(
        0.5 * alpha * stride, np.sqrt(gravity / com_height), single_support
    )
    return double_support_time(-x1, speed, x1, speed, omega_d)


def pendulum_point(back_ankle, com_begin, front_ankle, com_end):
    """P_d (x, z): where line (back ankle, P1) meets line (front ankle, P2)."""
    a, p1, b, p2 = (
        np.asarray(p, dtype=float)
        for p in (back_ankle, com_begin, front_ankle, com_end)
    )
    u, w = p1 - a, p2 - b
    k = np.linalg.solve(np.column_stack([u, -w]), b - a)[0]
    return a + k * u


def in_stable_region(p_d, p1, p2, p3, p4):
    """Whether P_d lies in the P_d stable region (corrected eq. 16).

    P1, P2: CoG at the start and end of the double support; P3: back heel;
    P4: front toe (all (x, z), m). Above line (P1, P3) the ZMP starts in front
    of the heel; above line (P2, P4) it ends behind the toe.
    """
    (x, z), (x1, z1), (x2, z2), (x3, z3), (x4, z4) = p_d, p1, p2, p3, p4
    line1 = (z1 - z3) / (x1 - x3) * x + (x1 * z3 - x3 * z1) / (x1 - x3)
    line2 = (z2 - z4) / (x2 - x4) * x + (x2 * z4 - x4 * z2) / (x2 - x4)
    return bool(z > line1 and z > line2)


def lpm_zmp(x, pivot, h_s, h_d):
    """ZMP x (m) of the LPM hanging from P_d at world x ``pivot`` (eq. 15)."""
    return pivot + (x - pivot) * (h_s + h_d) / h_d
