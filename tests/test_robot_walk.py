"""A humanoid that shares no naming convention with the built-in one walks
with the same pipeline (pattern, whole-body IK, compliance feed-forward,
Kaynov's stabilizer designed from its own model): renamed links and joints,
another joint order, flipped axes, a sole frame ahead of the ankle and a
turned F/T sensor frame (``renamed_robot``)."""

import dataclasses

import numpy as np
import pytest
from renamed_robot import write_renamed_robot

from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions, simulate_humanoid_walk
from zmpwalk.models.robot_file import load_robot_file
from zmpwalk.systems.planning.scenario import load_scenario

# Both tests read one full walk (the module's fixture).
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    # A RobotFile object, as a notebook would pass it.
    robot = load_robot_file(write_renamed_robot(tmp_path_factory.mktemp("renamed")))
    scenario = dataclasses.replace(load_scenario("kaynov-ten-steps"), steps=3)
    options = HumanoidWalkOptions(robot=robot, record=False)
    return simulate_humanoid_walk(scenario, options)


def test_renamed_robot_walks(walk):
    """Three 0.2 m steps (and the closing one) with the stabilizer, sensor
    noise and a 2 cm trunk CoM error: no fall, every step, 0.6 m within
    5 cm, walking RMS ZMP error below 2 cm and trunk peaks below 1 deg; the
    metrics name the robot."""
    m = walk.metrics
    assert m["robot"] == "renamed"
    assert not m["fell"]
    assert m["steps_completed"] == m["steps_planned"]
    assert m["distance_traveled_m"] == pytest.approx(0.6, abs=0.05)
    assert m["rms_zmp_error_walking_m"] < 0.02
    assert max(m["max_trunk_pitch_deg"], m["max_trunk_roll_deg"]) < 1.0


def test_renamed_robot_corrections_follow_its_axes(walk):
    """The stabilizer's ankle pitch corrections of the renamed robot (its
    ankle pitch axis is -y) are logged by role, and they are not all zero:
    the loop acts through the flipped joints."""
    correction = walk.columns["delta_right_ankle_pitch"]
    assert np.max(np.abs(correction)) > 1e-4
