"""Pendulum models for analysis (Kaynov et al. Figs. 2 and 4) as continuous plants.

Both models live in the world x-z (sagittal) plane, x forward and z up, and are
continuous ``MultibodyPlant``s (time_step = 0) so that
``pydrake.systems.primitives.Linearize`` can be applied to them (Drake 1.51's
Linearize aborts on a discrete plant).

Sign conventions:
  - Every angle is a rotation about the world **+y** axis, zero upright. A
    positive angle therefore leans the mass forward, towards +x.
  - The ZMP is x_zmp = -M_y / F_z (m), with (M, F) the wrench that the world
    applies to the foot, taken about the world origin on the flat ground z = 0.
    Standing still at angle theta the ZMP is under the mass, x_zmp = l sin(theta).
  - The frontal (roll) plane is the same model with y for x; there a rotation
    about +x moves the mass to -y, so y_zmp = +M_x / F_z = -l sin(phi) and the
    output matrices C, D change sign.
"""

import sys

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce_
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    RevoluteJoint,
    RotationalInertia,
    SpatialInertia,
)
from pydrake.systems.framework import DiagramBuilder, LeafSystem_
from pydrake.systems.primitives import Adder, MatrixGain
from pydrake.systems.scalar_conversion import TemplateSystem

from zmpwalk.models.contact import GRAVITY


# The scope given: without it pydrake finds this module by inspect.stack(),
# which reads the source of every frame on the stack (25 ms at import).
@TemplateSystem.define("ZmpFromReactionWrench_", scope=sys.modules[__name__])
def ZmpFromReactionWrench_(T):
    class Impl(LeafSystem_[T]):
        """Sagittal ZMP from the reaction wrench of the weld holding the foot.

        .. pydrake_system::

            name: ZmpFromReactionWrench
            input_ports:
            - reaction_forces
            output_ports:
            - zmp

        ``reaction_forces`` is the plant's ``get_reaction_forces_output_port()``
        (one SpatialForce per joint, F_CJc_Jc: the force on the child body at the
        joint's child frame). The weld's child frame must sit at the world origin,
        world-aligned, so that the entry is the ground wrench on the foot about
        the origin. ``zmp`` is x_zmp = -M_y / F_z (m).

        A TemplateSystem so that Linearize can convert it to AutoDiffXd.
        """

        def _construct(self, weld_joint_index, converter=None):
            LeafSystem_[T].__init__(self, converter)
            self._weld_joint_index = int(weld_joint_index)
            self._reaction_forces_port = self.DeclareAbstractInputPort(
                "reaction_forces", Value[list[SpatialForce_[T]]]()
            )
            self._zmp_port = self.DeclareVectorOutputPort(
                "zmp",
                1,
                self.CalcZmp,
                prerequisites_of_calc={
                    self.input_port_ticket(self._reaction_forces_port.get_index())
                },
            )

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._weld_joint_index, converter=converter)

        def get_reaction_forces_input_port(self):
            return self._reaction_forces_port

        def get_zmp_output_port(self):
            return self._zmp_port

        def CalcZmp(self, context, output):
            F_foot = self._reaction_forces_port.Eval(context)[self._weld_joint_index]
            M = F_foot.rotational()
            f = F_foot.translational()
            output.SetAtIndex(0, -M[1] / f[2])

    return Impl


def ZmpFromReactionWrench(weld_joint_index):
    """The float instantiation, ZmpFromReactionWrench_[None]: made on first
    use, because pydrake names each instantiation's module by inspect.stack(),
    which at import time walks the import machinery's frames (40 ms)."""
    return ZmpFromReactionWrench_[None](weld_joint_index)


def _PointMass(mass, p_BoBcm_B):
    # SpatialInertia.PointMass is not bound in Drake 1.51's Python bindings.
    return SpatialInertia.MakeFromCentralInertia(
        mass, p_BoBcm_B, RotationalInertia(0.0, 0.0, 0.0)
    )


def MakeCompliantAnklePendulum(
    mass, length, stiffness, damping=0.0, gravity=GRAVITY, foot_mass=1e-9
):
    """Inverted pendulum with a compliant ankle (Kaynov Fig. 4) as a Diagram.

    A point mass on a massless link turns on a revolute ``ankle`` joint (axis
    +y, at the world origin) on a ``foot`` welded to the world. The motor
    position u drives the link through a spring: the torque on the link is
    tau = K (u - theta) - b theta_dot, built from two MatrixGains and an Adder
    into the plant's actuation. The damper acts on the link's velocity because
    u_dot is not an input. The ZMP comes from the weld's reaction wrench, not
    from a formula, so Linearize tests the analytic model independently.

    .. pydrake_system::

        name: compliant_ankle_pendulum
        input_ports:
        - motor_angle
        output_ports:
        - state
        - zmp
        - ankle_torque

    ``motor_angle`` u (rad); ``state`` [theta (rad), theta_dot (rad/s)];
    ``zmp`` x_zmp (m); ``ankle_torque`` tau on the link about +y (N m).

    Args:
        mass: pendulum point mass m (kg).
        length: ankle-to-mass distance l (m).
        stiffness: ankle spring K (N m/rad).
        damping: ankle damper b (N m s/rad).
        gravity: g (m/s^2).
        foot_mass: foot mass at the origin (kg). Drake needs it positive; it adds
            to F_z, so the ZMP gain is K / ((m + foot_mass) g).

    Returns:
        The Diagram; its subsystems are named ``plant``, ``zmp_sensor``,
        ``spring_feedforward``, ``spring_feedback`` and ``spring_torque``.
    """
    if foot_mass <= 0.0:
        # Drake aborts the process (uncatchable) on a massless body.
        raise ValueError(f"foot_mass must be positive, got {foot_mass}")
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", MultibodyPlant(time_step=0.0))
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -gravity])
    foot = plant.AddRigidBody("foot", _PointMass(foot_mass, [0.0, 0.0, 0.0]))
    weld = plant.WeldFrames(plant.world_frame(), foot.body_frame())
    link = plant.AddRigidBody("link", _PointMass(mass, [0.0, 0.0, length]))
    ankle = plant.AddJoint(
        RevoluteJoint("ankle", foot.body_frame(), link.body_frame(), [0.0, 1.0, 0.0])
    )
    plant.AddJointActuator("ankle", ankle)
    plant.Finalize()

    feedforward = builder.AddNamedSystem(
        "spring_feedforward", MatrixGain(np.array([[stiffness]]))
    )
    feedback = builder.AddNamedSystem(
        "spring_feedback", MatrixGain(np.array([[-stiffness, -damping]]))
    )
    torque = builder.AddNamedSystem("spring_torque", Adder(2, 1))
    builder.Connect(feedforward.get_output_port(), torque.get_input_port(0))
    builder.Connect(plant.get_state_output_port(), feedback.get_input_port())
    builder.Connect(feedback.get_output_port(), torque.get_input_port(1))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())

    zmp = builder.AddNamedSystem("zmp_sensor", ZmpFromReactionWrench(weld.index()))
    builder.Connect(
        plant.get_reaction_forces_output_port(),
        zmp.get_reaction_forces_input_port(),
    )

    builder.ExportInput(feedforward.get_input_port(), "motor_angle")
    builder.ExportOutput(plant.get_state_output_port(), "state")
    builder.ExportOutput(zmp.get_zmp_output_port(), "zmp")
    builder.ExportOutput(torque.get_output_port(), "ankle_torque")
    diagram = builder.Build()
    diagram.set_name("compliant_ankle_pendulum")
    return diagram


def MakeDoubleInvertedPendulum(m1, m2, l1, l2, gravity=GRAVITY):
    """Double inverted pendulum (Kaynov Fig. 2) as a continuous MultibodyPlant.

    Massless links with point masses at their tips: ``link1`` turns on the
    ``ankle`` joint at the world origin, ``link2`` on the ``hip`` joint at the
    tip of link1; both axes are +y, and each has an actuator of the same name,
    so the actuation input is [tau_ankle, tau_hip] (N m). Drake's positions are
    joint angles q = [theta1, theta2 - theta1]; the paper's theta2 is absolute.

    Args:
        m1: lower (leg) mass at the hip (kg).
        m2: upper (trunk) mass (kg).
        l1: ankle-to-hip length (m).
        l2: hip-to-trunk-mass length (m).
        gravity: g (m/s^2).

    Returns:
        The finalized plant.
    """
    plant = MultibodyPlant(time_step=0.0)
    plant.set_name("double_inverted_pendulum")
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, -gravity])
    link1 = plant.AddRigidBody("link1", _PointMass(m1, [0.0, 0.0, l1]))
    link2 = plant.AddRigidBody("link2", _PointMass(m2, [0.0, 0.0, l2]))
    ankle = plant.AddJoint(
        RevoluteJoint("ankle", plant.world_frame(), link1.body_frame(), [0.0, 1.0, 0.0])
    )
    hip_frame = plant.AddFrame(
        FixedOffsetFrame("hip_frame", link1.body_frame(), RigidTransform([0, 0, l1]))
    )
    hip = plant.AddJoint(
        RevoluteJoint("hip", hip_frame, link2.body_frame(), [0.0, 1.0, 0.0])
    )
    plant.AddJointActuator("ankle", ankle)
    plant.AddJointActuator("hip", hip)
    plant.Finalize()
    return plant
