"""The contact schedule of a walk: which feet are down, when, and where.

A walk is a sequence of contact phases: standing (both feet down, the ZMP
still), double support (both feet down, the ZMP moving from foot to foot) and
single support (one foot swinging from its lift-off point to its landing
point). Timeline (T_ss single support, T_ds double support, n steps):
``initial_stand`` (the ZMP moves from the midpoint of the feet to the first
stance foot during its last T_ds), then n single supports separated by n - 1
double supports, then ``final_stand`` (the ZMP moves back to the midpoint
during its first T_ds).

The ``contact_schedule`` port carries the phase at the current time as a
``ContactScheduleVector``, read by field name. Consumers that read it at the
control period get it from a table of those instants
(``contact_schedule_table``): a table lookup, or Drake's ``TrajectorySource``
(``ContactScheduleTrajectory``), rather than a phase search per read.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.common.containers import namedview
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.systems.planning.footsteps import footstep_plan, initial_feet
from zmpwalk.systems.planning.scenario import Scenario, ScenarioError

STAND, DOUBLE, SINGLE = 0, 1, 2
PHASE_NAMES = {STAND: "stand", DOUBLE: "double", SINGLE: "single"}


@dataclasses.dataclass(frozen=True)
class Phase:
    """One contact phase on [t_start, t_end] (s); positions in world x-y (m).

    ``left``/``right`` are where the feet rest on the ground (in single
    support the swing foot's entry is its lift-off point).
    ``zmp_start``/``zmp_end`` are the reference ZMP at the phase ends (equal
    unless the ZMP moves during the phase). In single support ``swing`` names
    the foot in the air and ``swing_start``/``swing_goal`` its lift-off and
    landing points; otherwise ``swing`` is None.
    """

    kind: int
    t_start: float
    t_end: float
    left: np.ndarray
    right: np.ndarray
    zmp_start: np.ndarray
    zmp_end: np.ndarray
    swing: str | None = None
    swing_start: np.ndarray | None = None
    swing_goal: np.ndarray | None = None

    @property
    def duration(self) -> float:
        return self.t_end - self.t_start


class ContactSchedule:
    """The phases of a walk, in time order.

    Args:
        phases: contiguous phases starting at t = 0.
    """

    def __init__(self, phases: list[Phase]):
        self.phases = list(phases)
        self.duration = self.phases[-1].t_end
        self._starts = np.array([p.t_start for p in self.phases])

    @classmethod
    def FromScenario(cls, scenario: Scenario, double_support: float | None = None):
        """The schedule of a scenario's footsteps and timing.

        Args:
            double_support: overrides the scenario's double-support time (s);
                needed for LPM scenarios, whose double support the LPM planner
                derives.
        """
        ds = scenario.double_support if double_support is None else double_support
        if ds is None:
            raise ScenarioError(
                f"scenario '{scenario.name}': field 'double_support': not given "
                "(an LPM scenario takes it from the LPM planner)"
            )
        return cls(_make_phases(scenario, float(ds)))

    def phase_index(self, t):
        """Index of the phase holding time(s) t (vectorised)."""
        i = np.searchsorted(self._starts, t, side="right") - 1
        return np.clip(i, 0, len(self.phases) - 1)

    def phase_rows(self, t):
        """(phase, rows) for each phase holding some of the times t, in
        order: rows is the boolean mask of its times."""
        index = self.phase_index(t)
        # Not np.unique, which imports numpy.ma on its first call (0.08 s).
        for i in np.flatnonzero(np.bincount(index)):
            yield self.phases[i], index == i

    def phase_at(self, t: float) -> Phase:
        return self.phases[int(self.phase_index(t))]

    def support_exchange_times(self) -> list[float]:
        """When the support passes from one foot to the other (s): the switch
        between two consecutive single supports, or the middle of the double
        support between them."""
        p = self.phases
        times = [a.t_end for a, b in zip(p, p[1:]) if a.kind == b.kind == SINGLE]
        times += [
            0.5 * (phase.t_start + phase.t_end)
            for before, phase, after in zip(p, p[1:], p[2:])
            if phase.kind == DOUBLE and before.kind == after.kind == SINGLE
        ]
        return sorted(times)


def _make_phases(s: Scenario, ds: float) -> list[Phase]:
    feet = initial_feet(s)
    steps = footstep_plan(s)
    mid = 0.5 * (feet["left"] + feet["right"])
    first_stance = steps[0].stance
    phases = []
    t = 0.0

    def add(kind, duration, zmp_start, zmp_end, **swing):
        nonlocal t
        if duration <= 0.0:
            return
        phases.append(
            Phase(
                kind,
                t,
                t + duration,
                feet["left"].copy(),
                feet["right"].copy(),
                np.array(zmp_start, dtype=float),
                np.array(zmp_end, dtype=float),
                **swing,
            )
        )
        t += duration

    shift_in = min(ds, s.initial_stand)
    add(STAND, s.initial_stand - shift_in, mid, mid)
    add(DOUBLE, shift_in, mid, first_stance)
    for i, step in enumerate(steps):
        add(
            SINGLE,
            s.single_support,
            step.stance,
            step.stance,
            swing=step.swing,
            swing_start=step.start,
            swing_goal=step.goal,
        )
        feet[step.swing] = step.goal
        if i + 1 < len(steps):
            add(DOUBLE, ds, step.stance, steps[i + 1].stance)
    mid = 0.5 * (feet["left"] + feet["right"])
    shift_out = min(ds, s.final_stand)
    add(DOUBLE, shift_out, steps[-1].stance, mid)
    add(STAND, s.final_stand - shift_out, mid, mid)
    return phases


# The contact_schedule port: the phase at time t. Flags are 1.0 or 0.0; the
# swing points are 0 outside single support; positions in world x-y (m).
ContactScheduleVector = namedview(
    "ContactScheduleVector",
    (
        "left_down",  # the left foot is on the ground
        "right_down",
        "phase",  # STAND, DOUBLE or SINGLE
        "phase_progress",  # (t - t_start) / duration, in [0, 1]
        "swing_is_left",
        "swing_start_x",
        "swing_start_y",
        "swing_goal_x",
        "swing_goal_y",
        "phase_start_time",  # s
        "phase_duration",  # s
        "left_foot_x",  # where the left foot rests in this phase (Phase.left)
        "left_foot_y",
        "right_foot_x",
        "right_foot_y",
    ),
)
CONTACT_SCHEDULE_SIZE = len(ContactScheduleVector.get_fields())


def contact_schedule_vector(phase: Phase, t: float, out=None) -> ContactScheduleVector:
    """The contact_schedule value of ``phase`` at time t (s), written into
    ``out`` (an array of CONTACT_SCHEDULE_SIZE) or a new array."""
    if out is None:
        out = np.zeros(CONTACT_SCHEDULE_SIZE)
    v = ContactScheduleVector(out)
    single = phase.kind == SINGLE
    swing_left = single and phase.swing == "left"
    v.left_down = 0.0 if swing_left else 1.0
    v.right_down = 0.0 if single and phase.swing == "right" else 1.0
    v.phase = float(phase.kind)
    v.phase_progress = np.clip((t - phase.t_start) / phase.duration, 0.0, 1.0)
    v.swing_is_left = 1.0 if swing_left else 0.0
    v.swing_start_x, v.swing_start_y = phase.swing_start if single else (0.0, 0.0)
    v.swing_goal_x, v.swing_goal_y = phase.swing_goal if single else (0.0, 0.0)
    v.phase_start_time = phase.t_start
    v.phase_duration = phase.duration
    v.left_foot_x, v.left_foot_y = phase.left
    v.right_foot_x, v.right_foot_y = phase.right
    return v


def contact_schedule_selection(fields) -> np.ndarray:
    """The matrix that picks ``fields`` (names, in order) out of a
    contact_schedule value, for a ``MatrixGain``."""
    names = ContactScheduleVector.get_fields()
    selection = np.zeros((len(fields), CONTACT_SCHEDULE_SIZE))
    for row, field in enumerate(fields):
        selection[row, names.index(field)] = 1.0
    return selection


def contact_schedule_table(schedule: ContactSchedule, t) -> np.ndarray:
    """The contact_schedule values at the times ``t`` (s, a 1-D array), one
    row each (len(t), CONTACT_SCHEDULE_SIZE): row k is
    contact_schedule_vector(schedule.phase_at(t[k]), t[k]), vectorised."""
    t = np.asarray(t, dtype=float)
    rows = np.array(
        [contact_schedule_vector(phase, phase.t_start) for phase in schedule.phases]
    )
    table = rows[schedule.phase_index(t)]
    v = ContactScheduleVector(table.T)
    v.phase_progress = np.clip((t - v.phase_start_time) / v.phase_duration, 0.0, 1.0)
    return table


def ContactScheduleTrajectory(schedule: ContactSchedule, dt: float):
    """The contact_schedule at the sample times k dt, held from halfway
    before each sample to halfway after it (past the end, the last sample):
    a PiecewisePolynomial for Drake's TrajectorySource that gives each
    sample exactly at its instant, even off by the simulator's rounding."""
    t = sample_times(schedule.duration, dt)
    table = contact_schedule_table(schedule, t)
    breaks = np.concatenate([[t[0]], t + 0.5 * dt])
    return PiecewisePolynomial.ZeroOrderHold(breaks, np.vstack([table, table[-1:]]).T)


def sample_times(duration: float, dt: float) -> np.ndarray:
    """The control samples of a walk: t_k = k dt (s) for k = 0..M-1,
    covering [0, duration]."""
    count = int(np.floor(duration / dt + 1e-9)) + 1
    return dt * np.arange(count)


def DeclareContactScheduleOutputPort(
    system: LeafSystem, schedule: ContactSchedule, dt: float | None = None
):
    """Declares the ``contact_schedule`` output of ``system``: the
    ContactScheduleVector of ``schedule`` at the context time (past the end,
    its last phase); with a sample period ``dt`` (s), that of sample
    round(t / dt), read from a table (``contact_schedule_table``). Returns
    the port."""
    if dt is None:

        def calc(context, output):
            t = context.get_time()
            contact_schedule_vector(schedule.phase_at(t), t, output.get_mutable_value())

    else:
        table = contact_schedule_table(schedule, sample_times(schedule.duration, dt))
        last = len(table) - 1

        def calc(context, output):
            k = min(round(context.get_time() / dt), last)
            output.SetFromVector(table[k])

    return system.DeclareVectorOutputPort(
        "contact_schedule",
        BasicVector(CONTACT_SCHEDULE_SIZE),
        calc,
        prerequisites_of_calc={system.time_ticket()},
    )
