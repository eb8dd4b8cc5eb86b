"""Tests of planar10's contact material (zmpwalk.models.planar10_contact):
the sole's vertical stiffness that the planned sole sink uses."""

import numpy as np
import pytest
from planar10_standing import standing_simulator

from zmpwalk.models.contact import GRAVITY, GROUND_HEIGHT
from zmpwalk.models.planar10 import ANKLE_HEIGHT, standing_posture
from zmpwalk.models.planar10_contact import SOLE_SPHERES, Planar10Contact


def test_foot_stiffness_is_the_spheres_in_parallel():
    """Each sphere and the ground combine in series (k/2), the four spheres
    of a sole in parallel: 4 k / 2."""
    contact = Planar10Contact(point_stiffness=3.0e5)
    assert SOLE_SPHERES == 4
    assert contact.foot_stiffness() == pytest.approx(4 * 3.0e5 / 2, rel=1e-12)


def test_standing_soles_sink_by_their_load_over_the_stiffness():
    """Standing 1 s on both feet (implicit PD holding the posture), each
    sole sits below the ground by its share of the weight over
    foot_stiffness (Hunt-Crossley at rest: F = k x): the two sinks add up
    to m g / foot_stiffness (0.94 mm) within 5 % (2.6 % short measured)."""
    simulator, plant, robot, context = standing_simulator(
        standing_posture(0.55, -0.05, 0.05)
    )
    simulator.AdvanceTo(1.0)
    sinks = []
    for foot in robot.sole.values():
        X_WF = foot.EvalPoseInWorld(context)
        # The sole is ANKLE_HEIGHT below the ankle axis, the foot's origin.
        sinks.append(GROUND_HEIGHT - (X_WF.translation()[2] - ANKLE_HEIGHT))
    weight = plant.CalcTotalMass(context) * GRAVITY
    expected = weight / Planar10Contact().foot_stiffness()
    assert np.all(np.array(sinks) > 0.0)
    assert sum(sinks) == pytest.approx(expected, rel=0.05)
