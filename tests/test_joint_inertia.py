"""Tests of the inertia a joint of planar10 sees
(zmpwalk.systems.control.joint_inertia): the mass-matrix diagonal, the
inertia with a foot held, and their range over Shibuya's walks against the
stable band of PD + DOB."""

import numpy as np
import pytest

from zmpwalk.models.planar10 import (
    ANKLE_HEIGHT,
    DRIVE,
    SOLE,
    MakePlanar10Plant,
    SetPlanar10Posture,
    leg_ik,
    standing_posture,
)
from zmpwalk.systems.control.joint_inertia import (
    HeldFootInertia,
    NominalJointInertia,
    WalkJointInertiaRange,
)
from zmpwalk.systems.control.servo_stability import (
    pd_dob_loop_matrix,
    spectral_radius,
)
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.pattern.planar_pattern import PlanPlanarPattern
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan
from zmpwalk.systems.planning.scenario import load_scenario

DT = 5e-3  # s, the walk's control period
RUNS = {
    "shibuya-table3-lpm": "lpm",
    "shibuya-table3-lipm": "lipm",
    "shibuya-table4-stop": "lpm",
}


def _one_foot_posture():
    """Waist over the left ankle, the right sole 4 cm up."""
    posture = standing_posture(0.55, 0.0, 0.0)
    posture.joint_angles[3:] = leg_ik(np.array([0.0, ANKLE_HEIGHT + 0.04 - 0.55]))
    return posture


def test_nominal_inertia_is_the_outboard_inertia():
    """At the standing posture J_n is the mass-matrix diagonal: the ankle's is
    the inertia of the bodies below it about its axis plus the drive's
    reflected inertia ratio^2 x rotor inertia, the same for both legs."""
    _, plant, _, robot = MakePlanar10Plant(gains=None)
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, standing_posture(0.55, -0.05, 0.05))
    J_n = NominalJointInertia(plant, context, robot.leg_joints)
    # Outboard of the ankle: the ankle link and the foot welded to it; both
    # body frames sit on the ankle axis, which is along -y.
    ankle = plant.GetBodyByName("left_ankle", robot.model_instance)
    M_ankle = plant.CalcSpatialInertia(
        context, ankle.body_frame(), [ankle.index(), robot.sole["left"].index()]
    )
    I_ankle = M_ankle.CalcRotationalInertia().CopyToFullMatrix3()
    reflected = DRIVE.gear_ratio**2 * DRIVE.rotor_inertia
    assert J_n[2] == pytest.approx(I_ankle[1, 1] + reflected, rel=1e-9)
    np.testing.assert_allclose(J_n[:3], J_n[3:], rtol=1e-2)
    assert J_n[0] > J_n[1] > J_n[2] > 0


def _foot_pose(plant, context, foot):
    """[x, z, pitch] of ``foot`` in the world (pitch about -y)."""
    X_WF = foot.EvalPoseInWorld(context)
    R = X_WF.rotation().matrix()
    return np.array(
        [X_WF.translation()[0], X_WF.translation()[2], np.arctan2(-R[0, 2], R[0, 0])]
    )


def test_held_foot_inertia_is_twice_the_kinetic_energy():
    """With the left foot held, a unit rate of a left-leg joint moves the
    base by the rate that keeps the foot still, found here by finite
    differences of the foot's pose (a Newton step on the base); Drake's
    kinetic energy at that velocity (bodies and the drive's 1/2 N^2 J_r) is
    half HeldFootInertia (1e-6 relative: the differences' O(h) error), more
    than the joint's M_jj. The swing (right) leg's joints see their
    M_jj."""
    _, plant, _, robot = MakePlanar10Plant(gains=None, add_ground=False)
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, _one_foot_posture())
    foot = robot.sole["left"]
    held = HeldFootInertia(plant, context, robot.floating_joint, robot.leg_joints, foot)
    free = NominalJointInertia(plant, context, robot.leg_joints)
    np.testing.assert_allclose(held[3:], free[3:], rtol=1e-12)  # right: swing
    base = robot.floating_joint.position_start()
    q0 = plant.GetPositions(context).copy()
    h = 1e-7
    scratch = plant.CreateDefaultContext()

    def pose(q):
        plant.SetPositions(scratch, q)
        return _foot_pose(plant, scratch, foot)

    base_jacobian = np.column_stack(
        [(pose(q0 + h * np.eye(len(q0))[base + i]) - pose(q0)) / h for i in range(3)]
    )
    for i, joint in enumerate(robot.leg_joints[:3]):
        step = np.zeros(len(q0))
        step[joint.position_start()] = h
        move = pose(q0 + step) - pose(q0)
        step[base : base + 3] = -np.linalg.solve(base_jacobian, move)
        plant.SetPositions(scratch, q0)
        plant.SetVelocities(scratch, step / h)
        # Drake's kinetic energy counts the drives' 1/2 N^2 J_r qdot^2.
        energy = plant.CalcKineticEnergy(scratch)
        assert 2 * energy == pytest.approx(held[i], rel=1e-6)
        assert held[i] > free[i] + 0.5  # the leg carries the robot


@pytest.fixture(scope="module")
def walks():
    """Per scenario, the planned pattern and its plan on the nominal plant."""
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    out = {}
    for name, planner in RUNS.items():
        scenario = load_scenario(name)
        plan = MakeSagittalPlan(scenario, planner, SOLE)
        ik = PlanarWaistIk(plant, robot)
        out[name] = (plan, PlanPlanarPattern(plan, DT, scenario.com_height, ik))
    return out


def _range(walk, drive):
    plan, pattern = walk
    _, plant, _, robot = MakePlanar10Plant(drive=drive, add_ground=False)
    return WalkJointInertiaRange(
        plant, robot, pattern.t, pattern.motion.q, plan.schedule
    )


@pytest.mark.parametrize("name", list(RUNS))
def test_geared_walk_stays_in_the_stable_band(walks, name):
    """On planar10's geared joints every joint's inertia over the walk
    (swing to stance, each foot held in double support) spans a ratio below
    12.5 (the stance ankle's, 10.3 to 12.2 measured), inside the band of 100
    (0.103 to 10.3); with the constant J_n = sqrt(low high) the 1 ms closed
    loop has its poles inside the unit circle at every inertia in the range
    (50 per joint, log-spaced, ends included), the largest modulus below
    0.99 (0.984 measured). On direct drives the ankle spans more than 100
    (610 to 740) and no J_n is stable at both ends."""
    geared = _range(walks[name], DRIVE)
    assert np.all(geared.ratio() < 12.5)
    J_n = geared.centred()
    worst = max(
        spectral_radius(pd_dob_loop_matrix(J, nominal))
        for low, high, nominal in zip(geared.low, geared.high, J_n)
        for J in np.geomspace(low, high, 50)
    )
    assert worst < 0.99
    direct = _range(walks[name], None)
    assert direct.ratio()[2] > 100 and direct.ratio()[5] > 100
    for nominal in np.geomspace(direct.low[2], direct.high[2], 40):
        ends = [pd_dob_loop_matrix(J, nominal) for J in (direct.low[2], direct.high[2])]
        assert max(spectral_radius(m) for m in ends) > 1.0
