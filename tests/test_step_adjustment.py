"""The step adjustment: its LIPM arithmetic against the ODE, the swing
foot's re-planned quintic, the step bounds, and the StepAdjuster closed
around a LIPM, where a capture must hold exactly."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource, LinearSystem

from zmpwalk.systems.pattern.generators import sampled_generator
from zmpwalk.systems.planning.capture_step import (
    bounded_dcm,
    propagate_dcm,
    retarget_quintic,
)
from zmpwalk.systems.planning.contact_schedule import SINGLE
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.planning.step_adjuster import DEVIATION_FIELDS, StepAdjuster
from zmpwalk.systems.planning.step_limits import StepAdjustmentParams, StepBounds
from zmpwalk.systems.planning.swing_foot import sample_feet
from zmpwalk.systems.planning.zmp_reference import ZmpReference

OMEGA = math.sqrt(9.81 / 0.814)
PERIOD = 0.005


def _integrate_dcm(xi, segments, steps=20000):
    """xi' = w (xi - p) by RK4 over the ramps (duration, p0, p1)."""
    xi = float(xi)
    for duration, p0, p1 in segments:
        h = duration / steps
        for n in range(steps):
            s = n * h

            def f(s, x, p0=p0, p1=p1, duration=duration):
                return OMEGA * (x - (p0 + (p1 - p0) * s / duration))

            k1 = f(s, xi)
            k2 = f(s + h / 2, xi + h / 2 * k1)
            k3 = f(s + h / 2, xi + h / 2 * k2)
            k4 = f(s + h, xi + h * k3)
            xi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return xi


SEGMENTS = [(0.3, 0.02, 0.02), (0.1, 0.02, -0.05), (0.7, -0.05, -0.05)]


def test_propagate_dcm_is_the_ode_solution():
    """The closed form over ramps matches RK4 on xi' = w (xi - p)."""
    assert propagate_dcm(0.01, SEGMENTS, OMEGA) == pytest.approx(
        _integrate_dcm(0.01, SEGMENTS), abs=1e-9
    )


def test_bounded_dcm_inverts_propagate_and_rests_on_a_constant_zmp():
    """bounded_dcm is propagate_dcm solved backward, and over a constant
    ZMP the bounded DCM is the ZMP itself."""
    xi0 = bounded_dcm(SEGMENTS, OMEGA, 0.3)
    assert propagate_dcm(xi0, SEGMENTS, OMEGA) == pytest.approx(0.3, abs=1e-12)
    assert bounded_dcm([(0.5, 0.07, 0.07)], OMEGA, 0.07) == pytest.approx(0.07)


def _follow(goal_of_time, duration=0.6, period=PERIOD):
    p = v = a = np.zeros(1)
    path = [(p, v, a)]
    for n in range(int(round(duration / period))):
        t = n * period
        p, v, a = retarget_quintic(p, v, a, goal_of_time(t), duration - t, period)
        path.append((p, v, a))
    return np.array(path)[:, :, 0]


def test_quintic_held_goal_is_one_quintic_and_lands_at_rest():
    """A goal held still: the re-planned quintic is the minimum-jerk one
    from rest to rest (10 s^3 - 15 s^4 + 6 s^5), and ends at the goal with
    zero velocity and acceleration."""
    path = _follow(lambda t: np.array([0.2]))
    s = np.linspace(0.0, 1.0, len(path))
    np.testing.assert_allclose(
        path[:, 0], 0.2 * (10 * s**3 - 15 * s**4 + 6 * s**5), atol=1e-9
    )
    np.testing.assert_allclose(path[-1], [0.2, 0.0, 0.0], atol=1e-12)


def test_quintic_moved_goal_bends_the_path_without_jumps():
    """The goal jumps by 10 cm at mid-swing: position, velocity and
    acceleration change by no more than their rates allow in a tick (C2:
    no jump), and the foot still lands at rest on the new goal."""
    path = _follow(lambda t: np.array([0.2 if t < 0.3 else 0.3]))
    steps = np.abs(np.diff(path, axis=0))
    assert steps[:, 0].max() < 2.0 * PERIOD  # |v| < 2 m/s
    assert steps[:, 1].max() < 40.0 * PERIOD  # |a| < 40 m/s^2
    np.testing.assert_allclose(path[-1], [0.3, 0.0, 0.0], atol=1e-12)


BOUNDS = StepBounds(
    max_length=0.4,
    max_reach=0.15,
    min_width=0.16,
    max_width=0.35,
    ankle_room=(0, 0, 0),
    stand_lateral=0.0,
)


def test_bounds_refuse_a_crossing_and_keep_the_planned_landing():
    """A left foot asked to land across the stance (right) foot is put at
    the least stance width; a landing beyond the reach from the CoM is
    pulled in, but the planned landing always passes; a step too long is
    cut to max_length."""
    stance, com = np.array([0.0, -0.095]), np.array([0.0, 0.0])
    crossing = BOUNDS.clip([0.2, -0.2], [0.2, 0.095], stance, True, com)
    assert crossing[1] == pytest.approx(-0.095 + 0.16)
    assert crossing[0] == pytest.approx(0.2)
    reach = BOUNDS.clip([0.3, 0.095], [0.1, 0.095], stance, True, com)
    assert reach[0] == pytest.approx(0.15)  # the reach from the CoM
    planned = [0.2, 0.095]
    np.testing.assert_allclose(
        BOUNDS.clip(planned, planned, stance, True, com), planned
    )
    long = BOUNDS.clip([0.9, 0.095], [0.2, 0.095], stance, True, [0.5, 0.0])
    assert long[0] == pytest.approx(0.4)


ANKLE_ROOM = (0.1, 0.1, 0.05)  # m, the ZMP's room on the stance sole


class _Ankle(LeafSystem):
    """The stabilizer's part in the LIPM test: the ZMP is the adjusted
    reference plus the DCM feedback p += 2 (xi - xi_adjusted) (the DCM
    error decays at w), saturated to ANKLE_ROOM."""

    def __init__(self, xi_plan):
        super().__init__()
        self._xi_plan = xi_plan
        self._zmp = self.DeclareVectorInputPort("zmp_ref", 2)
        self._deviation = self.DeclareVectorInputPort("deviation", 8)
        self._xi = self.DeclareVectorInputPort("dcm", 2)
        self.DeclareVectorOutputPort("zmp", 2, self._calc)

    def _calc(self, context, output):
        k = min(int(round(context.get_time() / PERIOD)), len(self._xi_plan) - 1)
        adjusted = self._xi_plan[k] + self._deviation.Eval(context)[2:4]
        back, front, lateral = ANKLE_ROOM
        feedback = np.clip(
            2.0 * (self._xi.Eval(context) - adjusted),
            [-back, -lateral],
            [front, lateral],
        )
        output.SetFromVector(self._zmp.Eval(context) + feedback)


def _lipm_walk(kick, adjust=True, seconds=None):
    """kaynov-ten-steps planned on the LIPM (the exact convolution), walked
    by a LIPM c' = -w (c - xi), xi' = w (xi - p) with the ankle feedback of
    ``_Ankle`` on the StepAdjuster's reference, which reads the LIPM's DCM
    back, kicked at 6.9 s (mid single support) by a DCM jump ``kick`` (m);
    without ``adjust`` the steps stay the plan's (the ankle alone). Returns
    (the plan's DCM, the logged [t, c, xi, the adjuster's deviation])."""
    scenario = load_scenario("kaynov-ten-steps")
    reference = ZmpReference.FromScenario(scenario)
    t = reference.sample_times(PERIOD)
    zmp = reference.Evaluate(t)
    pattern = sampled_generator("convolution-exact", PERIOD, 0.814, 9.81)(t, zmp)
    com = np.column_stack([pattern.com, np.full(len(t), 0.814)])
    plan = dict(
        zmp=zmp,
        com=com,
        com_v=pattern.com_v,
        feet=sample_feet(reference.schedule, t),
    )
    xi_plan = com[:, :2] + pattern.com_v / OMEGA
    params = StepAdjustmentParams(deadband=1e9 if not adjust else 0.03)
    bounds = StepBounds(
        max_length=0.4,
        max_reach=0.2,
        min_width=0.16,
        max_width=0.35,
        ankle_room=ANKLE_ROOM,
        stand_lateral=0.1,
    )
    adjuster = StepAdjuster(
        reference.schedule,
        plan,
        OMEGA,
        bounds,
        params,
        1e9,
        period=PERIOD,
        start_time=0.0,
    )
    builder = DiagramBuilder()
    builder.AddSystem(adjuster)
    ankle = builder.AddSystem(_Ankle(xi_plan))
    w, I2, Z2 = OMEGA, np.eye(2), np.zeros((2, 2))
    A = np.block([[-w * I2, w * I2], [Z2, w * I2]])
    B = np.vstack([Z2, -w * I2])
    C = np.hstack([Z2, I2])
    lipm = builder.AddSystem(LinearSystem(A, B, C, np.zeros((2, 2))))
    forces = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(
        forces.get_output_port(), adjuster.get_foot_normal_forces_input_port()
    )
    builder.Connect(lipm.get_output_port(), adjuster.get_dcm_estimate_input_port())
    builder.Connect(adjuster.get_zmp_ref_output_port(), ankle.GetInputPort("zmp_ref"))
    builder.Connect(
        adjuster.get_deviation_output_port(), ankle.GetInputPort("deviation")
    )
    builder.Connect(lipm.get_output_port(), ankle.GetInputPort("dcm"))
    builder.Connect(ankle.get_output_port(), lipm.get_input_port())
    simulator = Simulator(builder.Build())
    context = simulator.get_mutable_context()
    t0 = 6.9
    k0 = int(round(t0 / PERIOD))
    context.SetTime(t0)
    lipm.GetMyMutableContextFromRoot(context).SetContinuousState(
        np.concatenate([com[k0, :2], xi_plan[k0] + kick])
    )
    simulator.Initialize()
    out = []
    end = seconds or reference.duration
    for time in np.arange(t0 + PERIOD, end, PERIOD):
        simulator.AdvanceTo(time)
        state = lipm.GetMyContextFromRoot(context).get_continuous_state_vector()
        deviation = adjuster.get_deviation_output_port().Eval(
            adjuster.GetMyContextFromRoot(context)
        )
        out.append((time, *state.CopyToVector(), *deviation))
    return xi_plan, np.array(out)


def test_a_kicked_lipm_is_captured_by_the_adjusted_steps():
    """A 0.35 m/s push mid single support (a 10 cm forward DCM jump, 2 cm
    lateral) is beyond the ankle's reach: with the plan's steps the LIPM's
    DCM is 30 cm off the plan 2 s later; with the adjusted steps it returns onto
    the plan, within 5 mm of its final DCM, after one longer step."""
    kick = np.array([0.10, 0.02])
    xi_plan, out = _lipm_walk(kick, adjust=False, seconds=9.0)
    k = int(round(out[-1, 0] / PERIOD))
    assert np.hypot(*(out[-1, 3:5] - xi_plan[k])) > 0.3
    xi_plan, out = _lipm_walk(kick)
    k = int(round(out[-1, 0] / PERIOD))
    np.testing.assert_allclose(out[-1, 3:5], xi_plan[k], atol=5e-3)
    landing = dict(zip(DEVIATION_FIELDS, out[:, 5:].T))
    assert np.max(landing["landing_x"]) > 0.1  # it stepped further


def test_no_deviation_moves_nothing():
    """The LIPM on its plan (no kick): the adjuster's deviation stays zero,
    so it changes no footstep and no reference."""
    _, out = _lipm_walk(np.zeros(2), seconds=9.0)
    assert np.max(np.abs(out[:, 5:])) == 0.0


def test_bad_params_are_refused():
    errors = []
    StepAdjustmentParams(deadband=-1.0, max_reach=0.0).check(
        lambda name, reason: errors.append(name)
    )
    assert errors == ["deadband", "max_reach"]


def test_schedule_singles_have_goals():
    """The schedule the adjuster reads gives every single support a goal."""
    scenario = load_scenario("kaynov-ten-steps")
    schedule = ZmpReference.FromScenario(scenario).schedule
    assert all(p.swing_goal is not None for p in schedule.phases if p.kind == SINGLE)
