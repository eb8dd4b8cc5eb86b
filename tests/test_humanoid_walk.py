"""Tests of the humanoid walk (zmpwalk.diagrams.humanoid_walk)."""

import dataclasses

import numpy as np
import pytest

from zmpwalk.diagrams.humanoid_walk import (
    HumanoidWalkOptions,
    MakeHumanoidWalkDiagram,
    simulate_humanoid_walk,
)
from zmpwalk.diagrams.options import OptionsError
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.systems.control.ankle_zmp_lqr import ZMP_LOOP_FIGURES, ZmpLoopFigures
from zmpwalk.systems.control.stabilizer import DesignDecoupledStabilizer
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


def test_walk_reports_the_zmp_loop_figures_as_run(two_steps):
    """The walk's metrics carry the ZMP loop's figures on its linear model as
    run (ZmpLoopFigures of the design of the options as run, the nominal
    robot in its walking posture), |S| at the step frequency 2 pi /
    (single + double support) = 2 pi / 0.8 s."""
    options = two_steps.options
    figures = DeriveRobotFigures("humanoid", foot_separation=0.19)
    design = DesignDecoupledStabilizer(options.stabilizer_params, figures)
    expected = ZmpLoopFigures(design.zmp_loop, 2 * np.pi / 0.8)
    for name in ZMP_LOOP_FIGURES:
        assert two_steps.metrics[name] == pytest.approx(expected[name], rel=1e-12)
    assert expected["zmp_loop_sensitivity_step"] is not None


def test_two_step_walk_with_stabilizer(two_steps):
    """Two steps (and the closing step) of the Kaynov walk with the
    stabilizer, sensor noise and the 2 cm trunk CoM error: no fall, 0.4 m
    travelled (2 cm), the measured ZMP following its reference over the
    walking window (RMS <= 1.5 cm, largest <= 5 cm) with at least 2.5 cm to
    the support polygon's edge, trunk peaks below 1 deg, one log row per
    5 ms with the log's columns, a replay, and the options as they ran."""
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
    assert result.options.stabilizer_params.attitude_start_time == 4.0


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
    with pytest.raises(OptionsError, match="generator 'magic' is not one of"):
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
