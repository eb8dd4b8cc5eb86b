"""The ZMP reference: the ZMP sits on the support foot in single support,
moves between feet in double support, starts and ends at the feet's
midpoint; the trajectory and the LeafSystem agree with it."""

import numpy as np
import pytest
from pydrake.systems.primitives import TrajectorySource

from zmpwalk.systems.planning.contact_schedule import (
    DOUBLE,
    SINGLE,
    ContactScheduleVector,
)
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.planning.zmp_reference import ZmpReference, ZmpReferenceSource


@pytest.fixture
def kim():
    return load_scenario("kim-three-steps")


def test_zmp_on_support_foot_and_midpoints(kim):
    """Mid single support the ZMP is on the stance foot, mid double support
    halfway between the phase's ends; it starts and ends at the midpoint."""
    reference = ZmpReference.FromScenario(kim)
    schedule = reference.schedule
    np.testing.assert_allclose(reference.Evaluate(0.0), [0.0, 0.0])
    np.testing.assert_allclose(reference.Evaluate(schedule.duration), [0.9, 0.0])
    for p in schedule.phases:
        mid = 0.5 * (p.t_start + p.t_end)
        if p.kind == SINGLE:
            stance = p.right if p.swing == "left" else p.left
            np.testing.assert_allclose(reference.Evaluate(mid), stance, atol=1e-15)
            assert np.linalg.norm(p.swing_goal - p.swing_start) > 0
        elif p.kind == DOUBLE:
            np.testing.assert_allclose(
                reference.Evaluate(mid), 0.5 * (p.zmp_start + p.zmp_end), atol=1e-15
            )


def test_smooth_transition_has_zero_end_slopes(kim):
    """The smoothstep leaves and reaches each foot with zero ZMP velocity."""
    reference = ZmpReference.FromScenario(kim, transition="smooth")
    phase = reference.schedule.phases[3]
    assert phase.kind == DOUBLE
    eps = 1e-7
    for t in (phase.t_start + eps, phase.t_end - eps):
        slope = (reference.Evaluate(t + eps) - reference.Evaluate(t - eps)) / (2 * eps)
        assert np.abs(slope).max() < 1e-4
    linear = ZmpReference.FromScenario(kim)
    mid = 0.5 * (phase.t_start + phase.t_end)
    np.testing.assert_allclose(reference.Evaluate(mid), linear.Evaluate(mid))


@pytest.mark.parametrize("transition", ["linear", "smooth"])
@pytest.mark.parametrize(
    "name", ["kim-three-steps", "kaynov-ten-steps", "shibuya-table3-lipm"]
)
def test_piecewise_polynomial_matches(name, transition):
    """The PiecewisePolynomial (for TrajectorySource, ZmpPlanner) equals the
    vectorised evaluation, jumps included (no double support)."""
    s = load_scenario(name)
    reference = ZmpReference.FromScenario(s, transition=transition)
    trajectory = reference.ToPiecewisePolynomial()
    t = reference.sample_times(s.dt)
    values = np.array([trajectory.value(x).ravel() for x in t])
    np.testing.assert_allclose(values, reference.Evaluate(t), atol=1e-12)
    TrajectorySource(trajectory)  # Drake accepts it.


def test_source_outputs(kim):
    """ZmpReferenceSource gives the sampled reference, its preview window and
    the contact schedule at the context time, and holds past the end."""
    reference = ZmpReference.FromScenario(kim)
    source = ZmpReferenceSource(reference, kim.dt, preview_samples=4)
    context = source.CreateDefaultContext()
    t = 1.5
    context.SetTime(t)
    n = round(t / kim.dt)
    np.testing.assert_allclose(
        source.get_zmp_ref_output_port().Eval(context), reference.Evaluate(t)
    )
    window = source.get_zmp_preview_output_port().Eval(context).reshape(2, 4)
    np.testing.assert_allclose(
        window.T, reference.Evaluate(kim.dt * np.arange(n, n + 4))
    )
    schedule = ContactScheduleVector(
        source.get_contact_schedule_output_port().Eval(context)
    )
    assert schedule.phase == SINGLE
    assert schedule.right_down == 0 and schedule.left_down == 1
    np.testing.assert_allclose(
        [schedule.swing_goal_x, schedule.swing_goal_y], [0.3, -0.1]
    )
    np.testing.assert_allclose([schedule.left_foot_x, schedule.left_foot_y], [0.0, 0.1])
    assert 0 < schedule.phase_progress < 1
    context.SetTime(100.0)  # Past the end the reference holds its last value.
    np.testing.assert_allclose(
        source.get_zmp_ref_output_port().Eval(context), [0.9, 0.0]
    )


def test_source_previews_the_samples_it_is_given(kim):
    """With ``preview_zmp`` (here the reference shifted by (1 cm, -2 cm) and
    scaled in time, any samples will do) the preview window shows those
    samples from the current one on, held at their last past the end, while
    zmp_ref stays the reference (exactly, both being the same samples)."""
    reference = ZmpReference.FromScenario(kim)
    t = reference.sample_times(kim.dt)
    preview = reference.Evaluate(0.9 * t) + [0.01, -0.02]
    n_window = 4
    source = ZmpReferenceSource(reference, kim.dt, n_window, preview)
    context = source.CreateDefaultContext()
    for n in (0, 300, len(t) - 2):
        context.SetTime(n * kim.dt)
        window = source.get_zmp_preview_output_port().Eval(context).reshape(2, -1)
        rows = np.minimum(np.arange(n, n + n_window), len(t) - 1)
        np.testing.assert_array_equal(window.T, preview[rows])
        np.testing.assert_array_equal(
            source.get_zmp_ref_output_port().Eval(context), reference.Evaluate(t[n])
        )
