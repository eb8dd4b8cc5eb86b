"""The 10-DOF biped of Shibuya et al. (Table I), constrained to the sagittal plane.

The links, masses and CoG offsets live in ``planar10.sdf`` beside this module.
The file's header says how Table I was read: one waist and one ankle link per
leg (38.4 kg in total), and the foot's 0.12 m as the ankle height. This module
adds what a file cannot hold: the planar floating base, the geared drives and
PD gains of the actuators (``planar10_actuators``), a trunk payload and the
contact material. It also gives the analytic standing posture.

Conventions (all SI units: m, rad, kg, N):
- The base is a ``PlanarJoint`` whose positions are [x, z, pitch] of the waist
  point (midway between the hip pitch axes) in the world x-z plane. Its pitch
  turns about world -y: positive leans the trunk back.
- The six pitch joints turn about -y too. Every angle is counterclockwise with
  x to the right and z up, so a link's pitch is the sum of the angles above it.
  Standing with bent knees: hip > 0, knee < 0, ankle > 0.
"""

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.geometry import (
    SceneGraph,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    JointActuator,
    ModelInstanceIndex,
    PdControllerGains,
    PlanarJoint,
    RevoluteJoint,
    RigidBody,
    RotationalInertia,
    SpatialInertia,
)
from pydrake.systems.framework import Context, DiagramBuilder

from zmpwalk.models.contact import (
    Sole,
    point_contact_scene_graph_config,
)
from zmpwalk.models.planar10_actuators import (
    TABLE_II_GAINS,
    Planar10Drive,
    ReadDrive,
    SetDrives,
)
from zmpwalk.models.planar10_contact import AddSoleContact, Planar10Contact

MODEL_FILE = Path(__file__).with_name("planar10.sdf")

# Actuated joints in actuator order: the order of the desired-state input.
JOINT_NAMES = (
    "left_hip_pitch",
    "left_knee",
    "left_ankle_pitch",
    "right_hip_pitch",
    "right_knee",
    "right_ankle_pitch",
)
# Bodies, one per Table I row and leg (the rows are Trunk, Waist, Thigh, Calf,
# Ankle, Foot).
BODY_NAMES = ("trunk",) + tuple(
    f"{side}_{link}"
    for side in ("left", "right")
    for link in ("waist", "thigh", "calf", "ankle", "foot")
)
TRUNK_BODY = "trunk"
FOOT_BODIES = ("left_foot", "right_foot")

# Geometry [m]; it must match planar10.sdf (tests/test_planar10.py checks).
THIGH_LENGTH = 0.30  # hip to knee, Table I.
CALF_LENGTH = 0.30  # knee to ankle, Table I.
ANKLE_HEIGHT = 0.12  # ankle pitch axis above the sole, Table I foot "length".
HEEL_OFFSET = 0.08  # heel behind the ankle (chosen; Table I has no sole).
TOE_OFFSET = 0.14  # toe ahead of the ankle: l_tip of Shibuya eq. 19.
SOLE_WIDTH = 0.12
HIP_HALF_WIDTH = 0.08  # lateral offset of each leg; no effect in the plane.
CONTACT_SPHERE_RADIUS = 0.005
SOLE = Sole(heel=HEEL_OFFSET, toe=TOE_OFFSET, width=SOLE_WIDTH)
# Sole corner points in the foot frame (origin on the ankle axis).
SOLE_CORNERS_F = SOLE.corners_F(height=-ANKLE_HEIGHT)
DRIVE = ReadDrive(MODEL_FILE)  # every pitch joint's geared motor, from the file.


@dataclass
class Planar10:
    """Handles to one planar10 robot in a MultibodyPlant; per-side dicts
    keyed "right" and "left" as the humanoid's, which the sensors share.

    Args:
        model_instance: the robot's model instance.
        trunk: the trunk body (base link; its origin is the waist point).
        floating_joint: the PlanarJoint, positions [x, z, pitch] of the trunk.
        leg_joints, actuators: the six pitch joints in actuator order
            (JOINT_NAMES), and their actuators.
        sole: per side the foot body (origin on the ankle axis).
        ft_sensor_joints: per side the F/T sensor, the weld ankle -> foot
            ``{side}_ankle_roll``: reaction_forces[ft_sensor_joint_index] is
            the ankle's wrench on the foot at and in ft_sensor_frame (the
            foot frame). The foot hangs below the sensor.
    """

    model_instance: ModelInstanceIndex
    trunk: RigidBody
    floating_joint: PlanarJoint
    leg_joints: tuple[RevoluteJoint, ...]
    actuators: tuple[JointActuator, ...]
    sole: dict
    ft_sensor_joints: dict
    ft_sensor_joint_index: dict
    ft_sensor_frame: dict


def AddPlanar10(
    plant: MultibodyPlant,
    scene_graph: SceneGraph | None = None,
    *,
    gains: PdControllerGains | None = TABLE_II_GAINS,
    drive: Planar10Drive | None = DRIVE,
    payload: float = 0.0,
    contact: Planar10Contact | None = None,
    add_ground: bool = True,
    model_name: str | None = None,
) -> Planar10:
    """Adds planar10 to an unfinalized ``plant`` and returns its handles.

    Args:
        plant: the plant, registered with ``scene_graph`` if contact is wanted.
        scene_graph: the plant's SceneGraph. It is needed to give the sole
            spheres their contact material; without it they keep the defaults
            (the plant then derives them from its penetration allowance).
        gains: PD gains for every actuator, or None for torque-only actuators.
            A discrete plant applies them implicitly; a continuous one as
            explicit torques.
        drive: every joint's geared motor, or None for direct drives.
        payload: kg, a point mass welded at the trunk's CoG.
        contact: contact material for the spheres and the ground.
        add_ground: add a HalfSpace ground at z = GROUND_HEIGHT on the world
            body.
        model_name: a prefix for the model instance name ("name::planar10"), for
            several robots in one plant (add the ground only once).
    """
    parser = Parser(plant, model_name) if model_name else Parser(plant)
    (model_instance,) = parser.AddModels(str(MODEL_FILE))
    trunk = plant.GetBodyByName(TRUNK_BODY, model_instance)

    # The joint's x-y plane is the world x-z plane; its angle turns about -y.
    X_plane = RigidTransform(RotationMatrix.MakeXRotation(np.pi / 2))
    # Name the world-side frame after the model, so robots can share a plant.
    base_name = plant.GetModelInstanceName(model_instance)
    parent = plant.AddFrame(
        FixedOffsetFrame(f"{base_name}_planar_base", plant.world_frame(), X_plane)
    )
    child = plant.AddFrame(
        FixedOffsetFrame("planar_base_child", trunk.body_frame(), X_plane)
    )
    floating_joint = plant.AddJoint(
        PlanarJoint("planar_base", parent, child, damping=np.zeros(3))
    )

    leg_joints = tuple(plant.GetJointByName(n, model_instance) for n in JOINT_NAMES)
    # The parser names each actuator after its joint. The desired-state port
    # takes actuator (index) order; the SDF lists the joints in JOINT_NAMES
    # order so the two agree.
    actuators = tuple(
        plant.GetJointActuatorByName(name, model_instance) for name in JOINT_NAMES
    )
    indices = [int(actuator.index()) for actuator in actuators]
    assert indices == sorted(indices), "planar10.sdf joint order changed"
    if gains is not None:
        for actuator in actuators:
            actuator.set_controller_gains(gains)
    SetDrives(actuators, drive)
    if payload > 0.0:
        point = SpatialInertia.MakeFromCentralInertia(
            payload, [0, 0, 0], RotationalInertia(0, 0, 0)
        )
        load = plant.AddRigidBody("payload", model_instance, point)
        X_TrunkLoad = RigidTransform(trunk.default_com())
        plant.WeldFrames(trunk.body_frame(), load.body_frame(), X_TrunkLoad)

    sides = ("right", "left")
    sole = {s: plant.GetBodyByName(f"{s}_foot", model_instance) for s in sides}
    welds = {s: plant.GetJointByName(f"{s}_ankle_roll", model_instance) for s in sides}
    AddSoleContact(plant, scene_graph, sole.values(), contact, add_ground)

    return Planar10(
        model_instance=model_instance,
        trunk=trunk,
        floating_joint=floating_joint,
        leg_joints=leg_joints,
        actuators=actuators,
        sole=sole,
        ft_sensor_joints=welds,
        ft_sensor_joint_index={s: int(j.index()) for s, j in welds.items()},
        ft_sensor_frame={s: j.frame_on_child() for s, j in welds.items()},
    )


def MakePlanar10Plant(
    time_step: float = 1e-3,
    *,
    builder: DiagramBuilder | None = None,
    gains: PdControllerGains | None = TABLE_II_GAINS,
    drive: Planar10Drive | None = DRIVE,
    payload: float = 0.0,
    contact: Planar10Contact | None = None,
    add_ground: bool = True,
    discrete_contact_approximation: str = "lagged",
) -> tuple[DiagramBuilder, MultibodyPlant, SceneGraph, Planar10]:
    """Builds a finalized plant with planar10 and point contact.

    Args:
        time_step: plant period [s]. 0 gives the continuous twin for
            Linearize, always with torque-only actuators: Drake 1.51 drops PD
            gains when it converts a plant to AutoDiffXd, so a linearization
            would silently leave the PD out. Linearize it with
            add_ground=False; point contact properties have no AutoDiff form.
        builder: the builder to add to; a new one if None.
        gains: PD gains of every actuator, or None for torque-only actuators
            (ignored when time_step is 0).
        drive, payload: as AddPlanar10.
        contact: contact material (see Planar10Contact).
        add_ground: add the ground HalfSpace.
        discrete_contact_approximation: "lagged", "similar" or "sap" (the ones
            that support implicit PD); unused when time_step is 0.

    Returns:
        (builder, plant, scene_graph, robot).
    """
    builder = builder or DiagramBuilder()
    approximation = discrete_contact_approximation if time_step > 0 else ""
    config = MultibodyPlantConfig(
        time_step=time_step,
        contact_model="point",
        discrete_contact_approximation=approximation,
    )
    plant, scene_graph = AddMultibodyPlant(
        config, point_contact_scene_graph_config(), builder
    )
    robot = AddPlanar10(
        plant,
        scene_graph,
        gains=gains if time_step > 0 else None,
        drive=drive,
        payload=payload,
        contact=contact,
        add_ground=add_ground,
    )
    plant.Finalize()
    return builder, plant, scene_graph, robot


@dataclass
class Planar10Posture:
    """A configuration of planar10 at rest.

    Args:
        base_x, base_z: waist point in the world [m].
        base_pitch: trunk pitch [rad], about world -y.
        joint_angles: the six pitch angles in actuator order [rad].
    """

    base_x: float
    base_z: float
    base_pitch: float
    joint_angles: np.ndarray

    def desired_state(self) -> np.ndarray:
        """[q_d; v_d] for the plant's desired-state input port (v_d = 0)."""
        return np.concatenate([self.joint_angles, np.zeros(len(self.joint_angles))])


def leg_ik(p_HA: np.ndarray, base_pitch: float = 0.0) -> np.ndarray:
    """Hip, knee and ankle angles that put the ankle at p_HA, foot flat.

    Args:
        p_HA: ankle axis relative to the hip axis, [x, z] in the world [m].
        base_pitch: trunk pitch [rad], about -y.

    Returns:
        [hip, knee, ankle] [rad], knee bent forward (knee < 0).
    """
    dx, dz = p_HA
    d = np.hypot(dx, dz)
    if not abs(THIGH_LENGTH - CALF_LENGTH) < d < THIGH_LENGTH + CALF_LENGTH:
        raise ValueError(f"ankle {d:.4f} m from the hip is out of reach")
    cos_knee = (d**2 - THIGH_LENGTH**2 - CALF_LENGTH**2) / (
        2 * THIGH_LENGTH * CALF_LENGTH
    )
    knee = -np.arccos(cos_knee)
    # Angles from the downward vertical, counterclockwise: the hip-to-ankle
    # line, and the thigh turned forward of it by the triangle's hip angle.
    line = np.arctan2(dx, -dz)
    thigh = line + np.arctan2(
        CALF_LENGTH * np.sin(-knee), THIGH_LENGTH + CALF_LENGTH * np.cos(knee)
    )
    hip = thigh - base_pitch
    ankle = -(base_pitch + hip + knee)  # foot pitch 0: sole flat.
    return np.array([hip, knee, ankle])


def standing_posture(
    waist_height: float,
    stance_x_left: float,
    stance_x_right: float,
    *,
    waist_x: float | None = None,
    base_pitch: float = 0.0,
) -> Planar10Posture:
    """The posture with the waist at ``waist_height`` and both soles flat on z = 0.

    Args:
        waist_height: height of the waist point (hip pitch axes) [m].
        stance_x_left, stance_x_right: x of each ankle axis [m].
        waist_x: x of the waist point [m]; midway between the ankles if None.
        base_pitch: trunk pitch [rad], about world -y.
    """
    if waist_x is None:
        waist_x = 0.5 * (stance_x_left + stance_x_right)
    angles = [
        leg_ik(np.array([x - waist_x, ANKLE_HEIGHT - waist_height]), base_pitch)
        for x in (stance_x_left, stance_x_right)
    ]
    return Planar10Posture(
        base_x=waist_x,
        base_z=waist_height,
        base_pitch=base_pitch,
        joint_angles=np.concatenate(angles),
    )


def SetPlanar10Posture(
    plant: MultibodyPlant,
    plant_context: Context,
    robot: Planar10,
    posture: Planar10Posture,
) -> None:
    """Writes ``posture`` into ``plant_context``, with zero velocities."""
    robot.floating_joint.set_pose(
        plant_context, [posture.base_x, posture.base_z], posture.base_pitch
    )
    robot.floating_joint.set_translational_velocity(plant_context, [0.0, 0.0])
    robot.floating_joint.set_angular_velocity(plant_context, 0.0)
    for joint, angle in zip(robot.leg_joints, posture.joint_angles, strict=True):
        joint.set_angle(plant_context, angle)
        joint.set_angular_rate(plant_context, 0.0)
