"""Feed-forward for the robot's compliance: joint references that give the
planned posture under the planned loads.

A position-controlled joint with Drake's PD actuator exerts
tau = k_p (q_d - q) + k_d (v_d - v): to carry the torque tau that the planned
motion needs at q = q_plan it must be commanded q_d = q_plan + tau / k_p.
The ankle bushing below the motors (a spring of stiffness K between the ankle
and the sole, HRP-2's rubber bushing) deflects by delta = -tau_b / K under the
torque tau_b it carries; the sole stays flat on the ground, so the ankle above
it turns by -delta. The ankle motor about the same axis makes up for it with
q_d += tau_b / K (the total rotation from shank to sole is the motor angle
plus the bushing's). This is the "planned ankle torque / stiffness"
compensation of the bushing deflection.

The torques come from Drake's inverse dynamics of the planned motion with the
ground wrench it needs (``multibody_zmp``) shared by the feet in contact:
all of it on the stance foot in single support; in double support the ZMP p
splits it between the feet at a and b by where p lies along the segment
(w_b = (p - a).(b - a) / |b - a|^2, clipped to [0, 1]; half each for feet
side by side at one x, as planar10 stands), each foot's centre of
pressure offset from its sole centre by p - (w_a a + w_b b), so the feet's
forces and moments add up to the total. Nothing is left for the floating base:
the inverse dynamics' six base entries are zero up to the finite differences
(a check, ``FeedforwardTorques.base_residual``).
"""

import dataclasses

import numpy as np
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.tree import MultibodyForces

from zmpwalk.models.contact import GROUND_HEIGHT
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.kinematics.whole_body_motion import WholeBodyMotion
from zmpwalk.systems.pattern.multibody_zmp import GroundWrench
from zmpwalk.systems.planning.contact_schedule import SINGLE


def FootLoadShares(schedule, t, zmp) -> dict:
    """Each foot's share w of the ground wrench at the samples ``t``.

    Args:
        schedule: the ContactSchedule (which feet are down, and where).
        t: sample times (s), shape (M,).
        zmp: the ZMP (M, 2) of the wrench (m).

    Returns:
        {"right": (M,), "left": (M,)}, summing to 1 at every sample.
    """
    t = np.asarray(t, dtype=float)
    share_left = np.empty(len(t))
    for phase, rows in schedule.phase_rows(t):
        if phase.kind == SINGLE:
            share_left[rows] = 0.0 if phase.swing == "left" else 1.0
            continue
        a, b = phase.right, phase.left
        span = b - a
        if span @ span < 1e-12:  # feet side by side in a sagittal robot
            share_left[rows] = 0.5
            continue
        along = (zmp[rows] - a) @ span / (span @ span)
        share_left[rows] = np.clip(along, 0.0, 1.0)
    return {"right": 1.0 - share_left, "left": share_left}


@dataclasses.dataclass
class FeedforwardTorques:
    """The generalized forces the planned motion needs, one row per sample.

    Args:
        tau: (M, num_velocities), the inverse dynamics with the feet's
            ground wrenches applied.
        base_residual: max |tau| (N or N m) over the floating base's six
            entries: zero for a motion consistent with its ground wrench.
    """

    tau: np.ndarray
    base_residual: float


def CalcFeedforwardTorques(
    plant, robot, motion: WholeBodyMotion, wrench: GroundWrench, shares
) -> FeedforwardTorques:
    """Inverse dynamics of ``motion`` with the ground wrench shared by the feet.

    Args:
        plant: the nominal plant of the motion (with the bushing joints).
        robot: its handles (``floating_joint``, ``sole`` per side).
        motion: the planned motion.
        wrench: the ground wrench it needs (``CalcGroundWrench``).
        shares: {"right": (M,), "left": (M,)} (``FootLoadShares``).
    """
    context = plant.CreateDefaultContext()
    zmp = wrench.zmp()
    samples = len(motion.t)
    p_WP = np.column_stack([zmp, np.full(samples, GROUND_HEIGHT)])
    # Moment about the ZMP: only its vertical part is left (the ZMP's definition).
    moment_z = wrench.moment[:, 2] - (
        p_WP[:, 0] * wrench.force[:, 1] - p_WP[:, 1] * wrench.force[:, 0]
    )
    world = plant.world_frame()
    base = slice(
        robot.floating_joint.velocity_start(),
        robot.floating_joint.velocity_start() + robot.floating_joint.num_velocities(),
    )
    tau = np.empty((samples, plant.num_velocities()))
    forces = MultibodyForces(plant)
    for k in range(samples):
        plant.SetPositions(context, motion.q[k])
        plant.SetVelocities(context, motion.v[k])
        plant.CalcForceElementsContribution(context, forces)  # gravity (it zeroes)
        p_WSo = {s: robot.sole[s].EvalPoseInWorld(context).translation() for s in SIDES}
        p_WMid = sum(shares[side][k] * p_WSo[side] for side in SIDES)
        for side in SIDES:
            w = shares[side][k]
            if w == 0.0:
                continue
            p_WCop = p_WSo[side] + (p_WP[k] - p_WMid)
            p_WCop[2] = GROUND_HEIGHT
            p_SoCop_W = p_WCop - p_WSo[side]
            F_Cop_W = SpatialForce([0.0, 0.0, w * moment_z[k]], w * wrench.force[k])
            robot.sole[side].AddInForce(context, p_SoCop_W, F_Cop_W, world, forces)
        tau[k] = plant.CalcInverseDynamics(context, motion.vdot[k], forces)
    return FeedforwardTorques(tau, float(np.abs(tau[:, base]).max()))


def DeflectionCompensation(
    robot, torques: FeedforwardTorques, joint_kp, ankle_stiffness, signs=None
):
    """Offsets (rad) to add to the leg joints' planned angles, one column per
    joint in ``robot.leg_joints`` order (module docstring).

    Args:
        robot: handles with ``leg_joints`` (per side in LEG_ROLES order: hip
            yaw, roll, pitch, knee, ankle pitch, roll) and ``bushing_joints``
            (per side: pitch, roll; () without compliance).
        torques: ``CalcFeedforwardTorques``.
        joint_kp: N m/rad, the leg motors' PD stiffness (one value or one
            per joint).
        ankle_stiffness: N m/rad, the compliance's [roll, pitch] stiffness
            per foot; None for a robot without compliance (planar10: then
            ``bushing_joints`` is not read).
        signs: {side: (6,)} +1 or -1, each leg joint's axis along its role's
            direction (``LegChain.signs``), which the compliance's axes
            (the sole frame's y and x) follow; all +1 if None.
    """
    tau = torques.tau
    legs = [joint.velocity_start() for joint in robot.leg_joints]
    offset = tau[:, legs] / np.asarray(joint_kp, dtype=float)
    if ankle_stiffness is None:
        return offset
    roll_stiffness, pitch_stiffness = ankle_stiffness
    for i, side in enumerate(SIDES):
        if not robot.bushing_joints[side]:
            continue
        sign = np.ones(6) if signs is None else signs[side]
        pitch, roll = robot.bushing_joints[side]
        offset[:, 6 * i + 4] += (
            sign[4] * tau[:, pitch.velocity_start()] / pitch_stiffness
        )
        offset[:, 6 * i + 5] += sign[5] * tau[:, roll.velocity_start()] / roll_stiffness
    return offset
