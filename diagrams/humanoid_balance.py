"""Kaynov's static tests (Figs. 7-9): the humanoid stands in half-sitting
while a sinusoid drives both ankle pitch references (``excite="ankle"``, the
attitude test, Fig. 8) or both hip pitch references (``"hip"``, the ZMP test,
Fig. 9), with the sensors and the stabilizer of ``humanoid_loop``.

``MakeHumanoidBalanceDiagram`` builds it, ``simulate_balance`` runs it and
measures it (``results.balance_metrics``).

The default 0.1 Hz is a quasi-static reading of the paper's "static test"
(Fig. 8's time axis is not available): the ZMP's dynamic term
z_c (2 pi f)^2 / g is then 3% of the CoM's shift; at 0.5 Hz it is 80% and a
5 deg ankle excitation tips the robot over the sole's edge (the ZMP loop, off
in this test, would be needed).

Each test exercises one loop, as the paper's did: by default the ankle test
runs the attitude loop only (the ZMP loop would undo the ankle excitation)
and the hip test the ZMP loop only (the attitude loop would undo the hip
excitation). The attitude loop starts after ``standing_time``; the
excitation starts ``level_time`` later (the loop first levels the trunk from
its standing tilt, ~0.09 deg, which is no response to the excitation) and
lasts ``cycles`` periods, then the robot stands ``settle_time`` more.
"""

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.humanoid_loop import (
    N_JOINT_STATE,
    AddHumanoidLogsAndPorts,
    AddHumanoidLoop,
    AddHumanoidPlant,
    BuildHumanoidDiagram,
    HumanoidDiagram,
    run_humanoid,
)
from zmpwalk.diagrams.humanoid_options import (
    HumanoidLoopOptions,
    standing_time,
)
from zmpwalk.diagrams.options import check_options
from zmpwalk.diagrams.results.replay import replay_recorder
from zmpwalk.diagrams.results.walk_result import WalkResult
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.models.robot_file import LEG_ROLES, SIDES, load_robot_file
from zmpwalk.systems.control.stabilizer_params import StabilizerParams
from zmpwalk.systems.disturbance.push import AddPushes

CONTROL_PERIOD = 0.005  # s, the stabilizer's and the log's period
# m, the feet's separation in Kaynov's walking posture (kaynov-ten-steps);
# the CoM height is the robot's (its robot file's walking posture).
FOOT_SEPARATION = 0.19
EXCITED_JOINT = {
    "ankle": "ankle_pitch",
    "hip": "hip_pitch",
    "zmp-step": None,
    "none": None,
}
# s the robot stands after the last push of ``excite="none"``: time to come
# to rest (a CoM speed below 1 cm/s within 3 s of a push).
REST_TIME = 3.0
# The standing ZMP loop is designed on both ankle bushings in parallel (the
# stiffness the ``full`` shares meet), and follows a reference change faster
# than the walk's, whose reference is the plan (1/rad^2, against the ZMP
# weight's 100/m^2). A 3 cm ZMP step, measured (noise off): within 3 mm
# after 0.38 s, undershoot 5.4 cm, margin 6.6 cm; with the walk's 100,
# 1.02 s and 8.8 cm; designed on one bushing, 0.82 s, 12 cm and a margin of
# 0.1 mm, the ZMP at the heel.
STANDING_REFERENCE_LEAN_WEIGHT = 10.0
# rad, the standing tests' hip limit: the attitude test's hips follow its
# 5 deg ankle excitation (the walk's 0.01 rad is for pushes:
# ``StabilizerParams.hip_limit``).
STANDING_HIP_LIMIT = 0.15


@dataclasses.dataclass
class BalanceOptions(HumanoidLoopOptions):
    """The static test's options: those of HumanoidLoopOptions (by default
    without model error), and

    Args:
        excite: "ankle" or "hip", the joints driven by the sinusoid, or
            "zmp-step": the reference ZMP steps forward by ``amplitude_m``
            at the excitation's start, with the posture unchanged (the ZMP
            loop must move the robot's ZMP there on its own), or "none":
            the robot stands still, with both loops, for its ``pushes``
            (``excitation_end``).
        amplitude_deg: deg, amplitude A of the excitation.
        amplitude_m: m, the step of "zmp-step".
        frequency_hz: Hz, its frequency f.
        cycles: periods of excitation.
        settle_time: s of standing after it.
        level_time: s from the attitude loop's start to the excitation's.
        ramp_time: s, the excitation's amplitude ramps in and out over it
            (``balance_excitation``).
        zmp_control: bool, or None for the loop the test exercises (on for
            the hip test, the ZMP step and none).
        attitude_control: bool, or None for the loop the test exercises (on
            for the ankle test and none).
        stabilizer_params: by default the standing design: the robot's own
            standing attitude bandwidth (None:
            ``stabilizer_params.resolved_stabilizer_params``), the hips to
            STANDING_HIP_LIMIT, the ZMP loop on both bushings with
            STANDING_REFERENCE_LEAN_WEIGHT.
    """

    com_offset: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0])
    zmp_control: bool | None = None
    attitude_control: bool | None = None
    excite: str = "ankle"
    amplitude_deg: float = 5.0
    amplitude_m: float = 0.03
    frequency_hz: float = 0.1
    cycles: float = 2.0
    settle_time: float = 1.0
    level_time: float = 1.0
    ramp_time: float = 2.5
    stabilizer_params: StabilizerParams = dataclasses.field(
        default_factory=lambda: StabilizerParams(
            attitude_bandwidth=None,
            hip_limit=STANDING_HIP_LIMIT,
            reference_lean_weight=STANDING_REFERENCE_LEAN_WEIGHT,
            support_bushings=2,
        )
    )

    def check(self, fail):
        """Refuses what the test can't run (``options.check_options``): an
        unknown excitation, a frequency that is not positive, or a ZMP step
        that is not forward within the sole (a reference the ZMP cannot
        reach)."""
        super().check(fail)
        if self.step_adjustment:
            # Recovery steps from standing are not built yet (a plan to add
            # steps to); say so rather than ignore the switch.
            fail("step_adjustment", "a balance test takes no recovery steps yet")
        if self.excite not in EXCITED_JOINT:
            names = "', '".join(EXCITED_JOINT)
            fail("excite", f"must be '{names}', got '{self.excite}'")
        if not self.frequency_hz > 0.0:
            fail("frequency_hz", f"must be positive, got {self.frequency_hz}")
        toe = load_robot_file(self.robot).feet.toe
        if self.excite == "zmp-step" and not 0.0 < self.amplitude_m < toe:
            fail(
                "amplitude_m",
                f"must be between 0 and the sole's toe, {toe:g} m, "
                f"got {self.amplitude_m:g}",
            )


def resolved_balance_options(options: BalanceOptions) -> BalanceOptions:
    """``options`` checked, with the loops the test exercises where they
    are None.

    Raises:
        OptionsError: for options the test refuses (``BalanceOptions.check``).
    """
    check_options(options, "options")
    zmp, attitude = options.zmp_control, options.attitude_control
    return dataclasses.replace(
        options,
        zmp_control=(options.excite != "ankle") if zmp is None else zmp,
        attitude_control=(options.excite in ("ankle", "none"))
        if attitude is None
        else attitude,
    )


@dataclasses.dataclass
class HumanoidBalanceHandles(HumanoidDiagram):
    """HumanoidDiagram, and

    Args:
        start, end: s, the excitation's start and end.
        excitation: (times s, angle rad) of the excitation.
    """

    start: float
    end: float
    excitation: tuple


def excitation_start(options: BalanceOptions) -> float:
    """s, when the excitation starts: ``level_time`` after standing."""
    return standing_time(options) + options.level_time


def excitation_end(options: BalanceOptions) -> float:
    """s, when the excitation ends: ``cycles`` periods after its start, or
    for ``none`` REST_TIME after the last push (after the start without
    one)."""
    start = excitation_start(options)
    if options.excite == "none":
        pushed = (p.time + p.duration for p in options.pushes)
        return max([start, *pushed]) + REST_TIME
    return start + options.cycles / options.frequency_hz


def balance_excitation(options: BalanceOptions, period: float, signs=None):
    """A joint-state trajectory adding A w(t) sin(2 pi f (t - start)) to both
    ankle pitch or both hip pitch references (and its rate to their
    velocities) for ``cycles`` periods, 0 elsewhere. The envelope w rises
    from 0 to 1 (and falls back at the end) as a half cosine over
    ``ramp_time`` (s, at most a quarter period): a bare sinusoid starts with
    a step in joint velocity (A 2 pi f, 3.1 deg/s for 5 deg at 0.1 Hz), which
    rings the robot's rocking mode on its bushings (17 rad/s in double
    support) and is no part of a slow disturbance.

    Returns (PiecewisePolynomial of [q (12); v (12)], angle rad, times s).
    """
    start, frequency = excitation_start(options), options.frequency_hz
    end = excitation_end(options)
    times = np.arange(0.0, end + 1.0 + period, period)
    phase = 2 * np.pi * frequency * (times - start)
    ramp = min(options.ramp_time, 0.25 / frequency)
    if ramp > 0.0:
        edge = np.clip(np.minimum(times - start, end - times) / ramp, 0.0, 1.0)
        envelope = 0.5 * (1.0 - np.cos(np.pi * edge))
    else:
        envelope = 1.0
    angle = np.where(
        (times >= start) & (times <= end) & (EXCITED_JOINT[options.excite] is not None),
        np.deg2rad(options.amplitude_deg) * envelope * np.sin(phase),
        0.0,
    )
    joint = EXCITED_JOINT[options.excite]
    values = np.zeros((N_JOINT_STATE, len(times)))
    rate = np.gradient(angle, times)
    n_joints = N_JOINT_STATE // 2
    if joint is not None:
        j = LEG_ROLES.index(joint)
        for k, side in enumerate(SIDES):
            sign = 1.0 if signs is None else float(signs[side][j])
            row = len(LEG_ROLES) * k + j
            values[row] = sign * angle
            values[n_joints + row] = sign * rate
    return PiecewisePolynomial.FirstOrderHold(times, values), angle, times


def MakeHumanoidBalanceDiagram(
    options: BalanceOptions | None = None, meshcat=None
) -> HumanoidBalanceHandles:
    """The static test of ``options`` (resolved_balance_options), shown in
    ``meshcat`` if given: the half-sitting posture plus the excitation
    (``pattern_adder``) are the pattern, whose ZMP is the ankles' midpoint;
    the ZMP reference is that too, or its step (``zmp-step``).

    Exported ports: those of AddHumanoidLogsAndPorts (``zmp_ref``,
    ``zmp_measured``, ``trunk_roll_pitch``, ``desired_state``,
    ``plant_state``).
    """
    period = CONTROL_PERIOD
    options = resolved_balance_options(options or BalanceOptions())
    robot = load_robot_file(options.robot)
    figures = DeriveRobotFigures(robot, foot_separation=FOOT_SEPARATION)
    trajectory, angle, angle_t = balance_excitation(options, period, figures.leg_signs)
    start, end = excitation_start(options), excitation_end(options)
    builder = DiagramBuilder()
    parts = AddHumanoidPlant(builder, options)
    AddPushes(builder, parts.plant, parts.robot.trunk, options.pushes)
    q0, X_WPelvis0 = figures.q_legs, figures.X_WPelvis
    posture = builder.AddNamedSystem(
        "posture", ConstantVectorSource(np.concatenate([q0, np.zeros(len(q0))]))
    )
    excitation = builder.AddNamedSystem("excitation", TrajectorySource(trajectory))
    pattern = builder.AddNamedSystem("pattern_adder", Adder(2, N_JOINT_STATE))
    builder.Connect(posture.get_output_port(), pattern.get_input_port(0))
    builder.Connect(excitation.get_output_port(), pattern.get_input_port(1))
    # The posture's ZMP is the feet's midpoint, the world origin.
    planned = builder.AddNamedSystem("zmp_planned", ConstantVectorSource([0.0, 0.0]))
    step = options.amplitude_m if options.excite == "zmp-step" else 0.0
    zmp_ref = builder.AddNamedSystem(
        "zmp_reference",
        TrajectorySource(
            PiecewisePolynomial.ZeroOrderHold(
                [0.0, start, start + 1.0], [[0.0, step, step], [0.0, 0.0, 0.0]]
            )
        ),
    )
    zmp_ref_port = zmp_ref.get_output_port()
    # Standing on both feet: each carries half of the planned load.
    shares = builder.AddNamedSystem("foot_shares", ConstantVectorSource([0.5, 0.5]))
    half = FOOT_SEPARATION / 2  # the feet rest at (0, -/+ half): [right, left]
    footholds = builder.AddNamedSystem(
        "footholds", ConstantVectorSource([0.0, -half, 0.0, half])
    )
    loop = AddHumanoidLoop(
        builder,
        parts,
        options,
        figures,
        zmp_ref_port,
        pattern.get_output_port(),
        shares.get_output_port(),
        zmp_planned_port=planned.get_output_port(),
        period=period,
        duration=end + options.settle_time,
        footholds_port=footholds.get_output_port(),
    )
    logs = AddHumanoidLogsAndPorts(builder, loop, zmp_ref_port, period, {})
    name = f"{figures.name}_balance_{options.excite}"
    posture, duration = (q0, X_WPelvis0), end + options.settle_time
    h = BuildHumanoidDiagram(builder, name, loop, logs, meshcat, posture, duration)
    return HumanoidBalanceHandles(
        **vars(h), start=start, end=end, excitation=(angle_t, angle)
    )


def simulate_balance(options: BalanceOptions | None = None, meshcat=None) -> WalkResult:
    """Runs the static test of ``options``; a fall ends it with ``fell``.

    Args:
        meshcat: where to show it live; with ``options.record`` and no
            meshcat, a private one on a free local port records the replay.

    Returns a WalkResult with the log, the metrics
    (``results.balance_metrics``), ``balance.png`` (Fig. 8 or 9), the
    replay and the options as they ran (the loops resolved).
    """
    from zmpwalk.diagrams.results.balance_metrics import balance_result

    options = options or BalanceOptions()
    if meshcat is None and options.record:
        meshcat = replay_recorder()
    h = MakeHumanoidBalanceDiagram(options, meshcat)
    run = run_humanoid(h, meshcat, f"balance-{h.options.excite}")
    return balance_result(h, run)
