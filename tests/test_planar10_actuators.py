"""Tests of planar10's geared drives (zmpwalk.models.planar10_actuators) and
the trunk payload of the model."""

import numpy as np
import pytest

from zmpwalk.models.planar10 import (
    DRIVE,
    MakePlanar10Plant,
    SetPlanar10Posture,
    standing_posture,
)
from zmpwalk.models.planar10_actuators import (
    CSF20_WAVE_GENERATOR_INERTIA,
    HARMONIC_DRIVE_RATIO,
    RE40_ROTOR_INERTIA,
    Planar10Drive,
)


def _plant(**kwargs):
    _, plant, _, robot = MakePlanar10Plant(gains=None, add_ground=False, **kwargs)
    context = plant.CreateDefaultContext()
    SetPlanar10Posture(plant, context, robot, standing_posture(0.55, -0.05, 0.05))
    return plant, robot, context


def test_reflected_inertia_is_ratio_squared_times_rotor():
    """N^2 (J_rotor + J_wave generator) = 160^2 x 3.35e-5 = 0.8576 kg m^2."""
    drive = Planar10Drive()
    assert drive.rotor_inertia == RE40_ROTOR_INERTIA + CSF20_WAVE_GENERATOR_INERTIA
    assert drive.gear_ratio == HARMONIC_DRIVE_RATIO == 160.0
    assert drive.reflected_inertia() == pytest.approx(160.0**2 * 3.35e-5, rel=1e-12)
    assert DRIVE == drive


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
