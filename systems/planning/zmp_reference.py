"""The reference ZMP of a contact schedule, and its source system.

The reference ZMP stays on the support foot in single support and moves from
foot to foot in double support (linearly, or along a C1 smoothstep); it starts
and ends at the midpoint of the feet (the timeline of ``contact_schedule``).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.systems.planning.contact_schedule import (
    ContactSchedule,
    DeclareContactScheduleOutputPort,
    sample_times,
)
from zmpwalk.systems.planning.scenario import Scenario

TRANSITIONS = ("linear", "smooth")


class ZmpReference:
    """The reference ZMP of a contact schedule, as samples or a trajectory.

    Args:
        schedule: the contact phases.
        transition: ``linear`` (first-order hold) or ``smooth`` (C1 cubic
            smoothstep 3s^2 - 2s^3) for the moves between feet.
    """

    def __init__(self, schedule: ContactSchedule, transition: str = "linear"):
        if transition not in TRANSITIONS:
            raise ValueError(f"transition must be one of {TRANSITIONS}")
        self.schedule = schedule
        self.transition = transition
        phases = schedule.phases
        self.breaks = np.array([p.t_start for p in phases] + [phases[-1].t_end])
        self.knots = np.array([p.zmp_start for p in phases] + [phases[-1].zmp_end])
        self._ends = np.array([p.zmp_end for p in phases])

    @classmethod
    def FromScenario(cls, scenario: Scenario, transition="linear", double_support=None):
        return cls(ContactSchedule.FromScenario(scenario, double_support), transition)

    @property
    def duration(self) -> float:
        return self.schedule.duration

    def sample_times(self, dt: float) -> np.ndarray:
        """t_k = k dt for k = 0..M-1, covering [0, duration]."""
        return sample_times(self.duration, dt)

    def Evaluate(self, t) -> np.ndarray:
        """Reference ZMP at time(s) t, shape (..., 2), vectorised."""
        t = np.asarray(t, dtype=float)
        i = self.schedule.phase_index(t)
        t0, t1 = self.breaks[i], self.breaks[i + 1]
        s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
        if self.transition == "smooth":
            s = s * s * (3.0 - 2.0 * s)
        start, end = self.knots[i], self._ends[i]
        return start + (end - start) * s[..., None]

    def ToPiecewisePolynomial(self) -> PiecewisePolynomial:
        """The reference as a 2-row PiecewisePolynomial (for TrajectorySource,
        ZmpPlanner); one segment per phase, so a support exchange without
        double support stays a jump."""
        result = None
        for phase in self.schedule.phases:
            breaks = [phase.t_start, phase.t_end]
            values = np.column_stack([phase.zmp_start, phase.zmp_end])
            if self.transition == "linear":
                piece = PiecewisePolynomial.FirstOrderHold(breaks, values)
            else:
                # Zero end slopes make the cubic the smoothstep.
                piece = PiecewisePolynomial.CubicHermite(
                    breaks, values, np.zeros_like(values)
                )
            if result is None:
                result = piece
            else:
                result.ConcatenateInTime(piece)
        return result


def DeclareZmpRefOutputPort(system: LeafSystem, calc, prerequisites_of_calc=None):
    """Declares the ``zmp_ref`` output of ``system``, the reference ZMP [x, y]
    in the world (m), computed by ``calc(context, output)``. Returns the port."""
    if prerequisites_of_calc is None:
        prerequisites_of_calc = {system.all_sources_ticket()}
    return system.DeclareVectorOutputPort(
        "zmp_ref", BasicVector(2), calc, prerequisites_of_calc=prerequisites_of_calc
    )


class ZmpReferenceSource(LeafSystem):
    """Publishes the reference ZMP, its preview window and the contact schedule.

    The reference and the schedule are sampled once at ``dt`` at
    construction; an output at time t reads sample round(t / dt). Past the
    end they hold their last value.

    .. pydrake_system::

        name: ZmpReferenceSource
        output_ports:
        - zmp_ref
        - zmp_preview
        - contact_schedule

    ``zmp_ref`` is [x, y] (m). ``zmp_preview`` holds the next
    ``preview_samples`` reference samples u[n], ..., u[n+N-1], x values then y
    values (2N, m). ``contact_schedule`` is a ContactScheduleVector.

    Args:
        reference: the ZMP reference.
        dt: sampling period (s).
        preview_samples: window length N (0 gives an empty zmp_preview).
        preview_zmp: (M, 2) samples (m) the preview window shows instead of
            the reference's, one per reference sample: the modified reference
            that an online generator is fed (``multibody_correction``); None
            for the reference itself.
    """

    def __init__(
        self,
        reference: ZmpReference,
        dt: float,
        preview_samples: int = 0,
        preview_zmp=None,
    ):
        super().__init__()
        self._reference = reference
        self._dt = dt
        self._preview_samples = preview_samples
        t = reference.sample_times(dt)
        samples = reference.Evaluate(t)
        self._samples = samples
        preview = samples if preview_zmp is None else np.asarray(preview_zmp)
        pad = np.repeat(preview[-1:], preview_samples + 1, axis=0)
        self._preview = np.vstack([preview, pad])
        self._last = len(t) - 1
        time_only = {self.time_ticket()}
        self._zmp_ref_port = DeclareZmpRefOutputPort(
            self, self.CalcZmpReference, time_only
        )
        self._zmp_preview_port = self.DeclareVectorOutputPort(
            "zmp_preview",
            2 * preview_samples,
            self.CalcZmpPreview,
            prerequisites_of_calc=time_only,
        )
        self._schedule_port = DeclareContactScheduleOutputPort(
            self, reference.schedule, dt
        )

    def get_zmp_ref_output_port(self):
        return self._zmp_ref_port

    def get_zmp_preview_output_port(self):
        return self._zmp_preview_port

    def get_contact_schedule_output_port(self):
        return self._schedule_port

    def _index(self, context) -> int:
        n = int(round(context.get_time() / self._dt))
        return min(n, self._last)

    def CalcZmpReference(self, context, output):
        output.SetFromVector(self._samples[self._index(context)])

    def CalcZmpPreview(self, context, output):
        n = self._index(context)
        window = self._preview[n : n + self._preview_samples]
        output.SetFromVector(window.T.reshape(-1))
