"""The LIPM arithmetic of stepping to capture the DCM.

The DCM xi = c + c' / w of the LIPM c'' = w^2 (c - p) obeys xi' = w (xi - p)
and the CoM follows it, c' = -w (c - xi). A step adjuster works on the
*deviation* of the robot from its plan: being linear, the LIPM lets the
deviation dxi, dc, dp be planned on its own and added to the plan.

* ``propagate_dcm``: xi at the end of a ZMP ramp p0 -> p1 over T (closed
  form below), chained over segments; ``bounded_dcm`` the same backward,
  the DCM now that ends at a given one (the plan's DCM, which stays
  bounded: xi(t) = w int_t^inf e^{-w(s-t)} p(s) ds).
* ``retarget_quintic``: the swing foot's offset re-planned C2 to a new
  landing point.

The closed form: xi(T) = e^{wT} xi0 - w int_0^T e^{w(T-s)} p(s) ds. With
p(s) = p0 + (p1 - p0) s / T and A = e^{wT} - 1 it is

    xi(T) = e^{wT} xi0 - (A - B) p0 - B p1,   B = A / (w T) - 1,

checked against an integrated ODE in ``tests/test_step_adjustment.py``.
"""

import math

import numpy as np


def propagate_dcm(xi, segments, omega):
    """The DCM (m) after ``segments`` [(duration s, p0, p1), ...] of a ZMP
    ramping linearly from p0 to p1 on each, from ``xi`` (m)."""
    xi = np.asarray(xi, dtype=float)
    for duration, p0, p1 in segments:
        if duration <= 0.0:
            continue
        growth = math.exp(omega * duration)
        a = growth - 1.0
        b = a / (omega * duration) - 1.0
        xi = growth * xi - (a - b) * np.asarray(p0) - b * np.asarray(p1)
    return xi


def bounded_dcm(segments, omega, xi_end):
    """The DCM (m) at the start of ``segments`` [(duration s, p0, p1), ...]
    that reaches ``xi_end`` at their end: ``propagate_dcm`` solved for xi0,
    xi0 = e^{-wT} (xi(T) + (A - B) p0 + B p1), segment by segment."""
    xi = np.asarray(xi_end, dtype=float)
    for duration, p0, p1 in reversed(segments):
        if duration <= 0.0:
            continue
        growth = math.exp(omega * duration)
        a = growth - 1.0
        b = a / (omega * duration) - 1.0
        xi = (xi + (a - b) * np.asarray(p0) + b * np.asarray(p1)) / growth
    return xi


def retarget_quintic(p, v, a, goal, remaining, period):
    """(p, v, a) one ``period`` (s) along the quintic from the state p, v, a
    (m, m/s, m/s^2, per axis) that reaches ``goal`` at rest (zero velocity
    and acceleration) after ``remaining`` s: the minimum-jerk re-plan.
    Re-planning from its own state to the same goal gives the same quintic,
    so a goal held still is followed exactly, and a moved goal bends the
    path without a jump in position, velocity or acceleration (C2). At or
    past the end: the goal, at rest."""
    if remaining <= period:
        zero = np.zeros_like(p)
        return np.array(goal, dtype=float), zero, zero
    T = remaining
    d = goal - p
    c3 = (20.0 * d - 12.0 * v * T - 3.0 * a * T * T) / (2.0 * T**3)
    c4 = (-30.0 * d + 16.0 * v * T + 3.0 * a * T * T) / (2.0 * T**4)
    c5 = (12.0 * d - 6.0 * v * T - a * T * T) / (2.0 * T**5)
    h = period
    p_next = p + v * h + 0.5 * a * h * h + c3 * h**3 + c4 * h**4 + c5 * h**5
    v_next = v + a * h + 3.0 * c3 * h * h + 4.0 * c4 * h**3 + 5.0 * c5 * h**4
    a_next = a + 6.0 * c3 * h + 12.0 * c4 * h * h + 20.0 * c5 * h**3
    return p_next, v_next, a_next
