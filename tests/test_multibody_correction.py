"""Tests of the multibody correction of a CoM pattern (Kajita's two stages)
on the humanoid, and of a base pattern on planar10: the ZMP the whole robot
needs converges to the reference."""

import numpy as np
import pytest

from zmpwalk.models.humanoid_params import HumanoidParams
from zmpwalk.models.planar10 import SOLE, MakePlanar10Plant
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.kinematics.whole_body_ik import HumanoidCentroidalIk
from zmpwalk.systems.kinematics.whole_body_motion import SolveWholeBodyMotion
from zmpwalk.systems.pattern.generators import sampled_generator
from zmpwalk.systems.pattern.multibody_correction import CorrectForMultibody
from zmpwalk.systems.pattern.multibody_zmp import CalcGroundWrench
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan
from zmpwalk.systems.planning.contact_schedule import SINGLE
from zmpwalk.systems.planning.scenario import load_scenario, scenario_variant
from zmpwalk.systems.planning.swing_foot import sample_feet
from zmpwalk.systems.planning.zmp_reference import ZmpReference


@pytest.fixture(scope="module")
def walk():
    scenario = scenario_variant("kaynov-ten-steps", steps=3, final_stand=0.5)
    reference = ZmpReference.FromScenario(scenario)
    t = reference.sample_times(scenario.dt)
    feet = sample_feet(reference.schedule, t)
    ik = HumanoidCentroidalIk(HumanoidParams(), tolerance=1e-8, max_iterations=30)

    def solve(pattern):
        p_WCom = np.column_stack([pattern.com, np.full(len(t), scenario.com_height)])
        return SolveWholeBodyMotion(ik, t, p_WCom, feet)

    singles = [p for p in reference.schedule.phases if p.kind == SINGLE]
    window = (t >= singles[0].t_start) & (t <= singles[-1].t_end)
    generate = sampled_generator(
        "convolution-exact", scenario.dt, scenario.com_height, scenario.gravity
    )
    result = CorrectForMultibody(
        t, reference.Evaluate(t), generate, solve, ik.plant, window, corrections=3
    )
    return scenario, reference, t, generate, ik, result


def test_correction_converges_to_the_reference(walk):
    """The uncorrected cart-table pattern needs a multibody ZMP centimetres
    off (> 1 cm RMS over the walking window); each pass shrinks the error by
    the legs' share, below 0.5 mm after three."""
    *_, result = walk
    history = np.array(result.rms_error_history)
    assert history[0] > 0.01
    assert np.all(np.diff(history) < 0.0)
    assert result.rms_error < 5e-4


def test_the_modified_reference_reproduces_the_pattern(walk):
    """The generator fed ``generator_zmp`` gives the corrected CoM (its
    linearity), and the reported ZMP is that of the returned motion."""
    _, reference, t, generate, ik, result = walk
    pattern = generate(t, result.generator_zmp)
    np.testing.assert_allclose(pattern.com, result.pattern.com, rtol=0, atol=1e-12)
    np.testing.assert_allclose(result.pattern.zmp_ref, reference.Evaluate(t), atol=0)
    wrench = CalcGroundWrench(ik.plant, ik.CreateScratchContext(), result.motion)
    np.testing.assert_allclose(wrench.zmp(), result.zmp_multibody, atol=1e-12)


def test_a_base_pattern_is_corrected_by_the_generator_stage():
    """planar10's waist on Shibuya's closed-form plan (table4-stop, x only)
    as the base b: every pass adds the stage's pattern of the accumulated
    error, so the result is b + G(generator_zmp - u) (1e-12 m), the error
    falls at every pass, and the reported ZMP is that of the returned
    motion's ground wrench, x alone."""
    scenario = load_scenario("shibuya-table4-stop")
    plan = MakeSagittalPlan(scenario, "lpm", SOLE)
    dt = 0.005
    t = dt * np.arange(int(plan.duration / dt))
    base = plan.sample(t)
    feet = sample_feet(plan.schedule, t)
    _, plant, _, robot = MakePlanar10Plant(add_ground=False)
    ik = PlanarWaistIk(plant, robot)

    def solve(pattern):
        waist = np.column_stack(
            [pattern.com[:, 0], np.zeros(len(t)), np.full(len(t), 0.55)]
        )
        return SolveWholeBodyMotion(ik, t, waist, feet)

    generate = sampled_generator("convolution-exact", dt, 0.55, scenario.gravity)
    window = np.ones(len(t), dtype=bool)
    result = CorrectForMultibody(
        t, base.zmp_ref, generate, solve, plant, window, 3, base=base, axes=1
    )
    stage = generate(t, result.generator_zmp - base.zmp_ref)
    np.testing.assert_allclose(
        result.pattern.com, base.com + stage.com, rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(result.pattern.zmp_ref, base.zmp_ref, atol=0)
    history = np.array(result.rms_error_history)
    assert len(history) == 4 and np.all(np.diff(history) < 0.0)
    wrench = CalcGroundWrench(plant, plant.CreateDefaultContext(), result.motion)
    assert result.zmp_multibody.shape == (len(t), 1)
    np.testing.assert_allclose(wrench.zmp()[:, :1], result.zmp_multibody, atol=1e-12)
