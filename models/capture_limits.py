"""The theoretical capture limits of a humanoid on the linear inverted
pendulum (LIPM): the largest push it can survive standing without a step
(Pratt et al., "Capture point", Humanoids 2006), and with one, two or any
number of steps (Koolen et al., "Capturability-based analysis and control of
legged locomotion, Part 1", IJRR 2012); and the step limits those steps obey
(the robot file's, or derived from its legs).

**Derivation.** At CoM height z, with ω = √(g / z), the CoP p and a
horizontal push F on the CoM, ẍ = ω² (x − p) + F / m. The DCM (capture
point) ξ = x + ẋ / ω then obeys

    ξ̇ = ẋ + ẍ / ω = ω (ξ − p) + F / (m ω),

and the CoM follows it stably (ẋ = ω (ξ − x)). A robot whose ξ lies inside
its support polygon can stop (p = ξ holds ξ still and the CoM converges to
it); one whose ξ lies outside cannot without a step.

*No step.* The CoP held at the support edge x_e in the push's direction
slows ξ the most. With e = ξ − x_e, ė = ω e + F / (m ω); a constant F for T
seconds from the standing e₀ = ξ₀ − x_e < 0 gives

    e(T) = e₀ e^(ωT) + F / (m ω²) (e^(ωT) − 1),

and after the push ė = ω e, so the robot is captured iff e(T) <= 0, that is
iff the impulse J = F T is at most

    J_max = m ω (x_e − ξ₀) · ωT / (1 − e^(−ωT)).

The factor ωT / (1 − e^(−ωT)) = 1 + ωT/2 + ... tends to 1 for an impulse
(T -> 0: ξ jumps by J / (m ω)). The same follows from superposition, the
equation being linear: after the push, any push F(t) on [0, T] has moved ξ
by e^(ωt) ∫ F / (m ω) e^(−ωs) ds whatever the CoP did meanwhile, as an
impulse at t = 0 of J (1 − e^(−ωT)) / (ωT) would have. So each limit below
is an impulse limit times that same factor, for any T.

*N steps.* The CoP at the stance foot's edge, a step of ℓ landing every Δt,
the first Δt after the push starts: u = ξ − (the stance edge) grows by
e^(ωΔt) during each step and drops by ℓ at each landing, and the robot is
captured after the N-th landing iff u_N <= 0, u_N = u₀ e^(NωΔt) −
ℓ Σ_{k=0..N−1} e^(kωΔt). With u₀ = Δξ − d₀ and d₀ = x_e − ξ₀ (the no-step
reach), the largest jump Δξ of the DCM is

    d_N = d₀ + ℓ Σ_{i=1..N} e^(−iωΔt) = d₀ + ℓ a (1 − a^N) / (1 − a),
    d_∞ = d₀ + ℓ / (e^(ωΔt) − 1),           with a = e^(−ωΔt),

and the impulse it allows J_N = m ω d_N · ωT / (1 − e^(−ωT)). This is
Koolen's recursion d_N = r + (ℓ − r + d_{N−1}) e^(−ωΔt), d₀ = r (his r,
the CoP's reach from the foot's centre, is x_e − ξ₀ with ξ₀ at the centre);
``tests/test_capture_limits.py`` checks each form against the CoM's
equation integrated numerically.

Directions: forward (the toe line of the two feet side by side), backward
(the heel line) and lateral (the outer edge of the two soles, toward the
nearer one). Steps are counted forward and backward only: a lateral step
toward the push must first move the weight onto the other leg, or cross the
legs, which neither model nor robot allows.
"""

import dataclasses
import math

import numpy as np

from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.leg_chain import LegChain
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.models.robot_file import (
    LEG_ROLES,
    SIDES,
    STEP_LIMITS,
    load_robot_file,
)

DIRECTIONS = ("forward", "backward", "lateral")
STEPPING_DIRECTIONS = ("forward", "backward")
STEP_COUNTS = (1, 2, math.inf)
KNEE = LEG_ROLES.index("knee")

# The derived step limits (a robot file's None). The stride of straight legs
# at the walking hip height is a singular knee and leaves the swing sole no
# clearance; keep 20 % of it in hand.
STEP_REACH_MARGIN = 0.8
# m/s, the swing foot's peak speed in the shortest step, a chosen bound: 1.4
# times the default walk's (its 0.4 m swings in 0.7 s peak at 15/8 * 0.4 /
# 0.7 = 1.07 m/s). The shortest step swings the foot max_step_length, from
# beside the stance foot as a recovery step does (in mid-walk it may swing
# twice that); joint speed limits are not read from the descriptions.
SWING_FOOT_SPEED = 1.5
# Peak rate of the minimum-jerk blend 10 s^3 - 15 s^4 + 6 s^5 of the swing
# (systems/planning/swing_foot.py), at s = 1/2: the peak speed of a swing
# of length D in time T is 15/8 D / T.
MIN_JERK_PEAK_RATE = 15.0 / 8.0
# m between the soles' inner edges: the swing foot's lateral tracking error
# and a few degrees of yaw (a 0.12 m half sole yawed 5 deg widens by 1 cm).
STANCE_CLEARANCE = 0.02


def lipm_omega(com_height, gravity=GRAVITY) -> float:
    """1/s, ω = √(g / z) of the LIPM at CoM height ``com_height`` (m)."""
    return math.sqrt(gravity / com_height)


def push_factor(omega, duration) -> float:
    """ωT / (1 − e^(−ωT)): a constant push of ``duration`` T (s) may carry
    this many times the impulse of an instantaneous one (1 at T = 0)."""
    x = omega * duration
    return 1.0 if x == 0.0 else x / -math.expm1(-x)


def step_reach(no_step_reach, step_length, step_time, omega, steps) -> float:
    """m, d_N = d₀ + ℓ Σ_{i=1..N} e^(−iωΔt) (module docstring): how far the
    DCM may be pushed from its standing place with ``steps`` N steps (0, a
    count, or math.inf) of ``step_length`` ℓ (m) every ``step_time`` Δt (s),
    d₀ = ``no_step_reach`` (m)."""
    if steps == 0:
        return float(no_step_reach)
    a = math.exp(-omega * step_time)
    tail = 0.0 if math.isinf(steps) else a**steps
    return float(no_step_reach + step_length * a * (1.0 - tail) / (1.0 - a))


def capture_impulse(mass, omega, reach, duration) -> float:
    """N s, J = m ω d · ωT / (1 − e^(−ωT)): the largest impulse of a constant
    push of ``duration`` T (s) that moves the DCM of a robot of ``mass``
    (kg) by at most ``reach`` d (m)."""
    return float(mass * omega * reach * push_factor(omega, duration))


@dataclasses.dataclass(frozen=True)
class StepLimits:
    """What a step may be: the robot file's values, or derived.

    Args:
        max_step_length: m, from the stance sole's origin to the landing
            one's, along the walk.
        min_step_time: s, the shortest single support.
        min_stance_width: m, the least lateral distance between the soles'
            origins.
        derived: the names of those derived (the robot file left them None).
        straight_stride: m, the stride of straight legs at the walking hip
            height, both ankles equally far from below the hips.
    """

    max_step_length: float
    min_step_time: float
    min_stance_width: float
    derived: tuple
    straight_stride: float


@dataclasses.dataclass(frozen=True)
class CaptureLimit:
    """One limit. Args: direction: of the push (DIRECTIONS). steps: 0
    (standing), a count or math.inf. reach: m, the largest jump of the DCM
    from ξ₀ (d_N). impulse: N s, the push's largest impulse."""

    direction: str
    steps: float
    reach: float
    impulse: float


@dataclasses.dataclass(frozen=True)
class CaptureLimits:
    """A robot's capture limits (module docstring), in the walking posture
    with the feet side by side.

    Args:
        name: the robot's.
        mass: kg.
        com_height: m, of the walking posture.
        omega: 1/s, √(g / com_height).
        push_duration: s, of the constant push.
        xi0: (x, y) m, the standing DCM, in the frame of the walking posture
            (the soles' origins at (0, ±foot_separation / 2)).
        step_limits: the robot's StepLimits.
        step_time: s, Δt of the steps counted.
        limits: the CaptureLimit of each direction standing and, forward
            and backward, of each step count.
    """

    name: str
    mass: float
    com_height: float
    omega: float
    push_duration: float
    xi0: tuple
    step_limits: StepLimits
    step_time: float
    limits: tuple

    def limit(self, direction, steps=0) -> CaptureLimit:
        """The CaptureLimit of ``direction`` with ``steps`` steps."""
        for limit in self.limits:
            if limit.direction == direction and limit.steps == steps:
                return limit
        raise KeyError(f"no capture limit {direction} with {steps} steps")


@dataclasses.dataclass(frozen=True)
class _Stance:
    """The walking posture measured on the model: p_WCom (2,) m, the CoM's
    ground projection; p_WSoles (2, 3) m, the soles' origins (SIDES order);
    straight_stride m (StepLimits)."""

    p_WCom: np.ndarray
    p_WSoles: np.ndarray
    straight_stride: float


def _measure_stance(robot, figures) -> _Stance:
    """The CoM, the soles and the legs of ``figures``' walking posture. Each
    leg's hip and ankle are the chain's joints either side of the knee; with
    the knee straight they are thigh + shank apart, and at the walking hip
    height h (and lateral offset y) the ankle reaches √(L² − h² − y²) ahead
    of or behind the hip."""
    plant, handles = MakeKinematicHumanoid(robot)
    context = plant.CreateDefaultContext()
    SetHumanoidPosture(plant, context, handles, figures.q_legs, figures.X_WPelvis)
    p_WSoles = np.array(
        [handles.foot_frame[s].CalcPoseInWorld(context).translation() for s in SIDES]
    )
    reaches = []
    for side in SIDES:
        chain = LegChain(plant, handles, side)
        knee = int(chain.role_to_chain[KNEE])  # its place along the chain
        joints = [chain.joints[chain.chain_to_role[k]] for k in (knee - 1, knee + 1)]
        p_hip, p_knee, p_ankle = (
            joint.frame_on_child().CalcPoseInWorld(context).translation()
            for joint in (joints[0], chain.joints[KNEE], joints[1])
        )
        length = np.linalg.norm(p_knee - p_hip) + np.linalg.norm(p_ankle - p_knee)
        height, lateral = p_hip[2] - p_ankle[2], p_hip[1] - p_ankle[1]
        reaches.append(math.sqrt(max(length**2 - height**2 - lateral**2, 0.0)))
    return _Stance(
        p_WCom=plant.CalcCenterOfMassPositionInWorld(context)[:2],
        p_WSoles=p_WSoles,
        straight_stride=2.0 * min(reaches),
    )


def _step_limits(robot, stance: _Stance) -> StepLimits:
    """DeriveStepLimits from a measured stance."""
    given = {field: getattr(robot, field) for field in STEP_LIMITS}
    length = given["max_step_length"]
    if length is None:
        length = STEP_REACH_MARGIN * stance.straight_stride
    time = given["min_step_time"]
    if time is None:  # a minimum-jerk swing of the longest step
        time = MIN_JERK_PEAK_RATE * length / SWING_FOOT_SPEED
    width = given["min_stance_width"]
    if width is None:
        width = robot.feet.width + STANCE_CLEARANCE
    return StepLimits(
        max_step_length=float(length),
        min_step_time=float(time),
        min_stance_width=float(width),
        derived=tuple(name for name, value in given.items() if value is None),
        straight_stride=stance.straight_stride,
    )


def DeriveStepLimits(robot, figures=None) -> StepLimits:
    """The StepLimits of ``robot`` (RobotFile, built-in name or path): the
    robot file's, and those it leaves None derived from the legs in the
    walking posture of ``figures`` (DeriveRobotFigures(robot) if None):
    the longest step STEP_REACH_MARGIN of the straight legs' stride; the
    shortest step a minimum-jerk swing of that length peaking at
    SWING_FOOT_SPEED; the narrowest stance the sole's width and
    STANCE_CLEARANCE."""
    robot = load_robot_file(robot)
    figures = DeriveRobotFigures(robot) if figures is None else figures
    return _step_limits(robot, _measure_stance(robot, figures))


def DeriveCaptureLimits(
    robot,
    push_duration=0.1,
    xi0=None,
    step_time=None,
    steps=STEP_COUNTS,
    figures=None,
) -> CaptureLimits:
    """The CaptureLimits of ``robot`` (RobotFile, built-in name or path) for
    a constant push of ``push_duration`` (s).

    Args:
        xi0: (x, y) m, the standing DCM in the walking posture's frame (the
            soles' origins at (0, ±foot_separation / 2)); None: the nominal
            CoM's ground projection there (the robot at rest). Pass a
            measured one: a model error moves it, and the limits with it.
        step_time: s, Δt of the steps counted; None: the robot's
            ``min_step_time`` (a push at lift-off; standing, the weight
            shift before the lift-off adds to it).
        steps: the step counts of the forward and backward limits.
        figures: the robot's RobotFigures (DeriveRobotFigures(robot) if
            None), whose walking posture the limits are of.
    """
    robot = load_robot_file(robot)
    figures = DeriveRobotFigures(robot) if figures is None else figures
    stance = _measure_stance(robot, figures)
    step_limits = _step_limits(robot, stance)
    step_time = step_limits.min_step_time if step_time is None else step_time
    xi0 = stance.p_WCom if xi0 is None else np.asarray(xi0, dtype=float)
    sole, soles = robot.feet, stance.p_WSoles
    # The support polygon's edges: the feet side by side, flat and unyawed.
    no_step_reach = {
        "forward": np.max(soles[:, 0]) + sole.toe - xi0[0],
        "backward": xi0[0] - (np.min(soles[:, 0]) - sole.heel),
        "lateral": min(
            np.max(soles[:, 1]) + sole.width / 2 - xi0[1],
            xi0[1] - (np.min(soles[:, 1]) - sole.width / 2),
        ),
    }
    omega = lipm_omega(figures.com_height)
    limits = []
    for direction in DIRECTIONS:
        counts = (0, *steps) if direction in STEPPING_DIRECTIONS else (0,)
        for count in counts:
            reach = step_reach(
                float(no_step_reach[direction]),
                step_limits.max_step_length,
                step_time,
                omega,
                count,
            )
            impulse = capture_impulse(figures.mass, omega, reach, push_duration)
            limits.append(CaptureLimit(direction, count, reach, impulse))
    return CaptureLimits(
        name=robot.name,
        mass=figures.mass,
        com_height=figures.com_height,
        omega=omega,
        push_duration=float(push_duration),
        xi0=(float(xi0[0]), float(xi0[1])),
        step_limits=step_limits,
        step_time=float(step_time),
        limits=tuple(limits),
    )
