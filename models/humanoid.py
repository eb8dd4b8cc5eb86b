"""A humanoid from its robot file, in a MultibodyPlant, for Kaynov-style walking.

``AddHumanoid`` parses the robot file's description (``description``), adds
the floating joint to its base, welds or PD-holds the joints that are not
leg joints, adds the 12 leg motors, and below each ankle zmpwalk's own foot
(``humanoid_feet``): the F/T weld, the ankle compliance and the sole with its
contact spheres. ``MakeHumanoidPlant`` builds the finalized plant with the
ground. Postures are in ``humanoid_posture``; what the controllers need is
derived in ``robot_figures``.

The ankle compliance is realised as PD-controlled actuators with desired state
zero (gains = stiffness and damping) in their own model instance. Drake's
discrete solver treats PD actuators implicitly, so a light sole, which rings
at sqrt(K / I_sole) = 800-900 rad/s about the ankle, cannot go unstable at any
K. An explicit `RevoluteSpring` would be stable only while omega dt < 2, i.e.
K < about 2e4 N m/rad at 1 ms, with little margin once contact is added. The
price is that the compliance's desired-state port must be connected:
`ConnectAnkleBushingSetpoint` does it (an unconnected PD port is *disarmed*,
leaving the ankles limp).
"""

import copy
from dataclasses import dataclass, field

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import (
    PdControllerGains,
    QuaternionFloatingJoint,
    RotationalInertia,
    SpatialInertia,
    WeldJoint,
)
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import AffineSystem, ConstantVectorSource

from zmpwalk.models.contact import AddGround, point_contact_scene_graph_config
from zmpwalk.models.description import ParseDescription
from zmpwalk.models.humanoid_feet import AddHumanoidFoot
from zmpwalk.models.robot_file import LEG_ROLES, SIDES, RobotFile, load_robot_file

REVOLUTE = "revolute"


@dataclass
class HumanoidHandles:
    """What AddHumanoid made. Per-side items are dicts keyed "right" and "left".

    Args:
        robot_file: the RobotFile it was built from.
        model_instance: the description's bodies and joints, and the motors;
            its desired-state port takes [q_d; v_d] of ``leg_joints`` then
            ``held_joints``.
        bushing_model_instance: the compliance joints and their PD actuators.
        floating_joint: the base's floating joint; pelvis: the base body.
        trunk: the robot file's trunk body; imu_frame: its IMU frame.
        leg_joints: the 12 motor joints, right leg then left, in LEG_ROLES
            order (whatever the robot's own order).
        held_joints: the joints held by posture PD (``other_joints:
            posture``), held_positions their angles (rad).
        welded_joints: names of the joints welded at their posture angle.
        bushing_joints: per side (pitch, roll) compliance joints, or ().
        ft_sensor_joints: per side the F/T weld, ankle -> plate;
            reaction_forces[ft_sensor_joint_index[side]] (the weld's
            ordinal, ``_joint_ordinal``) is the wrench the
            ankle exerts on the plate at and in ft_sensor_frame[side]
            (standing, its z force is minus the weight carried).
        ankle_link: per side the leg's last link.
        foot_frame: per side the sole frame on the ankle link (what the leg
            IK places); sole: per side the inserted sole body, whose frame
            coincides with it while the compliance is undeflected.
        sole_contact_points_S: (4, 3) lowest points of the contact spheres in
            the sole frame (its corners, z = 0).
    """

    robot_file: RobotFile
    model_instance: object
    bushing_model_instance: object
    floating_joint: object
    pelvis: object
    trunk: object
    imu_frame: object
    leg_joints: list
    leg_actuators: list
    held_joints: list
    held_positions: np.ndarray
    welded_joints: list
    bushing_joints: dict
    bushing_actuators: list
    ft_sensor_joints: dict
    ft_sensor_joint_index: dict
    ankle_link: dict
    foot_frame: dict
    sole: dict
    ft_sensor_frame: dict
    sole_contact_points_S: np.ndarray
    leg_joint_names: list = field(default_factory=list)


def _joint(plant, robot, instance, name, field_name):
    if not plant.HasJointNamed(name, instance):
        raise robot.error(field_name, f"no joint named '{name}' in the description")
    return plant.GetJointByName(name, instance)


def _leg_joints(plant, robot, instance):
    joints = []
    for side in SIDES:
        for role, name in zip(LEG_ROLES, robot.leg(side).joint_names()):
            joint = _joint(plant, robot, instance, name, f"{side}_leg.{role}")
            if joint.type_name() != REVOLUTE:
                raise robot.error(
                    f"{side}_leg.{role}",
                    f"joint '{name}' is {joint.type_name()}, a leg joint must be "
                    "revolute",
                )
            joints.append(joint)
    names = [j.name() for j in joints]
    if len(set(names)) != len(names):
        raise robot.error("right_leg", "a joint is named twice in the legs")
    return joints


def _base(plant, robot, instance):
    if not plant.HasBodyNamed(robot.floating_base, instance):
        raise robot.error(
            "floating_base", f"no body named '{robot.floating_base}' in the description"
        )
    base = plant.GetBodyByName(robot.floating_base, instance)
    for index in plant.GetJointIndices(instance):
        joint = plant.get_joint(index)
        if joint.child_body().index() == base.index():
            raise robot.error(
                "floating_base",
                f"body '{base.name()}' hangs from joint '{joint.name()}'; name the "
                "description's root body",
            )
    return base


def _hold_other_joints(plant, robot, instance, leg_names):
    """Welds, or lists for PD holding, every other joint with degrees of
    freedom, at its posture angle. Returns (held joints, angles, welded)."""
    held, angles, welded = [], [], []
    for index in list(plant.GetJointIndices(instance)):
        joint = plant.get_joint(index)
        if joint.num_velocities() == 0 or joint.name() in leg_names:
            continue
        q = float(robot.posture.joints.get(joint.name(), 0.0))
        if joint.type_name() not in (REVOLUTE, "prismatic"):
            raise robot.error(
                "other_joints", f"joint '{joint.name()}' is {joint.type_name()}"
            )
        if robot.other_joints == "posture":
            held.append(joint)
            angles.append(q)
            continue
        if joint.type_name() == REVOLUTE:
            X_FM = RigidTransform(RotationMatrix(AngleAxis(q, joint.revolute_axis())))
        else:
            X_FM = RigidTransform(q * np.asarray(joint.translation_axis()))
        parent, child, name = (
            joint.frame_on_parent(),
            joint.frame_on_child(),
            joint.name(),
        )
        plant.RemoveJoint(joint)
        plant.AddJoint(WeldJoint(name, parent, child, X_FM))
        welded.append(name)
    return held, np.array(angles), welded


def _add_actuators(plant, joints, gains_kp, gains_kd):
    actuators = []
    for joint in joints:
        actuator = plant.AddJointActuator(joint.name(), joint)
        actuator.set_controller_gains(PdControllerGains(p=gains_kp, d=gains_kd))
        actuators.append(actuator)
    return actuators


def AddHumanoid(
    plant, robot, com_offset=(0.0, 0.0), payload=0.0, add_ground=True, fuse=True
):
    """Adds the humanoid of ``robot`` (a RobotFile, a built-in name or a path)
    to an unfinalized ``plant`` and returns HumanoidHandles.

    Args:
        com_offset: [dx, dy] m, shift of the trunk CoM (model error), in the
            trunk link's frame.
        payload: kg, a point mass welded at the (shifted) trunk CoM.
        add_ground: add the ground half-space.
        fuse: fuse the description's welded links (``fused_links``).

    Visual and contact geometry are registered only if the plant has a
    SceneGraph. Call ConnectAnkleBushingSetpoint after Finalize
    (MakeHumanoidPlant does both).

    Raises:
        RobotFileError: for a name that isn't in the description, a joint of
            the wrong type, a description that doesn't parse.
    """
    robot = load_robot_file(robot)
    offset = (float(com_offset[0]), float(com_offset[1]), 0.0)
    instance, fused = ParseDescription(plant, robot, offset, fuse)
    bushing = plant.AddModelInstance(plant.GetModelInstanceName(instance) + "_ankle")
    base = _base(plant, robot, instance)
    leg_joints = _leg_joints(plant, robot, instance)
    leg_names = {j.name() for j in leg_joints}
    held, held_q, welded = _hold_other_joints(plant, robot, instance, leg_names)
    floating = plant.AddJoint(
        QuaternionFloatingJoint(
            f"{base.name()}_floating", plant.world_frame(), base.body_frame()
        )
    )
    for name in ("trunk", "imu_frame"):
        value = getattr(robot, name)
        has = plant.HasBodyNamed if name == "trunk" else plant.HasFrameNamed
        if not has(value, instance):
            raise robot.error(name, f"no {name} '{value}' in the description")
    trunk = plant.GetBodyByName(robot.trunk, instance)
    imu_frame = plant.GetFrameByName(robot.imu_frame, instance)
    feet = {
        side: AddHumanoidFoot(plant, robot, instance, bushing, side, leg_joints)
        for side in SIDES
    }
    leg_actuators = _add_actuators(
        plant, leg_joints, robot.leg_gains.kp, robot.leg_gains.kd
    )
    gains = robot.posture_gains
    _add_actuators(plant, held, gains.kp, gains.kd)
    stiffness, damping = (
        robot.ankle_compliance.stiffness,
        robot.ankle_compliance.damping,
    )
    bushing_actuators = []
    for side in SIDES:
        for joint, k, d in zip(
            feet[side].bushing_joints, stiffness[::-1], damping[::-1]
        ):
            # (pitch, roll) joints; the robot file gives [roll, pitch].
            bushing_actuators += _add_actuators(plant, [joint], k, d)
    if payload > 0.0:
        p_TCom = trunk.default_com()
        point = SpatialInertia.MakeFromCentralInertia(
            payload, p_TCom, RotationalInertia(0.0, 0.0, 0.0)
        )
        body = plant.AddRigidBody("payload", instance, point)
        plant.WeldFrames(trunk.body_frame(), body.body_frame())
    if add_ground:
        AddGround(plant, robot.contact)
    return HumanoidHandles(
        robot_file=robot,
        model_instance=instance,
        bushing_model_instance=bushing,
        floating_joint=floating,
        pelvis=base,
        trunk=trunk,
        imu_frame=imu_frame,
        leg_joints=leg_joints,
        leg_actuators=leg_actuators,
        held_joints=held,
        held_positions=held_q,
        welded_joints=fused + welded,
        bushing_joints={s: feet[s].bushing_joints for s in SIDES},
        bushing_actuators=bushing_actuators,
        ft_sensor_joints={s: feet[s].ft_sensor_joint for s in SIDES},
        ft_sensor_joint_index={
            s: _joint_ordinal(plant, feet[s].ft_sensor_joint) for s in SIDES
        },
        ankle_link={s: feet[s].ankle_link for s in SIDES},
        foot_frame={s: feet[s].foot_frame for s in SIDES},
        sole={s: feet[s].sole for s in SIDES},
        ft_sensor_frame={s: feet[s].ft_sensor_joint.frame_on_child() for s in SIDES},
        sole_contact_points_S=robot.feet.sole().corners_F(),
        leg_joint_names=[j.name() for j in leg_joints],
    )


def _joint_ordinal(plant, joint) -> int:
    """The joint's entry in the plant's reaction forces: its rank among the
    joints that remain (Drake's Joint::ordinal, which pydrake 1.51 doesn't
    bind; it differs from the index once joints are removed)."""
    return [int(i) for i in plant.GetJointIndices()].index(int(joint.index()))


def ConnectAnkleBushingSetpoint(builder, plant, handles):
    """Holds the compliance PD actuators at zero deflection, which makes them
    the compliance's spring and damper. Without it Drake disarms them (limp
    ankles). Returns the source, or None for a robot without compliance."""
    n = plant.num_actuators(handles.bushing_model_instance)
    if n == 0:
        return None
    source = builder.AddNamedSystem(
        "ankle_bushing_setpoint", ConstantVectorSource(np.zeros(2 * n))
    )
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(handles.bushing_model_instance),
    )
    return source


def AddLegDesiredState(builder, plant, handles):
    """The input port of the leg motors' desired state [q_d (12); v_d (12)]
    in ``leg_joints`` order: the plant's own when every other joint is
    welded, otherwise an affine map that appends the held joints' posture."""
    target = plant.get_desired_state_input_port(handles.model_instance)
    k = len(handles.held_joints)
    if k == 0:
        return target
    n = len(handles.leg_joints)
    D = np.zeros((2 * (n + k), 2 * n))
    D[:n, :n] = np.eye(n)
    D[n + k : 2 * n + k, n:] = np.eye(n)
    y0 = np.concatenate([np.zeros(n), handles.held_positions, np.zeros(n + k)])
    empty = np.zeros((0, 0))
    system = builder.AddNamedSystem(
        "held_joints_posture",
        AffineSystem(
            empty,
            np.zeros((0, 2 * n)),
            np.zeros(0),
            np.zeros((2 * (n + k), 0)),
            D,
            y0,
        ),
    )
    builder.Connect(system.get_output_port(), target)
    return system.get_input_port()


@dataclass
class HumanoidPlant:
    """What MakeHumanoidPlant made; `plant` is finalized. ``leg_desired_state``
    is the input port of the leg motors' [q_d; v_d] (AddLegDesiredState)."""

    builder: DiagramBuilder
    plant: MultibodyPlant
    scene_graph: object
    robot: HumanoidHandles
    bushing_setpoint: object
    leg_desired_state: object


def MakeHumanoidPlant(
    robot,
    time_step=1e-3,
    com_offset=(0.0, 0.0),
    payload=0.0,
    builder=None,
    plant_config=None,
):
    """Adds plant, scene graph, the humanoid of ``robot`` (RobotFile, name or
    path), the ground and the compliance setpoint to ``builder`` (a new one
    if None) and finalizes the plant.

    Args:
        time_step: s, the discrete plant's step (0 for a continuous twin).
        com_offset, payload: the model error (AddHumanoid).
        builder: DiagramBuilder to add to.
        plant_config: MultibodyPlantConfig; its time_step is replaced by
            `time_step`. Drake's defaults (lagged contact approximation) if None.
    """
    builder = builder or DiagramBuilder()
    config = copy.copy(plant_config) if plant_config else MultibodyPlantConfig()
    config.time_step = time_step
    plant, scene_graph = AddMultibodyPlant(
        config, point_contact_scene_graph_config(), builder
    )
    handles = AddHumanoid(plant, robot, com_offset, payload)
    plant.Finalize()
    setpoint = ConnectAnkleBushingSetpoint(builder, plant, handles)
    desired = AddLegDesiredState(builder, plant, handles)
    return HumanoidPlant(builder, plant, scene_graph, handles, setpoint, desired)


def MakeKinematicHumanoid(robot, fuse=True):
    """A finalized continuous plant of the nominal ``robot`` without geometry
    or ground, for kinematics and inverse dynamics: (plant, handles)."""
    plant = MultibodyPlant(0.0)
    handles = AddHumanoid(plant, robot, add_ground=False, fuse=fuse)
    plant.Finalize()
    return plant, handles
