"""Tests of the F/T-sensor ZMP on the HRP-2 class humanoid
(zmpwalk.systems.sensors.ft_zmp)."""

import numpy as np
from hrp2_leg_ik import leg_ik
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import (
    ConstantValueSource,
    ConstantVectorSource,
    LogVectorOutput,
)

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, walking_posture
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.sensors.contact_zmp import AddContactZmp
from zmpwalk.systems.sensors.ft_zmp import (
    AddFootWrenchZmp,
    ZmpFromFootWrenches,
    ZmpFromFootWrenchesParams,
)

PERIOD = 1e-3  # s, sensor and log period (the plant's step)
# Ideal sensors read and the ZMP sampled at every plant step from the start.
EVERY_STEP = dict(period=PERIOD, offset=0.0, seed=0)


def _posture(X_WPelvis, p_WFeet):
    """Leg angles that put the feet flat at p_WFeet[side] under X_WPelvis."""
    return np.concatenate(
        [leg_ik(X_WPelvis.inverse() @ RigidTransform(p_WFeet[s]), s) for s in SIDES]
    )


def _holding(q):
    """The humanoid at PERIOD in a new builder, its motors holding posture
    q. Returns (builder, plant, robot)."""
    parts = MakeHumanoidPlant("humanoid", time_step=PERIOD)
    builder, plant, robot = parts.builder, parts.plant, parts.robot
    hold = builder.AddNamedSystem(
        "posture", ConstantVectorSource(np.concatenate([q, np.zeros(12)]))
    )
    builder.Connect(
        hold.get_output_port(), plant.get_desired_state_input_port(robot.model_instance)
    )
    return builder, plant, robot


def _simulate(q, X_WPelvis, duration, push=None, zmp_params=None):
    """Holds posture q from X_WPelvis for `duration` s with an optional constant
    push [f_x, f_y] (N) on the trunk 0.3 m above the pelvis. Returns the logs
    (time, zmp_measured, zmp_valid, foot_normal_forces, contact zmp, contact
    valid),
    and the last cop_left with the left sensor origin."""
    builder, plant, robot = _holding(q)
    if push is not None:
        force = ExternallyAppliedSpatialForce()
        force.body_index = robot.trunk.index()
        force.p_BoBq_B = [0.0, 0.0, 0.3]
        force.F_Bq_W = SpatialForce([0, 0, 0], [push[0], push[1], 0.0])
        source = builder.AddNamedSystem(
            "push", ConstantValueSource(AbstractValue.Make([force]))
        )
        builder.Connect(
            source.get_output_port(), plant.get_applied_spatial_force_input_port()
        )
    _, zmp = AddFootWrenchZmp(
        builder, plant, robot, zmp_params=zmp_params, **EVERY_STEP
    )
    truth = AddContactZmp(builder, plant, [robot.sole[s] for s in SIDES])
    ports = [
        zmp.get_zmp_measured_output_port(),
        zmp.get_zmp_valid_output_port(),
        zmp.get_foot_normal_forces_output_port(),
        truth.get_zmp_output_port(),
        truth.get_zmp_valid_output_port(),
    ]
    loggers = [LogVectorOutput(port, builder, PERIOD) for port in ports]
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    context = plant.GetMyMutableContextFromRoot(root)
    SetHumanoidPosture(plant, context, robot, q, X_WPelvis)
    simulator.AdvanceTo(duration)
    logs = [logger.FindLog(root) for logger in loggers]
    zmp_context = zmp.GetMyContextFromRoot(root)
    cop_left = zmp.get_cop_output_port("left").Eval(zmp_context)
    p_WSensor = robot.ft_sensor_frame["left"].CalcPoseInWorld(context).translation()
    return [logs[0].sample_times()] + [log.data().T for log in logs], (
        cop_left,
        p_WSensor,
    )


def _rms(error):
    return np.sqrt(np.mean(np.sum(error**2, axis=1)))


def test_cop_formula_against_point_forces():
    """Ground point forces f_i at P_i (on the ground plane) under tilted feet,
    turned into the sensor readings they cause (statics of the parts below the
    sensor, whose mass and CoM come from the plant), give back CoP_i = P_i and
    the total ZMP sum(f_zi P_i) / sum(f_zi) to 1e-12."""
    parts = MakeHumanoidPlant("humanoid")
    plant, robot = parts.plant, parts.robot
    context = plant.CreateDefaultContext()
    X_WPelvis = RigidTransform(RollPitchYaw(0.05, -0.1, 0.2), [0.1, 0.05, 0.72])
    q = np.tile([0.1, 0.05, -0.4, 0.8, -0.3, -0.05], 2)
    SetHumanoidPosture(plant, context, robot, q, X_WPelvis)
    system = ZmpFromFootWrenches(plant, robot, period=PERIOD, offset=0.0)
    system_context = system.CreateDefaultContext()
    system.get_body_poses_input_port().FixValue(
        system_context, plant.get_body_poses_output_port().Eval(context)
    )
    g_W = np.array([0.0, 0.0, -GRAVITY])
    P = {"right": [0.03, -0.12, 0.0], "left": [-0.05, 0.11, 0.0]}
    f_G = {"right": np.array([5.0, -3.0, 200.0]), "left": np.array([-8, 2.0, 120.0])}
    readings = []
    for side in SIDES:
        X_WS = robot.ft_sensor_frame[side].CalcPoseInWorld(context)
        bodies = [
            plant.GetBodyByName(f"{side}_{name}")
            for name in ("ft_plate", "bushing_link")
        ] + [robot.sole[side]]
        masses = np.array([b.get_mass(context) for b in bodies])
        p_WCm = (
            sum(
                m
                * b.EvalPoseInWorld(context).multiply(
                    b.CalcCenterOfMassInBodyFrame(context)
                )
                for m, b in zip(masses, bodies)
            )
            / masses.sum()
        )
        p_WSo = X_WS.translation()
        # Foot on ankle = ground force + weight of the parts below.
        f_W = f_G[side] + masses.sum() * g_W
        tau_W = np.cross(P[side] - p_WSo, f_G[side]) + np.cross(
            p_WCm - p_WSo, masses.sum() * g_W
        )
        R_SW = X_WS.rotation().inverse()
        readings += [R_SW @ tau_W, R_SW @ f_W]
    system.get_wrenches_input_port().FixValue(system_context, np.concatenate(readings))
    system.ExecuteInitializationEvents(system_context)  # take a sample
    for side in SIDES:
        cop = system.get_cop_output_port(side).Eval(system_context)
        np.testing.assert_allclose(cop, P[side][:2], atol=1e-12)
    weights = np.array([f_G[s][2] for s in SIDES])
    expected = weights @ np.array([P[s][:2] for s in SIDES]) / weights.sum()
    zmp = system.get_zmp_measured_output_port().Eval(system_context)
    np.testing.assert_allclose(zmp, expected, atol=1e-12)
    np.testing.assert_allclose(
        system.get_foot_normal_forces_output_port().Eval(system_context),
        weights,
        atol=1e-9,
    )
    assert system.get_zmp_valid_output_port().Eval(system_context)[0] == 1.0


def test_pushed_robot_matches_contact_zmp(record_property):
    """Standing, then leaning under a 40 N forward and 25 N sideways push on
    the trunk (the ZMP moves ~10 cm forward): with zero noise the F/T ZMP
    matches the contact-results ZMP within 2 mm RMS and 1 mm max once the
    feet have landed (4 ms: the robot starts touching, unloaded). Without the
    weight of the foot parts below the sensors the error is above 1 mm RMS."""
    q, X_WPelvis = walking_posture("humanoid")
    no_mass = ZmpFromFootWrenchesParams(compensate_mass_below_sensor=False)
    for params in (None, no_mass):
        (t, zmp, valid, _, truth, truth_valid), _ = _simulate(
            q, X_WPelvis, 0.8, push=[40.0, 25.0], zmp_params=params
        )
        loaded = t > 0.004  # the first steps fall onto the ground
        assert np.all(valid[loaded] == 1.0) and np.all(truth_valid[loaded] == 1.0)
        rms = _rms(zmp[loaded] - truth[loaded])
        if params is None:
            assert np.max(truth[:, 0]) > 0.08  # the push really moved the ZMP
            assert rms < 2e-3
            assert np.max(np.abs(zmp[loaded] - truth[loaded])) < 1e-3
            record_property("ft_zmp_rms_error_m", rms)
            print(f"\npushed: F/T ZMP vs contact ZMP {1e3 * rms:.4f} mm RMS")
        else:
            assert rms > 1e-3
            print(f"without foot-mass compensation: {1e3 * rms:.2f} mm RMS")


def test_single_support_excludes_the_lifted_foot():
    """CoM over the right foot, left foot 3 cm up: the left foot's ground force
    is ~0 (|f| < 2 N: its weight compensated) and it is left out, its CoP is
    its sensor origin projected on the ground, and the ZMP is under the right
    foot within 2 mm of the contact ZMP."""
    _, X_WPelvis = walking_posture("humanoid")
    p_WFeet = {"right": [0.0, -0.095, 0.0], "left": [0.0, 0.095, 0.03]}
    parts = MakeHumanoidPlant("humanoid")
    plant, robot = parts.plant, parts.robot
    context = plant.CreateDefaultContext()
    x, y = 0.0, 0.0
    for _ in range(50):  # fixed point: pelvis moves by minus the CoM error
        X = RigidTransform([x, y, X_WPelvis.translation()[2]])
        q = _posture(X, p_WFeet)
        SetHumanoidPosture(plant, context, robot, q, X)
        p_WCom = plant.CalcCenterOfMassPositionInWorld(context)
        x, y = x - p_WCom[0], y - (p_WCom[1] + 0.095)
    (t, zmp, valid, normal, truth, _), (cop_left, p_WSensor) = _simulate(q, X, 0.5)
    late = t > 0.2
    assert np.all(valid[t > 0.004] == 1.0)
    assert np.all(np.abs(normal[late, 1]) < 2.0)
    assert np.all(normal[late, 0] > 500.0)
    np.testing.assert_allclose(cop_left, p_WSensor[:2], atol=1e-12)
    assert _rms(zmp[late] - truth[late]) < 2e-3
    assert abs(zmp[-1, 1] + 0.095) < 0.02


def test_airborne_robot_is_invalid_not_nan():
    """With the robot 0.3 m above the ground (falling), zmp_valid is 0 and every
    output is finite, for the F/T ZMP and the contact ZMP alike."""
    q, X_WPelvis = walking_posture("humanoid")
    X_high = RigidTransform([0.0, 0.0, 0.3]) @ X_WPelvis
    (t, zmp, valid, normal, truth, truth_valid), _ = _simulate(q, X_high, 0.15)
    assert np.all(valid == 0.0) and np.all(truth_valid == 0.0)
    for data in (zmp, normal, truth):
        assert np.all(np.isfinite(data))
    np.testing.assert_allclose(zmp, 0.0, atol=1e-6)  # midpoint of the feet


def test_sampled_at_the_control_period_equals_the_plant_rate_zmp():
    """Sampled every 5 ms half a plant step before each tick, the F/T ZMP
    and foot forces read at the ticks are exactly (0) those of the same
    system sampled at every plant step, read there, while the robot put
    down settles (its ZMP moves); between its samples it holds."""
    q, X_WPelvis = walking_posture("humanoid")
    builder, plant, robot = _holding(q)
    _, fast = AddFootWrenchZmp(
        builder, plant, robot, name_prefix="plant_rate_", **EVERY_STEP
    )
    control = 5e-3
    _, slow = AddFootWrenchZmp(
        builder, plant, robot, period=control, offset=control - PERIOD / 2, seed=0
    )
    ports = [s.get_zmp_measured_output_port() for s in (fast, slow)]
    ports += [s.get_foot_normal_forces_output_port() for s in (fast, slow)]
    loggers = [LogVectorOutput(port, builder, control) for port in ports]
    every_step = LogVectorOutput(slow.get_zmp_measured_output_port(), builder, PERIOD)
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    context = plant.GetMyMutableContextFromRoot(root)
    SetHumanoidPosture(plant, context, robot, q, X_WPelvis)
    simulator.AdvanceTo(0.3)
    fast_zmp, slow_zmp, fast_f, slow_f = (log.FindLog(root).data() for log in loggers)
    np.testing.assert_array_equal(slow_zmp, fast_zmp)
    np.testing.assert_array_equal(slow_f, fast_f)
    assert np.ptp(fast_zmp[0]) > 1e-3  # m: the ZMP moves, so timing shows
    held = every_step.FindLog(root).data()[:, :300].reshape(2, 60, 5)
    np.testing.assert_array_equal(held, np.repeat(held[:, :, :1], 5, axis=2))
