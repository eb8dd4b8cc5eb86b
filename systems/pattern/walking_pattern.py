"""The humanoid's open-loop walking pattern, planned whole before the walk.

With an offline generator nothing in the chain ZMP reference -> CoM -> swing
feet -> whole-body IK -> joint references has a feedback input, so it is
computed here at once, vectorised, and played back in the diagram from a
``TrajectorySource``:

1. the reference ZMP and the contact schedule of the scenario;
2. the CoM from a linear generator, corrected for the multibody robot
   (``multibody_correction``: the ZMP the whole robot needs follows the
   reference, not just the cart-table model's);
3. the swing feet and the whole-body motion of the nominal robot;
4. the joint references: the IK's angles plus the compliance feed-forward
   (``compliance_feedforward``: PD sag and bushing pre-wind under the
   planned loads).

Online generators can use step 2's ``generator_zmp``, the modified reference
the generator is fed, as their ZMP preview.
"""

import dataclasses

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.models.contact import GRAVITY
from zmpwalk.systems.kinematics.whole_body_motion import (
    SolveWholeBodyMotion,
    WholeBodyMotion,
)
from zmpwalk.systems.pattern.com_pattern import ComPattern
from zmpwalk.systems.pattern.compliance_feedforward import (
    CalcFeedforwardTorques,
    DeflectionCompensation,
    FootLoadShares,
)
from zmpwalk.systems.pattern.generators import (
    DEFAULT_GENERATOR,
    DEFAULT_PREVIEW_S,
    sampled_generator,
)
from zmpwalk.systems.pattern.multibody_correction import (
    CorrectForMultibody,
    MultibodyPattern,
)
from zmpwalk.systems.pattern.multibody_zmp import GroundWrenchFromMomentum
from zmpwalk.systems.planning.contact_schedule import SINGLE, ContactSchedule
from zmpwalk.systems.planning.swing_foot import DEFAULT_CLEARANCE, sample_feet
from zmpwalk.systems.planning.zmp_reference import ZmpReference


@dataclasses.dataclass
class WalkingPatternOptions:
    """The pattern's options; its generator is the walk's (``PlanWalkingPattern``).

    Args:
    corrections: passes of the multibody correction (0: the cart-table
        pattern as the generator gives it).
    compensate_compliance: add the compliance feed-forward to the joint
        references.
    clearance: m, the swing foot's peak height.
    preview: s, the preview window of the generators that have one.
    """

    corrections: int = 3
    compensate_compliance: bool = True
    clearance: float = DEFAULT_CLEARANCE
    preview: float = DEFAULT_PREVIEW_S

    def check(self, fail):
        """Refuses the values a pattern can't use (``fail(field, reason)``)."""
        if self.corrections < 0:
            fail("corrections", f"must be >= 0, got {self.corrections}")
        if not self.clearance >= 0.0:
            fail("clearance", f"must be >= 0 m, got {self.clearance}")
        if not self.preview > 0.0:
            fail("preview", f"must be > 0 s, got {self.preview}")


@dataclasses.dataclass
class WalkingPattern:
    """A planned walk of the nominal robot, one row per sample.

    Args:
        schedule: the contact phases.
        com_pattern: the (corrected) pattern of the IK's task point, the CoM
            (the waist for planar10: ``planar_pattern``); its zmp_ref is the
            reference.
        com_height: m, the task point's constant height.
        feet: {"left": (M, 3), "right": (M, 3)} foot-frame positions (m).
        motion: the nominal robot's whole-body motion.
        zmp_multibody: (M, 2) the ZMP that motion needs (m).
        generator_zmp: (M, 2) the reference the generator was fed (m).
        rms_error_history: the multibody correction's walking-window RMS (m).
        joint_positions: (M, n) leg joint references (rad), feed-forward in.
        joint_velocities: (M, n) their rates (rad/s).
        window: (M,) bool, the walking window (first lift-off to last
            touchdown).
        imu_acceleration: (M, 3) the planned acceleration of the IMU frame
            (m/s^2, world axes); None for a robot without one (planar10).
        foot_shares: (M, 2) each foot's planned share of the ground wrench,
            [right, left], summing to 1 (``FootLoadShares``); None if not
            computed.
    """

    schedule: ContactSchedule
    com_pattern: ComPattern
    com_height: float
    feet: dict
    motion: WholeBodyMotion
    zmp_multibody: np.ndarray
    generator_zmp: np.ndarray
    rms_error_history: list
    joint_positions: np.ndarray
    joint_velocities: np.ndarray
    window: np.ndarray
    imu_acceleration: np.ndarray | None = None
    foot_shares: np.ndarray | None = None

    @property
    def t(self) -> np.ndarray:
        return self.com_pattern.t

    @property
    def rms_error(self) -> float:
        """m, walking-window RMS of the planned motion's multibody ZMP
        against the reference."""
        return self.rms_error_history[-1]

    @property
    def uncorrected_rms_error(self) -> float:
        """m, the same for the generator's cart-table pattern."""
        return self.rms_error_history[0]

    def p_WCom(self) -> np.ndarray:
        """(M, 3) the CoM (m)."""
        com = self.com_pattern.com
        return np.column_stack([com, np.full(len(com), self.com_height)])

    @classmethod
    def FromCorrection(
        cls,
        schedule: ContactSchedule,
        corrected: MultibodyPattern,
        com_height,
        feet,
        joint_states,
        window,
        imu_acceleration=None,
        foot_shares=None,
    ) -> "WalkingPattern":
        """The pattern of a multibody correction's result (its pattern,
        motion, ZMP and error history), with the joint references
        ``joint_states`` = (positions, velocities) and the fields above."""
        return cls(
            schedule=schedule,
            com_pattern=corrected.pattern,
            com_height=com_height,
            feet=feet,
            motion=corrected.motion,
            zmp_multibody=corrected.zmp_multibody,
            generator_zmp=corrected.generator_zmp,
            rms_error_history=corrected.rms_error_history,
            joint_positions=joint_states[0],
            joint_velocities=joint_states[1],
            window=window,
            imu_acceleration=imu_acceleration,
            foot_shares=foot_shares,
        )

    def JointStateTrajectory(self, time_offset=0.0) -> PiecewisePolynomial:
        """[q; v] of the leg joints as a first-order hold, shifted by
        ``time_offset`` (s), for a TrajectorySource."""
        values = np.hstack([self.joint_positions, self.joint_velocities]).T
        return PiecewisePolynomial.FirstOrderHold(self.t + time_offset, values)


def walking_window(schedule: ContactSchedule, t) -> np.ndarray:
    """Samples from the first lift-off to the last touchdown."""
    singles = [p for p in schedule.phases if p.kind == SINGLE]
    t = np.asarray(t)
    if not singles:
        return np.zeros(len(t), dtype=bool)
    return (t >= singles[0].t_start) & (t <= singles[-1].t_end)


def PlanWalkingPattern(
    reference: ZmpReference,
    dt,
    com_height,
    ik,
    options: WalkingPatternOptions | None = None,
    gravity=GRAVITY,
    generator: str = DEFAULT_GENERATOR,
) -> WalkingPattern:
    """Plans the walk of ``reference`` for the nominal robot (module docstring).

    Args:
        reference: the ZMP reference and its contact schedule.
        dt: s, the sample period.
        com_height: m, the CoM's constant height.
        ik: the nominal robot's whole-body IK (``HumanoidCentroidalIk``),
            whose ``plant`` and ``robot`` handles the dynamics use, and whose
            robot file's leg gains and ankle compliance the feed-forward.
        options: WalkingPatternOptions.
        generator: the linear CoM generator (``generators.METHODS``).
    """
    options = options or WalkingPatternOptions()
    t = reference.sample_times(dt)
    zmp_ref = reference.Evaluate(t)
    feet = sample_feet(reference.schedule, t, options.clearance)
    window = walking_window(reference.schedule, t)

    last = None  # each correction's IK starts from the last one's motion

    def solve_motion(pattern):
        nonlocal last
        p_WCom = np.column_stack([pattern.com, np.full(len(t), com_height)])
        q_guess = None if last is None else last.q
        last = SolveWholeBodyMotion(ik, t, p_WCom, feet, q_guess)
        return last

    generate = sampled_generator(generator, dt, com_height, gravity, options.preview)
    weight = ik.plant.CalcTotalMass(ik.CreateScratchContext()) * np.array(
        ik.plant.gravity_field().gravity_vector()
    )

    def ground_wrench(motion):
        p_WCom, momentum = ik.CalcComAndMomentum(motion)
        return GroundWrenchFromMomentum(momentum, p_WCom, dt, weight)

    corrected = CorrectForMultibody(
        t,
        zmp_ref,
        generate,
        solve_motion,
        ik.plant,
        window,
        options.corrections,
        ground_wrench=ground_wrench,
    )
    motion = corrected.motion
    legs = [joint.position_start() for joint in ik.robot.leg_joints]
    q = motion.q[:, legs].copy()
    shares = FootLoadShares(reference.schedule, t, corrected.zmp_multibody)
    if options.compensate_compliance:
        torques = CalcFeedforwardTorques(
            ik.plant, ik.robot, motion, corrected.wrench, shares
        )
        robot = ik.robot_file
        compliance = robot.ankle_compliance
        q += DeflectionCompensation(
            ik.robot,
            torques,
            robot.leg_gains.kp,
            compliance.stiffness if compliance.enabled else None,
            {side: chain.signs for side, chain in ik.chains.items()},
        )
    # v_d is the rate of the whole reference, the PD sag offset tau / k_p
    # included, though the joint does not move by it: its rate adds
    # k_d d(tau / k_p)/dt to the motor torque, a lead of k_d / k_p = 10 ms
    # on the feed-forward. Measured on kaynov-ten-steps, walking RMS ZMP
    # error: 4.7 mm open loop (nominal, no noise) and 1.40 cm with the
    # stabilizer (then with proportional foot shares), against 5.2 mm and
    # 1.60 cm with the bushings' rate alone.
    v = np.gradient(q, dt, axis=0)
    context = ik.plant.CreateDefaultContext()
    p_WImu = np.empty((len(t), 3))
    for k, q_k in enumerate(motion.q):
        ik.plant.SetPositions(context, q_k)
        p_WImu[k] = ik.robot.imu_frame.CalcPoseInWorld(context).translation()
    imu_acceleration = np.gradient(np.gradient(p_WImu, dt, axis=0), dt, axis=0)
    return WalkingPattern.FromCorrection(
        reference.schedule,
        corrected,
        com_height,
        feet,
        (q, v),
        window,
        imu_acceleration,
        np.column_stack([shares["right"], shares["left"]]),
    )
