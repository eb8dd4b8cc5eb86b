"""One servoed joint as a linear map per period: the maps against Drake's
simulation of a rotor, and the stable band of PD + DOB."""

import numpy as np
import pytest
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, MatrixGain
from single_joint import DT, add_rotor, single_joint

from zmpwalk.systems.control.joint_servo import TABLE_II_KV
from zmpwalk.systems.control.servo_stability import (
    pd_dob_loop_matrix,
    pd_dob_routh_bound,
    pd_dob_stable_band,
    pd_loop_matrix,
    spectral_radius,
)

# Torque gains (N m/rad, N m s/rad) under which both PD laws hold a 0.05 kg m^2
# rotor: K_d dt / J = 0.01.
KP_TORQUE, KD_TORQUE = 20.0, 0.5


def _pd_rotor(inertia, implicit):
    """A rotor under a PD with torque gains: the actuator's implicit PD with a
    zero desired state, or tau = -K_p q - K_d v from the sampled state."""
    builder = DiagramBuilder()
    gains = PdControllerGains(p=KP_TORQUE, d=KD_TORQUE) if implicit else None
    plant, joint = add_rotor(builder, inertia, gains)
    if implicit:
        desired = builder.AddSystem(ConstantVectorSource([0.0, 0.0]))
        builder.Connect(
            desired.get_output_port(),
            plant.get_desired_state_input_port(joint.model_instance()),
        )
    else:
        law = builder.AddSystem(MatrixGain(np.array([[-KP_TORQUE, -KD_TORQUE]])))
        builder.Connect(plant.get_state_output_port(), law.get_input_port())
        builder.Connect(law.get_output_port(), plant.get_actuation_input_port())
    return Simulator(builder.Build()), plant, joint


def _assert_follows(simulator, plant, joint, matrix, x0, steps=300):
    """Drake's joint angle and rate from x0 equal matrix^k x0 for k <= steps."""
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    joint.set_angle(context, x0[0])
    joint.set_angular_rate(context, x0[1])
    x = np.array(x0, dtype=float)
    for k in range(1, steps + 1):
        x = matrix @ x
        simulator.AdvanceTo(k * DT)
        assert joint.get_angle(context) == pytest.approx(x[0], abs=1e-12)
        assert joint.get_angular_rate(context) == pytest.approx(x[1], abs=1e-10)


@pytest.mark.parametrize("inertia, nominal", [(0.3, 0.5), (2.0, 0.4)])
def test_pd_dob_map_matches_drake(inertia, nominal):
    """PD + DOB (DOB state 0, q_d = 0) from q = 0.1 rad: Drake's trajectory is
    the map's, angle to 1e-12 rad and rate to 1e-10 rad/s over 0.3 s."""
    simulator, plant, joint, _ = single_joint(inertia, nominal, 0.0, 0.0)
    matrix = pd_dob_loop_matrix(inertia, nominal, time_step=DT)
    _assert_follows(simulator, plant, joint, matrix, [0.1, 0.0, 0.0])


@pytest.mark.parametrize("implicit", [True, False])
def test_pd_map_matches_drake(implicit):
    """Drake's implicit PD actuator and an explicit PD on the sampled state,
    from q = 0.1 rad, v = -0.2 rad/s: the trajectories are the maps'."""
    inertia = 0.05
    simulator, plant, joint = _pd_rotor(inertia, implicit)
    matrix = pd_loop_matrix(inertia, KP_TORQUE, KD_TORQUE, DT, implicit=implicit)
    _assert_follows(simulator, plant, joint, matrix, [0.1, -0.2])


def test_implicit_pd_is_stable_where_explicit_is_not():
    """Drake's implicit PD is stable for every inertia; the explicit law
    loses a light one, K_d dt / J > 2 (here at J = K_d dt / 2.2)."""
    kp, kd = 2500.0, 100.0
    light = kd * DT / 2.2
    for inertia in (light, 0.013, 1.7, 100.0):
        assert spectral_radius(pd_loop_matrix(inertia, kp, kd, DT, implicit=True)) < 1
    assert spectral_radius(pd_loop_matrix(light, kp, kd, DT, implicit=False)) > 1
    assert spectral_radius(pd_loop_matrix(1.7, kp, kd, DT, implicit=False)) < 1


def test_spectral_radius_of_a_rotation():
    """A scaled rotation r R(theta) has the eigenvalues r e^{+-j theta}."""
    theta, r = 0.7, 0.9
    rotation = r * np.array(
        [[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]]
    )
    assert spectral_radius(rotation) == pytest.approx(r, rel=1e-12)


def test_routh_bound_is_where_a_continuous_root_crosses():
    """At rho = the bound, rho s^3 + (g + K_v) s^2 + (K_p + g K_v) s + g K_p
    has a root on the imaginary axis; just below it all roots are stable."""
    g, kp, kv = 100.0, 2500.0, 100.0
    bound = pd_dob_routh_bound(kp, kv, g)
    assert bound == pytest.approx(10.0, rel=1e-12)

    def roots(rho):
        return np.roots([rho, g + kv, kp + g * kv, g * kp])

    assert np.min(np.abs(roots(bound).real)) == pytest.approx(0.0, abs=1e-6)
    assert np.all(roots(0.99 * bound).real < 0.0)
    assert np.any(roots(1.01 * bound).real > 0.0)


@pytest.mark.parametrize(
    "rho, stable",
    [(0.05, False), (0.15, True), (1.0, True), (5.0, True), (15.0, False)],
)
def test_stable_band_of_inertia_ratios(rho, stable):
    """PD + DOB at Table II is stable for 0.103 < J/J_n < 10.3: the spectral
    radius, and Drake's simulation (1.5 s from a 0.1 rad step) agree; the
    upper bound sits near the continuous Routh bound 10."""
    assert (spectral_radius(pd_dob_loop_matrix(rho, 1.0)) < 1.0) == stable
    for below, above in ((0.102, 0.104), (10.4, 10.2)):
        assert spectral_radius(pd_dob_loop_matrix(below, 1.0)) > 1.0
        assert spectral_radius(pd_dob_loop_matrix(above, 1.0)) < 1.0
    simulator, plant, joint, _ = single_joint(rho * 0.5, 0.5, 0.0, 0.1)
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    try:
        simulator.AdvanceTo(1.5)
        error = abs(joint.get_angle(plant_context) - 0.1)
    except RuntimeError:  # NaN actuation: diverged.
        error = np.inf
    assert (error < 1e-3) == stable


@pytest.mark.parametrize("cutoff", [50.0, 100.0, 300.0])
@pytest.mark.parametrize("time_step", [5e-4, 1e-3, 2e-3])
def test_stable_band_ends(cutoff, time_step):
    """The band of J / J_n against the DOB's cut-off g and the period dt:
    its lower end is the explicit step's J_n (K_v + g) dt / J = 2 and its
    upper end the continuous Routh bound, each within 8 % (the sampling
    moves both, by at most 6.4 % and 7.2 % measured, at g = 300 and
    dt = 2 ms); a radius just inside each end is below 1, just outside
    above."""
    low, high = pd_dob_stable_band(cutoff=cutoff, time_step=time_step)
    assert low == pytest.approx((TABLE_II_KV + cutoff) * time_step / 2, rel=0.08)
    routh = pd_dob_routh_bound(cutoff=cutoff)
    assert high == pytest.approx(routh, rel=0.08)
    for rho, stable in ((1.01 * low, True), (0.99 * low, False), (0.99 * high, True)):
        loop = pd_dob_loop_matrix(rho, 1.0, cutoff=cutoff, time_step=time_step)
        assert (spectral_radius(loop) < 1.0) == stable
    loop = pd_dob_loop_matrix(1.01 * high, 1.0, cutoff=cutoff, time_step=time_step)
    assert spectral_radius(loop) > 1.0


def test_no_band_when_the_cutoff_outruns_the_period():
    """With the cut-off near the sampling's Nyquist rate (g dt = 3, against
    pi) the loop is unstable even at J = J_n: the band is (nan, nan); at
    Table II it is not."""
    assert np.all(np.isnan(pd_dob_stable_band(cutoff=1500.0, time_step=2e-3)))
    assert (
        spectral_radius(pd_dob_loop_matrix(1.0, 1.0, cutoff=1500.0, time_step=2e-3)) > 1
    )
    assert not np.any(np.isnan(pd_dob_stable_band()))
