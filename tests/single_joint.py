"""One revolute joint on a discrete Drake plant at 1 ms, the test rig shared
by test_joint_servo and test_servo_stability."""

from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import RevoluteJoint, RotationalInertia, SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.systems.control.joint_servo import TABLE_II_CUTOFF, AddJointServo

DT = 1e-3  # plant and servo period [s]


def add_rotor(builder, inertia, gains=None, drive=None, time_step=DT):
    """A finalized plant (discrete at ``time_step``, continuous if 0) holding
    a rotor of ``inertia`` (kg m^2) on a revolute joint with one actuator
    (PD ``gains``, or torque-only if None), geared by ``drive``
    (Planar10Drive; None: direct). Returns (plant, joint)."""
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step)
    J = inertia
    body = plant.AddRigidBody(
        "rotor",
        SpatialInertia.MakeFromCentralInertia(
            1.0, [0, 0, 0], RotationalInertia(J, J, J)
        ),
    )
    joint = plant.AddJoint(
        RevoluteJoint("joint", plant.world_frame(), body.body_frame(), [0, 0, 1])
    )
    actuator = plant.AddJointActuator("motor", joint)
    if gains is not None:
        actuator.set_controller_gains(gains)
    if drive is not None:
        actuator.set_default_rotor_inertia(drive.rotor_inertia)
        actuator.set_default_gear_ratio(drive.gear_ratio)
    plant.Finalize()
    return plant, joint


def single_joint(inertia, nominal_inertia, disturbance, q_d, cutoff=TABLE_II_CUTOFF):
    """A rotor J q'' = tau - d on a discrete plant, servoed to q_d by PD + DOB.
    Returns (simulator, plant, joint, servo)."""
    builder = DiagramBuilder()
    plant, joint = add_rotor(builder, inertia)
    control = AddJointServo(
        builder,
        plant,
        joint.model_instance(),
        "pd-dob",
        nominal_inertia=[nominal_inertia],
        cutoff=cutoff,
    )
    desired = builder.AddSystem(ConstantVectorSource([q_d, 0.0]))
    builder.Connect(desired.get_output_port(), control.desired_state_input)
    load = builder.AddSystem(ConstantVectorSource([-disturbance]))
    builder.Connect(
        load.get_output_port(), plant.get_applied_generalized_force_input_port()
    )
    simulator = Simulator(builder.Build())
    return simulator, plant, joint, control.servo
