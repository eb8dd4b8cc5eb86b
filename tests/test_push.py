"""Pushes on a body (zmpwalk.systems.disturbance.push): the force the plant
gets, the impulse it delivers, and where in a walk's gait a push lands."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import BodyIndex, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from zmpwalk.systems.disturbance.push import (
    AddPushes,
    Push,
    PushSource,
    push_force_columns,
    push_metrics,
)
from zmpwalk.systems.planning.contact_schedule import ContactSchedule
from zmpwalk.systems.planning.scenario import load_scenario

TIME_STEP = 1e-3  # s, the discrete plant's step
MASS = 2.0  # kg


def _free_body(pushes, p_BoBcm=(0.0, 0.0, 0.0)):
    """A free body without gravity, pushed; returns (simulator, plant, body)."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=TIME_STEP)
    plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    inertia = SpatialInertia(
        MASS,
        np.asarray(p_BoBcm),
        UnitInertia.SolidSphere(0.1).ShiftFromCenterOfMass(-np.asarray(p_BoBcm)),
    )
    body = plant.AddRigidBody("box", inertia)
    plant.Finalize()
    source = AddPushes(builder, plant, body, pushes)
    simulator = Simulator(builder.Build())
    return simulator, plant, body, source


def test_impulse_changes_momentum_by_its_value():
    """Two pushes (one of them overlapping the other) on a free body of 2 kg
    without gravity: its velocity afterwards is the impulse sum over the mass,
    (10 N x 0.1 s + 4 N x 0.05 s, -6 N x 0.1 s) / 2 kg, to 1e-9 m/s, and it
    does not spin (the force acts at the CoM, 1e-9 rad/s)."""
    pushes = [Push(0.1, 10.0, -6.0, 0.1), Push(0.15, 4.0, 0.0, 0.05)]
    simulator, plant, body, _ = _free_body(pushes, p_BoBcm=(0.05, 0.0, 0.02))
    simulator.AdvanceTo(0.5)
    context = plant.GetMyContextFromRoot(simulator.get_context())
    V = body.EvalSpatialVelocityInWorld(context)
    expected = np.array([10.0 * 0.1 + 4.0 * 0.05, -6.0 * 0.1, 0.0]) / MASS
    p_WBcm = body.CalcCenterOfMassTranslationalVelocityInWorld(context)
    np.testing.assert_allclose(p_WBcm, expected, atol=1e-9)
    np.testing.assert_allclose(V.rotational(), 0.0, atol=1e-9)
    assert pushes[0].impulse == pytest.approx(np.hypot(10.0, 6.0) * 0.1, abs=1e-15)


def test_no_push_leaves_the_plant_input_unconnected():
    """Without a push AddPushes adds nothing."""
    _, plant, _, source = _free_body([])
    assert source is None
    assert not plant.get_applied_spatial_force_input_port().HasValue(
        plant.CreateDefaultContext()
    )


def test_force_window_is_half_open():
    """The force acts on [time, time + duration): on at the start, off at the
    end, and the log columns say the same (exact)."""
    push = Push(1.0, 3.0, 4.0, 0.25)
    source = PushSource(BodyIndex(0), np.zeros(3), [push])
    assert source.force_at(0.999).tolist() == [0.0, 0.0, 0.0]
    assert source.force_at(1.0).tolist() == [3.0, 4.0, 0.0]
    assert source.force_at(1.25).tolist() == [0.0, 0.0, 0.0]
    columns = push_force_columns([push], [0.999, 1.0, 1.2, 1.25])
    assert columns["push_force_x"].tolist() == [0.0, 3.0, 3.0, 0.0]
    assert columns["push_force_y"].tolist() == [0.0, 4.0, 4.0, 0.0]
    with pytest.raises(ValueError):
        PushSource(BodyIndex(0), np.zeros(3), [Push(1.0, 1.0, 0.0, 0.0)])


def test_gait_phase_of_a_push():
    """On kaynov-ten-steps (stand 1 s, steps of 0.7 s single + 0.1 s double
    support, the right foot first): a push at 1 s + 0.8 s + 0.35 s lands in
    step 2 (the left foot swinging, the right on the ground) at 0.35 / 0.8 of
    its cycle; one at 1 s + 0.75 s in the double support after step 1, at
    0.75 / 0.8; one at 0.5 s while standing has no step (1e-12)."""
    schedule = ContactSchedule.FromScenario(load_scenario("kaynov-ten-steps"))
    m = push_metrics([Push(1.0 + 0.8 + 0.35, 100.0, 0.0, 0.1)], schedule)
    assert m["push_step"] == 2
    assert m["push_phase"] == "single-right"
    assert m["push_gait_phase"] == pytest.approx(0.35 / 0.8, abs=1e-12)
    assert m["push_impulse_Ns"] == pytest.approx(10.0, abs=1e-12)
    m = push_metrics([Push(1.0 + 0.75, 0.0, 50.0, 0.2)], schedule)
    assert (m["push_step"], m["push_phase"]) == (1, "double")
    assert m["push_gait_phase"] == pytest.approx(0.75 / 0.8, abs=1e-12)
    m = push_metrics([Push(0.5, 10.0, 0.0, 0.1)], schedule)
    assert (m["push_step"], m["push_phase"], m["push_gait_phase"]) == (
        None,
        "stand",
        None,
    )
    assert push_metrics([], schedule)["push_impulse_Ns"] == 0.0


def test_push_body_pose_is_irrelevant_to_the_impulse():
    """The body starting elsewhere and turned changes nothing of the
    velocity the push gives (1e-9 m/s)."""
    simulator, plant, body, _ = _free_body([Push(0.0, 2.0, 0.0, 0.1)])
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetFreeBodyPose(
        context, body, RigidTransform(RollPitchYaw(0.3, -0.2, 1.1), [1.0, 2.0, 3.0])
    )
    simulator.AdvanceTo(0.2)
    v = body.EvalSpatialVelocityInWorld(context).translational()
    np.testing.assert_allclose(v, [2.0 * 0.1 / MASS, 0.0, 0.0], atol=1e-9)


def test_polar_push_is_its_force_along_its_heading():
    """force along direction_deg adds to (fx, fy): 100 N at 135 deg is
    (-70.7, 70.7) N, and its impulse is the magnitude times the duration."""
    push = Push(time=1.0, force=100.0, direction_deg=135.0, duration=0.1)
    np.testing.assert_allclose(push.force_xy(), [-70.7107, 70.7107], atol=1e-4)
    assert push.impulse == pytest.approx(10.0)
    both = Push(fx=10.0, force=10.0, direction_deg=90.0)
    np.testing.assert_allclose(both.force_xy(), [10.0, 10.0], atol=1e-12)
