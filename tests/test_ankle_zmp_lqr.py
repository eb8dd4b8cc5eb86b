"""Tests of the ankle ZMP loop: the tracking LQR with its offset estimate on
the nonlinear compliant-ankle pendulum, the sensitivity against a simulated
disturbance response, and the design's figures on the humanoid."""

import numpy as np
import pytest
import scipy.signal
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    VectorLogSink,
    ZeroOrderHold,
)

from zmpwalk.models.pendulums import MakeCompliantAnklePendulum
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.systems.control.ankle_zmp_lqr import (
    ZMP_LOOP_FIGURES,
    DesignAnkleZmpLoop,
    MakeAnkleZmpController,
    ZmpLoopFigures,
    ZmpLoopSensitivity,
    ZmpReferenceStep,
    zmp_step_figures,
)
from zmpwalk.systems.control.compliant_ankle import LinearizeCompliantAnkle
from zmpwalk.systems.control.stabilizer_params import StabilizerParams

MASS, LENGTH, STIFFNESS, DAMPING = 56.8, 0.709, 5000.0, 150.0
PERIOD = 0.005
STEP_FREQUENCY = 2 * np.pi / 0.8  # rad/s, kaynov-ten-steps: a step every 0.8 s
# A fast loop for the pendulum tests: a faster offset estimate and a more
# trusted measurement than the walk's (StabilizerParams' 3e-9 and 0.1).
FAST_LOOP = StabilizerParams(disturbance_noise=3e-8, measurement_noise=1e-6)


@pytest.fixture(scope="module")
def design():
    lin = LinearizeCompliantAnkle(MASS, LENGTH, STIFFNESS, DAMPING, foot_mass=1.2)
    return DesignAnkleZmpLoop(lin, PERIOD, FAST_LOOP)


def _simulate_pendulum(design, reference, offset, duration):
    """The controller on Drake's nonlinear pendulum; the measured ZMP is the
    pendulum's plus a constant ``offset``. Returns (t, true ZMP, measured)."""
    builder = DiagramBuilder()
    pendulum = builder.AddSystem(
        MakeCompliantAnklePendulum(MASS, LENGTH, STIFFNESS, DAMPING, foot_mass=1.2)
    )
    controller = builder.AddSystem(MakeAnkleZmpController(design))
    # The stabilizer's joint corrections hold the command over a period.
    hold = builder.AddSystem(ZeroOrderHold(PERIOD, 1))
    measured = builder.AddSystem(Adder(2, 1))
    bias = builder.AddSystem(ConstantVectorSource([offset]))
    target = builder.AddSystem(ConstantVectorSource([reference]))
    builder.Connect(pendulum.GetOutputPort("zmp"), measured.get_input_port(0))
    builder.Connect(bias.get_output_port(), measured.get_input_port(1))
    builder.Connect(measured.get_output_port(), controller.GetInputPort("zmp_measured"))
    builder.Connect(target.get_output_port(), controller.GetInputPort("zmp_ref"))
    builder.Connect(controller.GetOutputPort("ankle_command"), hold.get_input_port())
    builder.Connect(hold.get_output_port(), pendulum.GetInputPort("motor_angle"))
    logs = {}
    for name, port in (
        ("true", pendulum.GetOutputPort("zmp")),
        ("measured", measured.get_output_port()),
    ):
        logs[name] = builder.AddSystem(VectorLogSink(1, publish_period=PERIOD))
        builder.Connect(port, logs[name].get_input_port())
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(duration)
    context = simulator.get_context()
    true = logs["true"].FindLog(context)
    return (
        true.sample_times(),
        true.data()[0],
        logs["measured"].FindLog(context).data()[0],
    )


def test_tracks_a_reference_step_on_the_nonlinear_pendulum(design):
    """A 3 cm reference step on Drake's nonlinear pendulum: the ZMP first moves
    the other way (the zeros at +-sqrt(g/l)), then settles on the reference
    (within 0.1 mm after 2 s)."""
    t, zmp, _ = _simulate_pendulum(design, 0.03, 0.0, 2.5)
    assert zmp.min() < -0.01
    assert np.abs(zmp[t > 2.0] - 0.03).max() < 1e-4


def test_removes_a_constant_offset_of_the_measured_zmp(design):
    """With a 2 cm offset on the measurement (as a CoM error gives) the
    estimated offset makes the *measured* ZMP reach the reference: integral
    action (within 0.1 mm after 8 s: the zeros make the estimate slow); the
    true ZMP sits at r - d."""
    t, zmp, measured = _simulate_pendulum(design, 0.0, 0.02, 8.5)
    late = t > 8.0
    assert np.abs(measured[late]).max() < 1e-4
    np.testing.assert_allclose(zmp[late], -0.02, atol=1e-4)


def test_sensitivity_matches_a_simulated_disturbance(design):
    """|S| at 2 and 7.85 rad/s from the transfer function equals the ratio of
    the measured ZMP's steady amplitude to a sinusoidal disturbance added to
    it, simulated on the loop's matrices (rtol 1e-3)."""
    state = MakeAnkleZmpController(design).GetSubsystemByName("ankle_zmp_state")
    A, B, C = state.A(), state.B(), state.C()
    for omega in (2.0, STEP_FREQUENCY):
        x_plant, x = np.zeros(3), np.zeros(len(A))
        k_end = int(round(40.0 / PERIOD))
        samples = []
        for k in range(k_end):
            d = np.sin(omega * PERIOD * k)
            y = (design.C @ x_plant).item() + d
            u = (C @ x).item()  # zero reference: no feedthrough term
            x = A @ x + B[:, 0] * y
            x_plant = design.Ad @ x_plant + design.Bd[:, 0] * u
            samples.append(y)
        last = np.array(samples[-int(round(8 * np.pi / omega / PERIOD)) :])
        amplitude = 0.5 * (last.max() - last.min())
        S = abs(ZmpLoopSensitivity(design, [omega])[0])
        assert amplitude == pytest.approx(S, rel=1e-3)


def test_humanoid_design_figures():
    """On the humanoid's pendulum at the walk's weights: the offset estimate
    gives |S| <= 0.1 at DC (1e-4 rad/s), the loop is robust (peak |S| <= 1.5,
    a gain margin above 3) and a 3 cm reference step settles within 3 mm in
    <= 0.5 s on the loop as run, after the zeros' undershoot. The price of
    that robustness is little authority at the step frequency: |S| there is
    above 0.9 (pushing it below 0.5 with a faster estimate made the walk
    track worse, as the README's loop study shows)."""
    figures = DeriveRobotFigures("humanoid").pendulum["pitch"]
    lin = LinearizeCompliantAnkle(
        figures.mass,
        figures.length,
        figures.stiffness,
        figures.damping,
        foot_mass=figures.foot_mass,
    )
    design = DesignAnkleZmpLoop(lin, PERIOD, StabilizerParams())
    omega = np.logspace(-2, np.log10(np.pi / PERIOD), 400)
    assert abs(ZmpLoopSensitivity(design, [1e-4])[0]) <= 0.1
    assert np.abs(ZmpLoopSensitivity(design, omega)).max() <= 1.5
    assert abs(ZmpLoopSensitivity(design, [STEP_FREQUENCY])[0]) > 0.9
    t, zmp, _ = ZmpReferenceStep(design, 0.03, 2.0)
    outside = np.flatnonzero(np.abs(zmp - 0.03) > 0.003)
    assert t[outside[-1]] + PERIOD <= 0.5
    assert zmp.min() < 0.0
    assert np.all(np.abs(design.closed_loop_poles) < 1.0)


def test_controller_converts_to_autodiff(design):
    """The controller is a Drake LinearSystem: it converts to AutoDiffXd, so
    it can be linearized with a plant."""
    assert MakeAnkleZmpController(design, planes=2).ToAutoDiffXdMaybe() is not None


def _closed_loop(design):
    """The loop as run from Drake's controller (its LinearSystem and
    reference feedthrough) and the plant as run, as scipy state spaces:
    the reference (m) to the ZMP, and an additive ZMP disturbance (m) to the
    measured ZMP (the sensitivity)."""
    controller = MakeAnkleZmpController(design)
    state = controller.GetSubsystemByName("ankle_zmp_state")
    Df = controller.GetSubsystemByName("reference_feedthrough").D()[0, 0]
    Ac, Bc, Cc = state.A(), state.B(), state.C()
    Ap, Bp, Cp = design.Ad, design.Bd, design.C
    n, m = len(Ap), len(Ac)
    # x = [plant, controller]; u = Cc x_c + Df r; the controller reads y + d.
    A = np.block([[Ap, Bp @ Cc], [Bc[:, :1] @ Cp, Ac]])
    B_ref = np.vstack([Bp * Df, Bc[:, 1:]])
    B_dist = np.vstack([np.zeros((n, 1)), Bc[:, :1]])
    C = np.hstack([Cp, np.zeros((1, m))])
    T = design.time_period
    reference = scipy.signal.StateSpace(A, B_ref, C, [[0.0]], dt=T)
    disturbance = scipy.signal.StateSpace(A, B_dist, C, [[1.0]], dt=T)
    return reference, disturbance


def test_loop_figures_match_the_closed_loop(design):
    """ZmpLoopFigures against the closed loop assembled from Drake's
    controller as a state space: |S| at DC and at the step frequency (rtol
    1e-9); the peak of |S| at least the largest on a grid of 20000
    frequencies up to Nyquist, where it is (rtol 1e-9) a local maximum
    (0.01% either side is lower), within one grid spacing of the grid's
    argmax; and the 3 cm reference step's settle time (3 mm band; to one
    period) and undershoot (to 1e-12 m) from scipy's dlsim of the loop.
    Without a step frequency, no |S| at it."""
    figures = ZmpLoopFigures(design, STEP_FREQUENCY)
    assert list(figures) == list(ZMP_LOOP_FIGURES)
    reference, disturbance = _closed_loop(design)
    T = design.time_period

    def S(omega):
        # C (zI - A)^-1 B + D of the closed loop, solved at each z (scipy's
        # dfreqresp goes through a transfer function, which loses the
        # digits at DC where the offset estimate's pole at z = 1 cancels).
        A, B = disturbance.A, disturbance.B
        C, D = disturbance.C, disturbance.D
        eye = np.eye(len(A))
        return np.array(
            [
                abs((C @ np.linalg.solve(z * eye - A, B) + D).item())
                for z in np.exp(1j * np.asarray(omega) * T)
            ]
        )

    assert figures["zmp_loop_sensitivity_dc"] == pytest.approx(S([1e-4])[0], rel=1e-9)
    assert figures["zmp_loop_sensitivity_step"] == pytest.approx(
        S([STEP_FREQUENCY])[0], rel=1e-9
    )
    omega = np.linspace(1e-3, np.pi / T, 20000)
    dense = S(omega)
    peak = figures["zmp_loop_sensitivity_peak"]
    at = figures["zmp_loop_sensitivity_peak_frequency_rad_s"]
    assert peak >= dense.max() - 1e-12
    assert S([at])[0] == pytest.approx(peak, rel=1e-9)
    assert np.all(S([at * (1 - 1e-4), at * (1 + 1e-4)]) < peak)
    assert abs(at - omega[np.argmax(dense)]) <= omega[1] - omega[0]
    t = T * np.arange(int(round(3.0 / T)))
    _, zmp, _ = scipy.signal.dlsim(reference, np.full(len(t), 0.03), t)
    zmp = zmp.ravel()
    outside = np.flatnonzero(np.abs(zmp - 0.03) > 3e-3)
    assert figures["zmp_loop_step_settle_time_s"] == pytest.approx(
        t[outside[-1]] + T, abs=T + 1e-12
    )
    assert figures["zmp_loop_step_undershoot_m"] == pytest.approx(-zmp.min(), abs=1e-12)
    assert ZmpLoopFigures(design)["zmp_loop_sensitivity_step"] is None


def test_step_figures_of_a_sampled_response():
    """zmp_step_figures on a response with known answers: a first move of
    -5 mm, then the step within the band from 0.4 s on: settle time 0.4 s
    after a start at 1 s (the end of the last sample out), undershoot 5 mm;
    no sample out gives 0; a last sample still out gives None; a backward
    step's undershoot is its forward excursion."""
    t = 0.01 * np.arange(300)
    zmp = np.where(t < 1.0, 0.0, 0.03)
    zmp[(t >= 1.0) & (t < 1.1)] = -0.005
    zmp[(t >= 1.1) & (t < 1.4)] = 0.02
    settle, undershoot = zmp_step_figures(t, zmp, 0.03, start=1.0)
    assert settle == pytest.approx(0.4, abs=1e-12)
    assert undershoot == pytest.approx(0.005, abs=1e-15)
    assert zmp_step_figures(t, np.full(len(t), 0.03), 0.03)[0] == 0.0
    zmp[-1] = 0.0
    assert zmp_step_figures(t, zmp, 0.03, start=1.0)[0] is None
    assert zmp_step_figures(t, -zmp, -0.03, start=1.0)[1] == pytest.approx(0.005)
