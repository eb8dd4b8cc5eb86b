"""Tests of the knee torque step on planar10 and its error window
(zmpwalk.diagrams.planar_disturbance)."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.diagrams.planar_disturbance import (
    AddKneeDisturbance,
    KneeDisturbance,
    KneeWindow,
    StanceKneeWindow,
    stance_knee_error,
)
from zmpwalk.models.planar10 import (
    JOINT_NAMES,
    SOLE,
    MakePlanar10Plant,
    SetPlanar10Posture,
    standing_posture,
)
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan
from zmpwalk.systems.planning.contact_schedule import SINGLE
from zmpwalk.systems.planning.scenario import load_scenario

DT = 1e-3  # s, the plant's period


def test_window_is_the_rest_of_the_stance():
    """For each single support of shibuya-table3-lpm: the step starts at
    its middle, the window runs from ``settle`` later to its end, and the
    knee is the leg that does not swing."""
    plan = MakeSagittalPlan(load_scenario("shibuya-table3-lpm"), "lpm", SOLE)
    singles = [p for p in plan.schedule.phases if p.kind == SINGLE]
    for step, phase in enumerate(singles):
        window = StanceKneeWindow(plan.schedule, KneeDisturbance(5.0, step))
        assert window.start == pytest.approx(0.5 * (phase.t_start + phase.t_end))
        assert window.low == pytest.approx(window.start + 0.1, abs=1e-12)
        assert window.high == phase.t_end
        assert not window.joint.startswith(phase.swing)
        assert plan.schedule.phase_at(window.low).kind == SINGLE


def test_stance_knee_error_is_the_window_mean():
    """On a ramp e = t in one joint's column (the others 1), the mean over
    [low, high] is (low + high) / 2 for evenly spaced samples."""
    t = np.arange(0.0, 2.0 + 1e-9, 0.005)
    errors = np.ones((len(t), 6))
    column = JOINT_NAMES.index("left_knee")
    errors[:, column] = t
    window = KneeWindow("left_knee", 0.4, 0.5, 1.5)
    assert stance_knee_error(t, errors, window) == pytest.approx(1.0, abs=1e-12)


def test_the_step_is_a_generalized_force_on_the_knee():
    """planar10 in the air, actuation zero: after the step the knee's rate
    gains dt M^-1 e_knee d per step against the same robot without it
    (the rest of v too, M the mass matrix with the drives), and nothing
    before the step."""
    d, start = 5.0, 0.01
    runs = []
    for torque in (0.0, d):
        builder, plant, _, robot = MakePlanar10Plant(gains=None, add_ground=False)
        knee = robot.leg_joints[JOINT_NAMES.index("right_knee")]
        window = KneeWindow("right_knee", start, start, 1.0)
        if torque:
            AddKneeDisturbance(builder, plant, robot, window, torque, 1.0)
        zero = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
        builder.Connect(zero.get_output_port(), plant.get_actuation_input_port())
        simulator = Simulator(builder.Build())
        context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
        SetPlanar10Posture(plant, context, robot, standing_posture(0.55, 0.0, 0.0))
        M = plant.CalcMassMatrix(context)
        v = []
        for t in (start, start + DT):
            simulator.AdvanceTo(t)
            v.append(plant.GetVelocities(context).copy())
        runs.append(v)
    np.testing.assert_allclose(runs[1][0], runs[0][0], atol=1e-12)
    force = np.zeros(len(M))
    force[knee.velocity_start()] = d
    expected = DT * np.linalg.solve(M, force)
    gained = (runs[1][1] - runs[1][0]) - (runs[0][1] - runs[0][0])
    np.testing.assert_allclose(gained, expected, rtol=1e-3, atol=1e-9)
