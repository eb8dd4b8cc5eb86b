"""Tests of planar10's geared drives (zmpwalk.models.planar10_actuators) and
the trunk payload of the model."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from zmpwalk.models.planar10 import (
    DRIVE,
    JOINT_NAMES,
    MODEL_FILE,
    MakePlanar10Plant,
    SetPlanar10Posture,
    standing_posture,
)
from zmpwalk.models.planar10_actuators import Planar10Drive, ReadDrive


def _plant(**kwargs):
    _, plant, _, robot = MakePlanar10Plant(gains=None, add_ground=False, **kwargs)
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, standing_posture(0.55, -0.05, 0.05))
    return plant, robot, context


def test_the_file_holds_the_catalogue_drive():
    """planar10.sdf's drive is the RE 40's rotor (1.42e-5 kg m^2) plus the
    CSF-20's wave generator (1.93e-5) at 160:1, N^2 J_r = 0.8576 kg m^2;
    Drake's parser alone (no AddPlanar10) gives it to each joint's actuator."""
    assert DRIVE == ReadDrive(MODEL_FILE)
    assert DRIVE.rotor_inertia == pytest.approx(1.42e-5 + 1.93e-5, rel=1e-12)
    assert DRIVE.gear_ratio == 160.0
    assert DRIVE.reflected_inertia() == pytest.approx(0.8576, rel=1e-12)
    plant = MultibodyPlant(1e-3)
    Parser(plant).AddModels(str(MODEL_FILE))
    plant.Finalize()
    for name in JOINT_NAMES:
        actuator = plant.GetJointActuatorByName(name)
        assert actuator.default_rotor_inertia() == DRIVE.rotor_inertia
        assert actuator.default_gear_ratio() == DRIVE.gear_ratio


def test_a_joint_without_drive_is_refused(tmp_path):
    """ReadDrive names a revolute joint that lacks drake:gear_ratio, and
    refuses joints whose drives differ."""
    text = MODEL_FILE.read_text()
    missing = tmp_path / "missing.sdf"
    missing.write_text(text.replace("<drake:gear_ratio>160</drake:gear_ratio>", "", 1))
    with pytest.raises(ValueError, match="left_hip_pitch has no drive"):
        ReadDrive(missing)
    different = tmp_path / "different.sdf"
    different.write_text(
        text.replace(
            "<drake:gear_ratio>160</drake:gear_ratio>",
            "<drake:gear_ratio>100</drake:gear_ratio>",
            1,
        )
    )
    with pytest.raises(ValueError, match="drives differ"):
        ReadDrive(different)
    assert Planar10Drive(1e-5, 100.0).reflected_inertia() == pytest.approx(0.1)


def test_drives_add_their_reflected_inertia_to_the_joints_only():
    """Drake's mass matrix with the drives less the one without: N^2 J_r on
    each of the six actuated joints' diagonal entries, zero elsewhere
    (1e-12 kg m^2)."""
    geared, robot, geared_context = _plant()
    direct, _, direct_context = _plant(drive=None)
    difference = geared.CalcMassMatrix(geared_context) - direct.CalcMassMatrix(
        direct_context
    )
    expected = np.zeros_like(difference)
    for joint in robot.leg_joints:
        j = joint.velocity_start()
        expected[j, j] = DRIVE.reflected_inertia()
    np.testing.assert_allclose(difference, expected, atol=1e-12)


def test_payload_is_a_point_mass_at_the_trunk_cog():
    """A 2 kg payload adds 2 kg and moves the whole-body CoM toward the
    trunk's CoG by 2 / (m + 2) of their distance (1e-12 m)."""
    plain, robot, plain_context = _plant()
    loaded, loaded_robot, loaded_context = _plant(payload=2.0)
    m = plain.CalcTotalMass(plain_context)
    assert loaded.CalcTotalMass(loaded_context) == pytest.approx(m + 2.0, abs=1e-12)
    p_WCom = plain.CalcCenterOfMassPositionInWorld(plain_context)
    trunk = robot.trunk
    p_WTrunkCom = trunk.EvalPoseInWorld(plain_context).multiply(trunk.default_com())
    expected = p_WCom + 2.0 / (m + 2.0) * (p_WTrunkCom - p_WCom)
    np.testing.assert_allclose(
        loaded.CalcCenterOfMassPositionInWorld(loaded_context), expected, atol=1e-12
    )
    assert loaded_robot.trunk.name() == trunk.name()
