"""The planners of the sagittal walk, one for every pattern generator.

A sagittal planner publishes the ports of ``planner_ports.WalkPlanner``: the
planned CoM ``com``, ``com_v``, ``com_a`` ([x, y, z]), the ``zmp_ref`` [x, y]
and the ``contact_schedule``. Shibuya's LIPM/LPM planner (``LpmPlanner``) does
it from closed forms; ``PatternPlanner`` does it for any of the CoM pattern
generators (a ``ComPattern`` on a ZMP-reference schedule), so LPM and the
convolution sum can be compared on the same robot.
"""

import dataclasses
from collections.abc import Callable

import numpy as np
from pydrake.systems.framework import LeafSystem

from zmpwalk.models.contact import Sole
from zmpwalk.systems.pattern.com_pattern import ComPattern
from zmpwalk.systems.pattern.generators import METHODS, generate_pattern, reference_of
from zmpwalk.systems.pattern.lpm_plan import plan_walk
from zmpwalk.systems.pattern.lpm_planner import LpmPlanner
from zmpwalk.systems.pattern.planner_ports import WalkPlanner
from zmpwalk.systems.planning.contact_schedule import ContactSchedule
from zmpwalk.systems.planning.scenario import Scenario, ScenarioError

PLANNERS = ("lpm", "lipm", *METHODS)


class PatternPlanner(WalkPlanner):
    """Publishes a sampled CoM pattern (linear between samples) and its
    contact schedule; past the end it holds the last sample.

    .. pydrake_system::

        name: PatternPlanner
        output_ports:
        - com
        - com_v
        - com_a
        - zmp_ref
        - contact_schedule

    ``com`` is [x, y, z] (m) with z = ``com_height``, ``com_v`` and ``com_a``
    its rates (m/s, m/s^2; z rates 0), ``zmp_ref`` [x, y] (m),
    ``contact_schedule`` a ContactScheduleVector.

    Args:
        pattern: the CoM pattern.
        schedule: the contact schedule the pattern was generated on.
        com_height: z of the planned CoG (m).
    """

    def __init__(self, pattern: ComPattern, schedule: ContactSchedule, com_height):
        super().__init__()
        self._t = pattern.t
        self._com = (pattern.com, pattern.com_v, pattern.com_a)
        self._zmp_ref = pattern.zmp_ref
        self._DeclarePlannerOutputPorts(
            com_height,
            self._CalcHorizontalCom,
            self.CalcZmpReference,
            schedule,
            {self.time_ticket()},
        )

    def _interpolate(self, values, t, xy):
        xy[0] = np.interp(t, self._t, values[:, 0])
        xy[1] = np.interp(t, self._t, values[:, 1])

    def _CalcHorizontalCom(self, context, order, xy):
        self._interpolate(self._com[order], context.get_time(), xy)

    def CalcZmpReference(self, context, output):
        self._interpolate(self._zmp_ref, context.get_time(), output.get_mutable_value())


@dataclasses.dataclass
class SagittalPlan:
    """A planner system with what the walk needs to know of its plan.

    Args:
        system: LpmPlanner or PatternPlanner.
        schedule: its contact schedule.
        max_accel_jump: largest jump of the planned CoG acceleration across a
            phase switch (m/s^2).
        duration: the planned walk's length (s).
        sample: ``sample(t)`` is the plan at the times t (s, (M,)) as a
            ComPattern in x alone (arrays (M, 1)): the CoG, its rates and
            the ZMP, what the system publishes at those times.
    """

    system: LeafSystem
    schedule: ContactSchedule
    max_accel_jump: float
    duration: float
    sample: Callable[[np.ndarray], ComPattern]

    @property
    def switch_times(self) -> np.ndarray:
        """The phase switches (s)."""
        return np.array([p.t_start for p in self.schedule.phases[1:]])


def MakeSagittalPlan(scenario: Scenario, planner: str, sole: Sole):
    """The planner ``planner`` (one of PLANNERS) for a sagittal scenario.

    ``lpm`` and ``lipm`` are Shibuya's planner: ``lpm`` needs the scenario's
    ``lpm`` section, ``lipm`` plans the same steps with plain LIPM and
    instantaneous support exchange. The generators plan on the scenario's
    ZMP reference (an LPM scenario's double support from its pendulum).
    ``sole`` is the robot's, where Shibuya's planner keeps the ZMP.
    """
    if planner not in PLANNERS:
        raise ScenarioError(f"planner '{planner}' is not one of {', '.join(PLANNERS)}")
    if planner in ("lpm", "lipm"):
        if planner == "lpm" and scenario.lpm is None:
            raise ScenarioError(
                f"scenario '{scenario.name}': field 'lpm': the lpm planner needs it"
            )
        if planner == "lipm":
            scenario = dataclasses.replace(
                scenario, lpm=None, stop=None, double_support=0.0
            )
        plan = plan_walk(scenario, sole)
        jumps = plan.accel_jumps()

        def sample(t):
            x, xd, xdd, zmp = (v[:, None] for v in plan.Evaluate(t))
            return ComPattern(np.asarray(t, dtype=float), zmp, x, xd, xdd)

        return SagittalPlan(
            LpmPlanner(plan),
            plan.schedule,
            float(jumps.max()) if len(jumps) else 0.0,
            plan.duration,
            sample,
        )
    reference = reference_of(scenario)
    pattern = generate_pattern(
        scenario, planner, reference=reference, repeats=1
    ).pattern
    schedule = reference.schedule
    # Sampled jump: the acceleration one sample after each switch minus one
    # sample before.
    switches = np.array([p.t_start for p in schedule.phases[1:]])
    dt = pattern.dt
    after = np.interp(switches + dt, pattern.t, pattern.com_a[:, 0])
    before = np.interp(switches - dt, pattern.t, pattern.com_a[:, 0])

    def sample(t):
        # The planner's linear interpolation, clamped past the end.
        x = [
            np.interp(t, pattern.t, values[:, 0])[:, None]
            for values in (pattern.zmp_ref, pattern.com, pattern.com_v, pattern.com_a)
        ]
        return ComPattern(np.asarray(t, dtype=float), *x)

    return SagittalPlan(
        PatternPlanner(pattern, schedule, scenario.com_height),
        schedule,
        float(np.abs(after - before).max()),
        schedule.duration,
        sample,
    )
