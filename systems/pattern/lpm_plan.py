"""Shibuya's walk plan: LIPM single supports joined by LPM double supports.

Shibuya, Suzuki and Ohnishi, "Trajectory Planning of Biped Robot Using Linear
Pendulum Mode for Double Support Phase"; the pendulums and the corrected
equations are in ``lpm_pendulum``. ``plan_walk`` lays a sagittal scenario's
steps out as contact phases, each filled by closed-form CoG segments
(``lpm_segments``), and refuses a plan whose ZMP leaves the robot's sole.

- ``lpm`` mode: each double support is the LPM of eqs. 8-16 with alpha from
  the scenario; its duration T_d comes from eq. 12.
- ``lipm`` mode (the paper's comparison: no ``lpm`` section, double_support 0):
  alpha = 1 and the support is exchanged instantly, where the acceleration
  jumps from +w_s^2 S/2 to -w_s^2 S/2.

Start and end (not in the paper). The feet start together at x = 0, the CoG at
rest above them. Every single support keeps its duration T. In the first half
of the first one the ZMP makes a small C1 quintic excursion inside the sole
(-0.35 mm to +0.05 mm for Table III) that gives the CoG the mid-stance speed
w_s (alpha S/2) / sinh(w_s T/2) at the ankle; the second half is the periodic
LIPM from mid-stance. (Entering the periodic single support at -alpha S/2 with
its speed would need the convergent component x - x'/w_s at -alpha S, behind
the heel.) The closing step's single support mirrors this and ends at rest
above the feet. With ``stop: lpm`` the closing step is dropped: the walk ends
in the double support after the last step with the stop motion of
``lpm_stop`` (eqs. 17-19). Where the CoG stops its acceleration is still
-w_d^2 x_end; the ZMP then moves to the CoG, as a step (the paper's stop,
``stop_settle`` = 0) or a C1 blend in which the CoG comes back to rest at
x_end. The ZMP, so the CoG acceleration, is continuous everywhere else.
"""

from __future__ import annotations

import bisect
import typing

import numpy as np

from zmpwalk.models.contact import Sole, support_interval_margin
from zmpwalk.systems.pattern.lpm_pendulum import (
    double_support_time,
    in_stable_region,
    lpm_zmp,
    pendulum_point,
    periodic_speed,
)
from zmpwalk.systems.pattern.lpm_segments import (
    LipmSegment,
    LpmSegment,
    RestSegment,
    ZmpShiftSegment,
)
from zmpwalk.systems.pattern.lpm_stop import plan_stop, stop_crossing_alpha
from zmpwalk.systems.planning.contact_schedule import (
    DOUBLE,
    SINGLE,
    STAND,
    ContactSchedule,
    Phase,
)
from zmpwalk.systems.planning.footsteps import footstep_plan, initial_feet
from zmpwalk.systems.planning.scenario import Scenario


class PlanError(ValueError):
    """A walk this planner cannot make; the message is one line."""


class PlanSample(typing.NamedTuple):
    """Planned CoG x (m), x' (m/s), x'' (m/s^2) and ZMP x (m)."""

    x: np.ndarray
    xd: np.ndarray
    xdd: np.ndarray
    zmp: np.ndarray


def support_interval(phase: Phase, sole: Sole):
    """The support polygon of a phase along x, (x_min, x_max) in m."""
    if phase.kind == SINGLE:
        feet = [phase.right[0] if phase.swing == "left" else phase.left[0]]
    else:
        feet = [phase.left[0], phase.right[0]]
    return min(feet) - sole.heel, max(feet) + sole.toe


class WalkPlan:
    """A planned walk: its contact phases and the closed-form CoG and ZMP.

    Attributes:
        schedule: the ContactSchedule (phases with feet, swing and ZMP ends).
        mode: ``lpm`` or ``lipm``. alpha: Shibuya's alpha (1 for lipm).
        stride: S (m). com_height: z_s (m). gravity: g (m/s^2).
        double_support_time: T_d (s), 0 for lipm.
        pendulum_height: h_d (m), None for lipm.
        switch_times: the phase switches (s).
        stop: the StopMotion, or None. sole: the robot's Sole.
    """

    def __init__(
        self,
        schedule,
        segments,
        *,
        mode,
        alpha,
        stride,
        com_height,
        gravity,
        double_support_time,
        pendulum_height,
        stop,
        sole,
    ):
        self.schedule, self._segments = schedule, segments
        self._starts = [seg.t0 for seg in segments]
        self.mode, self.alpha, self.stride = mode, alpha, stride
        self.com_height, self.gravity = com_height, gravity
        self.double_support_time = double_support_time
        self.pendulum_height, self.stop, self.sole = pendulum_height, stop, sole
        self.switch_times = np.array([p.t_start for p in schedule.phases[1:]])

    @property
    def duration(self) -> float:
        return self.schedule.duration

    @property
    def segment_breaks(self) -> np.ndarray:
        """Times (s) where the CoG closed form changes, phase switches included."""
        return np.array(self._starts[1:])

    def Evaluate(self, t) -> PlanSample:
        """CoG x, x', x'' and ZMP x at time(s) t (vectorised; clamped to the plan)."""
        t = np.clip(np.asarray(t, dtype=float), 0.0, self.duration)
        if t.ndim == 0:
            k = max(bisect.bisect_right(self._starts, float(t)) - 1, 0)
            seg = self._segments[k]
            return PlanSample(*(float(v) for v in seg.evaluate(float(t) - seg.t0)))
        index = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, None)
        out = np.empty((4,) + t.shape)
        # Not np.unique, which imports numpy.ma on its first call (0.08 s).
        for k in np.flatnonzero(np.bincount(index)):
            mask = index == k
            seg = self._segments[k]
            out[:, mask] = seg.evaluate(t[mask] - seg.t0)
        return PlanSample(*out)

    def zmp_margin(self, samples: int = 40001) -> float:
        """The smallest signed distance (m) of the planned ZMP to the ends of
        the current phase's support interval, at ``samples`` evenly spaced
        times over the plan (negative: outside)."""
        t = np.linspace(0.0, self.duration, samples)
        phases = self.schedule.phases
        bounds = np.array([support_interval(p, self.sole) for p in phases])
        low, high = bounds[self.schedule.phase_index(t)].T
        return float(np.min(support_interval_margin(self.Evaluate(t).zmp, low, high)))

    def accel_jumps(self, times=None) -> np.ndarray:
        """|x''(t+) - x''(t-)| (m/s^2) at ``times``, segment breaks after t = 0
        (default: switch_times)."""
        times = self.switch_times if times is None else times
        jumps = []
        for t in times:
            k = max(bisect.bisect_right(self._starts, t) - 1, 1)
            before, after = self._segments[k - 1], self._segments[k]
            a_minus = before.evaluate(before.duration)[2]
            jumps.append(abs(after.evaluate(0.0)[2] - a_minus))
        return np.array(jumps)


def _walk_steps(s: Scenario):
    """The steps to plan and the stride; drops the closing step of a stop."""
    if s.foot_separation != 0.0:
        raise PlanError(
            f"scenario '{s.name}': the LPM planner is sagittal "
            f"(foot_separation must be 0, got {s.foot_separation})"
        )
    steps = footstep_plan(s)
    closing = steps[-1].goal[0] == steps[-1].stance[0]
    if s.stop == "lpm" and closing and len(steps) > 1:
        steps = steps[:-1]  # The walk ends in the stop double support.
    elif s.stop is None and (not closing or len(steps) < 2):
        raise PlanError(
            f"scenario '{s.name}': without a stop the walk must end "
            "with a closing step that brings the feet together"
        )
    ankles = [step.stance[0] for step in steps]
    if s.stop == "lpm":
        ankles.append(steps[-1].goal[0])
    strides = np.diff(ankles)
    if not (strides[0] > 0.0 and np.allclose(strides, strides[0], atol=1e-12)):
        raise PlanError(
            f"scenario '{s.name}': the LPM planner needs equal forward "
            f"strides, got {np.round(strides, 6).tolist()}"
        )
    return steps, float(strides[0])


def _periodic_gait(s: Scenario, stride: float, alpha: float):
    """w_s (1/s); alpha S/2 (m), the CoG travel on each side of the ankle
    (eq. 13); the CoG speed at the switches (m/s); and x0 (m), the CoG from
    P_d entering a double support."""
    omega_s = np.sqrt(s.gravity / s.com_height)
    half = 0.5 * alpha * stride
    speed = periodic_speed(half, omega_s, s.single_support)
    return omega_s, half, speed, -0.5 * (1.0 - alpha) * stride


def _lpm_double_support(s: Scenario, stride: float):
    """The periodic LPM double support of an ``lpm`` scenario (eqs. 11-14):
    P_d (x, z) from the back ankle, h_d (m), w_d (1/s) and T_d (s)."""
    z = s.com_height
    _, half, speed, x0 = _periodic_gait(s, stride, s.lpm.alpha)
    p_d = pendulum_point((0.0, 0.0), (half, z), (stride, 0.0), (stride - half, z))
    h_d = float(p_d[1] - z)  # eq. 14
    omega_d = np.sqrt(s.gravity / h_d)  # corrected eq. 11
    return p_d, h_d, omega_d, float(double_support_time(x0, speed, -x0, speed, omega_d))


def scenario_double_support_time(scenario: Scenario) -> float:
    """T_d (s) of an ``lpm`` scenario's double supports (corrected eq. 12).

    It depends on the pendulum alone, not on the sole, so the ZMP reference
    of the other pattern generators can use it for any robot.
    """
    _, stride = _walk_steps(scenario)
    return _lpm_double_support(scenario, stride)[3]


class _Timeline:
    """Appends contact phases, each filled by CoG segments (zero-length skipped)."""

    def __init__(self, feet):
        self.feet, self.phases, self.segments, self.t = feet, [], [], 0.0

    def add(self, kind, zmp_start, zmp_end, pieces, step=None):
        t0 = self.t
        for segment, duration, *args in pieces:
            if duration > 0.0:
                self.segments.append(segment(self.t, duration, *args))
                self.t += duration
        if self.t > t0:
            swing = {}
            if step is not None:
                swing = dict(
                    swing=step.swing, swing_start=step.start, swing_goal=step.goal
                )
            feet = (self.feet["left"].copy(), self.feet["right"].copy())
            zmp = (np.array([zmp_start, 0.0]), np.array([zmp_end, 0.0]))
            self.phases.append(Phase(kind, t0, self.t, *feet, *zmp, **swing))


def plan_walk(scenario: Scenario, sole: Sole, stop_settle: float = 0.0) -> WalkPlan:
    """Plans a scenario's walk with LIPM + LPM (or plain LIPM).

    Args:
        scenario: a sagittal scenario with equal strides; ``lpm`` selects LPM
            double supports, otherwise ``double_support`` must be 0.
        sole: the robot's sole (``zmpwalk.models.planar10.SOLE``); the ZMP
            must stay between its heel and toe.
        stop_settle: with ``stop: lpm``, time (s) over which the ZMP moves to
            the stopped CoG, within ``final_stand`` (0: at once, as the paper).

    Raises:
        PlanError: for walks outside this method, or a ZMP outside the sole.
        StopError: for a stop that would put the ZMP past the front toe.
    """
    s = scenario
    steps, stride = _walk_steps(s)
    lpm = s.lpm is not None
    if not lpm and s.double_support != 0.0:
        raise PlanError(
            f"scenario '{s.name}': plain LIPM exchanges the support "
            "at once; set double_support: 0 or add an 'lpm' section"
        )
    if s.stop == "lpm" and not 0.0 <= stop_settle <= s.final_stand:
        raise PlanError(
            f"scenario '{s.name}': stop_settle {stop_settle} s must "
            f"lie in [0, final_stand = {s.final_stand}] s"
        )
    alpha = s.lpm.alpha if lpm else 1.0
    z, g, T = s.com_height, s.gravity, s.single_support
    omega_s, half, speed, x0 = _periodic_gait(s, stride, alpha)
    mid_speed = omega_s * half / np.sinh(0.5 * omega_s * T)
    h_d = t_d = omega_d = None
    if lpm:
        p_d, h_d, omega_d, t_d = _lpm_double_support(s, stride)
        p1, p2 = (half, z), (stride - half, z)
        if not in_stable_region(p_d, p1, p2, (-sole.heel, 0), (stride + sole.toe, 0)):
            raise PlanError(f"scenario '{s.name}': P_d {p_d} outside eq. 16's region")

    line = _Timeline(initial_feet(s))
    line.add(STAND, 0.0, 0.0, [(RestSegment, s.initial_stand, 0.0)])
    stop = None
    for i, step in enumerate(steps):
        a, last = step.stance[0], i == len(steps) - 1
        lipm_half = 0.5 * T
        if i == 0:  # from rest above the feet to mid-stance, then the LIPM
            pieces = [
                (ZmpShiftSegment, lipm_half, omega_s, a, 0.0, a, a, a, mid_speed),
                (LipmSegment, lipm_half, a, 0.0, half, omega_s),
            ]
        elif last and s.stop is None:  # the LIPM to mid-stance, then to rest
            pieces = [
                (LipmSegment, lipm_half, a, -half, 0.0, omega_s),
                (ZmpShiftSegment, lipm_half, omega_s, a, mid_speed, a, a, a, 0.0),
            ]
        else:
            pieces = [(LipmSegment, T, a, -half, half, omega_s)]
        line.add(SINGLE, a, a, pieces, step)
        line.feet[step.swing] = step.goal
        pivot = a + 0.5 * stride
        lpm_args = (pivot, z, h_d, x0, speed, omega_d)
        if not last and lpm:
            line.add(DOUBLE, a, a + stride, [(LpmSegment, t_d, *lpm_args)])
        elif last and s.stop == "lpm":
            limit = stop_crossing_alpha(stride, T, z, g, toe=sole.toe)
            stop = plan_stop(
                pivot, z, h_d, stride, sole.toe, line.t, x0, speed, g, s.name, limit
            )
            end = stop.com_stop
            zmp_stop = lpm_zmp(end, pivot, z, h_d)
            swing = stop.t_stop - stop.t_begin
            line.add(DOUBLE, a, zmp_stop, [(LpmSegment, swing, *lpm_args)])
            settle = (ZmpShiftSegment, stop_settle, omega_s, end, 0.0, zmp_stop)
            line.add(
                STAND,
                zmp_stop if stop_settle else end,
                end,
                [
                    (*settle, end, end, 0.0),
                    (RestSegment, s.final_stand - stop_settle, end),
                ],
            )
        elif last:
            line.add(STAND, a, a, [(RestSegment, s.final_stand, a)])

    plan = WalkPlan(
        ContactSchedule(line.phases),
        line.segments,
        mode="lpm" if lpm else "lipm",
        alpha=alpha,
        stride=stride,
        com_height=z,
        gravity=g,
        double_support_time=t_d or 0.0,
        pendulum_height=h_d,
        stop=stop,
        sole=sole,
    )
    _check_support(plan, s.name)
    return plan


def _check_support(plan: WalkPlan, name: str, samples: int = 201):
    """Refuses a plan whose ZMP leaves a phase's support polygon."""
    for seg in plan._segments:
        phase = plan.schedule.phase_at(seg.t0 + 0.5 * seg.duration)
        low, high = support_interval(phase, plan.sole)
        zmp = seg.evaluate(np.linspace(0.0, seg.duration, samples))[3]
        if zmp.min() < low - 1e-12 or zmp.max() > high + 1e-12:
            raise PlanError(
                f"scenario '{name}': planned ZMP reaches [{zmp.min():.4f}, "
                f"{zmp.max():.4f}] m at t = {seg.t0:.3f}-{seg.t0 + seg.duration:.3f}"
                f" s, outside the support [{low:.4f}, {high:.4f}] m"
            )
