"""planar10's walking pattern, planned whole before the walk: a sagittal
plan (Shibuya's LIPM/LPM or a pattern generator's) made dynamically
consistent with the multibody robot.

Shibuya Sec. V puts the pendulum's CoG at the waist (the hip axes), and the
IK places the waist on it. The whole robot's CoM then sits ahead of the
waist (the bent legs carry 59 % of the mass, the trunk's CoG is above the
hips), and the ZMP the planned motion needs is 5 cm off the plan's over the
walking window (RMS). As for the humanoid (``walking_pattern``):

1. the plan's CoG x and ZMP x and its contact schedule, sampled at ``dt``,
   and the feet of ``swing_foot``, each sole on the ground lowered by the
   sink of the compliant contact under its share of the weight (about 1 mm
   in single support): the legs then meet the ground where the simulated
   soles sit, and a stiff servo (the disturbance observer's integral action)
   does not push a landing foot into it or the two legs of a double support
   against each other;
2. the waist trajectory corrected for the multibody robot
   (``multibody_correction``): the plan's CoG as the base pattern, a linear
   generator as the stage, each pass solved by the closed-form IK
   (``planar_ik_batch``) with those feet and its ZMP
   from Newton-Euler (``multibody_zmp``). A pass leaves about a third of the
   error: the waist moves a little over half of the robot's mass;
3. the joint references: the IK's angles and joint rates, and the planned
   joint torques (``compliance_feedforward``'s inverse dynamics under the
   planned ground wrench). For a servo without integral action, Drake's
   implicit PD, the angles carry the PD sag under those torques
   (planar10 has no bushings): without it the Table II gains read as
   torque gains let the legs give by up to 28 mrad, which moves the ZMP by
   centimetres and undoes the correction. The disturbance observer of
   ``joint_servo`` needs no sag (it has integral action); it starts from
   the torques of the first sample.

Nothing in this chain has a feedback input, so the walk plays the joint
references back from a TrajectorySource (``diagrams/planar_walk``).
"""

import dataclasses

import numpy as np

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.planar10_contact import Planar10Contact
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.kinematics.whole_body_motion import SolveWholeBodyMotion
from zmpwalk.systems.pattern.compliance_feedforward import (
    CalcFeedforwardTorques,
    DeflectionCompensation,
    FootLoadShares,
)
from zmpwalk.systems.pattern.generators import sampled_generator
from zmpwalk.systems.pattern.multibody_correction import CorrectForMultibody
from zmpwalk.systems.pattern.sagittal_planner import SagittalPlan
from zmpwalk.systems.pattern.walking_pattern import WalkingPattern, walking_window
from zmpwalk.systems.planning.swing_foot import DEFAULT_CLEARANCE, sample_feet


@dataclasses.dataclass
class PlanarPatternOptions:
    """Args:
    corrections: passes of the multibody correction at most (0: the waist
        on the plan's CoG, as Shibuya Sec. V).
    tolerance: m, fewer passes once the walking-window RMS error of the
        multibody ZMP is below this.
    stage: the linear generator of the correction stage
        (``generators.METHODS``).
    compensate_compliance: add the PD sag under the planned loads to the
        joint references, for a servo with a joint stiffness
        (``PlanPlanarPattern``'s ``joint_stiffness``).
    clearance: m, the swing sole's peak height.
    foot_stiffness: N/m, the vertical contact stiffness of a sole on the
        ground (``Planar10Contact.foot_stiffness``) the planned sole sink is
        computed with; None for a rigid ground (no sink).
    """

    corrections: int = 6
    tolerance: float = 2e-4
    stage: str = "convolution-exact"
    compensate_compliance: bool = True
    clearance: float = DEFAULT_CLEARANCE
    foot_stiffness: float | None = Planar10Contact().foot_stiffness()


@dataclasses.dataclass
class PlanarWalkingPattern(WalkingPattern):
    """A WalkingPattern of planar10 with the planned torques.

    Args:
        joint_torques: (M, 6) N m, the leg joints' torques the planned
            motion needs (actuator order).
    """

    joint_torques: np.ndarray | None = None


def PlanPlanarPattern(
    plan: SagittalPlan,
    dt: float,
    waist_height: float,
    ik: PlanarWaistIk,
    options: PlanarPatternOptions | None = None,
    gravity: float = GRAVITY,
    joint_stiffness=None,
) -> PlanarWalkingPattern:
    """Plans the walk of ``plan`` for the nominal planar10 (module docstring).

    Args:
        plan: the sagittal plan (``MakeSagittalPlan``).
        dt: s, the sample period.
        waist_height: m, the waist's constant height (the plan's z_s).
        ik: the nominal robot's closed-form IK; its plant is the nominal
            model.
        options: PlanarPatternOptions.
        joint_stiffness: N m/rad, the servo's position stiffness (one value
            or one per joint) the sag is computed with; None for a servo
            with integral action (no sag).

    Returns:
        A PlanarWalkingPattern whose com_pattern is the waist's (x alone,
        (M, 1)) and whose zmp_multibody is the ZMP x (M, 1); no IMU
        acceleration.
    """
    options = options or PlanarPatternOptions()
    t = np.arange(int(np.floor(plan.duration / dt + 1e-9)) + 1) * dt
    base = plan.sample(t)
    feet = sample_feet(plan.schedule, t, options.clearance)
    if options.foot_stiffness is not None:
        # The planned ZMP shares the weight between the feet; the waist
        # height is constant, so the vertical force is the weight.
        weight = ik.plant.CalcTotalMass(ik.CreateScratchContext()) * gravity
        shares = FootLoadShares(plan.schedule, t, base.zmp_ref)
        for side, p_WFoot in feet.items():
            p_WFoot[:, 2] -= shares[side] * weight / options.foot_stiffness
    window = walking_window(plan.schedule, t)

    def solve_motion(pattern):
        waist = np.zeros((len(t), 3))
        waist[:, 0] = pattern.com[:, 0]
        waist[:, 2] = waist_height
        return SolveWholeBodyMotion(ik, t, waist, feet)

    generate = sampled_generator(options.stage, dt, waist_height, gravity)
    corrected = CorrectForMultibody(
        t,
        base.zmp_ref,
        generate,
        solve_motion,
        ik.plant,
        window,
        options.corrections,
        options.tolerance,
        base=base,
        axes=1,
    )
    robot, motion = ik.robot, corrected.motion
    q = motion.q[:, [joint.position_start() for joint in robot.leg_joints]]
    # The PD servo tracks q_d = q + tau / k_p with v_d = q': at the planned
    # motion its torque k_p (q_d - q) + k_d (v_d - v) is tau. The offset's
    # rate does not belong in v_d (k_d d(tau / k_p)/dt would be an extra
    # torque; at LIPM's instantaneous support exchange a 150 N m pulse).
    legs = [joint.velocity_start() for joint in robot.leg_joints]
    v = motion.v[:, legs]
    shares = FootLoadShares(plan.schedule, t, corrected.wrench.zmp())
    torques = CalcFeedforwardTorques(ik.plant, robot, motion, corrected.wrench, shares)
    if options.compensate_compliance and joint_stiffness is not None:
        q = q + DeflectionCompensation(robot, torques, joint_stiffness, None)
    pattern = PlanarWalkingPattern.FromCorrection(
        plan.schedule, corrected, waist_height, feet, (q, v), window
    )
    pattern.joint_torques = torques.tau[:, legs]
    return pattern
