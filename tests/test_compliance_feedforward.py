"""Tests of the compliance feed-forward: the inverse dynamics of a planned
motion with its ground wrench, and the joint references that hold the planned
posture under load (checked by simulating the compliant robot)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.systems.kinematics.whole_body_ik import HumanoidCentroidalIk
from zmpwalk.systems.kinematics.whole_body_motion import MotionFromPositions
from zmpwalk.systems.pattern.compliance_feedforward import (
    CalcFeedforwardTorques,
    DeflectionCompensation,
    FootLoadShares,
)
from zmpwalk.systems.pattern.multibody_zmp import CalcGroundWrench
from zmpwalk.systems.planning.contact_schedule import (
    SINGLE,
    STAND,
    ContactSchedule,
    Phase,
)

HALF = 0.095  # m, half the foot separation
FEET = {"right": np.array([0.0, -HALF]), "left": np.array([0.0, HALF])}


def _standing(p_WCom, kind=STAND, swing=None):
    """A constant posture with the CoM at p_WCom and its schedule."""
    ik = HumanoidCentroidalIk("humanoid", tolerance=1e-10, max_iterations=50)
    context = ik.CreateScratchContext()
    feet = {side: np.r_[xy, 0.0] for side, xy in FEET.items()}
    if swing is not None:
        feet[swing][2] = 0.05
    ik.Solve(context, p_WCom, feet, ik.initial_com_offset())
    t = 0.005 * np.arange(40)
    q = np.tile(ik.positions, (len(t), 1))
    motion = MotionFromPositions(ik.plant, context, t, q)
    zmp = np.zeros(2)
    phase = Phase(kind, 0.0, 1.0, FEET["left"], FEET["right"], zmp, zmp, swing=swing)
    return ik, motion, ContactSchedule([phase])


def test_shares_split_the_load_by_where_the_zmp_lies():
    """Double support: the share of each foot is the ZMP's position along
    the segment between the feet; single support: all on the stance foot."""
    _, _, schedule = _standing([0.0, 0.0, 0.8])
    t = np.zeros(3)
    zmp = np.array([[0.0, -HALF], [0.0, 0.5 * HALF], [0.0, 2 * HALF]])
    shares = FootLoadShares(schedule, t, zmp)
    np.testing.assert_allclose(shares["left"], [0.0, 0.75, 1.0], atol=1e-15)
    np.testing.assert_allclose(shares["right"], [1.0, 0.25, 0.0], atol=1e-15)
    _, _, single = _standing([0.0, -HALF, 0.8], kind=SINGLE, swing="left")
    shares = FootLoadShares(single, t, zmp)
    np.testing.assert_allclose(shares["right"], 1.0, atol=0)


def test_feet_side_by_side_share_half_each():
    """A sagittal robot standing with its feet at the same place in x-y
    (planar10's start): the segment between the feet is a point, the ZMP
    says nothing about the split, and each foot takes half."""
    zmp = np.array([[0.02, 0.0], [-0.03, 0.0]])
    phase = Phase(STAND, 0.0, 1.0, np.zeros(2), np.zeros(2), zmp[0], zmp[0])
    shares = FootLoadShares(ContactSchedule([phase]), np.zeros(2), zmp)
    np.testing.assert_allclose(shares["left"], 0.5, atol=0)
    np.testing.assert_allclose(shares["right"], 0.5, atol=0)


def test_static_torques_balance_the_weight():
    """Standing still with the CoM 3 cm ahead of the feet: the floating base
    needs nothing (residual < 1e-6 N), and the ankle motors together carry
    the ground reaction's moment m g (0.03 m) about the ankle axes (the sole
    parts below them hang at zero lever arm)."""
    ik, motion, schedule = _standing([0.03, 0.0, 0.8])
    wrench = CalcGroundWrench(ik.plant, ik.CreateScratchContext(), motion)
    np.testing.assert_allclose(wrench.zmp()[5:-5], [[0.03, 0.0]] * 30, atol=1e-9)
    shares = FootLoadShares(schedule, motion.t, wrench.zmp())
    torques = CalcFeedforwardTorques(ik.plant, ik.robot, motion, wrench, shares)
    assert torques.base_residual < 1e-6
    ankles = [
        ik.plant.GetJointByName(f"{side}_ankle_pitch").velocity_start()
        for side in ("right", "left")
    ]
    weight = ik.plant.CalcTotalMass(ik.CreateScratchContext()) * GRAVITY
    assert np.sum(torques.tau[20, ankles]) == pytest.approx(weight * 0.03, rel=1e-6)


def _settled_posture(ik, q_legs_reference, motion, seconds=1.5):
    """The simulated robot's pelvis pose relative to the right sole, after
    standing for ``seconds`` on the given leg references."""
    parts = MakeHumanoidPlant("humanoid", 1e-3)
    builder, plant, robot = parts.builder, parts.plant, parts.robot
    source = builder.AddSystem(
        ConstantVectorSource(np.r_[q_legs_reference, np.zeros(12)])
    )
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    legs = [j.position_start() for j in ik.robot.leg_joints]
    start = ik.robot.floating_joint.position_start()
    q0 = motion.q[0]
    SetHumanoidPosture(
        plant, context, robot, q0[legs], RigidTransform(q0[start + 4 : start + 7])
    )
    simulator.AdvanceTo(seconds)
    X_SP = robot.sole["right"].EvalPoseInWorld(context).inverse() @ (
        robot.pelvis.EvalPoseInWorld(context)
    )
    return X_SP


def test_compensated_references_hold_the_planned_posture():
    """Standing with the CoM 3 cm ahead: with the plain references the PD
    motors sag and the bushings deflect (the pelvis pitches by 0.63 mrad
    relative to the sole); with the compensated ones the simulated robot
    keeps its planned pose relative to the sole to within a fiftieth of
    that (0.004 mrad: what is left is the contact and the transient)."""
    ik, motion, schedule = _standing([0.03, 0.0, 0.8])
    wrench = CalcGroundWrench(ik.plant, ik.CreateScratchContext(), motion)
    shares = FootLoadShares(schedule, motion.t, wrench.zmp())
    torques = CalcFeedforwardTorques(ik.plant, ik.robot, motion, wrench, shares)
    robot = ik.robot_file
    offset = DeflectionCompensation(
        ik.robot, torques, robot.leg_gains.kp, robot.ankle_compliance.stiffness
    )[20]
    legs = [j.position_start() for j in ik.robot.leg_joints]
    q_plan = motion.q[20, legs]
    plan_context = ik.CreateScratchContext()
    ik.plant.SetPositions(plan_context, motion.q[20])
    X_SP_plan = ik.robot.sole["right"].EvalPoseInWorld(plan_context).inverse() @ (
        ik.robot.pelvis.EvalPoseInWorld(plan_context)
    )

    def pitch_error(X_SP):
        R = (X_SP_plan.rotation().inverse() @ X_SP.rotation()).matrix()
        return abs(np.arctan2(R[0, 2], R[2, 2]))

    plain = pitch_error(_settled_posture(ik, q_plan, motion))
    compensated = pitch_error(_settled_posture(ik, q_plan + offset, motion))
    assert plain > 3e-4
    assert compensated < 0.02 * plain
