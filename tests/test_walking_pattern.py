"""Tests of the humanoid's planned walking pattern
(zmpwalk.systems.pattern.walking_pattern) on a 3-step Kaynov walk: the
joint-state trajectory, the IMU's planned acceleration and the multibody ZMP
of the planned motion, each against an independent computation."""

import numpy as np
import pytest
from pydrake.multibody.tree import MultibodyForces

from zmpwalk.models.humanoid_params import HumanoidParams
from zmpwalk.systems.kinematics.whole_body_ik import HumanoidCentroidalIk
from zmpwalk.systems.pattern.walking_pattern import PlanWalkingPattern, walking_window
from zmpwalk.systems.planning.contact_schedule import SINGLE
from zmpwalk.systems.planning.scenario import scenario_variant
from zmpwalk.systems.planning.zmp_reference import ZmpReference


@pytest.fixture(scope="module")
def planned():
    scenario = scenario_variant("kaynov-ten-steps", steps=3)
    reference = ZmpReference.FromScenario(scenario)
    ik = HumanoidCentroidalIk(HumanoidParams(), max_iterations=50)
    pattern = PlanWalkingPattern(
        reference, scenario.dt, scenario.com_height, ik, HumanoidParams()
    )
    return scenario, reference, ik, pattern


def test_joint_state_trajectory_plays_the_samples(planned):
    """The trajectory the walk plays back gives, at each sample time (shifted
    by time_offset), the joint positions and velocities of the pattern
    (to 1e-12 rad and rad/s: a first-order hold through its knots)."""
    *_, pattern = planned
    for offset in (0.0, 4.0):
        trajectory = pattern.JointStateTrajectory(offset)
        for k in (0, 1, 137, len(pattern.t) // 2, len(pattern.t) - 1):
            value = trajectory.value(pattern.t[k] + offset).ravel()
            n = pattern.joint_positions.shape[1]
            np.testing.assert_allclose(
                value[:n], pattern.joint_positions[k], atol=1e-12
            )
            np.testing.assert_allclose(
                value[n:], pattern.joint_velocities[k], atol=1e-12
            )


def test_imu_acceleration_is_the_second_difference_of_its_planned_position(planned):
    """The IMU frame's position along the planned motion, computed here from
    its body's pose and the frame's fixed offset (Drake's
    CalcPointsPositions), differenced twice by central differences over two
    samples, (p[k+2] - 2 p[k] + p[k-2]) / (2 dt)^2, is the pattern's planned
    IMU acceleration (to 1e-9 m/s^2), away from the two one-sided samples at
    each end. It is the motion's acceleration: the one-step second
    difference is within 3% RMS of it in x and y (their difference is
    O(dt^2 p''''); its largest, below 0.1 m/s^2, is where the reference
    ZMP's corners at the supports' ends make the CoM's jerk jump), with
    forward peaks of ~1 m/s^2."""
    _, _, ik, pattern = planned
    plant, frame = ik.plant, ik.robot.imu_frame
    context = plant.CreateDefaultContext()
    p_BS = frame.GetFixedPoseInBodyFrame().translation().reshape(3, 1)
    p = np.empty((len(pattern.t), 3))
    for k, q in enumerate(pattern.motion.q):
        plant.SetPositions(context, q)
        p[k] = plant.CalcPointsPositions(
            context, frame.body().body_frame(), p_BS, plant.world_frame()
        ).ravel()
    dt = pattern.t[1] - pattern.t[0]
    wide = (p[4:] - 2 * p[2:-2] + p[:-4]) / (2 * dt) ** 2
    np.testing.assert_allclose(pattern.imu_acceleration[2:-2], wide, atol=1e-9)
    compact = (p[2:] - 2 * p[1:-1] + p[:-2]) / dt**2
    planned = pattern.imu_acceleration[1:-1, :2]
    difference = planned - compact[:, :2]
    rms = np.sqrt(np.mean(difference**2, axis=0))
    assert np.all(rms < 0.03 * np.sqrt(np.mean(planned**2, axis=0)))
    assert np.abs(difference).max() < 0.1
    assert 0.5 < np.max(np.abs(pattern.imu_acceleration[:, 0])) < 3.0


def test_planned_motion_needs_the_reference_zmp(planned):
    """The ZMP the planned whole-body motion needs, from Drake's inverse
    dynamics of the nominal robot (the floating joint's generalized force is
    the ground's wrench on the pelvis, shifted to the ground plane z = 0),
    follows the reference within 1 mm RMS over the walking window (first
    lift-off to last touchdown), and agrees with the pattern's own multibody
    ZMP (from the momentum rate) within 0.1 mm RMS."""
    scenario, reference, ik, pattern = planned
    plant, robot, motion = ik.plant, ik.robot, pattern.motion
    context = plant.CreateDefaultContext()
    start = robot.floating_joint.position_start()
    base = robot.floating_joint.velocity_start()
    window = walking_window(pattern.schedule, pattern.t)
    singles = [p for p in pattern.schedule.phases if p.kind == SINGLE]
    assert len(singles) == 4  # three steps and the closing one
    assert window.sum() > 0.5 / scenario.dt
    rows = np.flatnonzero(window)
    zmp = np.empty((len(rows), 2))
    forces = MultibodyForces(plant)
    for i, k in enumerate(rows):
        plant.SetPositions(context, motion.q[k])
        plant.SetVelocities(context, motion.v[k])
        forces.SetZero()
        plant.CalcForceElementsContribution(context, forces)
        tau = plant.CalcInverseDynamics(context, motion.vdot[k], forces)
        # The IK keeps the pelvis level: its rotational part is in world axes.
        torque, force = tau[base : base + 3], tau[base + 3 : base + 6]
        p_WPelvis = motion.q[k, start + 4 : start + 7]
        moment = torque + np.cross(p_WPelvis, force)  # about the world origin
        zmp[i] = [-moment[1] / force[2], moment[0] / force[2]]
    target = reference.Evaluate(pattern.t[rows])
    rms = np.sqrt(np.mean(np.sum((zmp - target) ** 2, axis=1)))
    print(f"\nplanned multibody ZMP: {rms * 1e3:.3f} mm RMS over the walking window")
    assert rms < 1e-3
    own = pattern.zmp_multibody[rows]
    assert np.sqrt(np.mean(np.sum((zmp - own) ** 2, axis=1))) < 1e-4
