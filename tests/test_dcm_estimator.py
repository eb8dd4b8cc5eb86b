"""Tests of the CoM and DCM estimator (zmpwalk.systems.sensors.dcm_estimator):
the LIPM's sampled model against the matrix exponential of its ODE, the
kinematic CoM against the walking posture and Drake's rotations, the
filter's bias and DCM against a simulated LIPM, and the system's ports."""

import numpy as np
import pytest
import scipy.linalg
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.systems.sensors.dcm_estimator import (
    ESTIMATE_FIELDS,
    DcmEstimator,
    DcmEstimatorParams,
    DesignDcmFilter,
    KinematicCom,
    lipm_step,
)

OMEGA, PERIOD = np.sqrt(9.81 / 0.814), 0.005


def test_lipm_step_is_the_exact_solution_of_the_ode():
    """[x, x']' = [[0, 1], [w^2, 0]] [x, x'] + [0, -w^2] p with p held: the
    zero-order-hold sampling by the exponential of the augmented matrix."""
    M = np.zeros((3, 3))
    M[0, 1], M[1, 0], M[1, 2] = 1.0, OMEGA**2, -(OMEGA**2)
    E = scipy.linalg.expm(M * PERIOD)
    A, B = lipm_step(OMEGA, PERIOD)
    np.testing.assert_allclose(A, E[:2, :2], rtol=1e-12)
    np.testing.assert_allclose(B, E[:2, 2], rtol=1e-10)


@pytest.fixture(scope="module")
def humanoid():
    return KinematicCom("humanoid"), DeriveRobotFigures("humanoid")


def test_kinematic_com_in_the_walking_posture(humanoid):
    """In the walking posture (feet 0.19 m apart, CoM 0.814 m above the
    origin) the CoM is (0, +/-0.095, 0.814) from the right and left sole;
    a trunk tilt turns both vectors as Drake's RollPitchYaw(roll, pitch, 0)."""
    kinematics, figures = humanoid
    level = kinematics.relative_to_soles(figures.q_legs, 0.0, 0.0)
    np.testing.assert_allclose(
        level, [[0, 0.095, 0.814], [0, -0.095, 0.814]], atol=1e-9
    )
    R = RollPitchYaw(0.03, -0.05, 0.0).ToRotationMatrix().matrix()
    tilted = kinematics.relative_to_soles(figures.q_legs, 0.03, -0.05)
    np.testing.assert_allclose(tilted, level @ R.T, atol=1e-12)


def _simulate_lipm(initial_bias, kick_time, seconds, seed=0):
    """A LIPM balanced by a DCM law (p = 2 xi), standing at x = 3 cm, its
    CoM seen 2 cm off (the bias) with 1 mm noise, its ZMP with 5 mm noise,
    kicked by 0.25 m/s at ``kick_time`` (a 15 N s push on 58 kg); the filter
    starts at rest on the first sample with ``initial_bias``. Returns
    (times, true DCM, estimated DCM, estimated bias)."""
    rng = np.random.default_rng(seed)
    A2, B2 = lipm_step(OMEGA, PERIOD)
    A, B, C, K = DesignDcmFilter(OMEGA, PERIOD, DcmEstimatorParams())
    x, bias = np.array([0.03, 0.0]), 0.02
    s, p_last = np.array([x[0] - bias + initial_bias, 0.0, initial_bias]), 0.0
    out = []
    for k in range(round(seconds / PERIOD)):
        if kick_time is not None and k == round(kick_time / PERIOD):
            x[1] += 0.25
        y = x[0] - bias + 1e-3 * rng.standard_normal()
        if k:
            prior = A @ s + B * p_last
            s = prior + K * (y - C @ prior)
        xi = x[0] + x[1] / OMEGA
        out.append((k * PERIOD, xi, s[0] + s[1] / OMEGA, s[2]))
        p = xi + 1.0 * (xi - 0.03)  # drives the DCM back to 3 cm
        p_last = p + 5e-3 * rng.standard_normal()
        x = A2 @ x + B2 * p
    return np.array(out).T


def test_filter_follows_a_push_and_keeps_the_bias():
    """Started with the bias it has at rest (p - y, as the system starts),
    the filter keeps it within 4 mm through a 0.25 m/s kick (it takes part
    of the kick for bias), and its DCM
    follows the kicked one (a 7 cm jump) within 2 cm RMS over the next
    0.6 s, 5 mm RMS standing before it (the 1 mm CoM noise, differentiated)."""
    t, xi, estimate, bias = _simulate_lipm(0.02, kick_time=2.0, seconds=4.0)
    assert np.max(np.abs(bias - 0.02)) < 4e-3
    before, after = t < 2.0, (t >= 2.0) & (t < 2.6)
    assert np.sqrt(np.mean((estimate - xi)[before] ** 2)) < 5e-3
    assert np.sqrt(np.mean((estimate - xi)[after] ** 2)) < 0.02


def test_filter_learns_a_bias_it_starts_without():
    """Started with no bias, the filter learns the 2 cm one: within 3 mm
    after 25 s (its time constant, from the gain, about 8 s), and not
    within 3 mm in the first 2 s (the bias is learnt, not assumed)."""
    t, _, _, bias = _simulate_lipm(0.0, kick_time=None, seconds=30.0)
    assert abs(np.mean(bias[t > 25.0]) - 0.02) < 3e-3
    assert abs(np.mean(bias[t < 2.0]) - 0.02) > 3e-3


def _standing_estimate(figures, footholds, zmp, seconds):
    """The DcmEstimator's estimate (ESTIMATE_FIELDS -> value) after
    ``seconds`` in the walking posture, both feet loaded (290 N right, 280
    N left), the plan's ``footholds`` and the measured ``zmp`` held."""
    builder = DiagramBuilder()
    estimator = builder.AddSystem(
        DcmEstimator("humanoid", 0.814, 9.81, period=PERIOD, offset=0.0)
    )
    inputs = {
        "leg_angles": figures.q_legs,
        "trunk_roll_pitch": [0.0, 0.0],
        "foot_normal_forces": [290.0, 280.0],
        "footholds": footholds,
        "zmp_measured": zmp,
    }
    for name, value in inputs.items():
        source = builder.AddSystem(ConstantVectorSource(np.asarray(value, float)))
        builder.Connect(source.get_output_port(), estimator.GetInputPort(name))
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(seconds)
    context = estimator.GetMyContextFromRoot(simulator.get_context())
    return dict(
        zip(ESTIMATE_FIELDS, estimator.get_estimate_output_port().Eval(context))
    )


def test_system_estimates_a_standing_robots_com_offset(humanoid):
    """The DcmEstimator standing in the walking posture, both feet loaded,
    the ZMP measured 1 cm ahead of the kinematic CoM (a CoM the model puts
    1 cm too far back): the filter starts at rest there, the CoM estimate
    at the ZMP and the bias 1 cm, and they stay so; the velocity and the
    DCM settle; the kinematic CoM stays at 0."""
    _, figures = humanoid
    out = _standing_estimate(figures, [0.0, -0.095, 0.0, 0.095], [0.01, 0.0], 5.0)
    assert out["kinematic_com_x"] == pytest.approx(0.0, abs=1e-9)
    assert out["kinematic_com_y"] == pytest.approx(0.0, abs=1e-9)
    assert out["com_x"] == pytest.approx(0.01, abs=5e-4)
    assert out["bias_x"] == pytest.approx(0.01, abs=5e-4)
    assert out["dcm_x"] == pytest.approx(0.01, abs=5e-4)
    assert abs(out["com_vx"]) < 1e-3 and abs(out["bias_y"]) < 1e-6


def test_bad_params_are_refused():
    """A noise that is not positive is refused by the check, naming it."""
    refused = []
    DcmEstimatorParams(bias_noise=0.0).check(lambda f, r: refused.append((f, r)))
    assert refused and refused[0][0] == "bias_noise"


def test_odometry_places_a_foot_the_plan_has_wrong(humanoid):
    """Legged odometry: both feet loaded, the right carrying more (the
    anchor), the plan's foothold of the left 5 cm too far ahead. The left
    foot is placed from the right by the legs' kinematics, so the kinematic
    CoM stays above the feet (x = 0); read from the plan's footholds it
    would be 2.5 cm ahead (the left's share of 5 cm)."""
    _, figures = humanoid
    out = _standing_estimate(figures, [0.0, -0.095, 0.05, 0.095], [0.0, 0.0], 1.0)
    assert out["kinematic_com_x"] == pytest.approx(0.0, abs=1e-6)
    assert out["kinematic_com_y"] == pytest.approx(0.0, abs=1e-6)
