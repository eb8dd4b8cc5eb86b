"""Shibuya's LPM stop motion (Sec. VII, eqs. 17-19) and its Fig. 17 analysis.

In the last double support the LPM pendulum hangs from P_d, h_d above the
CoG, midway between the feet. Started behind P_d and moving forward, the CoG
swings past P_d and its velocity reaches 0 at x_end; the robot stops there.
Coordinates x are measured from P_d, horizontally (m).

Corrections to the printed equations:
  - eq. 17 prints E = xd^2/2 + (g / 2 z_d) x^2. For x'' = (g / z_d) x the
    conserved energy is E = xd^2/2 - (g / 2 z_d) x^2 = xd^2/2 + (g / 2 h_d) x^2
    (z_d = -h_d < 0); the printed sign is the LIPM orbital energy.
  - eq. 18, x_end = sqrt((2 h_d / g) E) = sqrt(x_beg^2 + (h_d / g) xd_beg^2),
    is right: it already uses the corrected E.
  - eq. 19, x_lim = h_d / (h_s + h_d) (S/2 + l_tip), is right: the ZMP of the
    LPM, x_z = x (h_s + h_d) / h_d (eq. 15), reaches the front toe at S/2 + l_tip.
``lpm_plan`` builds the stop of a walk from it.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.pattern.lpm_pendulum import pendulum_height, periodic_speed


class StopError(ValueError):
    """A stop motion that would put the ZMP outside the support polygon."""


def orbital_energy(x, xd, h_d, gravity=GRAVITY):
    """LPM orbital energy per unit mass (J/kg), corrected eq. 17."""
    return 0.5 * np.asarray(xd) ** 2 + 0.5 * gravity / h_d * np.asarray(x) ** 2


def stop_position(x_beg, xd_beg, h_d, gravity=GRAVITY):
    """x_end (m from P_d) where the CoG velocity becomes 0 (eq. 18)."""
    return np.sqrt(2.0 * h_d / gravity * orbital_energy(x_beg, xd_beg, h_d, gravity))


def stop_time(x_beg, xd_beg, h_d, gravity=GRAVITY):
    """Time (s) from the start of the double support to xd = 0.

    x(t) = x_end sin(w_d t + phi) with tan(phi) = w_d x_beg / xd_beg: the
    velocity vanishes at w_d t + phi = pi/2. Needs xd_beg > 0.
    """
    omega_d = np.sqrt(gravity / h_d)
    return (0.5 * np.pi - np.arctan2(omega_d * x_beg, xd_beg)) / omega_d


def stop_limit(h_s, h_d, stride, toe):
    """x_lim (m from P_d): CoG position whose LPM ZMP is on the front toe (eq. 19).

    Args:
        h_s: CoG height z_s (m). h_d: P_d above the CoG (m).
        stride: distance between the feet S (m). toe: ankle to toe l_tip (m).
    """
    return h_d / (h_s + h_d) * (0.5 * stride + toe)


def stop_margins(alpha, stride, single_support, com_height, gravity=GRAVITY, *, toe):
    """x_end and x_lim (m) against alpha for a periodic gait (Fig. 17).

    The stop double support starts like every other one: the CoG leaves a
    symmetric LIPM single support (from -alpha S/2 to alpha S/2 about the
    ankle in ``single_support`` s) at x_beg = -(1 - alpha) S/2 from P_d with
    xd_beg = w_s (alpha S/2) coth(w_s T / 2) (eqs. 5-6 with x(T) = -x(0)).

    Returns:
        (x_end, x_lim), arrays shaped like ``alpha``.
    """
    alpha = np.asarray(alpha, dtype=float)
    omega_s = np.sqrt(gravity / com_height)
    h_d = pendulum_height(alpha, com_height)
    x_beg = -(1.0 - alpha) * 0.5 * stride
    xd_beg = periodic_speed(0.5 * alpha * stride, omega_s, single_support)
    x_end = stop_position(x_beg, xd_beg, h_d, gravity)
    return x_end, stop_limit(com_height, h_d, stride, toe)


def stop_crossing_alpha(stride, single_support, com_height, gravity=GRAVITY, *, toe):
    """The alpha where x_end = x_lim (Fig. 17); below it the stop is feasible.

    Returns None when x_end < x_lim over the whole range alpha in (0.01, 0.999).
    """

    def margin(alpha):
        x_end, x_lim = stop_margins(
            alpha, stride, single_support, com_height, gravity, toe=toe
        )
        return float(x_end - x_lim)

    low, high = 0.01, 0.999
    if margin(low) * margin(high) > 0.0:
        return None
    from scipy.optimize import brentq  # here: scipy.optimize takes 0.3 s to import

    return brentq(margin, low, high, xtol=1e-12)


@dataclasses.dataclass(frozen=True)
class StopMotion:
    """A planned LPM stop; x values in m from P_d, times in s.

    Args:
        pivot: world x of P_d (m). h_d: P_d above the CoG (m).
        t_begin: start of the stop double support. t_stop: when xd = 0.
        x_beg, xd_beg: CoG state at t_begin (m, m/s).
        x_end: where the CoG stops (eq. 18). x_lim: the limit of eq. 19.
    """

    pivot: float
    h_d: float
    t_begin: float
    t_stop: float
    x_beg: float
    xd_beg: float
    x_end: float
    x_lim: float

    @property
    def com_stop(self) -> float:
        """World x (m) where the CoG comes to rest."""
        return self.pivot + self.x_end


def plan_stop(
    pivot,
    h_s,
    h_d,
    stride,
    toe,
    t_begin,
    x_beg,
    xd_beg,
    gravity=GRAVITY,
    name="",
    alpha_limit=None,
):
    """The stop motion from the CoG state at the start of the double support.

    Args:
        pivot: world x of P_d (m). h_s, h_d: z_s and P_d above the CoG (m).
        stride: S (m). toe: l_tip (m). t_begin: start of the double support (s).
        x_beg, xd_beg: the CoG then, from P_d (m, m/s).
        name: scenario name for messages. alpha_limit: the Fig. 17 crossing,
            quoted in the refusal.

    Raises:
        StopError: when x_end >= x_lim (the ZMP would pass the front toe), or
            when the CoG does not move forward into the double support.
    """
    where = f"scenario '{name}': " if name else ""
    if not xd_beg > 0.0:
        raise StopError(
            f"{where}LPM stop needs the CoG moving forward into the last double "
            f"support, got {xd_beg:.4g} m/s"
        )
    x_end = float(stop_position(x_beg, xd_beg, h_d, gravity))
    x_lim = float(stop_limit(h_s, h_d, stride, toe))
    if not x_end < x_lim:
        hint = "" if alpha_limit is None else f" below {alpha_limit:.3f}"
        zmp = pivot + x_end * (h_s + h_d) / h_d
        raise StopError(
            f"{where}LPM stop refused: the CoG would stop at x_end = {x_end:.4f} m "
            f"past P_d, beyond x_lim = {x_lim:.4f} m (eq. 19), putting the ZMP at "
            f"x = {zmp:.4f} m, outside the front toe at "
            f"x = {pivot + 0.5 * stride + toe:.4f} m; lower lpm.alpha{hint} or use "
            "a longer sole"
        )
    t_stop = t_begin + float(stop_time(x_beg, xd_beg, h_d, gravity))
    values = (pivot, h_d, t_begin, t_stop, x_beg, xd_beg, x_end, x_lim)
    return StopMotion(*(float(v) for v in values))
