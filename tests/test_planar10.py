"""Tests of the planar10 model: Table I parameters, posture and standing."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from planar10_standing import standing_simulator
from pydrake.geometry import Role
from pydrake.math import RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import (
    DiagramBuilder,
    InputPortIndex,
    OutputPortSelection,
)
from pydrake.systems.primitives import ConstantVectorSource, Linearize

from zmpwalk.models import planar10
from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.planar10 import (
    JOINT_NAMES,
    MODEL_FILE,
    MakePlanar10Plant,
    SetPlanar10Posture,
    standing_posture,
)
from zmpwalk.systems.sensors.contact_zmp import AddContactZmp
from zmpwalk.systems.sensors.ft_zmp import AddFootWrenchZmp

# Shibuya Table I: mass [kg], length [m], CoG from upper joint [m].
TABLE_I = {
    "trunk": (10.2, 0.40, 0.200),
    "waist": (2.6, 0.00, -0.200),
    "thigh": (3.5, 0.30, 0.126),
    "calf": (3.4, 0.30, 0.095),
    "ankle": (2.6, 0.00, -0.020),
    "foot": (2.0, 0.12, 0.023),
}
LEG_ROWS = ("waist", "thigh", "calf", "ankle", "foot")
# One waist and one ankle per leg (see planar10.sdf): 10.2 + 2 * 14.1.
TOTAL_MASS = 38.4


def table_heights(row):
    """Heights of a link's upper joint and CoG above the hip axis [m].

    Legs hang straight. Leg offsets run down the leg from each link's upper
    joint; the waist and ankle offsets are negative, i.e. toward the trunk (the
    SDF's reading). The trunk's runs up from the hip.
    """
    if row == "trunk":
        return 0.0, TABLE_I["trunk"][2]
    upper_joint = -sum(TABLE_I[r][1] for r in LEG_ROWS[: LEG_ROWS.index(row)])
    return upper_joint, upper_joint - TABLE_I[row][2]


@pytest.fixture(scope="module")
def standing_plant():
    builder, plant, scene_graph, robot = MakePlanar10Plant()
    diagram = builder.Build()
    return diagram, plant, scene_graph, robot


def test_total_mass():
    """The plant's mass is the sum of Table I with two legs: 38.4 kg."""
    assert sum(TABLE_I[r][0] for r in LEG_ROWS) * 2 + TABLE_I["trunk"][0] == (
        pytest.approx(TOTAL_MASS, abs=1e-12)
    )
    _, plant, _, _ = MakePlanar10Plant()
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context) == pytest.approx(TOTAL_MASS, abs=1e-9)


def test_link_masses_and_cog_offsets(standing_plant):
    """Each body's mass and world CoG at the zero pose follow Table I's chain."""
    _, plant, _, robot = standing_plant
    context = plant.CreateDefaultContext()
    robot.floating_joint.set_pose(context, [0.0, 0.0], 0.0)
    masses_times_heights = 0.0
    for side, y in (("left", 0.08), ("right", -0.08)):
        for row in ("trunk",) + LEG_ROWS:
            name = "trunk" if row == "trunk" else f"{side}_{row}"
            body = plant.GetBodyByName(name, robot.model_instance)
            expected_y = 0.0 if row == "trunk" else y
            joint_z, cog_z = table_heights(row)
            X_WB = plant.EvalBodyPoseInWorld(context, body)
            p_WCog = X_WB.multiply(body.CalcCenterOfMassInBodyFrame(context))
            assert body.get_mass(context) == pytest.approx(TABLE_I[row][0], abs=1e-12)
            # Body origins sit on their upper joint's axis (Table I lengths).
            np.testing.assert_allclose(
                X_WB.translation(), [0.0, expected_y, joint_z], atol=1e-12
            )
            np.testing.assert_allclose(p_WCog, [0.0, expected_y, cog_z], atol=1e-12)
            if row != "trunk" or side == "left":
                masses_times_heights += TABLE_I[row][0] * cog_z
    p_WCom = plant.CalcCenterOfMassPositionInWorld(context)
    np.testing.assert_allclose(
        p_WCom, [0.0, 0.0, masses_times_heights / TOTAL_MASS], atol=1e-12
    )


def test_plant_gravity_is_the_shared_gravity(standing_plant):
    """planar10's plant pulls with contact.GRAVITY along -z, so the weight
    below and the g of the planners are the plant's."""
    _, plant, _, _ = standing_plant
    np.testing.assert_array_equal(
        plant.gravity_field().gravity_vector(), [0.0, 0.0, -GRAVITY]
    )


def test_model_file_loads_with_a_fresh_parser():
    """The SDF loads alone (free trunk, six actuators) and is SDFormat: its
    only Drake elements are the drives' drake:rotor_inertia and
    drake:gear_ratio, custom elements in a declared namespace, which other
    SDFormat tools skip."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 1e-3)
    (model_instance,) = Parser(plant).AddModels(str(MODEL_FILE))
    plant.Finalize()
    assert plant.GetModelInstanceName(model_instance) == "planar10"
    assert plant.num_actuators() == 6
    assert plant.num_bodies() == 1 + len(planar10.BODY_NAMES)
    assert plant.CalcTotalMass(plant.CreateDefaultContext()) == pytest.approx(
        TOTAL_MASS, abs=1e-9
    )
    # Other tools: a single SDF model; namespaced elements only for the drives
    # (ElementTree resolves a declared prefix to {namespace}name).
    root = ET.parse(MODEL_FILE).getroot()
    assert root.tag == "sdf" and len(root.findall("model")) == 1
    custom = {element.tag for element in root.iter() if "}" in element.tag}
    assert custom == {
        "{http://drake.mit.edu}rotor_inertia",
        "{http://drake.mit.edu}gear_ratio",
    }


def test_actuators_gains_and_contact_geometry(standing_plant):
    """Six PD actuators with Table II gains; a sphere on each sole corner."""
    _, plant, scene_graph, robot = standing_plant
    indices = plant.GetJointActuatorIndices(robot.model_instance)
    names = [plant.get_joint_actuator(i).joint().name() for i in indices]
    assert names == list(JOINT_NAMES)
    for actuator in robot.actuators:
        gains = actuator.get_controller_gains()
        assert (gains.p, gains.d) == (2500.0, 100.0)
    desired = plant.get_desired_state_input_port(robot.model_instance)
    assert desired.size() == 12
    assert plant.num_positions() == 3 + 6

    inspector = scene_graph.model_inspector()
    radius = planar10.CONTACT_SPHERE_RADIUS
    corners = []
    for foot in (robot.sole["left"], robot.sole["right"]):
        ids = plant.GetCollisionGeometriesForBody(foot)
        assert len(ids) == 4
        p_FS = np.array([inspector.GetPoseInFrame(i).translation() for i in ids])
        expected = planar10.SOLE_CORNERS_F + [0.0, 0.0, radius]
        np.testing.assert_allclose(
            sorted(map(tuple, p_FS)), sorted(map(tuple, expected)), atol=1e-12
        )
        props = inspector.GetProperties(ids[0], Role.kProximity)
        assert props.GetProperty("material", "point_contact_stiffness") == 2.0e5
        corners.append(ids)
    assert inspector.CollisionFiltered(corners[0][0], corners[1][0])


@pytest.mark.parametrize(
    "waist_height, x_left, x_right, waist_x, base_pitch",
    [
        (0.55, 0.0, 0.0, None, 0.0),
        (0.55, -0.125, 0.125, None, 0.0),  # double support, 0.25 m stride
        (0.55, 0.0, 0.25, 0.0, 0.0),  # waist over the back foot, 0.25 m ahead
        (0.55, -0.25, 0.25, 0.0, 0.0),  # feet 0.25 m before and behind
        (0.62, 0.10, -0.05, 0.02, 0.15),  # trunk leaning back
    ],
)
def test_standing_posture_puts_soles_flat(
    standing_plant, waist_height, x_left, x_right, waist_x, base_pitch
):
    """Forward kinematics of standing_posture: ankles at x, soles flat on z=0."""
    _, plant, _, robot = standing_plant
    context = plant.CreateDefaultContext()
    posture = standing_posture(
        waist_height, x_left, x_right, waist_x=waist_x, base_pitch=base_pitch
    )
    SetPlanar10Posture(plant, context, robot, posture)
    X_WT = plant.EvalBodyPoseInWorld(context, robot.trunk)
    expected_waist_x = 0.5 * (x_left + x_right) if waist_x is None else waist_x
    np.testing.assert_allclose(
        X_WT.translation()[[0, 2]], [expected_waist_x, waist_height], atol=1e-12
    )
    for foot, x in ((robot.sole["left"], x_left), (robot.sole["right"], x_right)):
        X_WF = plant.EvalBodyPoseInWorld(context, foot)
        np.testing.assert_allclose(X_WF.rotation().matrix(), np.eye(3), atol=1e-9)
        np.testing.assert_allclose(
            X_WF.translation()[[0, 2]], [x, planar10.ANKLE_HEIGHT], atol=1e-9
        )
        p_WCorners = np.array([X_WF.multiply(p) for p in planar10.SOLE_CORNERS_F])
        np.testing.assert_allclose(p_WCorners[:, 2], 0.0, atol=1e-9)
    # Bent knees, away from the straight-leg singularity, and inside the limits.
    knees = posture.joint_angles[[1, 4]]
    assert np.all(knees < -0.5)
    for joint, angle in zip(robot.leg_joints, posture.joint_angles, strict=True):
        assert joint.position_lower_limits()[0] < angle
        assert angle < joint.position_upper_limits()[0]


def test_angle_convention():
    """Positive hip swings the leg forward; positive base pitch leans back."""
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    context = plant.CreateDefaultContext()
    robot.leg_joints[0].set_angle(context, 0.1)
    p_WF = plant.EvalBodyPoseInWorld(context, robot.sole["left"]).translation()
    # The foot origin is on the ankle axis, thigh + calf below the hip.
    assert p_WF[0] == pytest.approx(0.60 * np.sin(0.1), abs=1e-12)
    robot.leg_joints[0].set_angle(context, 0.0)
    robot.floating_joint.set_pose(context, [0.0, 0.0], 0.1)
    pitch = RollPitchYaw(plant.EvalBodyPoseInWorld(context, robot.trunk).rotation())
    assert pitch.pitch_angle() == pytest.approx(-0.1, abs=1e-12)


def test_unreachable_posture_raises():
    """An ankle beyond thigh + calf from the hip is rejected."""
    with pytest.raises(ValueError):
        standing_posture(0.55, -0.5, 0.5)


def test_stands_with_pd_holding_the_posture():
    """1 s standing at z_s = 0.55 m: no fall, CoM within 5 mm, sum F_z = m g."""
    simulator, plant, robot, plant_context = standing_simulator(
        standing_posture(0.55, -0.05, 0.05)
    )
    p_WCom_initial = plant.CalcCenterOfMassPositionInWorld(plant_context)
    simulator.AdvanceTo(1.0)

    p_WCom = plant.CalcCenterOfMassPositionInWorld(plant_context)
    assert np.linalg.norm(p_WCom - p_WCom_initial) < 5e-3
    X_WT = plant.EvalBodyPoseInWorld(plant_context, robot.trunk)
    assert X_WT.translation()[2] > 0.54
    assert abs(robot.floating_joint.get_rotation(plant_context)) < 0.01
    contact = plant.get_contact_results_output_port().Eval(plant_context)
    assert contact.num_point_pair_contacts() == 8
    world = plant.world_body().index()
    f_robot = np.zeros(3)
    for i in range(contact.num_point_pair_contacts()):
        info = contact.point_pair_contact_info(i)
        # contact_force() acts on body B; flip it when B is the ground.
        sign = -1.0 if info.bodyB_index() == world else 1.0
        f_robot += sign * info.contact_force()
    weight = TOTAL_MASS * GRAVITY
    assert f_robot[2] == pytest.approx(weight, rel=0.02)
    assert abs(f_robot[0]) < 0.02 * weight


def test_ft_sensor_handles_are_the_ankle_welds(standing_plant):
    """Per side the F/T handles name the weld ankle link -> foot, its joint
    index, and its frame on the foot: the foot frame itself (on the ankle
    axis); the foot is the sole body."""
    _, plant, _, robot = standing_plant
    for side in ("right", "left"):
        joint = robot.ft_sensor_joints[side]
        assert joint.type_name() == "weld"
        assert joint.parent_body().name() == f"{side}_ankle"
        assert joint.child_body() is robot.sole[side]
        assert robot.sole[side].name() == f"{side}_foot"
        assert robot.ft_sensor_joint_index[side] == int(joint.index())
        frame = robot.ft_sensor_frame[side]
        assert frame.body() is robot.sole[side]
        assert frame.GetFixedPoseInBodyFrame().IsExactlyIdentity()


def test_ankle_welds_measure_the_contact_zmp_standing():
    """The ankle-roll welds as F/T sensors (ft_zmp): standing 1 s on feet at
    x = 0.10 and -0.05 m with the waist at 0, the ZMP from the two sensors
    is the contact results' within 1 um, each foot's ground normal force
    (the sensor's load plus the 2 kg foot below it) the contact's within
    1 mN, they sum to the weight within 0.1 %, and the ZMP is the CoM's x
    within 0.5 mm (static balance)."""
    builder, plant, _, robot = MakePlanar10Plant()
    posture = standing_posture(0.55, 0.10, -0.05, waist_x=0.0)
    source = builder.AddSystem(ConstantVectorSource(posture.desired_state()))
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    # Ideal sensors, read and the ZMP sampled at every 1 ms plant step.
    _, zmp = AddFootWrenchZmp(builder, plant, robot, period=1e-3, offset=0.0, seed=0)
    truth = AddContactZmp(builder, plant, [robot.sole[s] for s in ("right", "left")])
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(root)
    SetPlanar10Posture(plant, plant_context, robot, posture)
    simulator.AdvanceTo(1.0)
    zmp_context, truth_context = (
        system.GetMyContextFromRoot(root) for system in (zmp, truth)
    )
    measured = zmp.get_zmp_measured_output_port().Eval(zmp_context)
    forces = zmp.get_foot_normal_forces_output_port().Eval(zmp_context)
    assert zmp.get_zmp_valid_output_port().Eval(zmp_context)[0] == 1.0
    assert measured[0] == pytest.approx(
        truth.get_zmp_output_port().Eval(truth_context)[0], abs=1e-6
    )
    np.testing.assert_allclose(
        forces,
        truth.get_foot_normal_forces_output_port().Eval(truth_context),
        atol=1e-3,
    )
    assert forces.sum() == pytest.approx(TOTAL_MASS * GRAVITY, rel=1e-3)
    p_WCom = plant.CalcCenterOfMassPositionInWorld(plant_context)
    assert measured[0] == pytest.approx(p_WCom[0], abs=5e-4)
    assert min(forces) > 150.0  # both feet loaded, x apart by 0.15 m


def test_continuous_twin_linearizes_to_the_mass_matrix():
    """time_step=0 builds torque-only; in the air, d(vdot)/du = M^-1 B."""
    builder, plant, _, robot = MakePlanar10Plant(0.0, add_ground=False)
    assert plant.time_step() == 0.0
    assert plant.num_actuators() == 6
    builder.ExportInput(plant.get_actuation_input_port(), "actuation")
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    diagram.GetInputPort("actuation").FixValue(context, np.zeros(6))
    plant_context = plant.GetMyMutableContextFromRoot(context)
    posture = standing_posture(0.55, -0.1, 0.1)
    SetPlanar10Posture(plant, plant_context, robot, posture)
    # Falling freely is no equilibrium, so skip Linearize's check.
    linear = Linearize(
        diagram,
        context,
        input_port_index=InputPortIndex(0),
        output_port_index=OutputPortSelection.kNoOutput,
        equilibrium_check_tolerance=np.inf,
    )
    nq = plant.num_positions()
    assert linear.A().shape == (18, 18) and linear.B().shape == (18, 6)
    M = plant.CalcMassMatrix(plant_context)
    expected = np.linalg.solve(M, plant.MakeActuationMatrix())
    np.testing.assert_allclose(linear.B()[:nq], 0.0, atol=1e-12)
    np.testing.assert_allclose(linear.B()[nq:], expected, rtol=1e-9, atol=1e-9)
