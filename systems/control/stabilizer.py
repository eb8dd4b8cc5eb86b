"""Kaynov's decoupled stabilizer: ZMP control at the ankles, attitude at the hips.

Kaynov et al., "A practical decoupled stabilizer for joint-position controlled
humanoid robots", Sec. IV, Fig. 6. Two loops add corrections to the joint
references that the pattern and the IK produce:

- **ZMP control** (Sec. IV-B), per plane (sagittal: ankle pitch, frontal:
  ankle roll): ``ankle_zmp_lqr``'s LQR on Drake's linearization of the
  compliant-ankle pendulum (Fig. 4, eqs. 15-17 corrected), designed to track
  the ZMP: the cost weights the ZMP error, an estimated ZMP offset removes
  steady errors, a reference model shapes the response to the reference.
  It runs as one discrete ``LinearSystem`` for both planes.
- **Attitude control** (Sec. IV-C, eq. 18), read as a rate law on the hips,
  and the mapping of both loops to the joints: ``stabilizer_joints``.
- **Time-scale separation** (Sec. IV-A, eq. 9): the attitude loop must be
  faster than the ZMP loop by the double pendulum's frequency ratio. Eq. 9's
  sqrt(l1 / l2) assumes m2 << m1; for the built-in humanoid (m2 / m1 = 0.8,
  l1 = 0.54 m hip height above the ankle, l2 = 0.49 m trunk CoM above the
  hip) it gives 1.05, while Drake's linearization of the double pendulum
  gives 2.24 (``time_scale``). ``StabilizerDesign.loop_ratio`` is the
  attitude bandwidth over the ZMP loop's; the design must keep it above both.

Every figure comes from the robot's model (``robot_figures``): the pendulums,
the double pendulum's split, and each corrected joint's axis direction.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    Demultiplexer,
    MatrixGain,
    Multiplexer,
)

from zmpwalk.models.robot_figures import DeriveRobotFigures, RobotFigures
from zmpwalk.models.robot_file import LEG_ROLES, SIDES
from zmpwalk.systems.control.ankle_zmp_lqr import (
    AnkleZmpLoopDesign,
    DesignAnkleZmpLoop,
    MakeAnkleZmpController,
)
from zmpwalk.systems.control.compliant_ankle import LinearizeCompliantAnkle
from zmpwalk.systems.control.stabilizer_joints import StabilizerJointCorrections
from zmpwalk.systems.control.stabilizer_params import StabilizerParams
from zmpwalk.systems.control.time_scale import (
    DoublePendulumFrequencyRatio,
    FrequencyRatio,
)


@dataclasses.dataclass
class StabilizerDesign:
    """The designed loops and the numbers behind the time-scale choice.

    Args:
        zmp_loop: AnkleZmpLoopDesign of the sagittal compliant-ankle
            pendulum (x, ankle pitch).
        frontal_zmp_loop: that of the frontal one (y, ankle roll): the same
            object when the compliance is the same about both axes.
        pendulum: dict of the sagittal pendulum's figures (mass kg, length
            m, stiffness N m/rad, damping N m s/rad, foot_mass kg).
        zmp_bandwidth: rad/s, the ZMP loops' slowest closed-loop pole.
        attitude_bandwidth: rad/s.
        loop_ratio: attitude_bandwidth / zmp_bandwidth.
        double_pendulum: FrequencyRatio of the humanoid's double pendulum.
        joints: {(side, role): index} of the corrected joints in the
            12-joint desired state (LEG_ROLES order per leg).
        signs: {(side, role): +1 or -1}, the joints' axis directions.
    """

    zmp_loop: AnkleZmpLoopDesign
    frontal_zmp_loop: AnkleZmpLoopDesign
    pendulum: dict
    zmp_bandwidth: float
    attitude_bandwidth: float
    loop_ratio: float
    double_pendulum: FrequencyRatio
    joints: dict
    signs: dict

    @property
    def period(self) -> float:
        """s, the control period both loops are designed for and run at."""
        return self.zmp_loop.time_period


def DesignDecoupledStabilizer(
    params: StabilizerParams | None = None,
    figures: RobotFigures | None = None,
    *,
    period: float,
):
    """Designs both loops, to run every ``period`` (s, the job's control
    period), with ``params`` (StabilizerParams() if None) from the nominal
    robot's derived ``figures`` (``robot_figures.DeriveRobotFigures``, in
    its walking posture; the built-in humanoid's if None): the ZMP loop of
    each plane on Drake's linearization of its compliant-ankle pendulum,
    the time-scale figures on its double pendulum.

    Raises:
        ValueError: for a robot without ankle compliance (no ZMP loop can act
            through a rigid ankle; Kaynov Sec. IV-B), or an attitude
            bandwidth of None (the robot's own: ``resolved_stabilizer_params``
            gives it).
    """
    params = params or StabilizerParams()
    figures = figures or DeriveRobotFigures("humanoid")
    if figures.pendulum is None:
        raise ValueError(
            f"robot '{figures.name}' has no ankle compliance: the stabilizer's "
            "ZMP loop acts through it (ankle_compliance in its robot file)"
        )
    if params.attitude_bandwidth is None:
        raise ValueError(
            "attitude_bandwidth None stands for the robot's own: resolve it "
            "with resolved_stabilizer_params(params, robot)"
        )

    n = params.support_bushings

    def design(plane):
        pendulum = figures.pendulum[plane]
        linearization = LinearizeCompliantAnkle(
            pendulum.mass,
            pendulum.length,
            n * pendulum.stiffness,
            damping=n * pendulum.damping,
            foot_mass=pendulum.foot_mass,
        )
        return DesignAnkleZmpLoop(linearization, period, params)

    zmp_loop = design("pitch")
    same = figures.pendulum["roll"] == figures.pendulum["pitch"]
    frontal = zmp_loop if same else design("roll")
    ratio = DoublePendulumFrequencyRatio(**figures.double_pendulum)
    bandwidth = min(zmp_loop.bandwidth, frontal.bandwidth)
    return StabilizerDesign(
        zmp_loop=zmp_loop,
        frontal_zmp_loop=frontal,
        pendulum=dataclasses.asdict(figures.pendulum["pitch"]),
        zmp_bandwidth=bandwidth,
        attitude_bandwidth=params.attitude_bandwidth,
        loop_ratio=params.attitude_bandwidth / bandwidth,
        double_pendulum=ratio,
        joints={
            (side, role): 6 * i + LEG_ROLES.index(role)
            for i, side in enumerate(SIDES)
            for role in ("ankle_pitch", "ankle_roll", "hip_pitch", "hip_roll")
        },
        signs={
            (side, role): float(figures.leg_signs[side][j])
            for side in SIDES
            for j, role in enumerate(LEG_ROLES)
        },
    )


class DecoupledStabilizer(Diagram):
    """Kaynov's decoupled stabilizer (module docstring) at the control rate:
    the ZMP loop's ``LinearSystem`` and the joint corrections.

    .. pydrake_system::

        name: DecoupledStabilizer
        input_ports:
        - zmp_measured
        - zmp_ref
        - zmp_planned
        - foot_shares
        - trunk_roll_pitch
        output_ports:
        - desired_state_correction
        - ankle_command

    zmp_measured, zmp_ref: [x, y] in world (m). zmp_planned: [x, y] (m), the
    ZMP the pattern's motion gives on its own; the loop acts on deviations
    from it (in a walk it is zmp_ref: the pattern realizes its reference;
    standing in a fixed posture it is the posture's ZMP, so a change of
    zmp_ref is for the loop to make). foot_shares: [right, left], the
    feet's planned shares of the load (``StabilizerJointCorrections``).
    trunk_roll_pitch: [roll, pitch] of the trunk (rad), the IMU
    estimate. desired_state_correction: [delta q (12), delta v (12)] in
    leg_joints order (LEG_ROLES per leg; rad, rad/s), to add to the pattern's desired
    state. ankle_command: [u_x, u_y], the ZMP loop's lean commands (rad)
    before the feet share them.

    Args:
        design: StabilizerDesign (DesignDecoupledStabilizer): the loops, run
            at its ``period``, and the attitude bandwidth.
        params: StabilizerParams (StabilizerParams() if None) the design was
            made with: its limits and its foot share.
        zmp_control: bool, the ankle ZMP loop runs (off, the ankles get no
            command).
        attitude_control: bool, the hip attitude loop runs.
        attitude_start_time: s, when the attitude loop starts (after the
            IMU's static alignment: ``humanoid_options.standing_time``).
    """

    def __init__(
        self, design, params=None, *, zmp_control, attitude_control, attitude_start_time
    ):
        super().__init__()
        p = params or StabilizerParams()
        builder = DiagramBuilder()
        corrections = builder.AddNamedSystem(
            "joint_corrections",
            StabilizerJointCorrections(
                joint_count=len(SIDES) * len(LEG_ROLES),
                joints=design.joints,
                period=design.period,
                attitude_control=attitude_control,
                attitude_bandwidth=design.attitude_bandwidth,
                attitude_start_time=attitude_start_time,
                ankle_limit=p.ankle_limit,
                hip_limit=p.hip_limit,
                foot_share=p.foot_share,
                signs=design.signs,
            ),
        )
        # The loop works on deviations from what the pattern does on its own:
        # [zmp_measured - zmp_planned, zmp_ref - zmp_planned].
        inputs = builder.AddNamedSystem("zmp_inputs", Multiplexer([2, 2, 2]))
        eye = np.eye(2)
        deviations = builder.AddNamedSystem(
            "zmp_deviations",
            MatrixGain(np.block([[eye, 0 * eye, -eye], [0 * eye, eye, -eye]])),
        )
        builder.Connect(inputs.get_output_port(), deviations.get_input_port())
        for i, name in enumerate(("zmp_measured", "zmp_ref", "zmp_planned")):
            builder.ExportInput(inputs.get_input_port(i), name)
        if zmp_control:
            controller = builder.AddNamedSystem(
                "ankle_zmp_controller", _MakePlanesController(design)
            )
            split = builder.AddNamedSystem("zmp_split", Demultiplexer([2, 2]))
            builder.Connect(deviations.get_output_port(), split.get_input_port())
            builder.Connect(
                split.get_output_port(0), controller.GetInputPort("zmp_measured")
            )
            builder.Connect(
                split.get_output_port(1), controller.GetInputPort("zmp_ref")
            )
            command = controller.GetOutputPort("ankle_command")
        else:
            command = builder.AddNamedSystem(
                "no_ankle_command", ConstantVectorSource(np.zeros(2))
            ).get_output_port()
        builder.Connect(command, corrections.get_ankle_command_input_port())
        builder.ExportInput(corrections.get_foot_shares_input_port(), "foot_shares")
        builder.ExportInput(
            corrections.get_trunk_roll_pitch_input_port(), "trunk_roll_pitch"
        )
        builder.ExportOutput(
            corrections.get_desired_state_correction_output_port(),
            "desired_state_correction",
        )
        builder.ExportOutput(command, "ankle_command")
        builder.BuildInto(self)
        self.set_name("stabilizer")

    def get_zmp_measured_input_port(self):
        return self.GetInputPort("zmp_measured")

    def get_zmp_ref_input_port(self):
        return self.GetInputPort("zmp_ref")

    def get_zmp_planned_input_port(self):
        return self.GetInputPort("zmp_planned")

    def get_foot_shares_input_port(self):
        return self.GetInputPort("foot_shares")

    def get_trunk_roll_pitch_input_port(self):
        return self.GetInputPort("trunk_roll_pitch")

    def get_desired_state_correction_output_port(self):
        return self.GetOutputPort("desired_state_correction")

    def get_ankle_command_output_port(self):
        return self.GetOutputPort("ankle_command")


def _MakePlanesController(design: StabilizerDesign):
    """The ZMP loops of both planes, [x, y] in and out: one two-plane
    controller when they share a design, else one per plane."""
    if design.frontal_zmp_loop is design.zmp_loop:
        return MakeAnkleZmpController(design.zmp_loop, 2)
    builder = DiagramBuilder()
    command = builder.AddNamedSystem("ankle_command", Multiplexer([1, 1]))
    for name in ("zmp_measured", "zmp_ref"):
        split = builder.AddNamedSystem(f"{name}_planes", Demultiplexer([1, 1]))
        builder.ExportInput(split.get_input_port(), name)
    for i, loop in enumerate((design.zmp_loop, design.frontal_zmp_loop)):
        plane = builder.AddNamedSystem(f"plane_{'xy'[i]}", MakeAnkleZmpController(loop))
        for name in ("zmp_measured", "zmp_ref"):
            builder.Connect(
                builder.GetSubsystemByName(f"{name}_planes").get_output_port(i),
                plane.GetInputPort(name),
            )
        builder.Connect(plane.GetOutputPort("ankle_command"), command.get_input_port(i))
    builder.ExportOutput(command.get_output_port(), "ankle_command")
    diagram = builder.Build()
    diagram.set_name("ankle_zmp_controller")
    return diagram
