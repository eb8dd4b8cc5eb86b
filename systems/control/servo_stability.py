"""Stability of one servoed joint on Drake's discrete plant, as linear maps.

A joint driving an inertia J (kg m^2) on a discrete plant of period dt steps
semi-implicitly: v+ = v + dt tau / J, q+ = q + dt v+. Closed with a servo
(desired state zero), one period is a linear map of the joint's state, stable
when its spectral radius is below 1. Three servos:

- PD + DOB (``joint_servo.PdDobServo``, Shibuya's Table II) with nominal
  inertia J_n: state [q, v, z]. The torque at t_k uses x[k]; the DOB update
  sees x[k+1], because the plant's sampled output ports step first
  (tests/test_joint_servo.py checks this order against Drake's trajectory).
- Explicit PD with torque gains (N m/rad, N m s/rad): tau = -K_p q - K_d v.
- Drake's implicit PD actuators (``PdControllerGains``): tau = -K_p (q + dt
  v+) - K_d v+, solved for v+ together with the step; stable for every J > 0.

The continuous PD + DOB loop with J = rho J_n has the characteristic
polynomial rho s^3 + (g + K_v) s^2 + (K_p + g K_v) s + g K_p; by Routh it is
stable for rho < ``pd_dob_routh_bound``. On the discrete plant the band of
stable rho (``pd_dob_stable_band``) also has a lower end, where the light
inertia makes the explicit step diverge; both ends move with the cut-off
and the period.
"""

import numpy as np

from zmpwalk.systems.control.joint_servo import (
    TABLE_II_CUTOFF,
    TABLE_II_KP,
    TABLE_II_KV,
    TABLE_II_TIME_STEP,
    pd_dob_matrices,
)


def pd_dob_loop_matrix(
    inertia,
    nominal_inertia,
    kp=TABLE_II_KP,
    kv=TABLE_II_KV,
    cutoff=TABLE_II_CUTOFF,
    time_step=TABLE_II_TIME_STEP,
) -> np.ndarray:
    """One period of a joint under PD + DOB, [q, v, z] -> next (3 x 3).

    Args:
        inertia: J, the inertia the joint drives [kg m^2].
        nominal_inertia: J_n, the servo's [kg m^2].
        kp [1/s^2], kv [1/s], cutoff [rad/s], time_step [s]: as PdDobServo.
    """
    _, B_m, _, D_m = pd_dob_matrices([nominal_inertia], kp, kv, cutoff, time_step)
    tau = np.array([D_m[0, 0], D_m[0, 1], 1.0])
    v_row = np.array([0.0, 1.0, 0.0]) + time_step / inertia * tau
    q_row = np.array([1.0, 0.0, 0.0]) + time_step * v_row
    z_row = np.array([0.0, 0.0, 1.0]) + B_m[0, 0] * q_row + B_m[0, 1] * v_row
    return np.array([q_row, v_row, z_row])


def pd_loop_matrix(inertia, kp, kd, time_step, *, implicit: bool) -> np.ndarray:
    """One period of a joint under a PD with torque gains, [q, v] -> next (2 x 2).

    Args:
        inertia: J [kg m^2]. kp: K_p [N m/rad]. kd: K_d [N m s/rad].
        time_step: dt [s].
        implicit: Drake's implicit PD (True) or the explicit law (False).
    """
    if implicit:
        scale = inertia / time_step + kd + kp * time_step
        v_row = np.array([-kp, inertia / time_step]) / scale
    else:
        v_row = np.array([0.0, 1.0]) + time_step / inertia * np.array([-kp, -kd])
    return np.array([np.array([1.0, 0.0]) + time_step * v_row, v_row])


def spectral_radius(matrix) -> float:
    """The largest eigenvalue modulus of a square matrix (stable below 1)."""
    return float(np.abs(np.linalg.eigvals(matrix)).max())


def pd_dob_routh_bound(kp=TABLE_II_KP, kv=TABLE_II_KV, cutoff=TABLE_II_CUTOFF):
    """The largest J / J_n of a stable continuous PD + DOB loop (Routh),
    (g + K_v)(K_p + g K_v) / (g K_p); 10 at Table II."""
    return (cutoff + kv) * (kp + cutoff * kv) / (cutoff * kp)


def pd_dob_stable_band(
    kp=TABLE_II_KP,
    kv=TABLE_II_KV,
    cutoff=TABLE_II_CUTOFF,
    time_step=TABLE_II_TIME_STEP,
    span=1e4,
    iterations=60,
):
    """(low, high): the band of J / J_n in which PD + DOB on Drake's discrete
    plant is stable, by bisection on the spectral radius of
    ``pd_dob_loop_matrix`` from J / J_n = 1 (which must be stable) toward
    1/span and span. An end that reaches its limit stays there; (nan, nan)
    if the loop is unstable even at J = J_n (the cut-off too high for the
    period).
    """

    def stable(rho):
        loop = pd_dob_loop_matrix(rho, 1.0, kp, kv, cutoff, time_step)
        return spectral_radius(loop) < 1.0

    if not stable(1.0):
        return float("nan"), float("nan")
    ends = []
    for limit in (1.0 / span, span):
        if stable(limit):
            ends.append(limit)
            continue
        inside, outside = 1.0, limit
        for _ in range(iterations):
            middle = np.sqrt(inside * outside)
            inside, outside = (middle, outside) if stable(middle) else (inside, middle)
        ends.append(inside)
    return float(ends[0]), float(ends[1])
