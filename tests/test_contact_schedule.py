"""The contact schedule: the timeline of phases from a scenario, and its port
value, a ContactScheduleVector read by field name."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.framework import LeafSystem

from zmpwalk.systems.planning.contact_schedule import (
    CONTACT_SCHEDULE_SIZE,
    SINGLE,
    STAND,
    ContactSchedule,
    ContactScheduleTrajectory,
    ContactScheduleVector,
    DeclareContactScheduleOutputPort,
    contact_schedule_selection,
    contact_schedule_table,
    contact_schedule_vector,
    sample_times,
)
from zmpwalk.systems.planning.scenario import ScenarioError, load_scenario

SCENARIOS = ("kim-three-steps", "kaynov-ten-steps", "shibuya-table3-lipm")


@pytest.fixture
def kim():
    return load_scenario("kim-three-steps")


def test_timeline_and_durations(kim):
    """Stand, then four single supports with double supports between, then
    stand: the phases are contiguous, the ZMP continuous across them, and the
    total is the sum of the scenario's times."""
    schedule = ContactSchedule.FromScenario(kim)
    kinds = [p.kind for p in schedule.phases]
    assert kinds[0] == STAND and kinds[-1] == STAND
    assert kinds.count(SINGLE) == 4
    assert schedule.duration == pytest.approx(1.0 + 4 * 0.72 + 3 * 0.08 + 2.0)
    for a, b in zip(schedule.phases, schedule.phases[1:]):
        assert a.t_end == b.t_start
        np.testing.assert_array_equal(a.zmp_end, b.zmp_start)


def test_feet_follow_the_footsteps(kim):
    """A single support keeps the feet where the previous phase left them;
    the phase after it has the swing foot on the landing point."""
    phases = ContactSchedule.FromScenario(kim).phases
    for before, phase, after in zip(phases, phases[1:], phases[2:]):
        if phase.kind != SINGLE:
            continue
        for side in ("left", "right"):
            np.testing.assert_array_equal(getattr(phase, side), getattr(before, side))
        np.testing.assert_array_equal(getattr(after, phase.swing), phase.swing_goal)
        np.testing.assert_array_equal(getattr(phase, phase.swing), phase.swing_start)


@pytest.mark.parametrize("double_support", [0.08, 0.0])
def test_support_exchange_times(kim, double_support):
    """The support passes between the n = 4 stance feet at initial_stand + k
    (T_ss + T_ds) - T_ds / 2, k = 1 .. n - 1: the middle of each double
    support, or the switch itself without double supports."""
    scenario = dataclasses.replace(kim, double_support=double_support)
    times = ContactSchedule.FromScenario(scenario).support_exchange_times()
    period = scenario.single_support + double_support
    expected = [1.0 + k * period - 0.5 * double_support for k in (1, 2, 3)]
    np.testing.assert_allclose(times, expected, rtol=0, atol=1e-12)


def test_lpm_scenario_needs_a_double_support_time():
    """An LPM scenario has no double-support time of its own."""
    with pytest.raises(ScenarioError, match="double_support"):
        ContactSchedule.FromScenario(load_scenario("shibuya-table3-lpm"))


@pytest.mark.parametrize("name", SCENARIOS)
def test_vector_round_trip_field_by_field(name):
    """At times through every phase the vector gives back the phase field by
    field: feet down, kind, progress, swing side and points (0 outside single
    support), start time, duration and both resting feet."""
    schedule = ContactSchedule.FromScenario(load_scenario(name))
    for phase in schedule.phases:
        for s in (0.0, 0.3, 0.999):
            t = phase.t_start + s * phase.duration
            v = contact_schedule_vector(phase, t)
            single = phase.kind == SINGLE
            assert v.left_down == float(not (single and phase.swing == "left"))
            assert v.right_down == float(not (single and phase.swing == "right"))
            assert v.phase == phase.kind
            assert v.phase_progress == pytest.approx(s, abs=1e-12)
            assert v.swing_is_left == float(single and phase.swing == "left")
            start = phase.swing_start if single else (0.0, 0.0)
            goal = phase.swing_goal if single else (0.0, 0.0)
            assert (v.swing_start_x, v.swing_start_y) == tuple(start)
            assert (v.swing_goal_x, v.swing_goal_y) == tuple(goal)
            assert v.phase_start_time == phase.t_start
            assert v.phase_duration == phase.duration
            assert (v.left_foot_x, v.left_foot_y) == tuple(phase.left)
            assert (v.right_foot_x, v.right_foot_y) == tuple(phase.right)
            # The start time leads back to the same phase.
            assert schedule.phase_at(v.phase_start_time) is phase


def test_progress_is_clipped(kim):
    """Before and after its phase the progress stays in [0, 1]."""
    phase = ContactSchedule.FromScenario(kim).phases[2]
    assert contact_schedule_vector(phase, phase.t_start - 1.0).phase_progress == 0.0
    assert contact_schedule_vector(phase, phase.t_end + 1.0).phase_progress == 1.0


def test_vector_writes_into_the_given_array(kim):
    """With ``out`` the vector is a view on that array (no new allocation)."""
    phase = ContactSchedule.FromScenario(kim).phases[2]
    out = np.full(CONTACT_SCHEDULE_SIZE, np.nan)
    view = contact_schedule_vector(phase, phase.t_start, out)
    assert np.asarray(view) is out
    assert not np.isnan(out).any()
    assert ContactScheduleVector(out).phase == phase.kind


def test_selection_picks_fields_by_name(kim):
    """The selection matrix times a vector gives the named fields in order."""
    selection = contact_schedule_selection(("right_down", "left_down", "phase"))
    assert selection.shape == (3, CONTACT_SCHEDULE_SIZE)
    np.testing.assert_array_equal(selection.sum(axis=1), 1.0)
    for phase in ContactSchedule.FromScenario(kim).phases:
        v = contact_schedule_vector(phase, phase.t_start)
        np.testing.assert_array_equal(
            selection @ np.asarray(v), [v.right_down, v.left_down, v.phase]
        )


class _Source(LeafSystem):
    def __init__(self, schedule):
        super().__init__()
        self.port = DeclareContactScheduleOutputPort(self, schedule)


def test_output_port_gives_the_phase_at_the_context_time(kim):
    """The declared port holds contact_schedule_vector of the phase at the
    context time, and the last phase past the end."""
    schedule = ContactSchedule.FromScenario(kim)
    source = _Source(schedule)
    context = source.CreateDefaultContext()
    assert source.port.get_name() == "contact_schedule"
    assert source.port.size() == CONTACT_SCHEDULE_SIZE
    for t in (0.0, 1.2, 1.9, 3.0, schedule.duration, schedule.duration + 5.0):
        context.SetTime(t)
        expected = contact_schedule_vector(schedule.phase_at(t), t)
        np.testing.assert_array_equal(source.port.Eval(context), np.asarray(expected))
    assert ContactScheduleVector(source.port.Eval(context)).phase == STAND


@pytest.mark.parametrize("name", SCENARIOS)
def test_table_equals_the_vector_of_each_sample(name):
    """contact_schedule_table row k is exactly contact_schedule_vector of
    the phase at t_k, at every control sample of the scenario and past its
    end."""
    s = load_scenario(name)
    schedule = ContactSchedule.FromScenario(s, double_support=0.1)
    t = np.append(sample_times(schedule.duration, s.dt), schedule.duration + 1.0)
    table = contact_schedule_table(schedule, t)
    expected = [np.asarray(contact_schedule_vector(schedule.phase_at(x), x)) for x in t]
    np.testing.assert_array_equal(table, expected)


def test_trajectory_gives_each_sample_at_its_instant(kim):
    """ContactScheduleTrajectory at t_k, and a rounding error either side of
    it, is exactly sample k of the table (a 1e-15 s miss would read a
    neighbour's phase through a first-order hold); past the end it holds the
    last sample."""
    schedule = ContactSchedule.FromScenario(kim)
    t = sample_times(schedule.duration, kim.dt)
    table = contact_schedule_table(schedule, t)
    trajectory = ContactScheduleTrajectory(schedule, kim.dt)
    for k, t_k in enumerate(t):
        for x in (np.nextafter(t_k, -1.0), t_k, np.nextafter(t_k, 1e3)):
            np.testing.assert_array_equal(trajectory.value(x).ravel(), table[k])
    np.testing.assert_array_equal(trajectory.value(t[-1] + 1.0).ravel(), table[-1])


def test_sampled_port_reads_the_table(kim):
    """With a sample period, the declared port gives the vector of sample
    round(t / dt) (contact_schedule_vector of the phase at t_k = k dt, where
    k dt is sample_times' t_k), also off the instant by a rounding error."""
    schedule = ContactSchedule.FromScenario(kim)
    source = LeafSystem()
    port = DeclareContactScheduleOutputPort(source, schedule, kim.dt)
    context = source.CreateDefaultContext()
    t = sample_times(schedule.duration, kim.dt)
    for k in (0, 240, 380, 600, len(t) - 1):
        context.SetTime(t[k] + 1e-12)
        expected = contact_schedule_vector(schedule.phase_at(t[k]), t[k])
        np.testing.assert_array_equal(port.Eval(context), np.asarray(expected))


def test_phase_rows_partition_the_samples_by_phase(kim):
    """Each sample falls in exactly one (phase, rows) pair, the phase that
    holds it; the phases come in order, with none that holds no sample;
    the times need not be sorted."""
    schedule = ContactSchedule.FromScenario(kim)
    t = np.random.default_rng(0).uniform(-1.0, schedule.duration + 1.0, 500)
    pairs = list(schedule.phase_rows(t))
    covered = np.sum([rows for _, rows in pairs], axis=0)
    np.testing.assert_array_equal(covered, np.ones(len(t)))
    indices = [schedule.phases.index(phase) for phase, _ in pairs]
    assert indices == sorted(set(schedule.phase_index(t)))
    for phase, rows in pairs:
        assert all(schedule.phase_at(float(s)) is phase for s in t[rows])
