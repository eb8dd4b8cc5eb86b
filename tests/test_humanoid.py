"""Tests of the assembled humanoid (zmpwalk.models.humanoid): motors and
compliance actuators, standing, the F/T sensor welds and the ankle
compliance, on the built-in humanoid; JVRC-1's welded joints and actuators,
and a robot held by posture PD."""

import time

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, walking_posture
from zmpwalk.models.robot_file import LEG_ROLES, SIDES, load_robot_file

HUMANOID = load_robot_file("humanoid")
LEG_JOINT_NAMES = [f"{s}_{role}" for s in SIDES for role in LEG_ROLES]
K_ANKLE, D_ANKLE = 5.0e3, 150.0  # humanoid.yaml's compliance
KP, KD = 2.0e4, 200.0  # and leg gains


def _bodies_below_ft_sensor(robot, side):
    names = ("ft_plate", "bushing_link", "sole_plate")
    plant = robot.pelvis.GetParentPlant()
    return [plant.GetBodyByName(f"{side}_{n}", robot.model_instance) for n in names]


def _com_of(plant, context, bodies):
    """Mass (kg) and world CoM (m) of a set of bodies."""
    masses = np.array([b.get_mass(context) for b in bodies])
    p_WCm = [
        b.EvalPoseInWorld(context).multiply(b.CalcCenterOfMassInBodyFrame(context))
        for b in bodies
    ]
    return masses.sum(), masses @ np.array(p_WCm) / masses.sum()


def test_actuators_and_ports():
    """12 PD motors in LEG_ROLES order per leg in the robot instance (24-wide
    desired state port) and 4 compliance PD actuators (gains K, D) in their
    own, at the robot file's gains."""
    parts = MakeHumanoidPlant(HUMANOID)
    plant, robot = parts.plant, parts.robot
    assert plant.num_actuators() == 16
    indices = plant.GetJointActuatorIndices(robot.model_instance)
    actuators = [plant.get_joint_actuator(i) for i in indices]
    assert [a.name() for a in actuators] == list(LEG_JOINT_NAMES)
    assert [a.joint().name() for a in actuators] == list(LEG_JOINT_NAMES)
    assert [j.name() for j in robot.leg_joints] == list(LEG_JOINT_NAMES)
    for a in actuators:
        gains = a.get_controller_gains()
        assert (gains.p, gains.d) == (KP, KD)
    assert plant.get_desired_state_input_port(robot.model_instance).size() == 24
    assert plant.num_actuators(robot.bushing_model_instance) == 4
    for a in robot.bushing_actuators:
        gains = a.get_controller_gains()
        assert (gains.p, gains.d) == (K_ANKLE, D_ANKLE)
        assert a.model_instance() == robot.bushing_model_instance
    assert plant.num_positions(robot.model_instance) == 7 + 12


def test_plant_gravity_is_the_shared_gravity():
    """The humanoid's plant pulls with contact.GRAVITY along -z, so the
    weights in these tests and the g of the controllers are the plant's."""
    plant = MakeHumanoidPlant(HUMANOID).plant
    np.testing.assert_array_equal(
        plant.gravity_field().gravity_vector(), [0.0, 0.0, -GRAVITY]
    )


def _simulate_standing(duration, robot=HUMANOID, com_offset=(0.0, 0.0)):
    """Stands the robot in its nominal walking posture, its trunk CoM off by
    ``com_offset`` (m), with the PD motors holding the posture; returns plant,
    robot, context, initial CoM, wall-clock seconds."""
    parts = MakeHumanoidPlant(robot, time_step=1e-3, com_offset=com_offset)
    plant, handles = parts.plant, parts.robot
    q, X_WPelvis = walking_posture(robot)
    hold = parts.builder.AddNamedSystem(
        "posture", ConstantVectorSource(np.concatenate([q, np.zeros(12)]))
    )
    parts.builder.Connect(hold.get_output_port(), parts.leg_desired_state)
    robot = handles
    simulator = Simulator(parts.builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    SetHumanoidPosture(plant, context, robot, q, X_WPelvis)
    p_WCom0 = plant.CalcCenterOfMassPositionInWorld(context)
    simulator.Initialize()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return plant, robot, context, p_WCom0, time.perf_counter() - start


@pytest.fixture(scope="module")
def standing():
    return _simulate_standing(duration=1.0)


def test_standing_is_stable(standing, record_property):
    """1 s of standing at 1 ms with compliant ankles: the trunk stays upright
    within 0.01 rad and the CoM moves less than 5 mm. Reports the realtime
    factor (not asserted)."""
    plant, robot, context, p_WCom0, wall = standing
    drift = plant.CalcCenterOfMassPositionInWorld(context) - p_WCom0
    assert np.linalg.norm(drift) < 5e-3
    R_WTrunk = robot.trunk.EvalPoseInWorld(context).rotation()
    assert np.linalg.norm(R_WTrunk.ToRollPitchYaw().vector()) < 0.01
    realtime_factor = 1.0 / wall
    record_property("standing_realtime_factor", realtime_factor)
    print(f"\nstanding: realtime factor {realtime_factor:.2f}, CoM drift {drift} m")


def test_ft_sensors_carry_weight_above_them(standing):
    """Standing still, the two F/T welds' reaction forces sum to minus the
    weight of everything above the sensors, within 1%."""
    plant, robot, context, _, _ = standing
    wrenches = plant.get_reaction_forces_output_port().Eval(context)
    below = sum(
        b.get_mass(context) for s in SIDES for b in _bodies_below_ft_sensor(robot, s)
    )
    weight_above = (plant.CalcTotalMass(context) - below) * GRAVITY
    f_W = [
        robot.ft_sensor_frame[s].CalcRotationMatrixInWorld(context)
        @ wrenches[robot.ft_sensor_joint_index[s]].translational()
        for s in SIDES
    ]
    np.testing.assert_allclose(
        sum(f_W), [0, 0, -weight_above], atol=0.01 * weight_above
    )


def test_ankle_compliance_deflects_as_torque_over_stiffness():
    """With the trunk CoM 5 cm forward of what the posture assumed, the robot
    leans on its bushings. After 3 s the pitch deflection of each bushing is
    the gravity torque of the mass above the sensors about the ankle line,
    shared by two feet, over K (1%), and matches the F/T sensor torque (0.5%)."""
    plant, robot, context, _, _ = _simulate_standing(3.0, com_offset=(0.05, 0.0))
    K = K_ANKLE
    below = [b for s in SIDES for b in _bodies_below_ft_sensor(robot, s)]
    above = [
        plant.get_body(i)
        for i in plant.GetBodyIndices(robot.model_instance)
        if plant.get_body(i) not in below
    ]
    m_above, p_WCmAbove = _com_of(plant, context, above)
    p_WSensor = robot.ft_sensor_frame["right"].CalcPoseInWorld(context).translation()
    gravity_torque = m_above * GRAVITY * (p_WCmAbove[0] - p_WSensor[0])
    assert gravity_torque > 10.0  # N m: the offset is a real load
    wrenches = plant.get_reaction_forces_output_port().Eval(context)
    for side in SIDES:
        pitch, roll = (j.get_angle(context) for j in robot.bushing_joints[side])
        # The bushing holds the robot back: the sole pitches back relative to
        # the foot, q = -tau / K.
        assert pitch == pytest.approx(-gravity_torque / 2 / K, rel=0.01)
        tau_sensor = wrenches[robot.ft_sensor_joint_index[side]].rotational()
        assert K * pitch == pytest.approx(-tau_sensor[1], rel=0.005)
        assert abs(roll) < 0.05 * abs(pitch)


def test_free_sole_is_stable():
    """The light sole off the ground, released from a 0.1 rad bushing
    deflection, returns to zero without ringing (implicit PD bushing, 1 ms)."""
    parts = MakeHumanoidPlant(HUMANOID, time_step=1e-3)
    plant, robot = parts.plant, parts.robot
    simulator = Simulator(parts.builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    q, X_WPelvis = walking_posture(HUMANOID)
    SetHumanoidPosture(
        plant, context, robot, q, RigidTransform([0, 0, 0.3]) @ X_WPelvis
    )
    plant.get_desired_state_input_port(robot.model_instance).FixValue(
        context, np.concatenate([q, np.zeros(12)])
    )
    for side in SIDES:
        for joint in robot.bushing_joints[side]:
            joint.set_angle(context, 0.1)
    angles = []
    for t in np.arange(0.01, 0.15, 0.01):  # free fall of 0.3 m takes 0.25 s
        simulator.AdvanceTo(t)
        angles.append(
            [j.get_angle(context) for s in SIDES for j in robot.bushing_joints[s]]
        )
    angles = np.array(angles)
    assert np.all(np.isfinite(angles))
    assert np.all(np.diff(angles, axis=0) <= 1e-9)  # monotone decay, no ringing
    # Overdamped: the slow root is K / D, so q(t) ~ 0.1 exp(-t K / D).
    K_over_D = K_ANKLE / D_ANKLE
    np.testing.assert_allclose(angles[-1], 0.1 * np.exp(-0.14 * K_over_D), rtol=0.5)


def test_jvrc1_joints_welded_and_actuated():
    """JVRC-1 from its package: 62.4 kg of description plus zmpwalk's 0.45 kg
    per foot, its 32 other joints (arms, neck, waist, fingers) welded, so the
    plant has 6 + 12 leg + 4 compliance velocities and 16 actuators; the
    motors are its own joints in LEG_ROLES order."""
    robot = load_robot_file("jvrc1")
    parts = MakeHumanoidPlant(robot)
    plant, handles = parts.plant, parts.robot
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context) == pytest.approx(62.4 + 2 * 0.45, abs=1e-9)
    assert len(handles.welded_joints) == 32
    assert plant.num_velocities() == 6 + 12 + 4
    assert plant.num_actuators() == 16
    assert [j.name() for j in handles.leg_joints] == [
        name for s in SIDES for name in robot.leg(s).joint_names()
    ]
    assert handles.leg_joints[0].name() == "R_HIP_Y"
    assert parts.leg_desired_state.size() == 24


def test_posture_held_joints_get_their_posture():
    """Held by posture PD instead of welded, JVRC-1's 32 other joints get
    actuators at the robot file's posture gains, and the leg desired-state
    input (24) reaches the plant with the held joints at their posture
    angles (WAIST_P 0.13 rad) and zero rates."""
    robot = load_robot_file("jvrc1")
    robot.other_joints = "posture"
    robot.posture_gains.kp, robot.posture_gains.kd = 500.0, 5.0
    parts = MakeHumanoidPlant(robot)
    plant, handles = parts.plant, parts.robot
    assert len(handles.held_joints) == 32 and not handles.welded_joints
    assert plant.num_actuators() == 16 + 32
    source = parts.builder.AddNamedSystem(
        "legs", ConstantVectorSource(np.arange(24, dtype=float))
    )
    parts.builder.Connect(source.get_output_port(), parts.leg_desired_state)
    diagram = parts.builder.Build()
    context = diagram.CreateDefaultContext()
    port = plant.get_desired_state_input_port(handles.model_instance)
    desired = port.Eval(plant.GetMyContextFromRoot(context))
    n = 12 + 32
    np.testing.assert_array_equal(desired[:12], np.arange(12))
    np.testing.assert_array_equal(desired[n : n + 12], np.arange(12, 24))
    waist = [j.name() for j in handles.held_joints].index("WAIST_P")
    assert desired[12 + waist] == 0.13
    np.testing.assert_array_equal(desired[n + 12 :], 0.0)


@pytest.mark.parametrize("robot", ["humanoid", "jvrc1"])
def test_payload_is_a_point_mass_at_the_trunk_com(robot):
    """A 5 kg payload adds 5 kg at the (shifted) trunk CoM: the plant's
    total mass grows by it and its CoM moves to the mass-weighted mean of
    the bare robot's CoM and the trunk CoM (closed form, 1e-12)."""
    payload, offset = 5.0, (0.01, -0.02)
    bare = MakeHumanoidPlant(robot, com_offset=offset)
    loaded = MakeHumanoidPlant(robot, com_offset=offset, payload=payload)
    figures = []
    for parts in (bare, loaded):
        plant = parts.plant
        context = plant.CreateDefaultContext()
        trunk = parts.robot.trunk
        p_WTcom = trunk.EvalPoseInWorld(context).multiply(trunk.default_com())
        figures.append(
            (
                plant.CalcTotalMass(context),
                plant.CalcCenterOfMassPositionInWorld(context),
                p_WTcom,
            )
        )
    (m0, c0, p_trunk), (m1, c1, _) = figures
    assert m1 == pytest.approx(m0 + payload, abs=1e-12)
    np.testing.assert_allclose(
        c1, (m0 * c0 + payload * p_trunk) / (m0 + payload), rtol=0, atol=1e-12
    )
