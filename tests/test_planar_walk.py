"""The sagittal walk of planar10 end to end: Shibuya's scenarios walk with
the F/T-measured ZMP on the plan's and well inside the support, the stop
scenario stops, LPM removes LIPM's acceleration jump (planned and
simulated), the F/T ZMP is the contact results', the convolution generator
plugs into the same diagram, a fall is detected, bad input is refused."""

import json

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from zmpwalk.diagrams.cli.main import EXIT_BAD_INPUT, main
from zmpwalk.diagrams.planar_disturbance import KneeDisturbance
from zmpwalk.diagrams.planar_walk import (
    FALL_HEIGHT,
    FALL_TILT,
    MakePlanarWalkDiagram,
    PlanarWalkOptions,
    simulate_planar_walk,
)
from zmpwalk.diagrams.results.walk_result import run_with_progress
from zmpwalk.models.contact import LOADED_FOOT_FORCE
from zmpwalk.models.planar10 import JOINT_NAMES, SOLE
from zmpwalk.systems.control.joint_servo import TABLE_II_KP
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan
from zmpwalk.systems.planning.contact_schedule import SINGLE
from zmpwalk.systems.planning.scenario import SCENARIO_DIR, load_scenario

COLUMNS = (
    "t",
    "com_x",
    "com_z",
    "com_vx",
    "com_ax",
    "zmp_ref_x",
    "zmp_meas_x",
    "zmp_true_x",
    "trunk_pitch",
    "phase",
)


@pytest.mark.slow
def test_stop_scenario_walks_and_stops(tmp_path):
    """shibuya-table4-stop through the CLI with the default servo (PD +
    DOB): all steps, no fall; over the walking window the F/T-measured ZMP
    tracks the plan within 5 mm RMS (3.9 measured) and 2 cm at worst (1.9),
    at least 5 cm inside the support interval (6.9 measured; the logged
    minimum as recomputed from the log), the standing parts too, where it
    tracks within 7 mm RMS (6.2 measured, the contact and the DOB settling
    over the first 0.3 s; 2.6 with the implicit PD); the F/T ZMP is the
    contact results' within 3 mm RMS (2.7); at rest (< 1 mm/s, 0.02
    measured) in the stop double support; the files of the contract."""
    out = tmp_path / "walk"
    assert (
        main(["walk", "--robot", "planar10", "shibuya-table4-stop", "--out", str(out)])
        == 0
    )
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["fell"] is False and metrics["fall_time"] is None
    assert metrics["steps_completed"] == metrics["steps_planned"] == 2
    assert metrics["rms_zmp_error_walking_m"] < 5e-3
    assert metrics["max_zmp_error_walking_m"] < 0.02
    assert metrics["rms_zmp_error_walking_x_m"] == metrics["rms_zmp_error_walking_m"]
    assert metrics["min_support_margin_m"] > 0.05
    assert metrics["p05_support_margin_m"] > 0.06
    assert metrics["min_support_margin_standing_m"] > 0.05
    assert metrics["servo"] == "pd-dob"
    assert metrics["rms_zmp_error_standing_m"] < 7e-3
    assert metrics["rms_ft_vs_contact_zmp_m"] < 3e-3
    assert metrics["multibody_zmp_rms_error_planned_m"] < 2e-4
    assert metrics["multibody_zmp_rms_error_uncorrected_m"] > 0.04
    assert metrics["final_com_speed_mps"] < 1e-3
    assert abs(metrics["distance_traveled_m"] - 0.225) < 5e-3  # feet 0.15, 0.3
    # The CoG stops over the stop double support, between the feet at 0.15, 0.3.
    header = (out / "log.csv").read_text().splitlines()[0].split(",")
    assert all(c in header for c in COLUMNS)
    rows = np.genfromtxt(
        out / "log.csv", delimiter=",", skip_header=1, usecols=range(len(header) - 1)
    )
    com_x = rows[:, header.index("com_x")]
    assert 0.15 < com_x[-1] < 0.3
    # The smallest distance of the measured ZMP to the nearer end of the
    # support interval over the walking window's samples with a measured
    # ZMP, from the log.
    column = {name: rows[:, header.index(name)] for name in header[:-1]}
    plan = MakeSagittalPlan(load_scenario("shibuya-table4-stop"), "lpm", SOLE)
    singles = [p for p in plan.schedule.phases if p.kind == SINGLE]
    t = column["t"]
    rows_walking = (
        (column["in_contact"] > 0.5)
        & (t >= singles[0].t_start)
        & (t <= singles[-1].t_end)
    )
    zmp = column["zmp_meas_x"][rows_walking]
    distance = [
        min(x - low, high - x)
        for x, low, high in zip(
            zmp,
            column["support_min_x"][rows_walking],
            column["support_max_x"][rows_walking],
        )
    ]
    assert metrics["min_support_margin_m"] == pytest.approx(min(distance), abs=1e-12)
    assert metrics["min_support_margin_m"] < SOLE.heel
    assert set(
        np.genfromtxt(
            out / "log.csv",
            delimiter=",",
            skip_header=1,
            usecols=len(header) - 1,
            dtype=str,
        )
    ) <= {"stand", "single", "double"}
    assert (out / "walk.png").stat().st_size > 10_000
    replay = (out / "replay.html").read_text()
    assert replay.startswith("<!DOCTYPE html>") or "<html" in replay[:500]
    assert len(replay) > 1_000_000  # meshcat.js inlined: self-contained


def _walk_table3(planner, servo):
    return simulate_planar_walk(
        load_scenario(f"shibuya-table3-{planner}"),
        PlanarWalkOptions(planner=planner, servo=servo, record=False),
    )


@pytest.fixture(scope="module")
def table3():
    """shibuya-table3-lpm and -lipm walked with the default servo (PD +
    DOB), without the replay."""
    return {planner: _walk_table3(planner, "pd-dob") for planner in ("lpm", "lipm")}


@pytest.fixture(scope="module")
def table3_implicit_pd():
    """The same walks on Drake's implicit PD, the servo the bounds were
    first set for."""
    return {planner: _walk_table3(planner, "pd") for planner in ("lpm", "lipm")}


@pytest.mark.slow
@pytest.mark.parametrize(
    "planner, servo, rms_bound",
    [
        ("lpm", "pd-dob", 8e-3),
        ("lipm", "pd-dob", 1.5e-2),
        ("lpm", "pd", 8e-3),
        ("lipm", "pd", 1.2e-2),
    ],
)
def test_table3_walks_track_the_plan(
    table3, table3_implicit_pd, planner, servo, rms_bound
):
    """Table III's four strides, LPM and LIPM, with the default servo (PD +
    DOB) and with Drake's implicit PD: no fall, all five steps, the planned
    distance walked at the feet within 1 cm (1 mm measured);
    over the walking window the F/T ZMP tracks the plan within the bound
    (PD + DOB: 6.1 and 13.8 mm measured, the goal is 1.5 cm; LIPM's
    instantaneous exchanges throw the stiffer servo's ZMP up to 6 cm past
    the new stance ankle for 0.1 s; implicit PD: 4.2 and 6.0 mm, held to
    the bounds set before the DOB) and stays 5 cm inside the support
    interval (6.9, 5.8 measured); the pattern's multibody ZMP is on the
    plan (LIPM: its instantaneous exchanges leave 1.4 mm)."""
    walks = table3 if servo == "pd-dob" else table3_implicit_pd
    m = walks[planner].metrics
    assert not m["fell"] and m["steps_completed"] == m["steps_planned"] == 5
    phases = MakeSagittalPlan(
        load_scenario(f"shibuya-table3-{planner}"), planner, SOLE
    ).schedule.phases
    planned = np.mean([phases[-1].left[0], phases[-1].right[0]]) - np.mean(
        [phases[0].left[0], phases[0].right[0]]
    )
    assert abs(m["distance_traveled_m"] - planned) < 0.01
    assert m["rms_zmp_error_walking_m"] < rms_bound
    assert m["min_support_margin_m"] > 0.05
    assert m["p05_support_margin_m"] > 0.06
    assert m["min_support_margin_standing_m"] > 0.05
    assert m["multibody_zmp_rms_error_planned_m"] < {"lpm": 2e-4, "lipm": 2e-3}[planner]
    assert m["final_com_speed_mps"] < 1e-3


@pytest.mark.slow
@pytest.mark.parametrize("servo, lipm_jump", [("pd-dob", 0.5), ("pd", 1.0)])
def test_lpm_removes_the_simulated_acceleration_jump(
    table3, table3_implicit_pd, servo, lipm_jump
):
    """Shibuya's point on the simulated robot: the whole-body CoM's
    acceleration jumps at LIPM's support exchanges (0.75 m/s^2 measured
    with PD + DOB, 1.9 with the implicit PD; the planned waist's 3.57 m/s^2
    shared with the legs and spread by the landing), not at LPM's
    switches (0.04); >= 10x (18 measured with PD + DOB)."""
    walks = table3 if servo == "pd-dob" else table3_implicit_pd
    lpm = walks["lpm"].metrics["max_com_accel_jump_at_switch_simulated"]
    lipm = walks["lipm"].metrics["max_com_accel_jump_at_switch_simulated"]
    assert lipm > lipm_jump
    assert lipm >= 10 * lpm


@pytest.mark.slow
def test_dob_rejects_a_knee_disturbance(table3):
    """5 N m on the stance knee from the middle of the second single support
    of shibuya-table3-lpm (PD + DOB): no fall, all five steps, and over the
    rest of that support the knee's error moves (against the undisturbed
    walk) by less than 0.01 of the PD alone's d / (J_n K_p) = 0.68 mrad
    (0.0004 mrad measured; 0.68 with the DOB off, 2.1 with the implicit PD,
    in benchmarks/planar_walk.py)."""
    disturbed = simulate_planar_walk(
        load_scenario("shibuya-table3-lpm"),
        PlanarWalkOptions(
            planner="lpm", record=False, knee_disturbance=KneeDisturbance(5.0)
        ),
    ).metrics
    undisturbed = table3["lpm"].metrics
    assert not disturbed["fell"]
    assert disturbed["steps_completed"] == disturbed["steps_planned"] == 5
    assert disturbed["stance_knee_window_s"] == undisturbed["stance_knee_window_s"]
    knee = JOINT_NAMES.index(disturbed["stance_knee"])
    J_n = disturbed["nominal_inertia_kgm2"][knee]
    pd_alone = 5.0 / (J_n * TABLE_II_KP)
    shift = disturbed["stance_knee_error_rad"] - undisturbed["stance_knee_error_rad"]
    assert abs(shift) < 0.01 * pd_alone


@pytest.mark.slow
def test_ft_zmp_is_the_contact_zmp_walking(table3):
    """While walking, the ankle welds' ZMP is the contact results' within
    0.5 mm RMS (0.13 measured) where both count the same feet (each foot
    above LOADED_FOOT_FORCE or below 1 N); a foot carrying 1-30 N (a rear
    foot about to lift) counts in the truth and not in the measurement,
    which leaves the RMS over all samples below 5 mm (3.6 measured)."""
    columns = table3["lpm"].columns
    forces = np.column_stack([columns["force_right"], columns["force_left"]])
    valid = columns["in_contact"] > 0.5
    same = valid & np.all((forces > LOADED_FOOT_FORCE) | (forces < 1.0), axis=1)
    error = columns["zmp_meas_x"] - columns["zmp_true_x"]
    assert np.sqrt(np.mean(error[same] ** 2)) < 5e-4
    assert same.sum() > 0.8 * valid.sum()
    assert table3["lpm"].metrics["rms_ft_vs_contact_zmp_m"] < 5e-3


def test_lpm_removes_the_lipm_acceleration_jump():
    """Shibuya's point: plain LIPM jumps in CoG acceleration at each support
    exchange (omega^2 S = 3.57 m/s^2 for Table III), LPM does not; >= 5x."""
    lipm = MakeSagittalPlan(load_scenario("shibuya-table3-lipm"), "lipm", SOLE)
    lpm = MakeSagittalPlan(load_scenario("shibuya-table3-lpm"), "lpm", SOLE)
    assert lipm.max_accel_jump == pytest.approx(9.81 / 0.55 * 0.2, rel=1e-9)
    assert lipm.max_accel_jump >= 5 * lpm.max_accel_jump
    assert lpm.max_accel_jump < 1e-9


@pytest.mark.slow
def test_convolution_generator_walks_the_same_robot():
    """The pattern generators plug into the sagittal diagram: the online
    convolution walk of the stop scenario's steps completes, tracking its
    reference within 5 mm RMS over the walking window (3.7 measured), at
    least 5 cm inside the support interval (6.8)."""
    scenario = load_scenario("shibuya-table4-stop")
    options = PlanarWalkOptions(planner="convolution-online-tail", record=False)
    result = simulate_planar_walk(scenario, options)
    m = result.metrics
    assert not m["fell"] and m["steps_completed"] == m["steps_planned"]
    assert m["rms_zmp_error_walking_m"] < 5e-3
    assert m["min_support_margin_m"] > 0.05


def test_a_fall_is_detected_and_ends_the_run():
    """Started tilted far forward the robot falls; the diagram's fall
    detector stops the run at the fall instead of simulating on."""
    scenario = load_scenario("shibuya-table4-stop")
    h = MakePlanarWalkDiagram(scenario)
    assert h.diagram.HasOutputPort("zmp_measured")  # exported by name
    simulator = Simulator(h.diagram)
    simulator.Initialize()
    context = simulator.get_mutable_context()
    plant_context = h.plant.GetMyMutableContextFromRoot(context)
    q = h.plant.GetPositions(plant_context)
    base = h.robot.floating_joint.position_start()
    q[base + 2] = -0.5  # pitched forward (pitch turns about -y)
    q[base + 1] += 0.05
    h.plant.SetPositions(plant_context, q)

    simulated, _ = run_with_progress(simulator, 5.0, "fall", quiet=True)
    detector = h.fall_detector
    fall_time = detector.fall_time(detector.GetMyContextFromRoot(context))
    assert fall_time == simulated and simulated < 3.0
    q = h.plant.GetPositions(plant_context)
    assert q[base + 1] < FALL_HEIGHT or abs(q[base + 2]) > FALL_TILT


@pytest.mark.slow
def test_stop_on_the_implicit_pd_stands_within_5mm():
    """shibuya-table4-stop on Drake's implicit PD: the standing parts track
    the plan within 5 mm RMS (2.6 measured), the bound set before the
    PD + DOB servo, whose contact and observer settling over the first
    0.3 s take it to 6.2 (test_stop_scenario_walks_and_stops)."""
    result = simulate_planar_walk(
        load_scenario("shibuya-table4-stop"),
        PlanarWalkOptions(servo="pd", record=False),
    )
    m = result.metrics
    assert not m["fell"] and m["steps_completed"] == m["steps_planned"] == 2
    assert m["rms_zmp_error_standing_m"] < 5e-3


def test_walk_bad_input_is_one_line(tmp_path, capsys):
    """A 3D scenario for the sagittal robot, and an infeasible stop (alpha
    past the Fig. 17 crossing), are refused before any simulation."""
    assert (
        main(["walk", "--robot", "planar10", "kim-three-steps", "--out", str(tmp_path)])
        == EXIT_BAD_INPUT
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "foot_separation" in err[0]
    text = tmp_path / "stop.yaml"
    source = (SCENARIO_DIR / "shibuya-table4-stop.yaml").read_text()
    text.write_text(source.replace("alpha: 0.3", "alpha: 0.97"))
    assert (
        main(["walk", "--robot", "planar10", str(text), "--out", str(tmp_path / "o")])
        == EXIT_BAD_INPUT
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "x_end" in err[0]
    assert not (tmp_path / "o").exists()


def test_fig17_crossing_with_planar10_toe():
    """Shibuya Fig. 17 for Table IV with planar10's ankle-to-toe length
    l_tip = 0.14 m: x_end < x_lim below the crossing, which lies near the
    paper's 'about 0.9'; it equals the closed form 1 - ((S/2)/(S/2 + l_tip))^2
    that holds when omega_s T is large."""
    from zmpwalk.systems.pattern.lpm_stop import stop_crossing_alpha, stop_margins

    s = load_scenario("shibuya-table4-stop")
    toe = SOLE.toe
    crossing = stop_crossing_alpha(s.stride, s.single_support, s.com_height, toe=toe)
    half = s.stride / 2
    assert crossing == pytest.approx(1 - (half / (half + toe)) ** 2, abs=1e-3)
    assert 0.85 < crossing < 0.92
    x_end, x_lim = stop_margins(
        np.array([0.3, crossing - 0.02, crossing + 0.02]),
        s.stride,
        s.single_support,
        s.com_height,
        toe=toe,
    )
    assert x_end[0] < x_lim[0] and x_end[1] < x_lim[1] and x_end[2] > x_lim[2]


def test_builder_refuses_lateral_feet():
    """MakePlanarWalkDiagram gives the one-line ScenarioError of
    require_sagittal before it builds anything."""
    from zmpwalk.systems.planning.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="planar10 needs 0, got 0.2"):
        MakePlanarWalkDiagram(load_scenario("kim-three-steps"))
