"""Tests of the PD + disturbance-observer joint servo and of the servo choice."""

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import (
    DiagramBuilder,
    InputPortIndex,
    OutputPortSelection,
)
from pydrake.systems.primitives import ConstantVectorSource, Linearize
from single_joint import DT, add_rotor, single_joint

from zmpwalk.models.contact import point_contact_scene_graph_config
from zmpwalk.models.planar10 import (
    ANKLE_HEIGHT,
    DRIVE,
    AddPlanar10,
    MakePlanar10Plant,
    SetPlanar10Posture,
    leg_ik,
    standing_posture,
)
from zmpwalk.systems.control.joint_inertia import NominalJointInertia
from zmpwalk.systems.control.joint_servo import (
    DEFAULT_SERVO,
    TABLE_II_CUTOFF,
    TABLE_II_KP,
    TABLE_II_KV,
    ActuatorGainsFor,
    AddJointServo,
    PdDobServo,
    pd_dob_matrices,
)
from zmpwalk.systems.control.servo_stability import (
    pd_dob_loop_matrix,
    spectral_radius,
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


def _planar10_run(kind, posture, duration, drive=DRIVE, nominal_inertia=None):
    """Stands planar10 at ``posture`` with servo ``kind`` and its joints
    geared by ``drive`` (None: direct drives); J_n the mass-matrix diagonal
    at the posture unless given. Returns max |q - q_d| over the last 0.1 s
    (inf if it blew up)."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=DT, contact_model="point")
    plant, scene_graph = AddMultibodyPlant(
        config, point_contact_scene_graph_config(), builder
    )
    robot = AddPlanar10(plant, scene_graph, gains=ActuatorGainsFor(kind), drive=drive)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, posture)
    control = AddJointServo(
        builder,
        plant,
        robot.model_instance,
        kind,
        nominal_inertia=nominal_inertia,
        plant_context=context,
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
    """On planar10 at 1 ms: PD + DOB at Table II (the default) diverges on
    direct drives (J_n the mass-matrix diagonal) and holds both stances on
    planar10's geared joints, error -> 0 (2.5e-5 and 8.4e-5 rad measured with
    J_n = the diagonal at the posture, 5e-6 and 6e-6 with the walk's J_n); the
    PD alone sags (2.8 and 7.1 mrad); Drake's implicit PD at the same numbers
    read as torque gains sags 8.2 and 20.5 mrad, geared or not."""
    assert DEFAULT_SERVO == "pd-dob"
    both_feet = standing_posture(0.55, -0.05, 0.05)
    one_foot = _one_foot_posture()
    walk_inertia = [2.7, 2.9, 3.0] * 2  # kg m^2, planar_walk's J_n, rounded
    for posture, sag in ((both_feet, 0.01), (one_foot, 0.025)):
        assert _planar10_run("pd-dob", posture, 0.3, drive=None) > 0.5
        assert _planar10_run("pd-dob", posture, 1.0) < 2e-4
        assert (
            _planar10_run("pd-dob", posture, 1.0, nominal_inertia=walk_inertia) < 2e-5
        )
        pd = _planar10_run("pd-no-dob", posture, 1.0, nominal_inertia=walk_inertia)
        assert 1e-3 < pd < sag
        # Gravity sag of a PD without integral action.
        assert sag / 2 < _planar10_run("pd", posture, 0.6) < sag
        assert sag / 2 < _planar10_run("pd", posture, 0.6, drive=None) < sag


def test_pd_gains_make_the_plant_ignore_actuation():
    """Why pd-dob refuses PD-gained actuators: with gains and no desired state,
    Drake 1.51 drops the actuation input (a torque-only plant responds)."""
    for kind, responds in (("pd", False), ("pd-dob", True)):
        builder, plant, _, robot = MakePlanar10Plant(
            gains=ActuatorGainsFor(kind), drive=None, add_ground=False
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
        AddJointServo(builder, plant, robot.model_instance, "pd-dob")
    builder, plant, _, robot = MakePlanar10Plant(gains=None)
    with pytest.raises(ValueError, match="PD gains"):
        AddJointServo(builder, plant, robot.model_instance, "pd")


def test_servo_ports():
    """Named ports of the right sizes; the DOB state can be preset."""
    servo = PdDobServo([0.1, 0.2])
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


def test_step_disturbance_follows_the_continuous_closed_form():
    """With J = J_n the continuous loop's error under a disturbance step d
    is E(s) = d / (J (s + g)(s + w)^2) (K_p = w^2, K_v = 2 w: the PD's
    double pole, g the DOB's cut-off), i.e.
    e(t) = d / J [e^{-g t} / (g - w)^2 + e^{-w t} (t / (g - w) - 1 / (g - w)^2)].
    Drake's 1 ms servo and rotor follow it within 6 % of its peak (the
    sampling's O(w dt) = 5 %; 4.7 % measured) and return to zero."""
    J, d = 0.8, 5.0
    w, g = np.sqrt(TABLE_II_KP), TABLE_II_CUTOFF
    assert TABLE_II_KV == pytest.approx(2 * w, rel=1e-12)
    simulator, plant, joint, _ = single_joint(J, J, d, 0.0)
    context = plant.GetMyContextFromRoot(simulator.get_context())
    t = np.arange(1, 301) * DT
    simulated = []
    for time in t:
        simulator.AdvanceTo(time)
        simulated.append(-joint.get_angle(context))
    closed = (
        d
        / J
        * (
            np.exp(-g * t) / (g - w) ** 2
            + np.exp(-w * t) * (t / (g - w) - 1 / (g - w) ** 2)
        )
    )
    peak = np.abs(closed).max()
    assert peak > 1e-4
    np.testing.assert_allclose(simulated, closed, rtol=0, atol=0.06 * peak)
    assert abs(simulated[-1]) < 1e-3 * peak


def test_linearized_servo_with_a_geared_planar10_joint():
    """planar10's swing ankle with its drive: the inertia Drake's mass matrix
    gives the joint (link and reflected rotor inertia) is what a continuous
    twin linearizes to (d vdot / d tau = 1 / J); Drake's Linearize of the
    PdDobServo diagram is the servo of ``pd_dob_matrices``; closed with the
    1 ms step they give ``pd_dob_loop_matrix`` (1e-12), poles inside the
    unit circle, and Drake's discrete geared joint follows that map."""
    _, planar, _, robot = MakePlanar10Plant(gains=None)
    context = planar.CreateDefaultContext()
    SetPlanar10Posture(planar, context, robot, _one_foot_posture())
    J = NominalJointInertia(planar, context, robot.leg_joints)[2]  # right ankle
    J_link = J - DRIVE.reflected_inertia()

    builder = DiagramBuilder()
    twin, _ = add_rotor(builder, J_link, drive=DRIVE, time_step=0.0)
    builder.ExportInput(twin.get_actuation_input_port(), "tau")
    diagram = builder.Build()
    twin_context = diagram.CreateDefaultContext()
    diagram.get_input_port(0).FixValue(twin_context, [0.0])
    joint_model = Linearize(
        diagram,
        twin_context,
        input_port_index=InputPortIndex(0),
        output_port_index=OutputPortSelection.kNoOutput,
    )
    assert joint_model.B()[1, 0] == pytest.approx(1.0 / J, rel=1e-9)
    np.testing.assert_allclose(joint_model.A(), [[0, 1], [0, 0]], atol=1e-12)

    J_n = 0.5 * J  # inside the band: J / J_n = 2
    servo = PdDobServo([J_n])
    servo_context = servo.CreateDefaultContext()
    servo.get_desired_state_input_port().FixValue(servo_context, [0.0, 0.0])
    servo.get_measured_state_input_port().FixValue(servo_context, [0.0, 0.0])
    # The servo as a discrete system of state z, linearized from each input
    # port in turn ([q_d, v_d], then [q, v]) to the torque.
    desired, measured = (
        Linearize(
            servo,
            servo_context,
            input_port_index=port.get_index(),
            output_port_index=servo.get_joint_torque_output_port().get_index(),
        )
        for port in (
            servo.get_desired_state_input_port(),
            servo.get_measured_state_input_port(),
        )
    )
    assert measured.time_period() == pytest.approx(DT, rel=1e-12)
    B_d, B_m, D_d, D_m = pd_dob_matrices([J_n], TABLE_II_KP, TABLE_II_KV, 100.0, DT)
    np.testing.assert_allclose(measured.A(), [[1.0]], atol=1e-12)
    np.testing.assert_allclose(desired.B(), B_d, atol=1e-9)
    np.testing.assert_allclose(measured.B(), B_m, atol=1e-9)
    np.testing.assert_allclose(desired.D(), D_d, atol=1e-9)
    np.testing.assert_allclose(measured.D(), D_m, atol=1e-9)
    np.testing.assert_allclose(measured.C(), [[1.0]], atol=1e-12)

    # One period: tau from x[k]; v+ = v + dt B tau, q+ = q + dt v+; the DOB
    # update sees x[k+1] (the plant's sampled ports step first).
    b = joint_model.B()[1, 0]
    tau = np.array([measured.D()[0, 0], measured.D()[0, 1], measured.C()[0, 0]])
    v_row = np.array([0.0, 1.0, 0.0]) + DT * b * tau
    q_row = np.array([1.0, 0.0, 0.0]) + DT * v_row
    z_row = np.array([0.0, 0.0, 1.0]) + measured.B()[0, 0] * q_row
    z_row += measured.B()[0, 1] * v_row
    loop = np.array([q_row, v_row, z_row])
    np.testing.assert_allclose(loop, pd_dob_loop_matrix(J, J_n), atol=1e-12)
    assert spectral_radius(loop) < 1.0

    builder = DiagramBuilder()
    rig, joint = add_rotor(builder, J_link, drive=DRIVE)
    control = AddJointServo(
        builder, rig, joint.model_instance(), "pd-dob", nominal_inertia=[J_n]
    )
    desired = builder.AddSystem(ConstantVectorSource([0.0, 0.0]))
    builder.Connect(desired.get_output_port(), control.desired_state_input)
    simulator = Simulator(builder.Build())
    rig_context = rig.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    joint.set_angle(rig_context, 0.1)
    x = np.array([0.1, 0.0, 0.0])
    for k in range(1, 301):
        x = loop @ x
        simulator.AdvanceTo(k * DT)
        assert joint.get_angle(rig_context) == pytest.approx(x[0], abs=1e-12)
        assert joint.get_angular_rate(rig_context) == pytest.approx(x[1], abs=1e-10)
