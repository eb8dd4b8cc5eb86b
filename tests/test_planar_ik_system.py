"""Tests of PlanarIk, the prioritised IK of planar10 as a Drake system."""

import numpy as np
import pytest
from conftest import (
    DT,
    WALK_END,
    double_support_targets,
    forward_kinematics,
    walk_targets,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import BasicVector, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import LogVectorOutput

from zmpwalk.models.planar10 import ANKLE_HEIGHT, MakePlanar10Plant, leg_ik
from zmpwalk.systems.kinematics.planar_ik import PlanarIkSolver, solve_planar_ik
from zmpwalk.systems.kinematics.planar_ik_system import PlanarIk


class WalkSource(LeafSystem):
    """Plays walk_targets sampled at DT (sample round(t / DT))."""

    def __init__(self, targets_at):
        super().__init__()
        self._samples = [targets_at(k * DT) for k in range(int(WALK_END / DT) + 2)]
        fields = {
            # The CoM ports are [x, y, z]; the plane uses x and z.
            "com": (3, lambda s: [s.com[0], 0.0, s.com[1]]),
            "com_v": (3, lambda s: [s.com_v[0], 0.0, s.com_v[1]]),
            "trunk_pitch": (1, lambda s: [s.trunk_pitch]),
            "trunk_pitch_v": (1, lambda s: [s.trunk_pitch_v]),
            "left_foot": (3, lambda s: s.left_foot),
            "right_foot": (3, lambda s: s.right_foot),
            "left_foot_v": (3, lambda s: s.left_foot_v),
            "right_foot_v": (3, lambda s: s.right_foot_v),
            "feet_down": (2, lambda s: [s.left_down, s.right_down]),
        }
        for name, (size, get) in fields.items():
            self.DeclareVectorOutputPort(
                name,
                BasicVector(size),
                lambda context, output, get=get: output.SetFromVector(
                    get(self._sample(context))
                ),
                prerequisites_of_calc={self.time_ticket()},
            )

    def _sample(self, context):
        k = min(int(round(context.get_time() / DT)), len(self._samples) - 1)
        return self._samples[k]


def connect_source(builder, source, ik, with_rates=True):
    pairs = [
        ("com", ik.get_com_ref_input_port()),
        ("trunk_pitch", ik.get_trunk_pitch_ref_input_port()),
        ("left_foot", ik.get_left_foot_ref_input_port()),
        ("right_foot", ik.get_right_foot_ref_input_port()),
        ("feet_down", ik.get_feet_down_input_port()),
    ]
    if with_rates:
        pairs += [
            ("com_v", ik.get_com_v_ref_input_port()),
            ("trunk_pitch_v", ik.get_trunk_pitch_v_ref_input_port()),
            ("left_foot_v", ik.get_left_foot_v_ref_input_port()),
            ("right_foot_v", ik.get_right_foot_v_ref_input_port()),
        ]
    for name, port in pairs:
        builder.Connect(source.GetOutputPort(name), port)


@pytest.fixture(scope="module")
def model():
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    return plant, robot


@pytest.fixture(scope="module")
def walk_log(model):
    """The PlanarIk system over the whole synthetic walk, logged every tick."""
    plant, robot = model
    builder = DiagramBuilder()
    source = builder.AddNamedSystem("walk", WalkSource(walk_targets))
    ik = builder.AddNamedSystem("ik", PlanarIk(plant, robot, time_step=DT))
    connect_source(builder, source, ik)
    logs = {
        name: LogVectorOutput(ik.GetOutputPort(name), builder, publish_period=DT)
        for name in (
            "plant_position_ref",
            "joint_state_ref",
            "ik_residual",
            "saturated",
        )
    }
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    simulator.AdvanceTo(WALK_END)
    return {name: log.FindLog(context).data().T for name, log in logs.items()} | {
        "t": logs["saturated"].FindLog(context).sample_times(),
    }


def test_walk_matches_forward_kinematics(model, walk_log):
    """Over the whole walk the commanded configuration reproduces the CoG and
    both soles within 1 mm and the trunk and foot pitches within 1 mrad, by
    Drake's forward kinematics; the residual is reported as such, nothing
    saturates."""
    plant, robot = model
    context = plant.CreateDefaultContext()
    q_log, t = walk_log["plant_position_ref"], walk_log["t"]
    assert len(t) > 0.95 * WALK_END / DT
    worst = np.zeros(9)
    for k, (t_k, q) in enumerate(zip(t, q_log)):
        # A log at t_k is published before the update at t_k: it holds the
        # solution for the previous tick's references (the first, t = 0).
        targets = walk_targets(max(t_k - DT, 0.0) if k else 0.0)
        error = forward_kinematics(plant, robot, context, q) - targets.task_vector()
        worst = np.maximum(worst, np.abs(error))
    positions = [0, 1, 3, 4, 6, 7]
    pitches = [2, 5, 8]
    assert worst[positions].max() < 1e-3
    assert worst[pitches].max() < 1e-3
    # What the solver actually reaches (tolerance 1e-8 m, rad):
    assert worst.max() < 1e-7
    assert walk_log["ik_residual"].max() < 1e-7
    assert walk_log["saturated"].max() == 0.0


def test_walk_stance_legs_match_closed_form(model, walk_log):
    """With the base the IK chose, a flat foot on the ground has the hip, knee
    and ankle angles of planar10.leg_ik, the closed-form two-link solution."""
    plant, robot = model
    solver = PlanarIkSolver(plant, robot)
    indices = solver.joint_position_indices
    checked = 0
    for k, (t_k, q) in enumerate(zip(walk_log["t"], walk_log["plant_position_ref"])):
        targets = walk_targets(max(t_k - DT, 0.0) if k else 0.0)
        base_x, base_z, base_pitch = q[:3]
        for leg, foot, down in (
            (slice(0, 3), targets.left_foot, targets.left_down),
            (slice(3, 6), targets.right_foot, targets.right_down),
        ):
            if not down:
                continue
            # The hip axes are on the waist point, the base origin.
            p_HA = np.array([foot[0] - base_x, foot[1] + ANKLE_HEIGHT - base_z])
            np.testing.assert_allclose(
                q[indices[leg]], leg_ik(p_HA, base_pitch), atol=1e-6
            )
            checked += 1
    assert checked > len(walk_log["t"])


def test_walk_velocity_meets_the_task_rates(model, walk_log):
    """v_d maps back through Drake's Jacobian at q_d to the references' rates
    (to 1e-3: eq. 2 is applied with the Jacobian of the last Newton step, one
    small step old), and agrees with the central difference of the commanded
    joint angles."""
    plant, robot = model
    solver = PlanarIkSolver(plant, robot)
    context = plant.CreateDefaultContext()
    t, q_log = walk_log["t"], walk_log["plant_position_ref"]
    v_joints = walk_log["joint_state_ref"][:, 6:]
    for k in range(1, len(t)):
        targets = walk_targets(t[k] - DT)
        _, J = solver.evaluate(context, q_log[k])
        # Rebuild the full v: base rates from the joint ones and the feet on
        # the ground, whose rows pin it (J is square and regular here).
        v = np.linalg.solve(J, targets.rate_vector())
        np.testing.assert_allclose(
            v[solver.joint_velocity_indices], v_joints[k], atol=1e-3
        )
    # Samples 0 and 1 both hold the solution for t = 0 (initialization, then
    # the update at t = 0); from 1 on they are one tick apart.
    q, v_joints = walk_log["joint_state_ref"][1:, :6], v_joints[1:]
    central = (q[2:] - q[:-2]) / (2 * DT)
    error = np.abs(central - v_joints[1:-1]).max(axis=1)
    # O(DT^2) apart, except next to the switches where the acceleration jumps.
    assert np.percentile(error, 95) < 5e-3
    assert error.max() < 5e-2
    assert np.abs(v_joints).max() > 1.0  # the swing leg moves at rad/s.


def make_fixed_ik(plant, robot, targets, **kwargs):
    ik = PlanarIk(plant, robot, time_step=DT, **kwargs)
    context = ik.CreateDefaultContext()
    ik.get_com_ref_input_port().FixValue(context, [targets.com[0], 0.0, targets.com[1]])
    ik.get_trunk_pitch_ref_input_port().FixValue(context, [targets.trunk_pitch])
    ik.get_left_foot_ref_input_port().FixValue(context, targets.left_foot)
    ik.get_right_foot_ref_input_port().FixValue(context, targets.right_foot)
    ik.get_feet_down_input_port().FixValue(
        context, [float(targets.left_down), float(targets.right_down)]
    )
    return ik, context


def test_unreachable_foot_is_reported(model):
    """A swing foot 1 m ahead sets ``saturated``, reports the miss in
    ``ik_residual``, and keeps every output finite while the CoG, trunk and
    stance foot stay exact."""
    plant, robot = model
    targets = walk_targets(0.8)
    targets.right_foot = np.array([1.0, 0.0, 0.0])
    ik, context = make_fixed_ik(plant, robot, targets)
    simulator = Simulator(ik, context)
    simulator.AdvanceTo(0.2)
    joint_state = ik.get_joint_state_ref_output_port().Eval(context)
    q = ik.get_plant_position_ref_output_port().Eval(context)
    assert np.isfinite(joint_state).all() and np.isfinite(q).all()
    assert ik.get_saturated_output_port().Eval(context)[0] == 1.0
    assert ik.get_ik_residual_output_port().Eval(context)[0] > 0.3
    error = forward_kinematics(plant, robot, plant.CreateDefaultContext(), q)
    error -= targets.task_vector()
    assert np.abs(error[:6]).max() < 1e-6  # CoG, trunk, left (stance) foot.
    # Joints stay inside the plant's limits.
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    assert np.all(q >= lower) and np.all(q <= upper)


def test_cog_out_of_reach_sets_saturated(model):
    """A CoG at 0.55 m over the back foot of a 0.25 m double support is out of
    reach (test_planar_ik.test_cog_out_of_reach_is_reported): the system says
    so on ``saturated`` and keeps its joint references finite."""
    plant, robot = model
    targets = double_support_targets([0.02, 0.55])
    ik, ik_context = make_fixed_ik(plant, robot, targets)
    Simulator(ik, ik_context).AdvanceTo(0.05)
    assert ik.get_saturated_output_port().Eval(ik_context)[0] == 1.0
    assert np.isfinite(ik.get_joint_state_ref_output_port().Eval(ik_context)).all()


def test_system_equals_numpy_function(model):
    """PlanarIk's initialization solve is solve_planar_ik from the same guess,
    and its outputs are that q in actuator order; with the walk's rates
    connected, one tick later it is the numpy solver's warm-started tick."""
    plant, robot = model
    targets = walk_targets(1.0)
    ik, context = make_fixed_ik(plant, robot, targets)
    simulator = Simulator(ik, context)
    simulator.Initialize()
    solver = ik.get_solver()
    plant_context = plant.CreateDefaultContext()
    guess = solver.centered_guess(
        plant_context, targets.task_vector(), solver.default_guess()
    )
    q, residual = solve_planar_ik(plant, plant_context, targets, guess)
    np.testing.assert_allclose(
        ik.get_plant_position_ref_output_port().Eval(context), q, atol=1e-15
    )
    joint_state = ik.get_joint_state_ref_output_port().Eval(context)
    indices = [robot.leg_joints[i].position_start() for i in range(6)]
    np.testing.assert_allclose(joint_state[:6], q[indices], atol=1e-15)
    assert ik.get_ik_residual_output_port().Eval(context)[0] == pytest.approx(
        residual, abs=1e-15
    )
    assert ik.get_saturated_output_port().Eval(context)[0] == 0.0


def test_cold_start_far_away(model):
    """Initialization from the default guess converges with the feet 5 m
    away and one of them lifted: the guess is first moved under the feet."""
    plant, robot = model
    targets = walk_targets(1.0)
    for foot in (targets.left_foot, targets.right_foot):
        foot[0] += 5.0
    targets.com[0] += 5.0
    ik, context = make_fixed_ik(plant, robot, targets)
    Simulator(ik, context).Initialize()
    assert ik.get_ik_residual_output_port().Eval(context)[0] < 1e-8


def test_joint_state_feeds_the_plant(model):
    """joint_state_ref connects to the plant's desired-state port, and the
    robot started in the IK's solution stands on it: after 0.3 s the CoG is
    within 5 mm of the reference."""
    builder, plant, _, robot = MakePlanar10Plant(time_step=1e-3)
    ik_plant, ik_robot = model
    targets = walk_targets(0.0)
    source = builder.AddNamedSystem("walk", WalkSource(lambda t: targets))
    ik = builder.AddNamedSystem("ik", PlanarIk(ik_plant, ik_robot, time_step=DT))
    connect_source(builder, source, ik, with_rates=False)
    builder.Connect(
        ik.get_joint_state_ref_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    q, _ = solve_planar_ik(
        ik_plant,
        ik_plant.CreateDefaultContext(),
        targets,
        ik.get_solver().default_guess(),
    )
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), q)
    simulator.AdvanceTo(0.3)
    plant_context = plant.GetMyContextFromRoot(context)
    p_WCom = plant.CalcCenterOfMassPositionInWorld(plant_context)
    # The soles sink about 0.5 mm into the ground; the PD sags a little.
    np.testing.assert_allclose(p_WCom[::2], targets.com, atol=5e-3)


def test_plain_leaf_system(model):
    """IK is never linearised or optimised through, so PlanarIk is a plain
    LeafSystem without AutoDiff conversion (only systems that are get the
    TemplateSystem treatment)."""
    plant, robot = model
    assert PlanarIk(plant, robot).ToAutoDiffXdMaybe() is None
