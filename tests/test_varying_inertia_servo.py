"""Tests of PD + DOB with a configuration-dependent nominal inertia
(zmpwalk.systems.control.varying_inertia_servo) and of the mass-matrix
diagonal it reads."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.models.planar10 import (
    MakePlanar10Plant,
    SetPlanar10Posture,
    standing_posture,
)
from zmpwalk.systems.control.joint_inertia import NominalJointInertia
from zmpwalk.systems.control.joint_servo import PdDobServo
from zmpwalk.systems.control.varying_inertia_servo import (
    MassMatrixDiagonal,
    VaryingInertiaServo,
)

DT = 1e-3  # s


def test_constant_inertia_input_is_the_linear_servo():
    """Fed a constant J_n, the LeafSystem servo is PdDobServo (Drake's
    LinearSystem): over 200 periods of random desired and measured states
    (a fixed seed) both give the same torques and estimates to 1e-9 N m."""
    J_n = np.array([0.9, 1.7])
    rng = np.random.default_rng(0)
    inputs = rng.normal(size=(200, 8))
    outputs = []
    for varying in (False, True):
        servo = VaryingInertiaServo(2, time_step=DT) if varying else PdDobServo(J_n)
        context = servo.CreateDefaultContext()
        if varying:
            servo.get_nominal_inertia_input_port().FixValue(context, J_n)
        servo.SetDisturbanceEstimate(context, [1.0, -2.0])
        simulator = Simulator(servo, context)
        desired = servo.get_desired_state_input_port().FixValue(context, inputs[0, :4])
        measured = servo.get_measured_state_input_port().FixValue(
            context, inputs[0, 4:]
        )
        rows = []
        for k, row in enumerate(inputs):
            desired.GetMutableData().set_value(row[:4])
            measured.GetMutableData().set_value(row[4:])
            rows.append(
                np.concatenate(
                    [
                        servo.get_joint_torque_output_port().Eval(context),
                        servo.get_disturbance_estimate_output_port().Eval(context),
                    ]
                )
            )
            simulator.AdvanceTo((k + 1) * DT)
        outputs.append(np.array(rows))
    np.testing.assert_allclose(outputs[1], outputs[0], rtol=0, atol=1e-9)
    assert np.abs(outputs[0]).max() > 10.0  # the inputs do move the servo


def test_mass_matrix_diagonal_follows_the_state():
    """MassMatrixDiagonal of planar10's state at two postures: the leg joints'
    M_jj there (NominalJointInertia, 1e-12); the hip's grows as the leg
    stretches (the foot farther from its axis), the ankle's, the foot's
    about its own axis, stays."""
    _, plant, _, robot = MakePlanar10Plant(gains=None, add_ground=False)
    diagonal = MassMatrixDiagonal(plant, robot.leg_joints)
    values = []
    for height in (0.5, 0.6):
        context = plant.CreateDefaultContext()
        SetPlanar10Posture(plant, context, robot, standing_posture(height, 0.0, 0.0))
        builder = DiagramBuilder()
        source = builder.AddSystem(
            ConstantVectorSource(
                np.concatenate(
                    [plant.GetPositions(context), plant.GetVelocities(context)]
                )
            )
        )
        system = builder.AddSystem(MassMatrixDiagonal(plant, robot.leg_joints))
        builder.Connect(source.get_output_port(), system.get_plant_state_input_port())
        root = builder.Build().CreateDefaultContext()
        value = system.get_joint_inertia_output_port().Eval(
            system.GetMyContextFromRoot(root)
        )
        expected = NominalJointInertia(plant, context, robot.leg_joints)
        np.testing.assert_allclose(value, expected, rtol=1e-12)
        values.append(value)
    assert values[1][0] > values[0][0]
    assert diagonal.get_plant_state_input_port().size() == 18
    assert values[0][2] == pytest.approx(values[1][2], rel=1e-9)  # the foot's
