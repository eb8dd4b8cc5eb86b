"""Tests of the whole-body IK: CoM and feet to leg joints."""

import dataclasses

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, walking_posture
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.kinematics.whole_body_ik import (
    HumanoidCentroidalIk,
    HumanoidPattern,
)
from zmpwalk.systems.kinematics.whole_body_motion import MotionFromPositions

COM_HEIGHT = 0.814  # m, the Kaynov scenario's


def _forward(q, p_WPelvis, com_offset=(0.0, 0.0)):
    """Feet poses and CoM of an independent plant (Drake forward kinematics)."""
    parts = MakeHumanoidPlant("humanoid", com_offset=com_offset)
    plant, robot = parts.plant, parts.robot
    context = plant.CreateDefaultContext()
    SetHumanoidPosture(plant, context, robot, q, RigidTransform(p_WPelvis))
    feet = {s: robot.foot_frame[s].CalcPoseInWorld(context) for s in SIDES}
    return feet, plant.CalcCenterOfMassPositionInWorld(context)


def test_walking_requests_meet_feet_and_com_tolerances():
    """Random walking requests (CoM within 6 cm of the feet midpoint, one foot
    up to 4 cm in the air and 10 cm ahead or behind): Drake's forward
    kinematics puts both feet within 1 mm (and flat within 1e-9) and the CoM
    within 2 mm of the request, from a poor initial pelvis guess."""
    ik = HumanoidCentroidalIk()
    context = ik.CreateScratchContext()
    rng = np.random.default_rng(7)
    _, X_WPelvis0 = walking_posture("humanoid")
    guess = np.array([0.0, 0.0, COM_HEIGHT]) - X_WPelvis0.translation()
    for _ in range(20):
        x0 = rng.uniform(0.0, 1.0)
        feet = {
            "right": np.array([x0 + rng.uniform(-0.1, 0.1), -0.095, 0.0]),
            "left": np.array([x0, 0.095, rng.uniform(0.0, 0.04)]),
        }
        p_WCom = np.array(
            [x0 + rng.uniform(-0.06, 0.06), rng.uniform(-0.06, 0.06), COM_HEIGHT]
        )
        q, p_WPelvis, _ = ik.Solve(context, p_WCom, feet, guess)
        X_WFeet, p_WComActual = _forward(q, p_WPelvis)
        for side in SIDES:
            assert np.linalg.norm(X_WFeet[side].translation() - feet[side]) < 1e-3
            np.testing.assert_allclose(
                X_WFeet[side].rotation().matrix(), np.eye(3), atol=1e-9
            )
        assert np.linalg.norm(p_WComActual - p_WCom) < 2e-3


def test_ik_uses_the_nominal_model():
    """The pattern's IK knows only the nominal robot: on a robot whose trunk
    CoM is 2 cm forward, the same angles put the whole-body CoM forward by
    the trunk's share of 2 cm (25.7 / 58 of it, 1e-6 m)."""
    ik = HumanoidCentroidalIk("humanoid")
    feet = {"right": [0.0, -0.095, 0.0], "left": [0.0, 0.095, 0.0]}
    _, X_WPelvis0 = walking_posture("humanoid")
    guess = np.array([0.0, 0.0, COM_HEIGHT]) - X_WPelvis0.translation()
    q, p_WPelvis, _ = ik.Solve(
        ik.CreateScratchContext(), [0, 0, COM_HEIGHT], feet, guess
    )
    _, p_WCom = _forward(q, p_WPelvis, (0.02, 0.0))
    expected = 0.02 * 25.7 / 58.0  # the trunk's share of the 58 kg
    np.testing.assert_allclose(p_WCom[0], expected, atol=1e-6)


def test_pattern_system_outputs_ik_and_rate():
    """HumanoidPattern holds its initial posture until the first tick, then
    outputs the IK solution for its inputs with v_d the backward difference
    over one period (1e-9)."""
    period = 0.005
    q0, X_WPelvis0 = walking_posture("humanoid")
    offset = np.array([0.0, 0.0, COM_HEIGHT]) - X_WPelvis0.translation()
    builder = DiagramBuilder()
    pattern = builder.AddSystem(HumanoidPattern(period, q0, offset))
    com = [0.01, 0.02, COM_HEIGHT]
    feet = {"right": [0.0, -0.095, 0.0], "left": [0.05, 0.095, 0.02]}
    builder.Connect(
        builder.AddSystem(ConstantVectorSource(com)).get_output_port(),
        pattern.get_com_ref_input_port(),
    )
    for side in SIDES:
        builder.Connect(
            builder.AddSystem(ConstantVectorSource(feet[side])).get_output_port(),
            pattern.get_foot_input_port(side),
        )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = pattern.GetMyContextFromRoot(simulator.get_context())
    port = pattern.get_desired_state_output_port()
    np.testing.assert_allclose(port.Eval(context)[:12], q0, atol=1e-12)
    simulator.AdvanceTo(0.5 * period)  # the tick at t = 0 has run
    ik = HumanoidCentroidalIk()
    q, _, _ = ik.Solve(ik.CreateScratchContext(), com, feet, offset)
    desired = port.Eval(context)
    np.testing.assert_allclose(desired[:12], q, atol=1e-6)
    np.testing.assert_allclose(desired[12:], (desired[:12] - q0) / period, atol=1e-9)


def test_batch_meets_drakes_com_and_feet_per_sample():
    """SolveBatch on 200 random walking requests (as above, and a foot up to
    4 cm in the air): Drake's CoM of each returned q is within 1e-9 m of the
    request and its foot frames within 1e-9 m (flat to 1e-9) of theirs; from
    that solution as ``q_guess``, requests moved by up to 1 mm are met as
    well, and the angles of the unmoved requests stay within 1e-8 rad."""
    ik = HumanoidCentroidalIk(max_iterations=50)
    rng = np.random.default_rng(5)
    n = 200
    x0 = rng.uniform(0.0, 1.0, n)
    feet = {
        "right": np.column_stack(
            [x0 + rng.uniform(-0.1, 0.1, n), np.full(n, -0.095), np.zeros(n)]
        ),
        "left": np.column_stack([x0, np.full(n, 0.095), rng.uniform(0.0, 0.04, n)]),
    }
    p_WCom = np.column_stack(
        [
            x0 + rng.uniform(-0.06, 0.06, n),
            rng.uniform(-0.06, 0.06, n),
            np.full(n, COM_HEIGHT),
        ]
    )
    context = ik.plant.CreateDefaultContext()

    def check(q, p_WCom):
        for k in range(n):
            ik.plant.SetPositions(context, q[k])
            com = ik.plant.CalcCenterOfMassPositionInWorld(context)
            np.testing.assert_allclose(com, p_WCom[k], rtol=0, atol=1e-9)
            for side in SIDES:
                X_WF = ik.robot.foot_frame[side].CalcPoseInWorld(context)
                np.testing.assert_allclose(X_WF.translation(), feet[side][k], atol=1e-9)
                np.testing.assert_allclose(
                    X_WF.rotation().matrix(), np.eye(3), atol=1e-9
                )

    q = ik.SolveBatch(p_WCom, feet)
    check(q, p_WCom)
    moved = p_WCom + rng.uniform(-1e-3, 1e-3, (n, 3)) * (rng.uniform(size=(n, 1)) < 0.5)
    q_moved = ik.SolveBatch(moved, feet, q_guess=q)
    check(q_moved, moved)
    same = np.all(moved == p_WCom, axis=1)
    np.testing.assert_allclose(q_moved[same], q[same], rtol=0, atol=1e-8)


def test_com_and_momentum_of_a_motion_match_drakes():
    """On a motion SolveBatch and MotionFromPositions make (the CoM swaying
    2 cm at 1 Hz over flat feet, 0.2 s at 200 Hz), CalcComAndMomentum gives
    Drake's CoM (1e-12 m) and spatial momentum about the origin (1e-12 of
    its largest entry) at every sample; a motion that turns the pelvis is
    refused."""
    ik = HumanoidCentroidalIk(max_iterations=50)
    t = 0.005 * np.arange(40)
    n = len(t)
    p_WCom = np.column_stack(
        [
            0.02 * np.sin(2 * np.pi * t),
            0.01 * np.cos(2 * np.pi * t),
            np.full(n, COM_HEIGHT),
        ]
    )
    feet = {
        "right": np.tile([0.0, -0.095, 0.0], (n, 1)),
        "left": np.tile([0.0, 0.095, 0.0], (n, 1)),
    }
    context = ik.CreateScratchContext()
    motion = MotionFromPositions(ik.plant, context, t, ik.SolveBatch(p_WCom, feet))
    com, momentum = ik.CalcComAndMomentum(motion)
    for k in range(n):
        ik.plant.SetPositions(context, motion.q[k])
        ik.plant.SetVelocities(context, motion.v[k])
        h = ik.plant.CalcSpatialMomentumInWorldAboutPoint(context, np.zeros(3))
        np.testing.assert_allclose(
            com[k], ik.plant.CalcCenterOfMassPositionInWorld(context), atol=1e-12
        )
        expected = [*h.rotational(), *h.translational()]
        np.testing.assert_allclose(
            momentum[k], expected, rtol=0, atol=1e-12 * np.abs(momentum).max()
        )
    turned = motion.q.copy()
    start = ik.robot.floating_joint.position_start()
    turned[:, start : start + 4] = [np.cos(0.05), 0.0, 0.0, np.sin(0.05)]
    with pytest.raises(ValueError, match="turns the pelvis"):
        ik.CalcComAndMomentum(dataclasses.replace(motion, q=turned))
