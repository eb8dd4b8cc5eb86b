"""Tests of the stabilizer's parameters
(zmpwalk.systems.control.stabilizer_params): None for the attitude bandwidth
is the robot's own standing bandwidth, resolved in one place."""

import dataclasses

import pytest

from zmpwalk.models.robot_file import load_robot_file
from zmpwalk.systems.control.stabilizer import DesignDecoupledStabilizer
from zmpwalk.systems.control.stabilizer_params import (
    STANDING_ATTITUDE_BANDWIDTH,
    StabilizerParams,
    resolved_stabilizer_params,
)


def test_none_is_the_robots_own_standing_bandwidth():
    """None resolves to the robot file's standing_attitude_bandwidth where it
    gives one (JVRC-1's 160 rad/s), else to STANDING_ATTITUDE_BANDWIDTH (the
    built-in humanoid's file gives 0); a value, even 320, is kept as given
    on either robot; the other fields pass through."""
    jvrc1 = load_robot_file("jvrc1").standing_attitude_bandwidth
    assert jvrc1 == 160.0
    assert load_robot_file("humanoid").standing_attitude_bandwidth == 0.0
    own = StabilizerParams(attitude_bandwidth=None, support_bushings=2)
    resolved = resolved_stabilizer_params(own, "jvrc1")
    assert resolved.attitude_bandwidth == jvrc1
    assert resolved == dataclasses.replace(own, attitude_bandwidth=jvrc1)
    humanoid = resolved_stabilizer_params(own, load_robot_file("humanoid"))
    assert humanoid.attitude_bandwidth == STANDING_ATTITUDE_BANDWIDTH == 320.0
    for robot in ("humanoid", "jvrc1"):
        for value in (20.0, STANDING_ATTITUDE_BANDWIDTH):
            given = StabilizerParams(attitude_bandwidth=value)
            assert resolved_stabilizer_params(given, robot) == given


def test_the_design_refuses_an_unresolved_bandwidth():
    """DesignDecoupledStabilizer with attitude_bandwidth None raises
    ValueError naming the resolving function; resolved, it designs with the
    robot's bandwidth."""
    own = StabilizerParams(attitude_bandwidth=None)
    with pytest.raises(ValueError, match="resolved_stabilizer_params"):
        DesignDecoupledStabilizer(own, period=0.005)
    design = DesignDecoupledStabilizer(
        resolved_stabilizer_params(own, "humanoid"), period=0.005
    )
    assert design.attitude_bandwidth == STANDING_ATTITUDE_BANDWIDTH
    assert design.loop_ratio == STANDING_ATTITUDE_BANDWIDTH / design.zmp_bandwidth
