"""The inertia a joint sees, from Drake's mass matrix, and its range over a
walk: what a servo's nominal inertia must cover.

A joint of a floating-base biped drives different bodies as the contacts
change. With the other joints held still:

- foot in the air, the joint moves the bodies outboard of it (toward the
  foot): the mass-matrix diagonal M_jj of the floating-base tree
  (``NominalJointInertia``);
- foot on the ground, the foot stays put and the joint turns everything
  else about it, the trunk and the other leg included: with the velocity of
  the foot zero, the base velocity follows the joint's, v = n(q) qdot_j, and
  the joint sees n^T M n (``HeldFootInertia``).

Both include the reflected rotor inertia of the joint's drive, which Drake
adds to M_jj. In double support, with every other joint held, a joint cannot
move at all; its servo then works against the other joints' servos, and the
range counts each foot held in turn.
"""

import dataclasses

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import Context

from zmpwalk.systems.planning.contact_schedule import SINGLE, ContactSchedule


def NominalJointInertia(plant: MultibodyPlant, plant_context: Context, joints):
    """The mass-matrix diagonal of each joint at ``plant_context`` [kg m^2]:
    the inertia of the bodies outboard of the joint about its axis, with the
    rest of the robot held still, plus the drive's reflected inertia."""
    M = plant.CalcMassMatrix(plant_context)
    return np.array([M[j.velocity_start(), j.velocity_start()] for j in joints])


def HeldFootInertia(
    plant: MultibodyPlant, plant_context: Context, floating_joint, joints, foot
):
    """Each joint's inertia with ``foot`` (a body) held on the ground and the
    other joints still [kg m^2] (module docstring).

    The floating joint's velocities must fix the foot's spatial velocity
    (for planar10 the three planar components): the base velocity that keeps
    the foot still is the least-squares solution, exact when the joint's
    motion stays in the plane of the base's. A joint of the other leg sees
    its M_jj.
    """
    M = plant.CalcMassMatrix(plant_context)
    world = plant.world_frame()
    J_WF = plant.CalcJacobianSpatialVelocity(
        plant_context,
        JacobianWrtVariable.kV,
        foot.body_frame(),
        np.zeros(3),
        world,
        world,
    )
    base = slice(
        floating_joint.velocity_start(),
        floating_joint.velocity_start() + floating_joint.num_velocities(),
    )
    base_map = -np.linalg.pinv(J_WF[:, base])
    inertia = np.empty(len(joints))
    for i, joint in enumerate(joints):
        j = joint.velocity_start()
        n = np.zeros(plant.num_velocities())
        n[j] = 1.0
        n[base] = base_map @ J_WF[:, j]
        inertia[i] = n @ M @ n
    return inertia


@dataclasses.dataclass
class JointInertiaRange:
    """The smallest and largest inertia each joint sees over a motion.

    Args:
        low, high: kg m^2, per joint (n,).
    """

    low: np.ndarray
    high: np.ndarray

    def ratio(self) -> np.ndarray:
        """high / low per joint [-]."""
        return self.high / self.low

    def centred(self) -> np.ndarray:
        """kg m^2, the geometric mean sqrt(low high): the constant nominal
        inertia with the same margin, as a ratio, to both ends. The stable band
        of J / J_n is nearly symmetric about 1 on a log scale (0.103 to 10.3
        at Table II and 1 ms)."""
        return np.sqrt(self.low * self.high)


def WalkJointInertiaRange(
    plant: MultibodyPlant,
    robot,
    t,
    q,
    schedule: ContactSchedule,
    every: int = 10,
) -> JointInertiaRange:
    """The range of the inertia of ``robot.leg_joints`` over a walk.

    At every ``every``-th sample, HeldFootInertia with each foot on the
    ground held in turn: the joints of a leg on the ground see the held
    inertia, those of a lifted leg their M_jj (in double support each leg's
    joints see both, as a bound).

    Args:
        plant: a plant of the robot (its drives included).
        robot: handles with ``floating_joint``, ``leg_joints`` and ``sole``
            (per side the foot body).
        t: s, (M,) sample times. q: (M, num_positions) the plant positions.
        schedule: the walk's contact phases.
        every: samples per evaluation.
    """
    context = plant.CreateDefaultContext()
    low = np.full(len(robot.leg_joints), np.inf)
    high = np.zeros(len(robot.leg_joints))
    for k in range(0, len(t), every):
        plant.SetPositions(context, q[k])
        phase = schedule.phase_at(t[k])
        down = [
            s for s in robot.sole if not (phase.kind == SINGLE and s == phase.swing)
        ]
        seen = [
            HeldFootInertia(
                plant, context, robot.floating_joint, robot.leg_joints, robot.sole[s]
            )
            for s in down
        ]
        low = np.minimum(low, np.min(seen, axis=0))
        high = np.maximum(high, np.max(seen, axis=0))
    return JointInertiaRange(low, high)
