"""Tests of the figures derived from a humanoid's model
(zmpwalk.models.robot_figures): against sums over the plant's bodies, on the
built-in humanoid (whose figures its URDF gives) and JVRC-1."""

import numpy as np
import pytest

from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.robot_figures import DeriveRobotFigures, bodies_below
from zmpwalk.models.robot_file import SIDES


def test_built_in_humanoid_figures():
    """The built-in humanoid: 58 kg, the pendulum's mass above the two
    compliances 56.8 kg at 0.814 - 0.105 m, 1 kg below each F/T sensor
    (plate 0.4, bushing link 0.05, sole 0.55), the trunk's 25.7 kg at
    0.491 m above the hips (humanoid.urdf), to 1e-9."""
    f = DeriveRobotFigures("humanoid")
    assert f.mass == pytest.approx(58.0, abs=1e-9)
    pitch = f.pendulum["pitch"]
    assert pitch.mass == pytest.approx(56.8, abs=1e-9)
    assert pitch.length == pytest.approx(0.814 - 0.105, abs=1e-9)
    assert pitch.foot_mass == pytest.approx(1.2, abs=1e-9)
    assert (pitch.stiffness, pitch.damping) == (5.0e3, 150.0)
    assert f.pendulum["roll"] == pitch
    for side in SIDES:
        assert f.mass_below_sensor[side] == pytest.approx(1.0, abs=1e-12)
    dp = f.double_pendulum
    assert dp["m2"] == pytest.approx(25.7, abs=1e-12)
    assert dp["m1"] == pytest.approx(58.0 - 25.7, abs=1e-9)
    assert dp["l2"] == pytest.approx(0.491, abs=1e-9)


def test_jvrc1_figures_are_sums_over_its_bodies():
    """JVRC-1's figures against direct sums over its unfused plant (a body
    per link of the description) in the walking posture: the trunk mass is
    WAIST_R_S and everything hanging from it, l2
    its CoM above the hip joints' origins, the pendulum length the CoM
    above the F/T frames (the compliance pivots), to 1e-9."""
    f = DeriveRobotFigures("jvrc1")
    plant, handles = MakeKinematicHumanoid("jvrc1", fuse=False)
    context = plant.CreateDefaultContext()
    SetHumanoidPosture(plant, context, handles, f.q_legs, f.X_WPelvis)
    trunk = bodies_below(plant, handles.trunk)
    assert {b.name() for b in trunk} >= {"WAIST_R_S", "NECK_P_S", "L_ELBOW_P_S"}
    assert "PELVIS_S" not in {b.name() for b in trunk}
    masses = np.array([b.default_mass() for b in trunk])
    p = np.array(
        [
            b.EvalPoseInWorld(context).multiply(b.CalcCenterOfMassInBodyFrame(context))
            for b in trunk
        ]
    )
    hip_z = np.mean(
        [
            plant.GetJointByName(n)
            .frame_on_parent()
            .CalcPoseInWorld(context)
            .translation()[2]
            for n in ("R_HIP_P", "L_HIP_P")
        ]
    )
    assert f.double_pendulum["m2"] == pytest.approx(masses.sum(), abs=1e-12)
    assert f.double_pendulum["l2"] == pytest.approx(
        masses @ p[:, 2] / masses.sum() - hip_z, abs=1e-9
    )
    sensor_z = np.mean(
        [
            plant.GetFrameByName(n).CalcPoseInWorld(context).translation()[2]
            for n in ("rfsensor", "lfsensor")
        ]
    )
    com = plant.CalcCenterOfMassPositionInWorld(context)
    assert f.pendulum["pitch"].length == pytest.approx(com[2] - sensor_z, abs=1e-9)
    assert f.com_height == pytest.approx(com[2], abs=1e-9)
