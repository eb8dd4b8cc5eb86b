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
  sqrt(l1 / l2) assumes m2 << m1; for this humanoid (m2 / m1 = 0.8, l1 = 0.54
  m hip height above the ankle, l2 = 0.49 m trunk CoM above the hip) it gives
  1.05, while Drake's linearization of the double pendulum gives 2.24
  (``time_scale``). ``StabilizerDesign.loop_ratio`` is the attitude
  bandwidth over the ZMP loop's; the design must keep it above both.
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

from zmpwalk.models.humanoid import LEG_JOINT_SUFFIXES, SIDES
from zmpwalk.models.humanoid_params import HumanoidParams
from zmpwalk.models.humanoid_posture import half_sitting_posture
from zmpwalk.systems.control.ankle_zmp_lqr import (
    AnkleZmpLoopDesign,
    DesignAnkleZmpLoop,
    MakeAnkleZmpController,
)
from zmpwalk.systems.control.compliant_ankle import LinearizeCompliantAnkle
from zmpwalk.systems.control.stabilizer_joints import StabilizerJointCorrections
from zmpwalk.systems.control.time_scale import (
    DoublePendulumFrequencyRatio,
    FrequencyRatio,
)


@dataclasses.dataclass
class StabilizerParams:
    """Args:
    period: s, control period of both loops.
    zmp_control: bool, the ankle ZMP loop is on.
    attitude_control: bool, the hip attitude loop is on.
    zmp_weight: 1/m^2, LQR weight on the ZMP error.
    command_weight: 1/rad^2, LQR weight on the ankle command.
    reference_lean_weight: 1/rad^2, the reference model's extra weight on
        the lean (how fast a reference change is followed).
    process_noise: [rad^2, (rad/s)^2] per sample, Kalman weights of the lean.
    disturbance_noise: m^2 per sample, random walk of the ZMP offset.
    measurement_noise: m^2, ZMP measurement variance.
    attitude_bandwidth: rad/s, omega_a of eq. 18 read as a rate law.
    attitude_start_time: s, the attitude loop waits for the IMU's static
        alignment (AttitudeEstimatorParams.alignment_time).
    ankle_limit: rad, each ankle command saturates here.
    hip_limit: rad, each hip correction saturates here.
    foot_share: how the feet share the ankle command
        (``stabilizer_joints.FOOT_SHARES``).
    support_bushings: the ankle bushings the designed pendulum stands on,
        in parallel: 1 to walk (the single support the loop must hold), 2
        to stand on both feet, where with ``full`` shares the same ankle
        angle meets twice the stiffness.
    """

    period: float = 0.005
    zmp_control: bool = True
    attitude_control: bool = True
    zmp_weight: float = 100.0
    command_weight: float = 1e-3
    reference_lean_weight: float = 100.0
    process_noise: list[float] = dataclasses.field(default_factory=lambda: [1e-6, 1e-5])
    disturbance_noise: float = 3e-9
    measurement_noise: float = 1e-1
    attitude_bandwidth: float = 20.0
    attitude_start_time: float = 1.0
    ankle_limit: float = 0.15
    hip_limit: float = 0.15
    foot_share: str = "full"
    support_bushings: int = 1


@dataclasses.dataclass
class StabilizerDesign:
    """The designed loops and the numbers behind the time-scale choice.

    Args:
        zmp_loop: AnkleZmpLoopDesign of the compliant-ankle pendulum.
        pendulum: dict of the pendulum figures (mass kg, length m, stiffness
            N m/rad, damping N m s/rad, foot_mass kg).
        zmp_bandwidth: rad/s, the ZMP loop's slowest closed-loop pole.
        attitude_bandwidth: rad/s.
        loop_ratio: attitude_bandwidth / zmp_bandwidth.
        double_pendulum: FrequencyRatio of the humanoid's double pendulum.
    """

    zmp_loop: AnkleZmpLoopDesign
    pendulum: dict
    zmp_bandwidth: float
    attitude_bandwidth: float
    loop_ratio: float
    double_pendulum: FrequencyRatio


def HumanoidPendulumFigures(params=None, com_height=0.814):
    """The compliant-ankle pendulum of a humanoid standing on one foot:
    the mass above the bushings at the CoM height over the ankle, one
    bushing's stiffness and damping, the sole parts below as the foot."""
    p = params or HumanoidParams()
    foot = p.bushing_link_mass + p.sole_mass
    return dict(
        mass=p.total_mass() - 2 * foot,
        length=com_height - p.ankle_height,
        stiffness=p.ankle_stiffness,
        damping=p.ankle_damping,
        foot_mass=2 * foot,
    )


def HumanoidDoublePendulum(params=None, com_height=0.814):
    """Kaynov Fig. 2 for the humanoid in its walking posture (half-sitting, the
    CoM at ``com_height``, m): m1 = legs and pelvis at the hip axes' height
    above the ankles (l1), m2 = trunk at its CoM above the hip axes (l2)."""
    p = params or HumanoidParams()
    m2 = p.trunk_mass + p.trunk_payload_mass
    m1 = p.total_mass() - m2
    # The pelvis frame sits on the hip axes.
    _, X_WPelvis = half_sitting_posture(p, com_height)
    hip_height = float(X_WPelvis.translation()[2])
    return dict(m1=m1, m2=m2, l1=hip_height - p.ankle_height, l2=p.trunk_com_height)


def DesignDecoupledStabilizer(params=None, humanoid_params=None, com_height=0.814):
    """Designs both loops from the humanoid's figures (nominal if
    ``humanoid_params`` is None) with its CoM at ``com_height`` (m)."""
    params = params or StabilizerParams()
    pendulum = HumanoidPendulumFigures(humanoid_params, com_height)
    n = params.support_bushings
    linearization = LinearizeCompliantAnkle(
        pendulum["mass"],
        pendulum["length"],
        n * pendulum["stiffness"],
        damping=n * pendulum["damping"],
        foot_mass=pendulum["foot_mass"],
    )
    zmp_loop = DesignAnkleZmpLoop(
        linearization,
        params.period,
        zmp_weight=params.zmp_weight,
        command_weight=params.command_weight,
        reference_lean_weight=params.reference_lean_weight,
        process_noise=params.process_noise,
        disturbance_noise=params.disturbance_noise,
        measurement_noise=params.measurement_noise,
    )
    ratio = DoublePendulumFrequencyRatio(
        **HumanoidDoublePendulum(humanoid_params, com_height)
    )
    return StabilizerDesign(
        zmp_loop=zmp_loop,
        pendulum=pendulum,
        zmp_bandwidth=zmp_loop.bandwidth,
        attitude_bandwidth=params.attitude_bandwidth,
        loop_ratio=params.attitude_bandwidth / zmp_loop.bandwidth,
        double_pendulum=ratio,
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
    LEG_JOINT_NAMES order (rad, rad/s), to add to the pattern's desired
    state. ankle_command: [u_x, u_y], the ZMP loop's lean commands (rad)
    before the feet share them.

    Args:
        design: StabilizerDesign (DesignDecoupledStabilizer).
        params: StabilizerParams (period, switches, limits).
    """

    def __init__(self, design, params=None):
        super().__init__()
        p = params or StabilizerParams()
        builder = DiagramBuilder()
        joints = {
            (side, role): 6 * i + LEG_JOINT_SUFFIXES.index(role)
            for i, side in enumerate(SIDES)
            for role in ("ankle_pitch", "ankle_roll", "hip_pitch", "hip_roll")
        }
        corrections = builder.AddNamedSystem(
            "joint_corrections",
            StabilizerJointCorrections(
                joint_count=len(SIDES) * len(LEG_JOINT_SUFFIXES),
                joints=joints,
                period=p.period,
                attitude_bandwidth=p.attitude_bandwidth if p.attitude_control else 0.0,
                attitude_start_time=p.attitude_start_time,
                ankle_limit=p.ankle_limit,
                hip_limit=p.hip_limit,
                foot_share=p.foot_share,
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
        if p.zmp_control:
            controller = builder.AddNamedSystem(
                "ankle_zmp_controller", MakeAnkleZmpController(design.zmp_loop, 2)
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
