"""Online step adjustment: move the next footstep so the DCM is captured.

The walk's plan (ZMP reference, CoM, feet, contact schedule) stays as it was
planned; the adjuster re-plans the *deviation* from it on the LIPM
(``capture_step``) and adds it: the CoM request c + dc, the ZMP reference
p + dp, and each foot's offset from its planned place. Each tick
(``period``):

1. e = xi_est - xi_plan, the estimated DCM against the plan's. An axis
   engages when e leaves the adjusted plan's own deviation dxi by more than
   ``deadband`` (what the stabilizer can take stays with it), and
   disengages within half of it.
2. While engaged, the next step that may still change (its swing more than
   ``freeze_time`` from touchdown, or about to start) lands where it
   captures e. The adjusted plan's DCM is the bounded LIPM solution of its
   ZMP offset, dxi(t) = w int_t^inf e^{-w(s-t)} dp(s) ds, with dp the feet's
   offsets weighted as the plan weighs the feet and the steps after this
   one going home; it is affine in the landing offset D, and the one D with
   dxi = e is the capture (any other leaves the LIPM's deviation
   unbounded). The ankle goes first: a ZMP offset u on the stance sole
   until touchdown moves the DCM by (1 - e^{-wT}) u, so the step takes only
   what u can't inside the sole (``StepBounds.ankle_room``). The landing is
   clipped to ``StepBounds`` (reach, no crossing, stance width); what a
   clipped step leaves goes to the next one.
3. The swing foot's offset follows the landing along a minimum-jerk quintic
   re-planned from its position, velocity and acceleration (C2), reaching
   it ``freeze_time`` before touchdown, so the sole comes down still. A
   swing foot that comes down early (its F/T sensor loaded after it lifted:
   the stance sole tipped) stays where it is.
4. dxi is recomputed, and the CoM request follows it, dc' = -w (dc - dxi),
   continuous however the landing moves.

What is planned offline, after a re-plan:

- the contact schedule, the log's ``phase``, ``steps_completed`` and the
  run's end: the plan's timing and number of steps are kept, so they hold;
- the multibody correction of the ZMP reference, the planned foot shares
  and the compliance feed-forward: a plan moved by a constant is the
  planned one translated, for which they hold as planned; the adjuster's
  plan is translated step by step (``home_share``), so they are off only
  by the change of the feet's relative placement, and are kept, not
  recomputed;
- the joint references: ``AdjustedJointPattern`` re-solves the whole-body
  IK for the adjusted CoM and feet and adds the change to the planned
  references (the feed-forward stays on);
- the IMU's planned acceleration (taken out of the accelerometer): the
  plan's, without the deviation's own, dc'' = w^2 (dc - dp).
"""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem

from zmpwalk.systems.planning.capture_step import bounded_dcm, retarget_quintic
from zmpwalk.systems.planning.contact_schedule import SINGLE, STAND
from zmpwalk.systems.planning.zmp_reference import DeclareZmpRefOutputPort

SIDES = ("right", "left")  # the order of the feet's weights and offsets
# The swing foot's state in its single support: on the ground still (0),
# in the air, down early.
AIRBORNE, DOWN_EARLY = 0.5, 1.0
PLAN_HORIZON = 3.0  # s, of the adjusted plan's DCM: e^{-w 3 s} < 1e-4

# The deviation port's entries, by name.
DEVIATION_FIELDS = (
    "com_x",
    "com_y",
    "dcm_x",
    "dcm_y",
    "zmp_x",
    "zmp_y",
    "landing_x",
    "landing_y",
)


def _weights(phase, point):
    """[right, left] weights that make ``point`` from the phase's feet."""
    if np.allclose(point, phase.right, atol=1e-9):
        return np.array([1.0, 0.0])
    if np.allclose(point, phase.left, atol=1e-9):
        return np.array([0.0, 1.0])
    return np.array([0.5, 0.5])


class StepAdjuster(LeafSystem):
    """The plan plus the deviation that captures the DCM (module docstring).

    .. pydrake_system::

        name: StepAdjuster
        input_ports:
        - dcm_estimate
        - foot_normal_forces
        output_ports:
        - zmp_ref
        - com_ref
        - right_foot
        - left_foot
        - footholds
        - adjusting
        - deviation

    ``dcm_estimate`` is the DCM [x, y] (m); ``foot_normal_forces`` the
    F/T sensors' [right, left] (N): a swing foot that carries
    ``touchdown_force`` is down, and stays where it landed. ``zmp_ref`` [x, y] and
    ``com_ref`` [x, y, z] (m) are the plan's plus dp and dc; ``right_foot``
    and ``left_foot`` [x, y, z] (m) the planned feet plus their offsets;
    ``footholds`` [right x, y, left x, y] (m) the feet's ground points (the
    DCM estimator's input); ``adjusting`` is 1 while the deviation is not
    zero; ``deviation`` is DEVIATION_FIELDS (m): dc, dxi, dp and the
    next landing's offset. Outputs depend on the state and the time only.

    Args:
        schedule: the walk's ContactSchedule.
        plan: the planned samples at ``period``: ``zmp`` (M, 2), ``com``
            (M, 3), ``com_v`` (M, 2), ``feet`` {side: (M, 3)}.
        omega: 1/s, sqrt(g / z_c).
        bounds: StepBounds.
        params: StepAdjustmentParams.
        touchdown_force: N.
        period: s; start_time: s, when the DCM estimate is trusted.
    """

    def __init__(
        self,
        schedule,
        plan,
        omega,
        bounds,
        params,
        touchdown_force,
        *,
        period,
        start_time,
    ):
        super().__init__()
        self._touchdown_force = touchdown_force
        self._phases = schedule.phases
        self._omega, self._bounds, self._params = omega, bounds, params
        self._period, self._start_time = period, start_time
        self._zmp, self._com = plan["zmp"], plan["com"]
        self._xi = plan["com"][:, :2] + plan["com_v"] / omega
        self._feet = np.stack([plan["feet"][side] for side in SIDES], axis=1)
        t = period * np.arange(len(self._zmp))
        self._phase_of = schedule.phase_index(t)
        self._ends = [
            (_weights(p, p.zmp_start), _weights(p, p.zmp_end)) for p in self._phases
        ]
        self._last = len(t) - 1
        self._com_decay = np.exp(-omega * period)
        # [dc, dxi, dp, rest right, rest left, swing p, v, a, landing] (2
        # each), engaged (x, y), the swing foot's state, the sample they are
        # of (whose phase says which foot the swing offset is of).
        self._state = self.DeclareDiscreteState(22)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._Update)
        self._dcm_port = self.DeclareVectorInputPort("dcm_estimate", 2)
        self._forces_port = self.DeclareVectorInputPort("foot_normal_forces", 2)
        ticket = {self.time_ticket(), self.xd_ticket()}
        self._zmp_port = DeclareZmpRefOutputPort(self, self._CalcZmp, ticket)
        declare = self.DeclareVectorOutputPort
        self._com_port = declare("com_ref", BasicVector(3), self._CalcCom, ticket)
        self._foot_ports = {
            side: declare(f"{side}_foot", BasicVector(3), self._FootCalc(i), ticket)
            for i, side in enumerate(SIDES)
        }
        self._footholds_port = declare(
            "footholds", BasicVector(4), self._CalcFootholds, ticket
        )
        self._adjusting_port = declare(
            "adjusting", BasicVector(1), self._CalcAdjusting, ticket
        )
        self._deviation_port = declare(
            "deviation", BasicVector(len(DEVIATION_FIELDS)), self._CalcDeviation, ticket
        )

    def get_dcm_estimate_input_port(self):
        return self._dcm_port

    def get_foot_normal_forces_input_port(self):
        return self._forces_port

    def get_zmp_ref_output_port(self):
        return self._zmp_port

    def get_com_ref_output_port(self):
        return self._com_port

    def get_foot_output_port(self, side):
        return self._foot_ports[side]

    def get_footholds_output_port(self):
        return self._footholds_port

    def get_adjusting_output_port(self):
        return self._adjusting_port

    def get_deviation_output_port(self):
        return self._deviation_port

    # Outputs -------------------------------------------------------------
    def _sample(self, context):
        """(the plan's sample now, the state). Between a tick's updates the
        state is the last tick's: the plan now plus the last offsets, as
        continuous as the offsets are, and exactly the plan when they are
        zero."""
        k = min(int(round(context.get_time() / self._period)), self._last)
        return k, context.get_discrete_state(self._state).get_value()

    def _CalcZmp(self, context, output):
        k, s = self._sample(context)
        output.SetFromVector(self._zmp[k] + s[4:6])

    def _CalcCom(self, context, output):
        k, s = self._sample(context)
        com = self._com[k].copy()
        com[:2] += s[0:2]
        output.SetFromVector(com)

    def _foot_offsets(self, s):
        """Each foot's offset, the swing foot's in the state's phase."""
        offsets = s[6:10].reshape(2, 2).copy()
        phase = self._phases[self._phase_of[int(s[21])]]
        if phase.kind == SINGLE:
            offsets[SIDES.index(phase.swing)] = s[10:12]
        return offsets

    def _FootCalc(self, i):
        def calc(context, output):
            k, s = self._sample(context)
            foot = self._feet[k, i].copy()
            foot[:2] += self._foot_offsets(s)[i]
            output.SetFromVector(foot)

        return calc

    def _CalcFootholds(self, context, output):
        k, s = self._sample(context)
        output.SetFromVector((self._feet[k, :, :2] + self._foot_offsets(s)).ravel())

    def _CalcAdjusting(self, context, output):
        _, s = self._sample(context)
        output.SetAtIndex(0, float(np.any(s[:18] != 0.0)))

    def _CalcDeviation(self, context, output):
        _, s = self._sample(context)
        output.SetFromVector(np.concatenate([s[0:6], s[16:18]]))

    # Update --------------------------------------------------------------
    def _Update(self, context, discrete_state):
        k = min(int(round(context.get_time() / self._period)), self._last)
        if k == 0:
            return
        s = context.get_discrete_state(self._state).get_value().copy()
        s[21] = k
        dc, dxi, dp = s[0:2], s[2:4], s[4:6]
        rest = s[6:10].reshape(2, 2)
        swing, landing, engaged = s[10:16].reshape(3, 2), s[16:18], s[18:20]
        t = k * self._period
        error = np.zeros(2)
        if t >= self._start_time:
            error = self._dcm_port.Eval(context) - self._xi[k - 1]
        # Each axis engages on its own: a lateral push moves no step along x.
        residual = np.abs(error - dxi)
        band = self._params.deadband
        engaged[(engaged > 0.0) & (residual < 0.5 * band)] = 0.0
        engaged[residual > band] = 1.0
        if not engaged.any() and not s[:21].any():
            discrete_state.get_mutable_vector(self._state).SetFromVector(s)
            return  # on the plan: nothing to do
        i_before, i = self._phase_of[k - 1], self._phase_of[k]
        phase = self._phases[i]
        if i != i_before:
            before = self._phases[i_before]
            if before.kind == SINGLE:  # touchdown: the next step heads home
                rest[SIDES.index(before.swing)] = landing
                swing[:] = 0.0
                landing *= self._params.home_share
                s[20] = 0.0
            if phase.kind == SINGLE:  # lift-off
                swing[0] = rest[SIDES.index(phase.swing)]
        dp[:] = self._zmp_offset(i, t, rest)
        step = self._next_step(i, t)
        if step is not None and engaged.any() and s[20] != DOWN_EARLY:
            capture = self._landing(step, i, t, dc, dxi, error, rest)
            landing[:] = np.where(engaged > 0.0, capture, landing)
        if phase.kind == SINGLE:
            side = SIDES.index(phase.swing)
            loaded = self._forces_port.Eval(context)[side] > self._touchdown_force
            if s[20] == 0.0 and not loaded:
                s[20] = AIRBORNE
            elif s[20] == AIRBORNE and loaded:
                # Down early (the stance sole tipped): the foot stays where
                # it is, the plan's swing path and all.
                s[20] = DOWN_EARLY
                landing[:] = self._feet[k - 1, side, :2] + swing[0] - phase.swing_goal
            if s[20] == DOWN_EARLY:
                swing[0] = landing + phase.swing_goal - self._feet[k, side, :2]
                swing[1:] = 0.0
            else:
                remaining = phase.t_end - self._params.freeze_time - (t - self._period)
                swing[:] = retarget_quintic(*swing, landing, remaining, self._period)
        # The adjusted plan's DCM: bounded, at rest over the ZMP at the horizon.
        segments = self._plan_segments(i, t, rest, landing)
        dxi[:] = bounded_dcm(segments, self._omega, segments[-1][2])
        # The CoM follows the DCM, c' = -w (c - xi), xi held over the tick.
        dc[:] = dxi + (dc - dxi) * self._com_decay
        if np.abs(s[:18]).max() < 2e-4 and not engaged.any():
            s[:21] = 0.0  # back on the plan
        discrete_state.get_mutable_vector(self._state).SetFromVector(s)

    def _zmp_offset(self, i, t, offsets):
        """dp now: the feet's offsets weighted as the plan weighs the feet."""
        phase = self._phases[i]
        w0, w1 = self._ends[i]
        progress = min(max((t - phase.t_start) / phase.duration, 0.0), 1.0)
        return ((1.0 - progress) * w0 + progress * w1) @ offsets

    def _plan_segments(self, i, t, rest, landing):
        """The ZMP offset of the adjusted plan from ``t`` (in phase ``i``) to
        PLAN_HORIZON on, as (duration, p0, p1) segments: the feet where they
        rest, the next step at ``landing``, each step after it at
        ``home_share`` of the one before (home geometrically)."""
        phases, offsets = self._phases, rest.copy()
        current = i if phases[i].kind == SINGLE else self._next_step(i, t)
        now = self._zmp_offset(i, t, offsets)
        segments = [(phases[i].t_end - t, now, self._ends[i][1] @ offsets)]
        offset = landing.copy()  # of the next step to land
        for n in range(i + 1, len(phases)):
            if phases[n].t_start > t + PLAN_HORIZON:
                break
            if (
                phases[n - 1].kind == SINGLE
                and current is not None
                and n - 1 >= current
            ):
                offsets[SIDES.index(phases[n - 1].swing)] = offset
                offset = offset * self._params.home_share
            w0, w1 = self._ends[n]
            segments.append((phases[n].duration, w0 @ offsets, w1 @ offsets))
        return segments

    def _next_step(self, i, t):
        """The index of the step whose landing may still move, or None."""
        phase = self._phases[i]
        if phase.kind == SINGLE:
            return i if phase.t_end - t > self._params.freeze_time else None
        if phase.kind != STAND and i + 1 < len(self._phases):
            if self._phases[i + 1].kind == SINGLE:
                return i + 1
        return None

    def _landing(self, j, i, t, dc, dxi, error, rest):
        """The landing offset D of step ``j`` (now in phase ``i`` at ``t``)
        that captures the measured DCM deviation ``error``, clipped to the
        step bounds: the adjusted plan's DCM, with the steps after ``j``
        going home, is affine in D, and it is ``error`` for one D, the only
        D after which the LIPM's deviation stays bounded."""

        def plan_dcm(offset):
            segments = self._plan_segments(i, t, rest, offset)
            return bounded_dcm(segments, self._omega, segments[-1][2])

        base = plan_dcm(np.zeros(2))
        slope = plan_dcm(np.ones(2)) - base
        step = self._phases[j]
        if abs(slope[0]) < 1e-6:  # no support on it within the horizon
            return rest[SIDES.index(step.swing)].copy()
        # The ankle first: a ZMP offset u held on the stance sole until
        # touchdown moves the DCM by (1 - e^{-w T}) u, seen from now; the
        # step takes what u can't inside the sole (a margin in). After the
        # last step the stand lasts: a DCM anywhere over both soles is
        # captured there, so only what leaves them moves that step.
        back, front, lateral = self._bounds.ankle_room
        last = not any(p.kind == SINGLE for p in self._phases[j + 1 :])
        if last:
            share, lateral = 1.0, self._bounds.stand_lateral
        else:
            share = 1.0 - np.exp(-self._omega * (step.t_end - t))
        ankle = np.clip((error - base) / share, [-back, -lateral], [front, lateral])
        touchdown = min(int(round(step.t_end / self._period)), self._last)
        com = self._com[touchdown, :2] + dc
        offset = (error - share * ankle - base) / slope
        s = SIDES.index(step.swing)
        stance = getattr(step, SIDES[1 - s]) + rest[1 - s]
        goal = step.swing_goal
        landing = self._bounds.clip(goal + offset, goal, stance, s == 1, com)
        return landing - goal
