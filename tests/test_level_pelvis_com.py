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


@pytest.mark.parametrize("robot", ["humanoid", "jvrc1", "renamed"])
def test_matches_drakes_com_per_sample(robot, renamed):
    """For 200 random leg angles (+-0.5 rad about the bent-knee guess) and
    level pelvis positions (+-1 m), with the ankle bushings held deflected
    (0.05 and -0.03 rad: joints other than the legs' at fixed angles), the
    batched CoM equals Drake's CoM of the same positions to 1e-12 m."""
    robot = renamed if robot == "renamed" else robot
    plant, handles = MakeKinematicHumanoid(robot)
    chains = {s: LegChain(plant, handles, s) for s in SIDES}
    context = plant.CreateDefaultContext()
    for side in SIDES:
        pitch, roll = handles.bushing_joints[side]
        pitch.set_angle(context, 0.05)
        roll.set_angle(context, -0.03)
    positions = plant.GetPositions(context)
    com = LevelPelvisCom(plant, handles, chains, positions)
    rng = np.random.default_rng(11)
    n = 200
    guess = np.concatenate([chains[s].default_guess() for s in SIDES])
    q_legs = guess + rng.uniform(-0.5, 0.5, (n, 12))
    p_WPelvis = rng.uniform(-1.0, 1.0, (n, 3))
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
