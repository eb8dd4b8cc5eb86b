"""Tests of planar10's offline walking pattern
(zmpwalk.systems.pattern.planar_pattern): the multibody correction of the
waist and the PD sag feed-forward (for Drake's implicit PD at Table II's
numbers read as torque gains)."""

import dataclasses

import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import TrajectorySource

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.planar10 import SOLE, MakePlanar10Plant
from zmpwalk.models.planar10_actuators import TABLE_II_GAINS
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.pattern.planar_pattern import (
    PlanarPatternOptions,
    PlanPlanarPattern,
)
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan
from zmpwalk.systems.planning.scenario import load_scenario

DT = 5e-3  # s, the walk's control period
RUNS = {
    "lpm": ("shibuya-table3-lpm", "lpm"),
    "lipm": ("shibuya-table3-lipm", "lipm"),
    "stop": ("shibuya-table4-stop", "lpm"),
}


@pytest.fixture(scope="module")
def nominal():
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    return plant, robot


@pytest.fixture(scope="module")
def patterns(nominal):
    out = {}
    for key, (name, planner) in RUNS.items():
        scenario = load_scenario(name)
        plan = MakeSagittalPlan(scenario, planner, SOLE)
        ik = PlanarWaistIk(*nominal)
        pattern = PlanPlanarPattern(
            plan, DT, scenario.com_height, ik, joint_stiffness=TABLE_II_GAINS.p
        )
        out[key] = (plan, pattern)
    return out


def zmp_from_bodies(plant, q, dt):
    """The ZMP x (m) of the sampled positions q from each body's CoM and
    pitch by finite differences (Newton-Euler per body, Drake's momentum
    functions not used):

        x_zmp = sum(m x (z'' + g) - m z x'' + I theta'') / sum(m (z'' + g)),

    theta the pitch about -y, I the body's central inertia about y."""
    context = plant.CreateDefaultContext()
    bodies = [plant.get_body(BodyIndex(i)) for i in range(plant.num_bodies())]
    bodies = [body for body in bodies if body.get_mass(context) > 0.0]
    samples = len(q)
    x = np.empty((samples, len(bodies)))
    z = np.empty_like(x)
    theta = np.empty_like(x)
    for k in range(samples):
        plant.SetPositions(context, q[k])
        for i, body in enumerate(bodies):
            X_WB = body.EvalPoseInWorld(context)
            p = X_WB.multiply(body.CalcCenterOfMassInBodyFrame(context))
            x[k, i], z[k, i] = p[0], p[2]
            R = X_WB.rotation().matrix()
            theta[k, i] = np.arctan2(-R[0, 2], R[0, 0])
    mass = np.array([body.get_mass(context) for body in bodies])
    inertia = np.array(
        [
            body.CalcSpatialInertiaInBodyFrame(context)
            .Shift(body.CalcCenterOfMassInBodyFrame(context))
            .CalcRotationalInertia()
            .get_moments()[1]
            for body in bodies
        ]
    )

    def second(values):
        return np.gradient(np.gradient(values, dt, axis=0), dt, axis=0)

    vertical = mass * (second(z) + GRAVITY)
    moment = vertical * x - mass * z * second(x) + inertia * second(theta)
    return moment.sum(axis=1) / vertical.sum(axis=1)


def _rms(values):
    return float(np.sqrt(np.mean(values**2)))


@pytest.mark.parametrize("key", ["lpm", "stop"])
def test_correction_brings_the_multibody_zmp_onto_the_plan(nominal, patterns, key):
    """The waist on the planned CoG (Shibuya Sec. V) needs a ZMP 5 cm off
    the plan's (RMS over the walking window): the whole robot's CoM is ahead
    of its waist. Each correction pass leaves at most 40 % of the error (the
    waist moves a little over half the mass), and the corrected motion's
    ZMP, recomputed body by body, is within 0.25 mm RMS of the plan's (the
    stopping tolerance of 0.2 mm and a margin; 0.08-0.1 mm measured) and
    within 10 um of the ZMP the correction computed from Drake's spatial
    momentum (0.5 um measured: the two finite differences differ at
    O(dt^2); the first lift-off and the last touch-down, where the planned
    sole sink's rate has a corner, are left out)."""
    plant, _ = nominal
    plan, pattern = patterns[key]
    history = np.array(pattern.rms_error_history)
    assert history[0] > 0.04
    assert np.all(history[1:] < 0.4 * history[:-1])
    assert pattern.rms_error < PlanarPatternOptions().tolerance
    zmp = zmp_from_bodies(plant, pattern.motion.q, DT)
    window = pattern.window.copy()
    # At the window's first and last two samples a sole leaves or meets the
    # ground, its planned sink's rate has a corner, and the two differences
    # differ at O(dt) (24 um measured).
    inside = np.flatnonzero(window)
    window[inside[[0, 1, -2, -1]]] = False
    error = zmp - plan.sample(pattern.t).zmp_ref[:, 0]
    assert _rms(error[window]) < 2.5e-4
    np.testing.assert_allclose(
        zmp[window], pattern.zmp_multibody[window, 0], rtol=0, atol=1e-5
    )


def test_lipm_exchange_leaves_a_millimetre(patterns):
    """LIPM's support exchange is instantaneous: the plan's ZMP steps by a
    stride (0.2 m) at each one, which no smooth waist motion follows within
    a sample. The correction still takes the walking-window RMS from 48 mm
    to below 2 mm (1.6 measured); the error left sits at the exchanges
    (0.09 mm RMS farther than 0.3 s from them)."""
    plan, pattern = patterns["lipm"]
    assert pattern.uncorrected_rms_error > 0.04
    assert pattern.rms_error < 2e-3
    error = pattern.zmp_multibody[:, 0] - plan.sample(pattern.t).zmp_ref[:, 0]
    switches = plan.switch_times
    far = np.min(np.abs(pattern.t[:, None] - switches[None, :]), axis=1) > 0.3
    assert _rms(error[pattern.window & far]) < 0.25e-3


def _hold(pattern, duration):
    """Plays ``pattern``'s joint references back on planar10 (its Table II
    PD servos) standing on the ground from the planned posture at rest;
    returns the largest |q - q_plan| (rad) of the leg joints over
    ``duration`` (s)."""
    builder, plant, _, robot = MakePlanar10Plant()
    source = builder.AddSystem(TrajectorySource(pattern.JointStateTrajectory()))
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    plant.SetPositions(context, pattern.motion.q[0])
    legs = [joint.position_start() for joint in robot.leg_joints]
    worst = 0.0
    for k in range(1, int(round(duration / DT)) + 1):
        simulator.AdvanceTo(k * DT)
        error = plant.GetPositions(context)[legs] - pattern.motion.q[k, legs]
        worst = max(worst, float(np.abs(error).max()))
    return worst


def test_feedforward_holds_the_planned_posture(nominal, patterns):
    """Standing (the first 0.8 s of the stop scenario), Table II's PD
    servos alone let the legs sag under the weight by about 10 mrad (more
    than 5 asserted); with the sag feed-forward the simulated joints stay
    within 1 mrad of the planned posture (0.6 measured: contact settling)."""
    plan, pattern = patterns["stop"]
    scenario = load_scenario("shibuya-table4-stop")
    without = PlanPlanarPattern(
        plan,
        DT,
        scenario.com_height,
        PlanarWaistIk(*nominal),
        dataclasses.replace(PlanarPatternOptions(), compensate_compliance=False),
    )
    assert _hold(without, 0.8) > 5e-3
    assert _hold(pattern, 0.8) < 1e-3
