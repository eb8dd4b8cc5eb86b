"""Tests of the ZMP from the plant's contact results
(zmpwalk.systems.sensors.contact_zmp): statics of planar10 standing and on one
foot, a hydroelastic box, no contact; the same ZMP from the floating
base's generalized contact forces."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.geometry import (
    AddCompliantHydroelasticProperties,
    AddContactMaterial,
    AddRigidHydroelasticProperties,
    Box,
    HalfSpace,
    ProximityProperties,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    CoulombFriction,
    ExternallyAppliedSpatialForce,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantValueSource,
    ConstantVectorSource,
    LogVectorOutput,
)

from zmpwalk.models import planar10
from zmpwalk.models.contact import (
    GRAVITY,
    LOADED_FOOT_FORCE,
    point_contact_scene_graph_config,
)
from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, walking_posture
from zmpwalk.models.planar10 import (
    MakePlanar10Plant,
    SetPlanar10Posture,
    leg_ik,
    standing_posture,
)
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.sensors.contact_zmp import (
    AddContactZmp,
    ContactZmp,
    ZmpFromBaseContactWrench,
    ZmpFromPlanarBaseContactForces,
)

X_LEFT, X_RIGHT = -0.05, 0.05


def _planar10(posture):
    """planar10 held at ``posture`` by its implicit PD, with ContactZmp on
    [left foot, right foot]."""
    builder, plant, _, robot = MakePlanar10Plant()
    desired = builder.AddSystem(ConstantVectorSource(posture.desired_state()))
    builder.Connect(
        desired.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    sensor = AddContactZmp(builder, plant, _feet(robot))
    simulator = Simulator(builder.Build())
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    SetPlanar10Posture(plant, plant_context, robot, posture)
    return simulator, plant, robot, sensor, plant_context


def _read(simulator, sensor):
    context = sensor.GetMyContextFromRoot(simulator.get_context())
    return {
        "zmp": sensor.get_zmp_output_port().Eval(context).copy(),
        "valid": sensor.get_zmp_valid_output_port().Eval(context)[0],
        "force": sensor.get_normal_force_output_port().Eval(context)[0],
        "feet": sensor.get_foot_normal_forces_output_port().Eval(context).copy(),
    }


def _feet(robot):
    return [robot.sole["left"], robot.sole["right"]]


def _support_interval(plant_context, feet, foot_forces):
    """[x_min, x_max] (m) of the sole corners of the loaded feet."""
    x = np.concatenate(
        [
            foot.EvalPoseInWorld(plant_context).multiply(planar10.SOLE_CORNERS_F.T)[0]
            for foot, force in zip(feet, foot_forces)
            if force > LOADED_FOOT_FORCE
        ]
    )
    return np.array([x.min(), x.max()])


@pytest.mark.parametrize("waist_x", [None, 0.06, -0.03])
def test_planar10_standing_zmp_is_under_the_com(waist_x):
    """Standing still (1 s), the ZMP is the CoM's ground projection within 2 mm,
    the normal force is m g within 1 % and it is the sum of the two feet's
    (1e-9 N), both loaded; leaning moves the ZMP with the CoM, inside the
    support interval [heel of the back foot, toe of the front one]."""
    posture = standing_posture(0.55, X_LEFT, X_RIGHT, waist_x=waist_x)
    simulator, plant, robot, sensor, plant_context = _planar10(posture)
    simulator.AdvanceTo(1.0)
    out = _read(simulator, sensor)
    p_WCom = plant.CalcCenterOfMassPositionInWorld(plant_context)
    weight = plant.CalcTotalMass(plant_context) * GRAVITY
    assert out["valid"] == 1.0
    assert out["zmp"][0] == pytest.approx(p_WCom[0], abs=2e-3)
    assert out["force"] == pytest.approx(weight, rel=0.01)
    assert out["feet"].sum() == pytest.approx(out["force"], abs=1e-9)
    assert np.all(out["feet"] > LOADED_FOOT_FORCE)
    heel = X_LEFT - planar10.HEEL_OFFSET
    toe = X_RIGHT + planar10.TOE_OFFSET
    support = _support_interval(plant_context, _feet(robot), out["feet"])
    np.testing.assert_allclose(support, [heel, toe], atol=1e-4)
    assert support[0] <= out["zmp"][0] <= support[1]
    # Both feet carry load at y = +-0.08: the lateral ZMP lies between them.
    assert abs(out["zmp"][1]) < planar10.HIP_HALF_WIDTH
    if waist_x is not None:
        # The shift from the upright stance follows the CoM's.
        upright = standing_posture(0.55, X_LEFT, X_RIGHT)
        context = plant.CreateDefaultContext()
        SetPlanar10Posture(plant, context, robot, upright)
        p_WCom_upright = plant.CalcCenterOfMassPositionInWorld(context)
        shift = p_WCom[0] - p_WCom_upright[0]
        assert abs(shift) > 0.015
        assert out["zmp"][0] - p_WCom_upright[0] == pytest.approx(shift, abs=2e-3)


def test_planar10_one_foot_support_is_that_foot():
    """The right sole 4 cm up: it carries nothing (exactly 0 N), the left foot
    all of m g (1 %), so the support interval is the left sole alone; the ZMP
    stays under the CoM, inside it."""
    posture = standing_posture(0.55, 0.0, 0.0)
    posture.joint_angles[3:] = leg_ik(
        np.array([0.0, planar10.ANKLE_HEIGHT + 0.04 - 0.55])
    )
    simulator, plant, robot, sensor, plant_context = _planar10(posture)
    # The sway on one foot rings for about a second (0.4 s period).
    simulator.AdvanceTo(1.5)
    out = _read(simulator, sensor)
    p_WRightAnkle = robot.sole["right"].EvalPoseInWorld(plant_context)
    assert p_WRightAnkle.translation()[2] > planar10.ANKLE_HEIGHT + 0.03
    weight = plant.CalcTotalMass(plant_context) * GRAVITY
    assert out["feet"][1] == 0.0
    assert out["feet"][0] == pytest.approx(weight, rel=0.01)
    support = _support_interval(plant_context, _feet(robot), out["feet"])
    np.testing.assert_allclose(
        support, [-planar10.HEEL_OFFSET, planar10.TOE_OFFSET], atol=1e-3
    )
    p_WCom = plant.CalcCenterOfMassPositionInWorld(plant_context)
    assert out["zmp"][0] == pytest.approx(p_WCom[0], abs=2e-3)
    assert support[0] <= out["zmp"][0] <= support[1]
    # All the load is on the left sole, centred at y = +0.08.
    assert out["zmp"][1] == pytest.approx(planar10.HIP_HALF_WIDTH, abs=2e-3)


def test_no_contact_is_invalid_not_nan():
    """In the air, before any contact and after the robot is lifted off the
    ground: zmp_valid 0, every normal force 0, the ZMP [0, 0] (no NaN)."""
    posture = standing_posture(0.55, X_LEFT, X_RIGHT)
    airborne = standing_posture(0.55, X_LEFT, X_RIGHT)
    airborne.base_z += 0.2
    simulator, plant, robot, sensor, plant_context = _planar10(airborne)
    simulator.AdvanceTo(0.05)  # falls 12 mm of its 200
    out = _read(simulator, sensor)
    assert out["valid"] == 0.0 and out["force"] == 0.0
    np.testing.assert_array_equal(out["feet"], [0.0, 0.0])
    np.testing.assert_array_equal(out["zmp"], [0.0, 0.0])

    simulator, plant, robot, sensor, plant_context = _planar10(posture)
    simulator.AdvanceTo(0.3)
    assert _read(simulator, sensor)["valid"] == 1.0
    SetPlanar10Posture(plant, plant_context, robot, airborne)  # lifted away
    simulator.AdvanceTo(0.32)
    lifted = _read(simulator, sensor)
    assert lifted["valid"] == 0.0 and lifted["force"] == 0.0
    np.testing.assert_array_equal(lifted["feet"], [0.0, 0.0])
    np.testing.assert_array_equal(lifted["zmp"], [0.0, 0.0])


@pytest.mark.parametrize(
    "push, ground_height", [((0.0, 0.0), 0.0), ((15.0, -10.0), 0.1)]
)
def test_hydroelastic_box_statics(push, ground_height):
    """A compliant box (10 kg, 20 x 10 x 5 cm) yawed 0.3 rad at (0.3, -0.2) on
    a rigid hydroelastic ground at z = ground_height, pushed horizontally at
    its centre of mass by f: statics put the ZMP at the centre plus f h_c /
    (m g) (h_c = 2.5 cm, the CoM above the sole), within 0.1 mm; F_z = m g
    (0.1 %), all of it on the box as a foot."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=1e-3, contact_model="hydroelastic")
    plant, _ = AddMultibodyPlant(config, point_contact_scene_graph_config(), builder)
    size, mass = (0.2, 0.1, 0.05), 10.0
    box = plant.AddRigidBody("box", SpatialInertia.SolidBoxWithMass(mass, *size))
    friction = CoulombFriction(1.0, 1.0)
    box_props = ProximityProperties()
    AddCompliantHydroelasticProperties(0.02, 1e6, box_props)
    AddContactMaterial(dissipation=10.0, friction=friction, properties=box_props)
    plant.RegisterCollisionGeometry(box, RigidTransform(), Box(*size), "box", box_props)
    ground_props = ProximityProperties()
    AddRigidHydroelasticProperties(ground_props)
    AddContactMaterial(friction=friction, properties=ground_props)
    plant.RegisterCollisionGeometry(
        plant.world_body(),
        RigidTransform([0.0, 0.0, ground_height]),
        HalfSpace(),
        "ground",
        ground_props,
    )
    plant.Finalize()
    force = ExternallyAppliedSpatialForce()
    force.body_index = box.index()
    force.p_BoBq_B = [0.0, 0.0, 0.0]
    force.F_Bq_W = SpatialForce([0.0, 0.0, 0.0], [push[0], push[1], 0.0])
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make([force])))
    builder.Connect(
        source.get_output_port(), plant.get_applied_spatial_force_input_port()
    )
    sensor = builder.AddSystem(ContactZmp(plant, [box], ground_height=ground_height))
    builder.Connect(
        plant.get_contact_results_output_port(),
        sensor.get_contact_results_input_port(),
    )
    simulator = Simulator(builder.Build())
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    yaw, center = 0.3, np.array([0.3, -0.2])
    X_WBox = RigidTransform(
        RollPitchYaw(0, 0, yaw), [*center, ground_height + size[2] / 2]
    )
    plant.SetFreeBodyPose(plant_context, box, X_WBox)
    simulator.AdvanceTo(0.3)
    results = plant.get_contact_results_output_port().Eval(plant_context)
    assert results.num_hydroelastic_contacts() == 1
    assert results.num_point_pair_contacts() == 0
    out = _read(simulator, sensor)
    # The box may creep under the push (regularized friction): take its centre
    # now.
    p_WBox = box.EvalPoseInWorld(plant_context).translation()
    expected = p_WBox[:2] + np.array(push) * (size[2] / 2) / (mass * GRAVITY)
    np.testing.assert_allclose(out["zmp"], expected, atol=1e-4)
    assert out["valid"] == 1.0
    assert out["force"] == pytest.approx(mass * GRAVITY, rel=1e-3)
    assert out["feet"][0] == pytest.approx(out["force"], abs=1e-9)


def _pushed_run(builder, plant, robot, desired_state, trunk, push, set_posture, T):
    """Holds ``robot`` (in ``builder``) at ``desired_state`` under the
    constant world force ``push`` (N) on ``trunk``, from the posture
    ``set_posture(plant_context)`` sets, for ``T`` s, logging at every 1 ms
    step. Returns (contact results' zmp, its valid flag, the generalized
    contact forces, the plant state), one row per step."""
    hold = builder.AddSystem(ConstantVectorSource(desired_state))
    builder.Connect(
        hold.get_output_port(), plant.get_desired_state_input_port(robot.model_instance)
    )
    force = ExternallyAppliedSpatialForce()
    force.body_index = trunk.index()
    force.F_Bq_W = SpatialForce([0, 0, 0], push)
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make([force])))
    builder.Connect(
        source.get_output_port(), plant.get_applied_spatial_force_input_port()
    )
    truth = AddContactZmp(builder, plant, [robot.sole[s] for s in SIDES])
    ports = (
        truth.get_zmp_output_port(),
        truth.get_zmp_valid_output_port(),
        plant.get_generalized_contact_forces_output_port(robot.model_instance),
        plant.get_state_output_port(),
    )
    loggers = [LogVectorOutput(port, builder, plant.time_step()) for port in ports]
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    set_posture(plant.GetMyMutableContextFromRoot(root))
    simulator.AdvanceTo(T)
    return tuple(log.FindLog(root).data().T for log in loggers)


def test_base_contact_wrench_zmp_is_the_contact_results_zmp():
    """The humanoid dropped onto its feet in its walking posture under a
    40 N forward push on the trunk (it lands, sways and leans): at every
    1 ms step the ZMP from the pelvis's six generalized contact forces, with
    the moment taken where the pelvis was when the step started (p - h v),
    is the contact results' ZMP to 1e-9 m; taken at the logged pelvis
    position it is off by more than 1e-5 m while the pelvis moves."""
    h = 1e-3
    q, X_WPelvis = walking_posture("humanoid")
    parts = MakeHumanoidPlant("humanoid", time_step=h)
    plant, robot = parts.plant, parts.robot
    zmp, valid, forces, state = _pushed_run(
        parts.builder,
        plant,
        robot,
        np.concatenate([q, 0 * q]),
        robot.trunk,
        [40.0, 0.0, 0.0],
        lambda c: SetHumanoidPosture(plant, c, robot, q, X_WPelvis),
        0.6,
    )
    joint = robot.floating_joint
    assert joint.velocity_start() == 0 and joint.position_start() == 0
    p, v = state[:, 4:7], state[:, plant.num_positions() + 3 :][:, :3]
    ours, ours_valid = ZmpFromBaseContactWrench(forces[:, :6], p - h * v)
    np.testing.assert_array_equal(ours_valid, valid[:, 0] == 1.0)
    assert valid[:, 0].mean() > 0.95
    np.testing.assert_allclose(ours, zmp, rtol=0, atol=1e-9)
    assert np.max(np.linalg.norm(v, axis=1)) > 0.01  # the pelvis moved
    unshifted, _ = ZmpFromBaseContactWrench(forces[:, :6], p)
    assert np.max(np.abs(unshifted - zmp)) > 1e-5


def test_planar_base_contact_forces_zmp_is_the_contact_results_zmp():
    """planar10 standing on feet 0.15 m apart under a 30 N forward push on
    the trunk (it sways): at every 1 ms step the ZMP from the planar base's
    three generalized contact forces, at the trunk's origin where the step
    started (p - h v), is the contact results' ZMP to 1e-9 m; at the logged
    position it is off by more than 1e-6 m."""
    h = 1e-3
    builder, plant, _, robot = MakePlanar10Plant(h)
    posture = standing_posture(0.55, 0.10, -0.05, waist_x=0.0)
    zmp, valid, forces, state = _pushed_run(
        builder,
        plant,
        robot,
        posture.desired_state(),
        plant.GetBodyByName(planar10.TRUNK_BODY),
        [30.0, 0.0, 0.0],
        lambda c: SetPlanar10Posture(plant, c, robot, posture),
        0.5,
    )
    joint = robot.floating_joint
    assert joint.velocity_start() == 0 and joint.position_start() == 0
    p, v = state[:, :2], state[:, plant.num_positions() :][:, :2]
    ours, ours_valid = ZmpFromPlanarBaseContactForces(forces[:, :3], p - h * v)
    np.testing.assert_array_equal(ours_valid, valid[:, 0] == 1.0)
    assert valid[:, 0].mean() > 0.95
    np.testing.assert_allclose(ours[:, 0], zmp[:, 0], rtol=0, atol=1e-9)
    assert np.max(np.abs(v)) > 0.01  # the trunk moved
    unshifted, _ = ZmpFromPlanarBaseContactForces(forces[:, :3], p)
    assert np.max(np.abs(unshifted[:, 0] - zmp[:, 0])) > 1e-6
