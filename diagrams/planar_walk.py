"""The sagittal walk of planar10: scenario -> planner -> pattern planned
whole (``planar_pattern``: the waist corrected for the multibody robot, the
joint references, with the PD sag feed-forward for the implicit PD) ->
joint servos (``joint_servo``: Shibuya's PD + disturbance observer on the
geared joints by default) -> plant -> ZMP from the ankle F/T welds, and,
as ground truth, the ZMP of the plant's contact forces on the base (logged,
and computed after the run: ``planar_log.planar_true_zmp``).

Every sagittal planner here is a closed form or a pattern generated before
the walk (``sagittal_planner``), so nothing in the chain from the plan to
the joint references has a feedback input: the references are computed
offline and played back from a TrajectorySource, with no IK in the loop.

``MakePlanarWalkDiagram`` wires the systems; ``simulate_planar_walk`` runs a
scenario and returns the log, the metrics, the figures, the replay and the
options (``planar_log``).
"""

import dataclasses
import time

import numpy as np
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.options import check_one_of, check_options
from zmpwalk.diagrams.planar_disturbance import (
    AddKneeDisturbance,
    KneeDisturbance,
    KneeWindow,
    StanceKneeWindow,
)
from zmpwalk.diagrams.results.planar_log import planar_walk_result
from zmpwalk.diagrams.results.replay import replay_recorder
from zmpwalk.diagrams.results.signal_log import FindLogs, LogSignals
from zmpwalk.diagrams.results.walk_result import WalkResult, simulate_recorded
from zmpwalk.models.planar10 import SOLE, MakePlanar10Plant
from zmpwalk.models.planar10_actuators import TABLE_II_GAINS
from zmpwalk.systems.control.joint_inertia import WalkJointInertiaRange
from zmpwalk.systems.control.joint_servo import (
    DEFAULT_SERVO,
    SERVO_KINDS,
    TABLE_II_CUTOFF,
    ActuatorGainsFor,
    AddJointServo,
    JointControl,
)
from zmpwalk.systems.control.varying_inertia_servo import (
    MassMatrixDiagonal,
    VaryingInertiaServo,
)
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.pattern.planar_pattern import (
    PlanarPatternOptions,
    PlanPlanarPattern,
)
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan, SagittalPlan
from zmpwalk.systems.pattern.walking_pattern import WalkingPattern
from zmpwalk.systems.planning.contact_schedule import ContactScheduleTrajectory
from zmpwalk.systems.planning.scenario import Scenario, require_sagittal
from zmpwalk.systems.sensors.fall_detector import AddFallDetector
from zmpwalk.systems.sensors.ft_zmp import AddFootWrenchZmp
from zmpwalk.systems.sensors.noise import sample_offset

CONTROL_PERIOD = 5e-3  # s, the pattern's samples; the log has one row per period.
FALL_HEIGHT = 0.3  # m, waist below this is a fall.
FALL_TILT = 0.6  # rad, trunk pitch beyond this is a fall.
NOMINAL_INERTIAS = ("constant", "mass-matrix")


@dataclasses.dataclass
class PlanarWalkOptions:
    """The planar10 walk's options.

    Args:
        planner: Shibuya's ``lpm`` or ``lipm``, or a pattern method
            (sagittal_planner.PLANNERS).
        pattern: PlanarPatternOptions (multibody corrections of the waist,
            PD sag feed-forward, swing clearance). With no corrections the
            waist is on the planned CoG, as Shibuya Sec. V sets the LIPM/LPM
            CoG at the waist.
        servo: the joint servo (``joint_servo.SERVO_KINDS``): ``pd-dob``
            Shibuya's PD + disturbance observer at Table II, ``pd-no-dob``
            the same PD without the observer, ``pd`` Drake's implicit PD
            with Table II's numbers as torque gains (and the sag
            feed-forward in the references).
        nominal_inertia: the servo's J_n (``pd-dob``, ``pd-no-dob``):
            ``constant``, per joint the geometric mean of the inertia range
            the planned walk visits (``joint_inertia``), or ``mass-matrix``,
            the diagonal of the mass matrix at every step
            (``varying_inertia_servo``).
        payload: kg, a point mass on the trunk of the simulated robot (the
            pattern is planned without it).
        knee_disturbance: KneeDisturbance (``planar_disturbance``).
        record: bool, record the Meshcat replay.
        quiet: bool, no progress line.
        plant: MultibodyPlantConfig of the discrete plant: MakePlanar10Plant
            takes its time_step (s) and discrete_contact_approximation
            ("lagged", "similar" or "sap", those with implicit PD); planar10
            has point contact.
    """

    planner: str = "lpm"
    pattern: PlanarPatternOptions = dataclasses.field(
        default_factory=PlanarPatternOptions
    )
    servo: str = DEFAULT_SERVO
    nominal_inertia: str = "constant"
    payload: float = 0.0
    knee_disturbance: KneeDisturbance = dataclasses.field(
        default_factory=KneeDisturbance
    )
    record: bool = True
    quiet: bool = True
    plant: MultibodyPlantConfig = dataclasses.field(
        default_factory=lambda: MultibodyPlantConfig(
            time_step=1e-3,
            contact_model="point",
            discrete_contact_approximation="lagged",
        )
    )

    def check(self, fail):
        """Refuses the values a walk can't use (``options.check_options``)."""
        from zmpwalk.systems.pattern.sagittal_planner import PLANNERS

        check_one_of(fail, "planner", self.planner, PLANNERS)
        check_one_of(fail, "servo", self.servo, SERVO_KINDS)
        check_one_of(fail, "nominal_inertia", self.nominal_inertia, NOMINAL_INERTIAS)
        if not 0.0 <= self.payload < float("inf"):
            fail("payload", f"must be a finite mass >= 0 kg, got {self.payload}")
        if not self.plant.time_step > 0.0:
            fail("plant.time_step", f"must be > 0 s, got {self.plant.time_step}")


@dataclasses.dataclass
class PlanarWalkHandles:
    """What a caller of MakePlanarWalkDiagram needs."""

    diagram: object
    plant: object
    robot: object
    plan: SagittalPlan
    pattern: WalkingPattern
    logs: dict
    visualizer: MeshcatVisualizer | None
    options: PlanarWalkOptions
    control: JointControl
    fall_detector: object
    nominal_inertia: np.ndarray | None = None
    knee_window: KneeWindow | None = None


def _PlanTrajectories(plan: SagittalPlan, t, com_height) -> dict:
    """What the plan's system publishes, as trajectories of its samples at
    the control samples ``t`` (s): ``com_ref`` [x, y, z] (m, z the CoG's
    height ``com_height``), ``com_v_ref`` and ``com_a_ref`` (its rates, z
    rates 0), ``zmp_ref`` [x, y] (m), each a first-order hold exact at the
    samples, and ``schedule`` (the ContactScheduleVector, tabulated at the
    control period). A sagittal plan has y = 0. Returns those names ->
    trajectories."""
    sample = plan.sample(t)
    zeros = np.zeros(len(t))
    rows = {
        "com_ref": (sample.com[:, 0], zeros, np.full(len(t), com_height)),
        "com_v_ref": (sample.com_v[:, 0], zeros, zeros),
        "com_a_ref": (sample.com_a[:, 0], zeros, zeros),
        "zmp_ref": (sample.zmp_ref[:, 0], zeros),
    }
    trajectories = {
        name: PiecewisePolynomial.FirstOrderHold(t, np.vstack(values))
        for name, values in rows.items()
    }
    trajectories["schedule"] = ContactScheduleTrajectory(plan.schedule, CONTROL_PERIOD)
    return trajectories


def MakePlanarWalkDiagram(
    scenario: Scenario,
    options: PlanarWalkOptions | None = None,
    meshcat: Meshcat | None = None,
) -> PlanarWalkHandles:
    """Builds the walk of planar10 on ``scenario`` with the planner of
    ``options``, shown in ``meshcat`` if given.

    The joints follow the planned references with ``options.servo``.

    Raises:
        ScenarioError: for a scenario with lateral feet (``require_sagittal``).
        OptionsError: for options a walk refuses (``PlanarWalkOptions.check``).
    """
    require_sagittal(scenario)
    options = options or PlanarWalkOptions()
    check_options(options, "options")
    builder = DiagramBuilder()
    _, plant, scene_graph, robot = MakePlanar10Plant(
        options.plant.time_step,
        builder=builder,
        gains=ActuatorGainsFor(options.servo),
        payload=options.payload,
        discrete_contact_approximation=options.plant.discrete_contact_approximation,
    )
    plan = MakeSagittalPlan(scenario, options.planner, SOLE)
    # The nominal model the pattern is planned on: planar10 alone, its drives.
    _, nominal, _, nominal_robot = MakePlanar10Plant(add_ground=False)
    implicit = options.servo == "pd"
    pattern = PlanPlanarPattern(
        plan,
        CONTROL_PERIOD,
        scenario.com_height,
        PlanarWaistIk(nominal, nominal_robot),
        options.pattern,
        scenario.gravity,
        joint_stiffness=TABLE_II_GAINS.p if implicit else None,
    )
    planned = _PlanTrajectories(plan, pattern.t, scenario.com_height)
    joints = builder.AddNamedSystem(
        "joint_pattern", TrajectorySource(pattern.JointStateTrajectory())
    )
    J_n = None
    if implicit:
        control = AddJointServo(builder, plant, robot.model_instance, options.servo)
    else:
        if options.nominal_inertia == "constant":
            J_n = WalkJointInertiaRange(
                nominal, nominal_robot, pattern.t, pattern.motion.q, plan.schedule
            ).centred()
        control = _AddServo(builder, plant, robot, options, J_n)
    builder.Connect(joints.get_output_port(), control.desired_state_input)
    knee = StanceKneeWindow(plan.schedule, options.knee_disturbance)
    if options.knee_disturbance.torque != 0.0:
        AddKneeDisturbance(
            builder, plant, robot, knee, options.knee_disturbance.torque, plan.duration
        )
    planned["zmp_multibody_planned"] = PiecewisePolynomial.FirstOrderHold(
        pattern.t, pattern.zmp_multibody.T
    )
    # The F/T ZMP is read at the log's period: sampled then, not at 1 kHz,
    # by ideal sensors (FootWrenchSensorParams' defaults: the seed draws
    # nothing).
    _, zmp = AddFootWrenchZmp(
        builder,
        plant,
        robot,
        period=CONTROL_PERIOD,
        offset=sample_offset(CONTROL_PERIOD, options.plant.time_step),
        seed=0,
    )
    base = robot.floating_joint.position_start()
    fall_detector = AddFallDetector(
        builder,
        plant,
        lambda q: (q[base + 1], q[base + 2]),  # waist height, trunk pitch
        FALL_HEIGHT,
        FALL_TILT,
    )

    ports = {
        "state": plant.get_state_output_port(robot.model_instance),
        "zmp_measured": zmp.get_zmp_measured_output_port(),
        "zmp_valid": zmp.get_zmp_valid_output_port(),
        "foot_normal_forces": zmp.get_foot_normal_forces_output_port(),
        "contact_forces": plant.get_generalized_contact_forces_output_port(
            robot.model_instance
        ),
        "joint_torque": plant.get_net_actuation_output_port(robot.model_instance),
    }
    # The plan's signals: the exported ones from C++ sources; the log takes
    # them all after the run, at its sample times (signal_log).
    for name in ("com_ref", "zmp_ref", "schedule"):
        source = builder.AddNamedSystem(name, TrajectorySource(planned[name]))
        builder.ExportOutput(source.get_output_port(), name)
    builder.ExportOutput(ports["zmp_measured"], "zmp_measured")
    builder.ExportOutput(joints.get_output_port(), "joint_state_ref")
    builder.ExportOutput(ports["state"], "robot_state")
    logs = LogSignals(builder, ports, CONTROL_PERIOD, trajectories=planned)
    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            scene_graph,
            meshcat,
            MeshcatVisualizerParams(publish_period=1 / 30),
        )
    diagram = builder.Build()
    diagram.set_name(f"planar_walk_{scenario.name}_{options.planner}")
    return PlanarWalkHandles(
        diagram,
        plant,
        robot,
        plan,
        pattern,
        logs,
        visualizer,
        options,
        control,
        fall_detector,
        J_n,
        knee,
    )


def _AddServo(builder, plant, robot, options, J_n) -> JointControl:
    """The ``pd-dob`` or ``pd-no-dob`` servo with the constant nominal inertia J_n
    (kg m^2), or with the mass-matrix diagonal if J_n is None."""
    if J_n is not None:
        return AddJointServo(
            builder, plant, robot.model_instance, options.servo, nominal_inertia=J_n
        )
    cutoff = TABLE_II_CUTOFF if options.servo == "pd-dob" else 0.0
    servo = VaryingInertiaServo(
        len(robot.leg_joints), cutoff=cutoff, time_step=plant.time_step()
    )
    control = AddJointServo(
        builder, plant, robot.model_instance, options.servo, servo=servo
    )
    diagonal = builder.AddNamedSystem(
        "joint_inertia", MassMatrixDiagonal(plant, robot.leg_joints)
    )
    builder.Connect(plant.get_state_output_port(), diagonal.get_input_port())
    builder.Connect(
        diagonal.get_joint_inertia_output_port(),
        servo.get_nominal_inertia_input_port(),
    )
    return control


def simulate_planar_walk(
    scenario: Scenario,
    options: PlanarWalkOptions | None = None,
    meshcat: Meshcat | None = None,
) -> WalkResult:
    """Simulates the walk; a fall ends it early with ``fell: true``.

    Args:
        meshcat: where to show it live; with ``options.record`` and no
            meshcat, a private one on a free local port records the replay.
    """
    options = options or PlanarWalkOptions()
    if meshcat is None and options.record:
        meshcat = replay_recorder()
    h = MakePlanarWalkDiagram(scenario, options, meshcat)
    return planar_walk_result(scenario, h, *run_planar_walk(h, scenario, meshcat))


def planar_walk_simulator(h: PlanarWalkHandles) -> Simulator:
    """An initialized Simulator of the walk ``h`` in the planned posture of
    t = 0, at rest, the DOB (if any) estimating the torques that hold it."""
    simulator = Simulator(h.diagram)
    context = simulator.get_mutable_context()
    h.plant.SetPositions(
        h.plant.GetMyMutableContextFromRoot(context), h.pattern.motion.q[0]
    )
    if h.control.servo is not None and h.options.servo == "pd-dob":
        servo_context = h.control.servo.GetMyMutableContextFromRoot(context)
        h.control.servo.SetDisturbanceEstimate(
            servo_context, h.pattern.joint_torques[0]
        )
    simulator.Initialize()
    return simulator


def run_planar_walk(h: PlanarWalkHandles, scenario: Scenario, meshcat=None):
    """Simulates the walk ``h`` of ``scenario`` from the planned posture of
    t = 0, at rest, until the plan ends or the robot falls, recording the
    replay in ``meshcat`` if the options say so. Returns (the logs, name ->
    SignalSamples; when the robot fell, s, or None; the simulated time, s; (the
    wall time, the CPU time) of the simulation, s; the replay's HTML or
    None)."""
    simulator = planar_walk_simulator(h)
    context = simulator.get_context()
    cpu = time.process_time()
    simulated, wall, replay = simulate_recorded(
        simulator,
        h.plan.duration,
        h.visualizer,
        meshcat,
        h.options.record,
        scenario.name,
        h.options.quiet,
    )
    logs = FindLogs(h.logs, context)
    cpu = time.process_time() - cpu
    detector = h.fall_detector
    fall_time = detector.fall_time(detector.GetMyContextFromRoot(context))
    return logs, fall_time, simulated, (wall, cpu), replay
