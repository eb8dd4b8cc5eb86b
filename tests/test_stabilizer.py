"""Tests of Kaynov's decoupled stabilizer (zmpwalk.systems.control.stabilizer)."""

import numpy as np
import pytest
import scipy.linalg

from zmpwalk.diagrams.humanoid_balance import BalanceOptions, simulate_balance
from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.systems.control.ankle_zmp_lqr import MakeAnkleZmpController
from zmpwalk.systems.control.compliant_ankle import LinearizeCompliantAnkle
from zmpwalk.systems.control.stabilizer import DesignDecoupledStabilizer
from zmpwalk.systems.control.stabilizer_params import (
    STANDING_ATTITUDE_BANDWIDTH,
    StabilizerParams,
)

PERIOD = 0.005  # s, the walk's control period


def _sampled_loop_radius(design, stiffness, weight):
    """Spectral radius of the sampled loop of the ZMP controller (designed
    for the single-support pendulum) on a compliant-ankle pendulum of
    ``stiffness``, each ankle getting ``weight`` of the command: the plant
    held over each period, the ZMP seeing the command held before."""
    p = design.pendulum
    ratio = stiffness / p["stiffness"]
    lin = LinearizeCompliantAnkle(
        p["mass"],
        p["length"],
        stiffness,
        p["damping"] * ratio,
        foot_mass=p["foot_mass"],
    )
    loop = design.zmp_loop
    A, B = lin.A(), lin.B() * weight
    C, D = lin.C(), lin.D() * weight
    n = A.shape[0]
    Phi = scipy.linalg.expm(
        np.block([[A, B], [np.zeros((1, n + 1))]]) * loop.time_period
    )
    Ap, Bp = Phi[:n, :n], Phi[:n, n:]
    state = MakeAnkleZmpController(loop).GetSubsystemByName("ankle_zmp_state")
    Ac, Bc, Cc = state.A(), state.B()[:, :1], state.C()
    # State [x (2), u_prev, controller]: u = Cc x_c, y = C x + D u_prev.
    m = len(Ac)
    M = np.zeros((n + 1 + m, n + 1 + m))
    M[:n, :n], M[:n, n + 1 :] = Ap, Bp @ Cc
    M[n, n + 1 :] = Cc
    M[n + 1 :, :n], M[n + 1 :, n : n + 1] = Bc @ C, Bc @ D
    M[n + 1 :, n + 1 :] = Ac
    return np.max(np.abs(np.linalg.eigvals(M)))


def test_design_time_scales_and_stability():
    """The ZMP loop's state feedback and the whole sampled loop are stable,
    and the attitude loop is faster than the ZMP loop by more than the
    humanoid's double-pendulum ratio (Drake linearization), itself above eq.
    9's sqrt(l1 / l2). The sampled loop on the pendulum is stable in single
    support (stiffness K, full command), in double support (2 K, half the
    command on each ankle) and with the bushing 30 % softer or stiffer."""
    design = DesignDecoupledStabilizer(StabilizerParams(), period=PERIOD)
    assert design.period == PERIOD
    assert np.all(np.abs(design.zmp_loop.closed_loop_poles) < 1.0)
    ratio = design.double_pendulum
    assert ratio.ratio > ratio.eq9_ratio
    assert design.loop_ratio > ratio.ratio
    K = design.pendulum["stiffness"]
    for stiffness, weight in ((K, 1.0), (2 * K, 0.5), (0.7 * K, 1.0), (1.3 * K, 1.0)):
        assert _sampled_loop_radius(design, stiffness, weight) < 1.0


@pytest.mark.parametrize("com_height", [0.78, 0.814])
def test_double_pendulum_legs_reach_the_hip_axes(com_height):
    """The built-in humanoid's double pendulum, derived from its model in
    the walking posture with its CoM at com_height: l1 is the height of the
    hip pitch axes above the ankle pitch axes in Drake's model (to 1e-9 m),
    l2 the trunk CoM's 0.491 m above the hip line (humanoid.urdf), m2 the
    trunk's 25.7 kg, and the design uses them: its eq. 9 ratio is
    sqrt(l1 / l2) (to 1e-12)."""
    figures = DeriveRobotFigures("humanoid", com_height)
    plant, handles = MakeKinematicHumanoid("humanoid")
    context = plant.CreateDefaultContext()
    SetHumanoidPosture(plant, context, handles, figures.q_legs, figures.X_WPelvis)

    def height(joint_name):
        frame = plant.GetJointByName(joint_name).frame_on_child()
        return frame.CalcPoseInWorld(context).translation()[2]

    pendulum = figures.double_pendulum
    for side in ("right", "left"):
        l1 = height(f"{side}_hip_pitch") - height(f"{side}_ankle_pitch")
        np.testing.assert_allclose(pendulum["l1"], l1, atol=1e-9)
    np.testing.assert_allclose(pendulum["l2"], 0.491, atol=1e-9)
    np.testing.assert_allclose(pendulum["m2"], 25.7, atol=1e-12)
    design = DesignDecoupledStabilizer(figures=figures, period=PERIOD)
    np.testing.assert_allclose(
        design.double_pendulum.eq9_ratio,
        np.sqrt(pendulum["l1"] / pendulum["l2"]),
        atol=1e-12,
    )


def _balance(
    excite, amplitude, stabilizer, cycles, settle, frequency=0.5, noise=False, seed=0
):
    options = BalanceOptions(
        excite=excite,
        amplitude_deg=amplitude,
        frequency_hz=frequency,
        stabilizer=stabilizer,
        cycles=cycles,
        settle_time=settle,
        record=False,
        sensor_noise=noise,
        seed=seed,
    )
    return simulate_balance(options)


@pytest.mark.slow
def test_static_attitude_test_meets_the_target():
    """Kaynov Fig. 8 (Sec. V): a 5 deg sinusoidal ankle pitch excitation,
    quasi-static at 0.1 Hz (the ZMP's dynamic term z_c w^2 / g is 3% of the
    CoM shift), the attitude loop at its standing bandwidth
    (STANDING_ATTITUDE_BANDWIDTH, 320 rad/s): with ideal sensors the trunk
    pitch varies by at most 0.02 deg (measured 0.016; the rate law's lag
    alone is 5 deg x 2 pi 0.1 / 320 = 0.010 deg), with sensor noise by less
    than 0.06 deg (the IMU's noise and bias walk through the estimate:
    0.029-0.047 deg over seeds 0-5, 0.044 for seed 0), far below the
    paper's 0.1 deg; without the stabilizer it follows the legs (more than
    4 deg)."""
    ideal = _balance("ankle", 5.0, True, 1.0, 0.3, frequency=0.1).metrics
    noisy = _balance("ankle", 5.0, True, 1.0, 0.3, frequency=0.1, noise=True)
    noisy = noisy.metrics
    off = _balance("ankle", 5.0, False, 0.5, 0.0, frequency=0.1, noise=True).metrics
    print(
        f"\ntrunk pitch variation: {ideal['trunk_pitch_variation_deg']:.4f} deg "
        f"ideal sensors, {noisy['trunk_pitch_variation_deg']:.4f} deg with noise, "
        f"{off['trunk_pitch_variation_deg']:.3f} deg off"
    )
    assert not ideal["fell"] and not noisy["fell"] and not off["fell"]
    assert ideal["attitude_loop_bandwidth_rad_s"] == STANDING_ATTITUDE_BANDWIDTH
    assert ideal["trunk_pitch_variation_deg"] <= 0.02
    assert noisy["trunk_pitch_variation_deg"] < 0.06
    assert off["trunk_pitch_variation_deg"] > 4.0


@pytest.mark.slow
def test_zmp_loop_reduces_zmp_error_on_the_humanoid():
    """Signs on the real humanoid: after one period of a 3 deg hip pitch
    excitation (0.5 Hz) the ZMP settles (within 5 mm of its final value) in
    less than 0.7 of the open loop's time (measured 0.70 s against 1.14 s),
    and stays in the support polygon, with or without the loop (its signed
    margin positive: measured 32 mm and 23 mm at the least)."""
    settle = {}
    for stabilizer in (True, False):
        metrics = _balance("hip", 3.0, stabilizer, 1.0, 1.5).metrics
        settle[stabilizer] = metrics["zmp_settle_time_s"]
        margin = metrics["min_support_margin_standing_m"]
        print(f"\nstabilizer {stabilizer}: least support margin {margin * 1e3:.1f} mm")
        assert margin > 0.0
    print(f"ZMP settling time: {settle[True]:.3f} s on, {settle[False]:.3f} s off")
    assert settle[True] < 0.7 * settle[False]
