"""Tests of the fall detector (zmpwalk.systems.sensors.fall_detector): the
trunk's height and tilt from a quaternion floating base's positions, and a
fall ending the simulation at the check that sees it."""

import math

import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.systems.sensors.fall_detector import (
    FallDetector,
    QuaternionBaseTrunkPose,
)


def test_quaternion_trunk_pose_is_the_z_axis_angle():
    """For quaternions of any norm, the tilt is the angle between the body's
    z axis and the world's, arccos of RotationMatrix's R_zz, and the height
    the base's z; positions start where the joint's do."""
    rng = np.random.default_rng(0)
    pose = QuaternionBaseTrunkPose(3)
    for _ in range(20):
        wxyz = rng.normal(size=4) * rng.uniform(0.5, 2.0)
        R = RotationMatrix(Quaternion(wxyz / np.linalg.norm(wxyz))).matrix()
        q = np.concatenate([rng.normal(size=3), wxyz, [0.1, 0.2, 0.65], [9.0]])
        height, tilt = pose(q)
        assert height == 0.65
        assert tilt == pytest.approx(math.acos(R[2, 2]), abs=1e-12)


@pytest.mark.parametrize("height, fall_time", [(0.5, 0.03), (1.0, None)])
def test_a_fall_ends_the_run_at_the_check_that_sees_it(height, fall_time):
    """A state whose height is below min_height ends AdvanceTo with
    kReachedTerminationCondition at the first check at or after the fall
    (checks every 10 ms from 0, the state below from 0.025 s on: 0.03 s),
    and the detector keeps that time; a robot standing tall runs on."""
    builder = DiagramBuilder()
    detector = builder.AddSystem(
        FallDetector(2, lambda q: (q[0], q[1]), 0.8, 0.6, 0.01)
    )
    source = builder.AddSystem(ConstantVectorSource([1.0, 0.0]))
    builder.Connect(source.get_output_port(), detector.get_plant_state_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    simulator.AdvanceTo(0.025 - 1e-9)  # standing tall until then
    source_context = source.GetMyMutableContextFromRoot(context)
    source.get_mutable_source_value(source_context).SetFromVector([height, 0.0])
    status = simulator.AdvanceTo(1.0)
    got = detector.fall_time(detector.GetMyContextFromRoot(context))
    reason = SimulatorStatus.ReturnReason.kReachedTerminationCondition
    if fall_time is None:
        assert got is None and status.reason() != reason
        assert context.get_time() == 1.0
    else:
        assert status.reason() == reason
        assert got == pytest.approx(fall_time, abs=1e-12)
        assert context.get_time() == pytest.approx(fall_time, abs=1e-12)
