"""Tests of planar10's closed-form whole-walk IK
(zmpwalk.systems.kinematics.planar_ik_batch)."""

import numpy as np
import pytest
from conftest import forward_kinematics

from zmpwalk.models.planar10 import SOLE, MakePlanar10Plant
from zmpwalk.systems.kinematics.planar_ik import (
    PlanarIkOptions,
    PlanarIkSolver,
    PlanarIkTargets,
)
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.planning.swing_foot import sample_feet

Z_S = 0.55  # m, the waist height of the Shibuya scenarios


@pytest.fixture(scope="module")
def walk():
    """Samples of shibuya-table3-lpm: the waist on the planned CoG, the feet
    of the swing trajectories (stand, single and double supports)."""
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    plan = MakeSagittalPlan(load_scenario("shibuya-table3-lpm"), "lpm", SOLE)
    t = np.linspace(0.0, plan.duration, 41)
    waist = np.column_stack(
        [plan.sample(t).com[:, 0], np.zeros(len(t)), np.full(len(t), Z_S)]
    )
    return plant, robot, plan, t, waist, sample_feet(plan.schedule, t)


def test_batch_meets_every_task_by_forward_kinematics(walk):
    """At every sample the waist, the upright trunk and both sole points
    (feet flat) are where they were asked, by Drake's poses, within 1e-12 m
    and rad; the swing foot's height is met too."""
    plant, robot, _, _, waist, feet = walk
    q = PlanarWaistIk(plant, robot).SolveBatch(waist, feet)
    context = plant.CreateDefaultContext()
    base = robot.floating_joint.position_start()
    for k, q_k in enumerate(q):
        x = forward_kinematics(plant, robot, context, q_k)
        np.testing.assert_allclose(q_k[base : base + 2], waist[k, ::2], atol=1e-12)
        np.testing.assert_allclose(x[2], 0.0, atol=1e-12)  # trunk pitch
        for side, rows in (("left", slice(3, 6)), ("right", slice(6, 9))):
            target = [feet[side][k, 0], feet[side][k, 2], 0.0]
            np.testing.assert_allclose(x[rows], target, atol=1e-12)
    assert max(feet["right"][:, 2].max(), feet["left"][:, 2].max()) > 0.01


def test_batch_is_the_prioritised_ik_solution(walk):
    """The closed form is the point the prioritised Newton iteration (task
    point ``waist``) converges to from its default guess: the same positions
    within 1e-7 (m, rad) at every sample."""
    plant, robot, plan, t, waist, feet = walk
    q = PlanarWaistIk(plant, robot).SolveBatch(waist, feet)
    solver = PlanarIkSolver(
        plant, robot, PlanarIkOptions(task_point="waist", tolerance=1e-12)
    )
    context = plant.CreateDefaultContext()
    schedule = plan.schedule
    for k in range(len(t)):
        phase = schedule.phase_at(t[k])
        down = {side: phase.swing != side for side in ("left", "right")}
        targets = PlanarIkTargets(
            com=waist[k, ::2],
            trunk_pitch=0.0,
            left_foot=np.array([feet["left"][k, 0], feet["left"][k, 2], 0.0]),
            right_foot=np.array([feet["right"][k, 0], feet["right"][k, 2], 0.0]),
            left_down=down["left"],
            right_down=down["right"],
        )
        guess = solver.centered_guess(
            context, targets.task_vector(), solver.default_guess()
        )
        solution = solver.solve(context, targets, guess, max_iterations=200)
        assert solution.residual < 1e-10
        np.testing.assert_allclose(solution.q, q[k], atol=1e-7)


def test_out_of_reach_raises(walk):
    """An ankle farther from the hip than the two leg links is refused with
    a ValueError, not a NaN."""
    plant, robot, _, _, waist, feet = walk
    high = waist.copy()
    high[:, 2] = 0.9  # legs 0.6 m, ankle 0.12 m above the sole
    with pytest.raises(ValueError, match="out of reach"):
        PlanarWaistIk(plant, robot).SolveBatch(high, feet)
