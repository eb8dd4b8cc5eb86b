"""Tests of the capture limits (zmpwalk.models.capture_limits): the closed
forms against the LIPM's CoM equation integrated numerically, their impulse
limit, the N-step sum against its geometric closed form and Koolen's
recursion, the humanoid's and JVRC-1's figures, and the derived step
limits."""

import math

import numpy as np
import pytest
from renamed_robot import write_renamed_robot
from scipy.integrate import solve_ivp

from zmpwalk.models.capture_limits import (
    STANCE_CLEARANCE,
    STEP_REACH_MARGIN,
    SWING_FOOT_SPEED,
    DeriveCaptureLimits,
    DeriveStepLimits,
    capture_impulse,
    lipm_omega,
    push_factor,
    step_reach,
)
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.models.robot_file import builtin_robots, load_robot_file
from zmpwalk.systems.planning.swing_foot import swing_foot_position

MASS, COM_HEIGHT, G = 58.0, 0.814, 9.81  # the HRP-2 class humanoid's
OMEGA = math.sqrt(G / COM_HEIGHT)
TOE, HEEL = 0.12, 0.12  # m, its sole from the ankle
TOLERANCES = dict(rtol=1e-10, atol=1e-12)


def _survives(impulse, duration, xi0=0.0, steps=0, step_length=0.0, step_time=1.0):
    """Whether the CoM of ẍ = ω² (x − p) + F / m, at rest at ``xi0`` (m),
    comes to rest on its feet after a constant push F = impulse / duration
    on [0, duration]. The CoP stays at the stance foot's toe until the push
    is over and the ``steps`` landings, each ``step_length`` ahead of the
    last, every ``step_time`` from the push, have happened; then it follows
    the DCM, clamped to the last foot, for 3 s."""
    force = impulse / duration
    landings = [k * step_time for k in range(1, steps + 1)]
    t_final = max(duration, landings[-1] if landings else 0.0)
    times = sorted({0.0, duration, *landings, t_final})
    y = np.array([xi0, 0.0])
    for start, end in zip(times[:-1], times[1:]):
        toe = TOE + step_length * sum(t <= start for t in landings)
        pushed = force if start < duration else 0.0

        def rhs(t, y, toe=toe, pushed=pushed):
            return [y[1], OMEGA**2 * (y[0] - toe) + pushed / MASS]

        y = solve_ivp(rhs, (start, end), y, **TOLERANCES).y[:, -1]
    foot = step_length * steps

    def standing(t, y):
        p = np.clip(y[0] + y[1] / OMEGA, foot - HEEL, foot + TOE)
        return [y[1], OMEGA**2 * (y[0] - p)]

    x, v = solve_ivp(standing, (t_final, t_final + 3.0), y, **TOLERANCES).y[:, -1]
    return abs(v) < 1e-3 and foot - HEEL <= x <= foot + TOE


@pytest.mark.parametrize(
    "duration, xi0, steps, step_time",
    [
        (0.1, 0.0, 0, None),  # the standing limit of a 0.1 s push
        (0.1, 0.03, 0, None),  # the DCM 3 cm ahead (a model error)
        (0.002, 0.0, 0, None),  # nearly an impulse
        (0.4, -0.02, 0, None),
        (0.1, 0.0, 1, 0.5),  # one step, standing
        (0.1, 0.0, 2, 0.35),
        (0.1, 0.0, 3, 0.4),
        (0.7, 0.0, 1, 0.5),  # the push outlasts the step
    ],
)
def test_closed_form_splits_survival_from_falling(duration, xi0, steps, step_time):
    """On the CoM's own equation integrated numerically, with the CoP held
    at the toe: a push of 0.995 J_N is survived and one of 1.005 J_N is
    not, J_N = m ω d_N · ωT / (1 − e^(−ωT)), d_N = (toe − ξ₀) + ℓ Σ
    e^(−iωΔt), with and without steps."""
    step_length = 0.4 if steps else 0.0
    reach = step_reach(TOE - xi0, step_length, step_time or 1.0, OMEGA, steps)
    limit = capture_impulse(MASS, OMEGA, reach, duration)
    args = (duration, xi0, steps, step_length, step_time or 1.0)
    assert _survives(0.995 * limit, *args)
    assert not _survives(1.005 * limit, *args)


def test_an_impulse_moves_the_dcm_by_j_over_m_omega():
    """T -> 0: the factor ωT / (1 − e^(−ωT)) tends to 1 like 1 + ωT/2 and
    the limit to m ω (x_e − ξ₀); at T = 0.1 s and ω = 3.47 1/s it is
    1.18 (issue 22's)."""
    assert push_factor(OMEGA, 0.0) == 1.0
    for T in (1e-3, 1e-5, 1e-8):
        x = OMEGA * T
        assert push_factor(OMEGA, T) == pytest.approx(1 + x / 2 + x**2 / 12, rel=1e-9)
    assert capture_impulse(MASS, OMEGA, TOE, 1e-9) == pytest.approx(
        MASS * OMEGA * TOE, rel=1e-8
    )
    assert push_factor(3.47, 0.1) == pytest.approx(1.18, abs=0.005)


def test_n_step_reach_is_the_geometric_sum():
    """d_N = d₀ + ℓ Σ_{i=1..N} e^(−iωΔt) for N = 0..12, Koolen's recursion
    d_N = d₀ + (ℓ + d_{N−1} − d₀) e^(−ωΔt) (ξ₀ at the foot's centre), and
    d_∞ = d₀ + ℓ / (e^(ωΔt) − 1), which large N approaches; and d₁ / d₀ =
    2.0, 1.59, 1.29 for Δt = 0.35, 0.5, 0.7 s at ℓ = 0.4 m, ω = 3.47 1/s,
    d₀ = 0.12 m."""
    d0, length, dt = 0.12, 0.4, 0.45
    previous = d0
    for n in range(13):
        explicit = d0 + length * sum(math.exp(-i * OMEGA * dt) for i in range(1, n + 1))
        assert step_reach(d0, length, dt, OMEGA, n) == pytest.approx(explicit, 1e-12)
        if n:
            koolen = d0 + (length + previous - d0) * math.exp(-OMEGA * dt)
            assert explicit == pytest.approx(koolen, rel=1e-12)
        previous = explicit
    infinite = step_reach(d0, length, dt, OMEGA, math.inf)
    assert infinite == pytest.approx(d0 + length / math.expm1(OMEGA * dt), rel=1e-12)
    assert step_reach(d0, length, dt, OMEGA, 60) == pytest.approx(infinite, rel=1e-12)
    table = ((0.35, 2.0, 0.05), (0.5, 1.59, 0.005), (0.7, 1.29, 0.005))
    for dt, ratio, shown in table:  # shown: half the table's last digit
        d1 = step_reach(d0, length, dt, 3.47, 1)
        assert d1 / d0 == pytest.approx(ratio, abs=shown)


@pytest.fixture(scope="module")
def humanoid():
    return DeriveCaptureLimits("humanoid")


def test_humanoid_standing_limits(humanoid):
    """The humanoid (58 kg, CoM 0.814 m, sole 0.12 m to the toe and to the
    heel of its origin, which its walking posture puts the CoM above):
    forward and backward 58 · 3.47 · 0.12 · 1.18 ≈ 28.5 N s for a 0.1 s
    push, lateral to the outer sole edge 0.095 + 0.07 m from the midline;
    each splits survival from falling on the integrated equation."""
    feet = load_robot_file("humanoid").feet
    assert (feet.toe, feet.heel, feet.width) == (TOE, HEEL, 0.14)
    assert humanoid.xi0 == pytest.approx((0.0, 0.0), abs=1e-9)
    assert humanoid.mass == pytest.approx(MASS, rel=1e-12)
    assert humanoid.omega == pytest.approx(OMEGA, rel=1e-12)
    forward = humanoid.limit("forward").impulse
    assert forward == pytest.approx(58 * 3.47 * 0.12 * 1.18, abs=0.15)
    assert humanoid.limit("backward").impulse == pytest.approx(forward, rel=1e-8)
    assert _survives(0.995 * forward, 0.1) and not _survives(1.005 * forward, 0.1)
    lateral = humanoid.limit("lateral")
    assert lateral.reach == pytest.approx(0.095 + 0.07, abs=1e-9)
    assert lateral.impulse == pytest.approx(forward * 0.165 / 0.12, rel=1e-8)


def test_humanoid_step_limits_and_reach(humanoid):
    """Its steps: 0.8 of the stride of its straight 0.3 + 0.3 m legs with
    the hips at the walking height above ankles 0.105 m up; the one-step
    reach toe + ℓ e^(−ωΔt) at its own min step time, and ever more steps
    add less and less."""
    steps = humanoid.step_limits
    assert steps.max_step_length == pytest.approx(
        _straight_leg_step(DeriveRobotFigures("humanoid")), rel=1e-9
    )
    assert humanoid.step_time == steps.min_step_time
    one = humanoid.limit("forward", 1)
    assert one.reach == pytest.approx(
        TOE + steps.max_step_length * math.exp(-OMEGA * steps.min_step_time), 1e-8
    )
    reaches = [humanoid.limit("forward", n).reach for n in (0, 1, 2, math.inf)]
    assert np.all(np.diff(reaches) > 0) and np.all(np.diff(np.diff(reaches)) < 0)


def test_a_measured_dcm_moves_the_limits():
    """ξ₀ 2 cm ahead and 1 cm to the left: 2 cm less forward, 2 cm more
    backward, the lateral limit toward the nearer (left) edge."""
    limits = DeriveCaptureLimits("humanoid", xi0=(0.02, 0.01))
    assert limits.limit("forward").reach == pytest.approx(0.10, abs=1e-12)
    assert limits.limit("backward").reach == pytest.approx(0.14, abs=1e-12)
    assert limits.limit("lateral").reach == pytest.approx(0.155, abs=1e-12)


def test_jvrc1_limits_use_its_own_sole():
    """JVRC-1's sole runs 0.150 m ahead of its ankle and 0.075 m behind,
    and its walking posture puts the CoM above the ankle: its forward limit
    reaches 0.150 m, its backward one 0.075 m."""
    limits = DeriveCaptureLimits("jvrc1")
    figures = DeriveRobotFigures("jvrc1")
    omega = lipm_omega(figures.com_height)
    for direction, reach in (("forward", 0.150), ("backward", 0.075)):
        limit = limits.limit(direction)
        assert limit.reach == pytest.approx(reach, abs=1e-9)
        assert limit.impulse == pytest.approx(
            figures.mass * omega * reach * omega * 0.1 / (1 - math.exp(-omega * 0.1)),
            rel=1e-8,
        )


def _straight_leg_step(figures, ankle_height=0.105, thigh=0.3, shank=0.3):
    """m, STEP_REACH_MARGIN of the stride of straight legs (the humanoid's
    0.3 m links) with the hips at the walking posture's height above
    ankles ``ankle_height`` above the soles."""
    hip_height = figures.p_WHips[0, 2] - ankle_height
    return STEP_REACH_MARGIN * 2 * math.sqrt((thigh + shank) ** 2 - hip_height**2)


def test_the_legs_are_measured_whatever_their_conventions(tmp_path):
    """The renamed robot (the humanoid's legs with another joint order and
    reversed axes, the sole frame 2 cm ahead of the ankle: heel 0.14, toe
    0.10 m) has the step length of its straight legs and reaches 0.10 m
    forward, 0.14 m backward (its CoM above the sole frame's origin)."""
    path = write_renamed_robot(tmp_path)
    limits = DeriveCaptureLimits(path)
    assert limits.step_limits.max_step_length == pytest.approx(
        _straight_leg_step(DeriveRobotFigures(path)), rel=1e-9
    )
    assert limits.limit("forward").reach == pytest.approx(0.10, abs=1e-9)
    assert limits.limit("backward").reach == pytest.approx(0.14, abs=1e-9)


def test_derived_step_limits(humanoid):
    """The built-in robot files leave the three fields out (None); derived,
    the shortest step's minimum-jerk swing of the longest step peaks at
    SWING_FOOT_SPEED (the swing foot trajectory's own speed) and the
    narrowest stance leaves STANCE_CLEARANCE between the soles."""
    for name in builtin_robots():
        robot = load_robot_file(name)
        assert (robot.max_step_length, robot.min_step_time, robot.min_stance_width) == (
            None,
            None,
            None,
        )
    steps = humanoid.step_limits
    assert steps.derived == ("max_step_length", "min_step_time", "min_stance_width")
    s = np.linspace(0.0, 1.0, 10001)
    _, dp_ds = swing_foot_position([0.0, 0.0], [steps.max_step_length, 0.0], s)
    peak = np.max(np.linalg.norm(dp_ds[:, :2], axis=1)) / steps.min_step_time
    assert peak == pytest.approx(SWING_FOOT_SPEED, rel=1e-6)
    gap = steps.min_stance_width - 2 * (0.14 / 2)
    assert gap == pytest.approx(STANCE_CLEARANCE, abs=1e-12)


def test_given_step_limits_are_used(tmp_path):
    """A robot file that gives max_step_length has it used, and the min step
    time derived from it; one that gives all three has none derived."""
    path = write_renamed_robot(tmp_path)
    text = (tmp_path / "renamed.yaml").read_text()
    (tmp_path / "renamed.yaml").write_text(text + "max_step_length: 0.3\n")
    steps = DeriveStepLimits(path)
    assert steps.max_step_length == 0.3
    assert steps.min_step_time == pytest.approx(15 / 8 * 0.3 / SWING_FOOT_SPEED)
    assert steps.derived == ("min_step_time", "min_stance_width")
    given = "max_step_length: 0.3\nmin_step_time: 0.6\nmin_stance_width: 0.18\n"
    (tmp_path / "renamed.yaml").write_text(text + given)
    steps = DeriveStepLimits(path)
    assert (steps.max_step_length, steps.min_step_time, steps.min_stance_width) == (
        0.3,
        0.6,
        0.18,
    )
    assert steps.derived == ()
