"""Tests of the humanoid walk (zmpwalk.diagrams.humanoid_walk)."""

import dataclasses

import numpy as np
import pytest

from zmpwalk.diagrams.humanoid_options import standing_time
from zmpwalk.diagrams.humanoid_walk import (
    HumanoidWalkOptions,
    MakeHumanoidWalkDiagram,
    simulate_humanoid_walk,
)
from zmpwalk.diagrams.options import OptionsError
from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.robot_file import SIDES, load_robot_file
from zmpwalk.systems.control.ankle_zmp_lqr import (
    ZMP_LOOP_FIGURES,
    DesignAnkleZmpLoop,
    ZmpLoopFigures,
)
from zmpwalk.systems.control.compliant_ankle import LinearizeCompliantAnkle
from zmpwalk.systems.control.stabilizer_params import StabilizerParams
from zmpwalk.systems.planning.scenario import ScenarioError, load_scenario

COLUMNS = (
    "t com_x com_y com_z com_vx com_ax zmp_ref_x zmp_ref_y zmp_meas_x zmp_meas_y "
    "trunk_roll trunk_pitch phase"
).split()
METRICS = (
    "fell fall_time steps_completed distance_traveled_m "
    "max_trunk_pitch_deg max_trunk_roll_deg rms_zmp_error_walking_m "
    "max_zmp_error_walking_m min_support_margin_m p05_support_margin_m "
    "rms_zmp_error_standing_m min_support_margin_standing_m realtime_factor "
    "final_com_speed_mps zmp_loop_bandwidth_rad_s"
).split()


@pytest.fixture(scope="module")
def two_steps():
    scenario = dataclasses.replace(load_scenario("kaynov-ten-steps"), steps=2)
    return simulate_humanoid_walk(scenario, HumanoidWalkOptions())


def _reference_zmp_loop():
    """The sagittal ZMP loop designed directly (DesignAnkleZmpLoop on
    Drake's linearization of the compliant-ankle pendulum) from figures
    taken here, not through DeriveRobotFigures: the pendulum is everything
    above the ankle bushings (the plant's total mass less the bodies
    outboard of the bushing joints), its length the robot file's CoM height
    above the bushings' pivot (its height above the sole, feet flat at
    q = 0), on one foot's pitch compliance from the robot file; the default
    stabilizer parameters at the scenario's 5 ms control period."""
    robot = load_robot_file("humanoid")
    plant, handles = MakeKinematicHumanoid(robot)
    context = plant.CreateDefaultContext()
    bushings = [joint for side in SIDES for joint in handles.bushing_joints[side]]
    feet = plant.GetBodiesKinematicallyAffectedBy([j.index() for j in bushings])
    foot_mass = sum(plant.get_body(b).default_mass() for b in feet)
    pivot = np.mean(
        [
            handles.bushing_joints[side][0]
            .frame_on_parent()
            .CalcPoseInWorld(context)
            .translation()[2]
            - handles.foot_frame[side].CalcPoseInWorld(context).translation()[2]
            for side in SIDES
        ]
    )
    # ankle_compliance's [roll, pitch]: the same, so the frontal loop is
    # the sagittal one.
    stiffness, damping = (
        robot.ankle_compliance.stiffness,
        robot.ankle_compliance.damping,
    )
    assert (stiffness[0], damping[0]) == (stiffness[1], damping[1])
    params = StabilizerParams()
    n = params.support_bushings
    linearization = LinearizeCompliantAnkle(
        plant.CalcTotalMass(context) - foot_mass,
        robot.posture.com_height - pivot,
        n * stiffness[1],
        damping=n * damping[1],
        foot_mass=foot_mass,
    )
    return DesignAnkleZmpLoop(
        linearization, load_scenario("kaynov-ten-steps").dt, params
    )


@pytest.mark.slow
def test_walk_reports_the_zmp_loop_figures_as_run(two_steps):
    """The walk's metrics carry the ZMP loop's figures on its linear model as
    run, |S| at the step frequency 2 pi / (single + double support) =
    2 pi / 0.8 s, its bandwidth and feedback gain: those of the loop
    designed from the robot file's and the plant's own figures
    (``_reference_zmp_loop``), so a wrong figure on the walk's way to its
    design (robot figures, posture, stabilizer parameters) shows here."""
    reference = _reference_zmp_loop()
    expected = ZmpLoopFigures(reference, 2 * np.pi / 0.8)
    metrics = two_steps.metrics
    assert metrics["com_height_m"] == pytest.approx(0.814, abs=1e-9)
    assert expected["zmp_loop_sensitivity_step"] is not None
    # 1e-6: the posture solver's CoM height (0.814 within 1e-12 m) and the
    # mass sums' round-off move the figures by up to 5e-8; 1 mm more
    # pendulum length moves each by 4e-4 or more, 1 g more mass by 2e-7
    # to 2e-6.
    for name in ZMP_LOOP_FIGURES:
        assert metrics[name] == pytest.approx(expected[name], rel=1e-6), name
    assert metrics["zmp_loop_bandwidth_rad_s"] == pytest.approx(
        reference.bandwidth, rel=1e-6
    )
    np.testing.assert_allclose(
        metrics["zmp_feedback_gain"],
        reference.feedback_gain.ravel(),
        rtol=1e-6,
        atol=1e-12,
    )


@pytest.mark.slow
def test_two_step_walk_with_stabilizer(two_steps):
    """Two steps (and the closing step) of the Kaynov walk with the
    stabilizer, sensor noise and the 2 cm trunk CoM error: no fall, 0.4 m
    travelled (2 cm), the measured ZMP following its reference over the
    walking window (RMS <= 1.5 cm, largest <= 5 cm) with at least 2.5 cm to
    the support polygon's edge, trunk peaks below 1 deg, one log row per
    5 ms with the log's columns, a replay, and the hip attitude loop silent
    until the IMU's alignment has ended (standing_time, 4 s) and acting
    after it."""
    result = two_steps
    metrics, columns = result.metrics, result.columns
    assert list(metrics)[0] == "fell" and not metrics["fell"]
    for name in METRICS:
        assert name in metrics
    for name in COLUMNS:
        assert name in columns and len(columns[name]) == len(columns["t"])
    np.testing.assert_allclose(np.diff(columns["t"]), 0.005, atol=1e-9)
    assert set(columns["phase"]) == {"stand", "double", "single"}
    assert metrics["steps_completed"] == 3
    assert metrics["distance_traveled_m"] == pytest.approx(0.4, abs=0.02)
    assert metrics["rms_zmp_error_walking_m"] <= 0.015
    assert metrics["max_zmp_error_walking_m"] <= 0.05
    assert metrics["min_support_margin_m"] >= 0.025
    assert metrics["max_trunk_pitch_deg"] < 1.0
    assert metrics["max_trunk_roll_deg"] < 1.0
    assert "walk.png" in result.figures
    assert result.replay_html and "<html" in result.replay_html.lower()
    t = np.asarray(columns["t"])
    hips = np.abs(
        [columns[f"delta_{s}_hip_{a}"] for s in SIDES for a in ("roll", "pitch")]
    ).max(axis=0)
    start = standing_time(result.options)
    assert start == 4.0
    assert hips[t < start].max() == 0.0 and hips[t > start + 0.1].max() > 1e-4


@pytest.mark.slow
def test_ft_zmp_matches_contact_zmp_over_the_walk(two_steps):
    """The measured ZMP (F/T sensors -> per-foot CoP -> total ZMP) matches the
    ground truth from the plant's contact results within 2 mm RMS over the
    walk; the swing foot's inertial load stays below the loaded-foot
    threshold, so it does not enter."""
    assert two_steps.metrics["rms_ft_vs_contact_zmp_m"] < 2e-3


def test_builder_refuses_a_sagittal_scenario_and_an_unknown_generator():
    """MakeHumanoidWalkDiagram gives the one-line ScenarioError of
    require_feet_apart, and an OptionsError for a generator that is not
    one of METHODS, before it builds anything."""
    with pytest.raises(ScenarioError, match="humanoid needs its feet apart"):
        MakeHumanoidWalkDiagram(load_scenario("shibuya-table3-lpm"))
    with pytest.raises(OptionsError, match="field 'generator': 'magic' is not one of"):
        MakeHumanoidWalkDiagram(
            load_scenario("kaynov-ten-steps"), HumanoidWalkOptions(generator="magic")
        )


@pytest.mark.parametrize(
    "generator, pattern_systems",
    [
        ("convolution-online-tail", ("com_generator", "swing_foot", "whole_body_ik")),
        ("preview", ("com_pattern", "joint_pattern")),
    ],
)
def test_walk_diagram_names_its_systems_and_exports_its_ports(
    generator, pattern_systems
):
    """The walk diagram is named after its scenario, holds the named systems
    of the pattern (an online generator, the swing feet and the IK as Drake
    systems; an offline pattern played back from trajectory sources) and of
    the loop, exports its ports by name, and its handles carry the scenario
    with its initial stand lengthened by the standing time (4 s)."""
    scenario = load_scenario("kaynov-ten-steps")
    h = MakeHumanoidWalkDiagram(scenario, HumanoidWalkOptions(generator=generator))
    assert h.diagram.get_name() == "humanoid_walk_kaynov-ten-steps"
    names = {system.get_name() for system in h.diagram.GetSystems()}
    for name in (
        "zmp_reference",
        *pattern_systems,
        "stabilizer",
        "joint_reference_adder",
        "attitude_estimator",
        "log",
        "log_signals",
    ):
        assert name in names, name
    for port in (
        "zmp_ref",
        "zmp_measured",
        "trunk_roll_pitch",
        "desired_state",
        "plant_state",
    ):
        assert h.diagram.HasOutputPort(port), port
    assert h.scenario.initial_stand == pytest.approx(
        scenario.initial_stand + 4.0, abs=1e-12
    )
    if generator == "convolution-online-tail":
        online = h.diagram.GetSubsystemByName("com_generator")
        assert type(online).__name__ == "ConvolutionGenerator"


@pytest.mark.slow
def test_dcm_estimate_tracks_the_true_com_and_dcm(two_steps):
    """The DCM estimator, from encoders, IMU and F/T sensors only, against
    the plant's true CoM (which carries the 2 cm trunk CoM error the model
    lacks): the filtered CoM beats the kinematic one and is within 4 mm RMS
    walking and standing (where the bias, learnt slowly, still drifts with
    the ankles' load); the DCM within 1 cm walking, 5 mm standing."""
    m = two_steps.metrics
    kinematic = m["rms_kinematic_com_estimate_error_walking_m"]
    assert m["rms_com_estimate_error_walking_m"] < min(kinematic, 0.004)
    assert m["rms_com_estimate_error_standing_m"] < 0.004
    assert m["rms_dcm_estimate_error_walking_m"] < 0.01
    assert m["rms_dcm_estimate_error_standing_m"] < 0.005
    for name in ("com_x_est", "dcm_y_est", "com_kin_x", "bias_x_est", "dcm_x"):
        assert len(two_steps.columns[name]) == len(two_steps.columns["t"])


@pytest.mark.slow
def test_the_stabilizer_does_not_make_a_push_worse():
    """The default walk pushed forward with 150 N for 0.1 s at 8.5 s (15 N s,
    the left foot standing): without the stabilizer it falls; with it (the
    hips limited to 0.01 rad, StabilizerParams.hip_limit) it completes every
    step."""
    from zmpwalk.systems.disturbance.push import Push

    scenario = load_scenario("kaynov-ten-steps")
    push = [Push(time=8.5, fx=150.0, duration=0.1)]
    runs = {
        on: simulate_humanoid_walk(
            scenario,
            HumanoidWalkOptions(stabilizer=on, pushes=push, record=False, quiet=True),
        ).metrics
        for on in (True, False)
    }
    assert not runs[True]["fell"] and runs[True]["steps_completed"] == 11
    assert runs[False]["fell"]


@pytest.mark.slow
def test_step_adjustment_steps_on_a_push_and_leaves_a_walk_alone():
    """Online step adjustment on the default walk. Unpushed, it never
    engages: the log is the one with it off, sample for sample. Pushed
    toward the swing side with 150 N for 0.1 s at 8.5 s (15 N s, the left
    foot standing, -y the swing side), it moves a landing outward by more
    than 5 cm, completes every step and ends with its CoM within 15 cm of
    the unpushed walk's."""
    from zmpwalk.systems.disturbance.push import Push

    scenario = load_scenario("kaynov-ten-steps")

    def walk(on, pushes=()):
        options = HumanoidWalkOptions(
            step_adjustment=on, pushes=list(pushes), record=False, quiet=True
        )
        return simulate_humanoid_walk(scenario, options)

    off, on = walk(False), walk(True)
    for name in ("com_x", "com_y", "zmp_meas_x", "zmp_meas_y", "trunk_pitch"):
        np.testing.assert_array_equal(on.columns[name], off.columns[name])
    assert on.metrics["max_step_adjustment_m"] == 0.0
    pushed = walk(True, [Push(time=8.5, fy=-150.0, duration=0.1)])
    m, c = pushed.metrics, pushed.columns
    assert not m["fell"] and m["steps_completed"] == 11
    assert np.min(c["step_landing_y"]) < -0.05
    end = np.array([off.columns["com_x"][-1], off.columns["com_y"][-1]])
    assert np.hypot(c["com_x"][-1] - end[0], c["com_y"][-1] - end[1]) < 0.15
