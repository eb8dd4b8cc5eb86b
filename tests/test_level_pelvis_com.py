"""Tests of the vectorised whole-body CoM (zmpwalk.models.level_pelvis_com)
against Drake's ``CalcCenterOfMassPositionInWorld``, one sample at a time."""

import numpy as np
import pytest
from renamed_robot import write_renamed_robot

from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.leg_chain import LegChain
from zmpwalk.models.level_pelvis_com import LevelPelvisCom
from zmpwalk.models.robot_file import SIDES


@pytest.fixture(scope="module")
def renamed(tmp_path_factory):
    return write_renamed_robot(tmp_path_factory.mktemp("renamed"))


def _model(robot, seed, n):
    """The kinematic humanoid with its ankle bushings held deflected (0.05
    and -0.03 rad: joints other than the legs' at fixed angles), its
    LevelPelvisCom, a context, those positions, and n random leg angles
    (+-0.5 rad about the bent-knee guess) and pelvis positions (+-1 m)."""
    plant, handles = MakeKinematicHumanoid(robot)
    chains = {s: LegChain(plant, handles, s) for s in SIDES}
    context = plant.CreateDefaultContext()
    for side in SIDES:
        pitch, roll = handles.bushing_joints[side]
        pitch.set_angle(context, 0.05)
        roll.set_angle(context, -0.03)
    positions = plant.GetPositions(context)
    com = LevelPelvisCom(plant, handles, chains, positions)
    rng = np.random.default_rng(seed)
    guess = np.concatenate([chains[s].default_guess() for s in SIDES])
    q_legs = guess + rng.uniform(-0.5, 0.5, (n, 12))
    p_WPelvis = rng.uniform(-1.0, 1.0, (n, 3))
    return plant, handles, com, context, positions, rng, q_legs, p_WPelvis


@pytest.mark.parametrize("robot", ["humanoid", "jvrc1", "renamed"])
def test_matches_drakes_com_per_sample(robot, renamed):
    """For 200 random leg angles and level pelvis positions (``_model``),
    the batched CoM equals Drake's CoM of the same positions to 1e-12 m."""
    robot = renamed if robot == "renamed" else robot
    n = 200
    plant, handles, com, context, positions, _, q_legs, p_WPelvis = _model(robot, 11, n)
    expected = np.empty((n, 3))
    start = handles.floating_joint.position_start()
    legs = [j.position_start() for j in handles.leg_joints]
    for k in range(n):
        q = positions.copy()
        q[start : start + 7] = [1.0, 0.0, 0.0, 0.0, *p_WPelvis[k]]
        q[legs] = q_legs[k]
        plant.SetPositions(context, q)
        expected[k] = plant.CalcCenterOfMassPositionInWorld(context)
    np.testing.assert_allclose(com.Calc(q_legs, p_WPelvis), expected, atol=1e-12)
    assert com.total_mass == pytest.approx(plant.CalcTotalMass(context), abs=1e-12)


@pytest.mark.parametrize("robot", ["humanoid", "jvrc1", "renamed"])
def test_momentum_matches_drakes_per_sample(robot, renamed):
    """For 100 random leg angles and level pelvis positions (``_model``),
    leg rates N(0, 1) rad/s and pelvis velocities N(0, 1) m/s, the batched
    spatial momentum about the world origin equals Drake's
    CalcSpatialMomentumInWorldAboutPoint to 1e-12 of its largest entry."""
    robot = renamed if robot == "renamed" else robot
    n = 100
    plant, handles, com, context, positions, rng, q_legs, p_WPelvis = _model(
        robot, 12, n
    )
    v_legs = rng.normal(size=(n, 12))
    v_WPelvis = rng.normal(size=(n, 3))
    floating = handles.floating_joint
    expected = np.empty((n, 6))
    for k in range(n):
        q = positions.copy()
        q[floating.position_start() : floating.position_start() + 7] = [
            1.0,
            0.0,
            0.0,
            0.0,
            *p_WPelvis[k],
        ]
        q[[j.position_start() for j in handles.leg_joints]] = q_legs[k]
        v = np.zeros(plant.num_velocities())
        v[floating.velocity_start() + 3 : floating.velocity_start() + 6] = v_WPelvis[k]
        v[[j.velocity_start() for j in handles.leg_joints]] = v_legs[k]
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        h = plant.CalcSpatialMomentumInWorldAboutPoint(context, np.zeros(3))
        expected[k] = [*h.rotational(), *h.translational()]
    momentum = com.CalcMomentum(q_legs, v_legs, p_WPelvis, v_WPelvis)
    scale = np.abs(expected).max()
    np.testing.assert_allclose(momentum, expected, rtol=0, atol=1e-12 * scale)
