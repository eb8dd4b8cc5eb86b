"""Tests of the sampled whole-body motion: finite differences against the
analytic derivatives of a known motion, through Drake's q' -> v map."""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant

from zmpwalk.models.humanoid import AddHumanoid
from zmpwalk.systems.kinematics.whole_body_motion import MotionFromPositions

DT = 0.005


def test_velocities_and_accelerations_of_a_known_motion():
    """A pelvis translation x = a sin(w t) and a knee angle q = b cos(w t):
    v and v' equal the analytic derivatives to the O(dt^2) of the central
    difference (w^3 a dt^2 / 6), away from the one-sided ends."""
    plant = MultibodyPlant(0.0)
    robot = AddHumanoid(plant, "humanoid", add_ground=False)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    t = DT * np.arange(400)
    a, b, w = 0.05, 0.3, 2 * np.pi
    q = np.tile(plant.GetPositions(context), (len(t), 1))
    floating = robot.floating_joint
    x_index = floating.position_start() + 4  # [quaternion (4), position (3)]
    knee = plant.GetJointByName("right_knee")
    q[:, x_index] = a * np.sin(w * t)
    q[:, knee.position_start()] = b * np.cos(w * t)
    motion = MotionFromPositions(plant, context, t, q)
    inner = slice(2, -2)
    vx = floating.velocity_start() + 3  # [angular (3), translational (3)]
    np.testing.assert_allclose(
        motion.v[inner, vx], (a * w * np.cos(w * t))[inner], atol=a * w**3 * DT**2
    )
    np.testing.assert_allclose(
        motion.vdot[inner, knee.velocity_start()],
        (-b * w**2 * np.cos(w * t))[inner],
        atol=b * w**4 * DT**2,
    )
    assert np.abs(motion.v[:, floating.velocity_start() : vx]).max() == 0.0


def _per_sample_velocities(plant, context, t, q):
    qdot = np.gradient(q, t[1] - t[0], axis=0)
    v = []
    for k in range(len(t)):
        plant.SetPositions(context, q[k])
        v.append(plant.MapQDotToVelocity(context, qdot[k]))
    return np.array(v)


def test_velocities_are_the_per_sample_map_whether_the_pelvis_turns_or_not():
    """With the pelvis's quaternion fixed (here yawed 30 deg) the map is taken
    once for all samples; turning it (a yaw sweep) needs the map at each
    sample. Both give exactly Drake's per-sample q' -> v map."""
    plant = MultibodyPlant(0.0)
    robot = AddHumanoid(plant, "humanoid", add_ground=False)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    t = DT * np.arange(200)
    start = robot.floating_joint.position_start()
    knee = plant.GetJointByName("left_knee").position_start()
    for yaw in (np.full(len(t), np.pi / 6), 0.5 * np.sin(2 * np.pi * t)):
        q = np.tile(plant.GetPositions(context), (len(t), 1))
        q[:, start : start + 4] = np.column_stack(
            [np.cos(yaw / 2), 0 * yaw, 0 * yaw, np.sin(yaw / 2)]
        )
        q[:, start + 4 : start + 7] = np.column_stack(
            [0.3 * t, 0.02 * np.sin(7 * t), 0.8 + 0.01 * np.cos(5 * t)]
        )
        q[:, knee] = 0.4 + 0.2 * np.sin(3 * t)
        motion = MotionFromPositions(plant, context, t, q)
        np.testing.assert_array_equal(
            motion.v, _per_sample_velocities(plant, context, t, q)
        )
