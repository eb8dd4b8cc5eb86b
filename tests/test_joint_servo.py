"""Tests of the PD + disturbance-observer joint servo and of the servo choice."""

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource
from single_joint import DT, single_joint

from zmpwalk.models.contact import point_contact_scene_graph_config
from zmpwalk.models.planar10 import (
    ANKLE_HEIGHT,
    AddPlanar10,
    MakePlanar10Plant,
    SetPlanar10Posture,
    leg_ik,
    standing_posture,
)
from zmpwalk.systems.control.joint_servo import (
    DEFAULT_SERVO,
    TABLE_II_KP,
    TABLE_II_KV,
    ActuatorGainsFor,
    AddJointServo,
    JointServo,
    NominalJointInertia,
    pd_dob_matrices,
)


def test_dob_estimates_and_rejects_a_constant_disturbance():
    """A 3 N m load: the DOB estimate converges to it and the error to zero;
    pure PD (g -> 0) keeps the closed-form error d / (J_n K_p)."""
    d, q_d, J = 3.0, 0.2, 0.4
    simulator, plant, joint, servo = single_joint(J, J, d, q_d)
    simulator.AdvanceTo(0.5)
    root = simulator.get_context()
    plant_context = plant.GetMyContextFromRoot(root)
    servo_context = servo.GetMyContextFromRoot(root)
    estimate = servo.get_disturbance_estimate_output_port().Eval(servo_context)
    assert estimate[0] == pytest.approx(d, rel=1e-6)
    assert joint.get_angle(plant_context) == pytest.approx(q_d, abs=1e-8)
    torque = servo.get_joint_torque_output_port().Eval(servo_context)
    assert torque[0] == pytest.approx(d, rel=1e-6)

    simulator, plant, joint, _ = single_joint(J, J, d, q_d, cutoff=1e-9)
    simulator.AdvanceTo(0.5)
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    error = q_d - joint.get_angle(plant_context)
    assert error == pytest.approx(d / (J * TABLE_II_KP), rel=1e-4)


def test_closed_loop_matches_the_difference_equation():
    """Drake's trajectory equals the servo's difference equation closed with
    the semi-implicit Euler step v+ = v + dt (tau - d) / J, q+ = q + dt v+.

    The plant (sampled output ports, Drake's default) steps before the servo
    updates: the DOB update at t_k sees x[k+1], while the torque used x[k].
    """
    J, J_n, d, q_d = 0.3, 0.5, 1.0, 0.1
    simulator, plant, joint, _ = single_joint(J, J_n, d, q_d)
    B_d, B_m, D_d, D_m = pd_dob_matrices([J_n], TABLE_II_KP, TABLE_II_KV, 100.0, DT)
    x_d = np.array([q_d, 0.0])
    q, v, z = 0.0, 0.0, 0.0
    plant_context = plant.GetMyContextFromRoot(simulator.get_context())
    for k in range(1, 201):
        tau = z + (D_d @ x_d + D_m @ np.array([q, v]))[0]
        v += DT * (tau - d) / J
        q += DT * v
        z += (B_d @ x_d + B_m @ np.array([q, v]))[0]
        simulator.AdvanceTo(k * DT)
        assert joint.get_angle(plant_context) == pytest.approx(q, abs=1e-12)
        assert joint.get_angular_rate(plant_context) == pytest.approx(v, abs=1e-10)


def _planar10_run(kind, posture, duration, rotor_inertia=0.0):
    """Stands planar10 at ``posture`` with servo ``kind``; max |q - q_d| over
    the last 0.1 s (inf if it blew up) and the plant's final joint rates."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=DT, contact_model="point")
    plant, scene_graph = AddMultibodyPlant(
        config, point_contact_scene_graph_config(), builder
    )
    robot = AddPlanar10(plant, scene_graph, gains=ActuatorGainsFor(kind))
    for actuator in robot.actuators:
        actuator.set_default_rotor_inertia(rotor_inertia)
        actuator.set_default_gear_ratio(1.0)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, posture)
    control = AddJointServo(
        builder, plant, robot.model_instance, kind, plant_context=context
    )
    desired = builder.AddSystem(ConstantVectorSource(posture.desired_state()))
    builder.Connect(desired.get_output_port(), control.desired_state_input)
    simulator = Simulator(builder.Build())
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    SetPlanar10Posture(plant, plant_context, robot, posture)
    error = 0.0
    try:
        for t in np.arange(duration - 0.1, duration + 1e-9, 0.01):
            simulator.AdvanceTo(t)
            q = np.array([joint.get_angle(plant_context) for joint in robot.leg_joints])
            error = max(error, np.abs(q - posture.joint_angles).max())
    except RuntimeError:
        return np.inf
    return error if np.isfinite(error) else np.inf


def _one_foot_posture():
    """Waist over the left ankle, the right sole 4 cm up."""
    posture = standing_posture(0.55, 0.0, 0.0)
    posture.joint_angles[3:] = leg_ik(np.array([0.0, ANKLE_HEIGHT + 0.04 - 0.55]))
    return posture


def test_planar10_servo_verdict():
    """On planar10 at 1 ms: implicit PD (the default) holds both stances;
    PD + DOB at Table II with J_n = the mass-matrix diagonal diverges; with
    1 kg m^2 reflected rotor inertia per joint PD + DOB holds, error -> 0."""
    assert DEFAULT_SERVO == "implicit_pd"
    both_feet = standing_posture(0.55, -0.05, 0.05)
    one_foot = _one_foot_posture()
    # Gravity sag of a PD without integral action: 8 mrad and 21 mrad.
    assert _planar10_run("implicit_pd", both_feet, 0.6) < 0.01
    assert _planar10_run("implicit_pd", one_foot, 0.6) < 0.025
    assert _planar10_run("pd_dob", both_feet, 0.3) > 0.5
    assert _planar10_run("pd_dob", one_foot, 0.3) > 0.5
    assert _planar10_run("pd_dob", one_foot, 1.0, rotor_inertia=1.0) < 2e-4


def test_nominal_inertia_is_the_outboard_inertia():
    """At the standing posture J_n is the mass-matrix diagonal: the ankle's is
    the inertia of the bodies below it about its axis, the same for both
    legs."""
    _, plant, _, robot = MakePlanar10Plant(gains=None)
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, standing_posture(0.55, -0.05, 0.05))
    J_n = NominalJointInertia(plant, context, robot.leg_joints)
    # Outboard of the ankle: the ankle link and the foot welded to it; both
    # body frames sit on the ankle axis, which is along -y.
    ankle = plant.GetBodyByName("left_ankle", robot.model_instance)
    M_ankle = plant.CalcSpatialInertia(
        context, ankle.body_frame(), [ankle.index(), robot.sole["left"].index()]
    )
    I_ankle = M_ankle.CalcRotationalInertia().CopyToFullMatrix3()
    assert J_n[2] == pytest.approx(I_ankle[1, 1], rel=1e-9)
    np.testing.assert_allclose(J_n[:3], J_n[3:], rtol=1e-2)
    assert J_n[0] > J_n[1] > J_n[2] > 0


def test_pd_gains_make_the_plant_ignore_actuation():
    """Why pd_dob refuses PD-gained actuators: with gains and no desired state,
    Drake 1.51 drops the actuation input (a torque-only plant responds)."""
    for kind, responds in (("implicit_pd", False), ("pd_dob", True)):
        builder, plant, _, robot = MakePlanar10Plant(
            gains=ActuatorGainsFor(kind), add_ground=False
        )
        simulator = Simulator(builder.Build())
        plant_context = plant.GetMyMutableContextFromRoot(
            simulator.get_mutable_context()
        )
        plant.get_actuation_input_port(robot.model_instance).FixValue(
            plant_context, [0, 0, 1.0, 0, 0, 0]
        )
        simulator.AdvanceTo(0.01)
        ankle_rate = robot.leg_joints[2].get_angular_rate(plant_context)
        assert (abs(ankle_rate) > 0.1) == responds
    builder, plant, _, robot = MakePlanar10Plant()
    with pytest.raises(ValueError, match="torque-only"):
        AddJointServo(builder, plant, robot.model_instance, "pd_dob")
    builder, plant, _, robot = MakePlanar10Plant(gains=None)
    with pytest.raises(ValueError, match="PD gains"):
        AddJointServo(builder, plant, robot.model_instance, "implicit_pd")


def test_servo_ports():
    """Named ports of the right sizes; the DOB state can be preset."""
    servo = JointServo([0.1, 0.2])
    assert servo.get_desired_state_input_port().size() == 4
    assert servo.get_measured_state_input_port().size() == 4
    assert servo.get_joint_torque_output_port().size() == 2
    assert servo.GetInputPort("measured_state").get_index() == (
        servo.get_measured_state_input_port().get_index()
    )
    context = servo.CreateDefaultContext()
    servo.get_desired_state_input_port().FixValue(context, np.zeros(4))
    servo.get_measured_state_input_port().FixValue(context, [0, 0, 1.0, 0])
    servo.SetDisturbanceEstimate(context, [2.0, -1.0], velocity=[1.0, 0.0])
    estimate = servo.get_disturbance_estimate_output_port().Eval(context)
    np.testing.assert_allclose(estimate, [2.0, -1.0], atol=1e-12)
    # tau = J_n a_ref + tau_dis_hat with a_ref = -K_v v.
    torque = servo.get_joint_torque_output_port().Eval(context)
    np.testing.assert_allclose(torque, [2.0 - 0.1 * TABLE_II_KV, -1.0], atol=1e-12)
