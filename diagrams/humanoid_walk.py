"""The HRP-2 class humanoid walking a scenario with Kaynov's decoupled
stabilizer.

Pattern (``walking_pattern``: ZMP reference -> CoM generator, corrected for
the multibody robot, + swing feet -> whole-body IK -> joint references with
the compliance feed-forward) -> [+ stabilizer corrections] -> the plant's PD
motors, with the sensors and the stabilizer of ``humanoid_loop``.
``MakeHumanoidWalkDiagram`` builds it, ``simulate_humanoid_walk`` runs it.
The walk starts with ``standing_time`` (4 s) of extra standing prepended to
the scenario's initial stand, for the start-up sway to die out and the IMU to
align (``humanoid_loop``).
"""

import dataclasses
from functools import partial

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.humanoid_loop import (
    N_JOINT_STATE,
    AddHumanoidLogsAndPorts,
    AddHumanoidLoop,
    AddHumanoidPlant,
    BuildHumanoidDiagram,
    HumanoidDiagram,
    fell_first,
    run_humanoid,
)
from zmpwalk.diagrams.humanoid_options import (
    HumanoidLoopOptions,
    stabilizer_on,
    standing_time,
)
from zmpwalk.diagrams.humanoid_step_adjustment import (
    AddStepAdjustment,
    ConnectStepAdjuster,
    step_metrics,
)
from zmpwalk.diagrams.options import check_one_of, check_options
from zmpwalk.diagrams.results.humanoid_log import columns_and_metrics, design_metrics
from zmpwalk.diagrams.results.humanoid_plots import walk_figure
from zmpwalk.diagrams.results.painter import LazyFigures
from zmpwalk.diagrams.results.replay import replay_recorder
from zmpwalk.diagrams.results.walk_result import WalkResult
from zmpwalk.models.robot_figures import DeriveRobotFigures
from zmpwalk.models.robot_file import SIDES, load_robot_file
from zmpwalk.systems.disturbance.push import (
    AddPushes,
    push_force_columns,
    push_metrics,
)
from zmpwalk.systems.kinematics.whole_body_ik import (
    HumanoidCentroidalIk,
    HumanoidPattern,
)
from zmpwalk.systems.pattern.convolution import ConvolutionGenerator
from zmpwalk.systems.pattern.generators import DEFAULT_GENERATOR, METHODS
from zmpwalk.systems.pattern.walking_pattern import (
    PlanWalkingPattern,
    WalkingPattern,
    WalkingPatternOptions,
    walking_window,
)
from zmpwalk.systems.planning.contact_schedule import (
    SINGLE,
    ContactSchedule,
    ContactScheduleTrajectory,
)
from zmpwalk.systems.planning.scenario import Scenario, require_feet_apart
from zmpwalk.systems.planning.swing_foot import SwingFootTrajectory
from zmpwalk.systems.planning.zmp_reference import ZmpReference, ZmpReferenceSource

ONLINE_METHODS = {
    "convolution-online": dict(kind="kim", tail=False),
    "convolution-online-tail": dict(kind="exact", tail=True),
}


@dataclasses.dataclass
class HumanoidWalkOptions(HumanoidLoopOptions):
    """The walk's options: those of HumanoidLoopOptions, and

    Args:
        generator: CoM pattern method (generators.METHODS). The offline ones
            are planned with the whole pattern before the walk and played
            back; the online ones (ONLINE_METHODS) run as Drake systems, fed
            the multibody-corrected reference, with the whole-body IK in the
            loop and the feed-forward played back.
        pattern: WalkingPatternOptions (multibody corrections, compliance
            feed-forward, swing clearance).
    """

    generator: str = DEFAULT_GENERATOR
    pattern: WalkingPatternOptions = dataclasses.field(
        default_factory=WalkingPatternOptions
    )

    def check(self, fail):
        """Refuses the values a walk can't use (``options.check_options``)."""
        super().check(fail)
        check_one_of(fail, "generator", self.generator, METHODS)
        if self.step_adjustment and self.generator in ONLINE_METHODS:
            fail("step_adjustment", f"needs an offline generator, not {self.generator}")


@dataclasses.dataclass
class HumanoidWalkHandles(HumanoidDiagram):
    """HumanoidDiagram, and

    Args:
        scenario: the scenario walked, its initial stand lengthened by
            ``standing_time``.
        schedule: its ContactSchedule.
        pattern: the WalkingPattern planned for it.
    """

    scenario: Scenario
    schedule: ContactSchedule
    pattern: WalkingPattern


def _AddWalkPattern(builder, scenario, options, robot, q0, X_WPelvis0):
    """The pattern stage: plans the walk (``walking_pattern``) of the nominal
    ``robot`` (RobotFile) and adds the systems that publish it. Returns (the
    ZMP reference port, the contact schedule port, the CoM port, the
    desired-state port of the leg motors, the WalkingPattern, the
    HumanoidCentroidalIk of the plan)."""
    period, z_c = scenario.dt, scenario.com_height
    reference = ZmpReference.FromScenario(scenario)
    # The solves start from the posture the robot stands in.
    standing = (z_c, q0, X_WPelvis0)
    ik = HumanoidCentroidalIk(robot, max_iterations=50, standing=standing)
    pattern = PlanWalkingPattern(
        reference, period, z_c, ik, options.pattern, generator=options.generator
    )
    n_preview = int(round(options.pattern.preview / period))
    if options.generator not in ONLINE_METHODS:
        # Everything is planned: C++ sources, exact at the control samples.
        sources = {
            "zmp_reference": PiecewisePolynomial.FirstOrderHold(
                pattern.t, reference.Evaluate(pattern.t).T
            ),
            "contact_schedule": ContactScheduleTrajectory(reference.schedule, period),
            "com_pattern": PiecewisePolynomial.FirstOrderHold(
                pattern.t, pattern.p_WCom().T
            ),
            "joint_pattern": pattern.JointStateTrajectory(),
        }
        ports = [
            builder.AddNamedSystem(name, TrajectorySource(trajectory)).get_output_port()
            for name, trajectory in sources.items()
        ]
        return (*ports, pattern, ik)
    source = builder.AddNamedSystem(
        "zmp_reference",
        ZmpReferenceSource(reference, period, n_preview, pattern.generator_zmp),
    )
    generator = builder.AddNamedSystem(
        "com_generator",
        ConvolutionGenerator(
            period,
            z_c,
            n_preview,
            pattern.generator_zmp[0],
            scenario.gravity,
            **ONLINE_METHODS[options.generator],
        ),
    )
    builder.Connect(
        source.get_zmp_preview_output_port(), generator.get_zmp_preview_input_port()
    )
    feet = builder.AddNamedSystem(
        "swing_foot", SwingFootTrajectory(options.pattern.clearance)
    )
    builder.Connect(
        source.get_contact_schedule_output_port(),
        feet.get_contact_schedule_input_port(),
    )
    p_PelvisCom = np.array([0.0, 0.0, z_c]) - X_WPelvis0.translation()
    ik_system = builder.AddNamedSystem(
        "whole_body_ik", HumanoidPattern(period, q0, p_PelvisCom, robot)
    )
    builder.Connect(generator.get_com_output_port(), ik_system.get_com_ref_input_port())
    for side in ("right", "left"):
        builder.Connect(
            getattr(feet, f"get_{side}_foot_output_port")(),
            ik_system.get_foot_input_port(side),
        )
    # The compliance feed-forward of the planned walk, added to the IK's angles.
    legs = [joint.position_start() for joint in ik.robot.leg_joints]
    q_ik = pattern.motion.q[:, legs]
    offset = np.hstack(
        [
            pattern.joint_positions - q_ik,
            pattern.joint_velocities - np.gradient(q_ik, period, axis=0),
        ]
    )
    feedforward = builder.AddNamedSystem(
        "compliance_feedforward",
        TrajectorySource(PiecewisePolynomial.FirstOrderHold(pattern.t, offset.T)),
    )
    joints = builder.AddNamedSystem("joint_pattern", Adder(2, N_JOINT_STATE))
    builder.Connect(ik_system.get_desired_state_output_port(), joints.get_input_port(0))
    builder.Connect(feedforward.get_output_port(), joints.get_input_port(1))
    return (
        source.get_zmp_ref_output_port(),
        source.get_contact_schedule_output_port(),
        generator.get_com_output_port(),
        joints.get_output_port(),
        pattern,
        ik,
    )


def MakeHumanoidWalkDiagram(
    scenario: Scenario, options: HumanoidWalkOptions | None = None, meshcat=None
) -> HumanoidWalkHandles:
    """The walk of ``scenario`` by the robot of ``options.robot``, shown in
    ``meshcat`` if given. The CoM height is the robot's walking posture's
    (its robot file's), which replaces the scenario's.

    Exported ports: ``zmp_ref``, ``zmp_measured``, ``trunk_roll_pitch``,
    ``desired_state`` (the references the motors get) and ``plant_state``.

    Raises:
        ScenarioError: for a sagittal scenario (``require_feet_apart``).
        OptionsError: for options the walk refuses (``HumanoidWalkOptions.check``).
        RobotFileError: for a robot file that can't be used.
    """
    require_feet_apart(scenario)
    options = options or HumanoidWalkOptions()
    check_options(options, "options")
    robot = load_robot_file(options.robot)
    figures = DeriveRobotFigures(robot, foot_separation=scenario.foot_separation)
    period = scenario.dt
    scenario = dataclasses.replace(
        scenario,
        com_height=figures.com_height,
        initial_stand=scenario.initial_stand + standing_time(options),
    )
    builder = DiagramBuilder()
    parts = AddHumanoidPlant(builder, options)
    AddPushes(builder, parts.plant, parts.robot.trunk, options.pushes)
    q0, X_WPelvis0 = figures.q_legs, figures.X_WPelvis
    zmp_ref, schedule, com_port, desired_state, pattern, ik = _AddWalkPattern(
        builder, scenario, options, robot, q0, X_WPelvis0
    )
    adjuster = None
    if options.step_adjustment:
        adjuster, joints = AddStepAdjustment(
            builder, options, pattern, ik, figures, desired_state, period
        )
        zmp_ref, com_port = (
            adjuster.get_zmp_ref_output_port(),
            adjuster.get_com_ref_output_port(),
        )
        desired_state = joints.get_desired_state_output_port()
        footholds = adjuster.get_footholds_output_port()
    else:
        # Where the feet are (the DCM estimator's footholds): the planned ones.
        feet_xy = np.hstack([pattern.feet[side][:, :2] for side in SIDES])
        footholds = builder.AddNamedSystem(
            "footholds",
            TrajectorySource(PiecewisePolynomial.FirstOrderHold(pattern.t, feet_xy.T)),
        ).get_output_port()
    imu_acceleration = builder.AddNamedSystem(
        "imu_planned_acceleration_pattern",
        TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(pattern.t, pattern.imu_acceleration.T)
        ),
    )
    foot_shares = builder.AddNamedSystem(
        "foot_shares_pattern",
        TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(pattern.t, pattern.foot_shares.T)
        ),
    )
    loop = AddHumanoidLoop(
        builder,
        parts,
        options,
        figures,
        zmp_ref,
        desired_state,
        foot_shares.get_output_port(),
        imu_acceleration.get_output_port(),
        period=period,
        duration=pattern.schedule.duration,
        footholds_port=footholds,
    )
    extra = {"com_ref": com_port, "schedule": schedule}
    if adjuster is not None:
        ConnectStepAdjuster(builder, adjuster, loop)
        extra["step_deviation"] = adjuster.get_deviation_output_port()
    logs = AddHumanoidLogsAndPorts(builder, loop, zmp_ref, period, extra)
    name = f"{robot.name}_walk_{scenario.name}"
    posture, duration = (q0, X_WPelvis0), pattern.schedule.duration
    h = BuildHumanoidDiagram(builder, name, loop, logs, meshcat, posture, duration)
    return HumanoidWalkHandles(
        **vars(h), scenario=scenario, schedule=pattern.schedule, pattern=pattern
    )


def simulate_humanoid_walk(
    scenario: Scenario, options: HumanoidWalkOptions | None = None, meshcat=None
) -> WalkResult:
    """Simulates ``scenario`` on the humanoid; a fall ends it with ``fell``.

    Args:
        meshcat: where to show it live; with ``options.record`` and no
            meshcat, a private one on a free local port records the replay.

    Returns a WalkResult with the log (one row per control period), the
    metrics, ``walk.png`` (Kaynov Figs. 11 and 12), the Meshcat replay and
    the options.
    """
    options = options or HumanoidWalkOptions()
    if meshcat is None and options.record:
        meshcat = replay_recorder()
    h = MakeHumanoidWalkDiagram(scenario, options, meshcat)
    run = run_humanoid(h, meshcat, scenario.name)
    columns, metrics = columns_and_metrics(
        h,
        run,
        standing_time(options),
        window=lambda t: walking_window(h.schedule, t),
    )
    singles = [p for p in h.schedule.phases if p.kind == SINGLE]
    fall_time = run.fall_time
    end = fall_time if fall_time is not None else run.simulated
    metrics["steps_completed"] = int(sum(p.t_end <= end + 1e-9 for p in singles))
    metrics["steps_planned"] = len(singles)
    metrics.update(_options_metrics(h.scenario, options, h.loop.design))
    metrics["multibody_zmp_rms_error_planned_m"] = h.pattern.rms_error
    metrics["multibody_zmp_rms_error_uncorrected_m"] = h.pattern.uncorrected_rms_error
    metrics.update(push_metrics(options.pushes, h.schedule))
    metrics.update(step_metrics(columns, h.pattern))
    columns.update(push_force_columns(options.pushes, columns["t"]))
    figure = partial(
        walk_figure,
        columns,
        h.schedule,
        scenario.name,
        fall_time,
        standing_time(options),
    )
    return WalkResult(
        columns,
        fell_first(metrics),
        LazyFigures({"walk.png": figure}),
        run.replay_html,
        h.options,
    )


def _options_metrics(scenario, options, design):
    estimator = options.attitude_estimator
    out = {
        "robot": getattr(options.robot, "name", options.robot),
        "scenario": scenario.name,
        "com_height_m": float(scenario.com_height),
        "generator": options.generator,
        **stabilizer_on(options),
        "com_offset_m": [float(v) for v in options.com_offset],
        "payload_kg": float(options.payload),
        "sensor_noise": bool(options.sensor_noise),
        "step_adjustment": bool(options.step_adjustment),
        "seed": int(options.seed),
        "startup_time_s": float(estimator.alignment_delay),
        "alignment_time_s": float(estimator.alignment_time),
    }
    # The ZMP loop's sensitivity at the walk's step frequency.
    step_period = scenario.single_support + (scenario.double_support or 0.0)
    running = stabilizer_on(options)["zmp_control"]
    out.update(design_metrics(design, running, 2 * np.pi / step_period))
    if design is not None:
        out["loop_ratio"] = design.loop_ratio
        out["double_pendulum_ratio"] = design.double_pendulum.ratio
        out["eq9_ratio"] = design.double_pendulum.eq9_ratio
        out["zmp_feedback_gain"] = design.zmp_loop.feedback_gain.ravel().tolist()
    return out
