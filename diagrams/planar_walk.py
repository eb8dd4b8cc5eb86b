"""The sagittal walk of planar10: scenario -> planner -> pattern planned
whole (``planar_pattern``: the waist corrected for the multibody robot, the
joint references with the PD sag feed-forward) -> joint servos -> plant ->
ZMP from the ankle F/T welds, and from the contact results as ground truth.

Every sagittal planner here is a closed form or a pattern generated before
the walk (``sagittal_planner``), so nothing in the chain from the plan to
the joint references has a feedback input: the references are computed
offline and played back from a TrajectorySource, with no IK in the loop.

``MakePlanarWalkDiagram`` wires the systems; ``simulate_planar_walk`` runs a
scenario and returns the log, the metrics, the figures, the replay and the
options (``planar_log``).
"""

import dataclasses

import numpy as np
from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams
from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.planar_log import planar_feet, planar_walk_result
from zmpwalk.diagrams.replay import replay_recorder
from zmpwalk.diagrams.walk_result import FallDetector, WalkResult, simulate_recorded
from zmpwalk.models.planar10 import SOLE, MakePlanar10Plant
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.pattern.planar_pattern import (
    PlanarPatternOptions,
    PlanPlanarPattern,
)
from zmpwalk.systems.pattern.sagittal_planner import MakeSagittalPlan, SagittalPlan
from zmpwalk.systems.pattern.walking_pattern import WalkingPattern
from zmpwalk.systems.planning.contact_schedule import ContactScheduleTrajectory
from zmpwalk.systems.planning.scenario import Scenario, require_sagittal
from zmpwalk.systems.sensors.contact_zmp import AddContactZmp
from zmpwalk.systems.sensors.ft_sensor import FootWrenchSensorParams
from zmpwalk.systems.sensors.ft_zmp import AddFootWrenchZmp
from zmpwalk.systems.sensors.noise import sample_offset

CONTROL_PERIOD = 5e-3  # s, the pattern's samples; the log has one row per period.
FALL_HEIGHT = 0.3  # m, waist below this is a fall.
FALL_TILT = 0.6  # rad, trunk pitch beyond this is a fall.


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
    record: bool = True
    quiet: bool = True
    plant: MultibodyPlantConfig = dataclasses.field(
        default_factory=lambda: MultibodyPlantConfig(
            time_step=1e-3,
            contact_model="point",
            discrete_contact_approximation="lagged",
        )
    )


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


def _AddPlanSources(builder, plan: SagittalPlan, t, com_height) -> dict:
    """What the plan's system publishes, for the log, as C++ sources of its
    samples at the control samples ``t`` (s): ``com_ref`` [x, y, z] (m, z
    the CoG's height ``com_height``), ``com_v_ref`` and ``com_a_ref`` (its
    rates, z rates 0), ``zmp_ref`` [x, y] (m), each a first-order hold exact
    at the samples, and ``schedule`` (the ContactScheduleVector, tabulated
    at the control period).
    A sagittal plan has y = 0. Returns those names -> output ports."""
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
    return {
        name: builder.AddNamedSystem(
            name, TrajectorySource(trajectory)
        ).get_output_port()
        for name, trajectory in trajectories.items()
    }


def MakePlanarWalkDiagram(
    scenario: Scenario,
    options: PlanarWalkOptions | None = None,
    meshcat: Meshcat | None = None,
) -> PlanarWalkHandles:
    """Builds the walk of planar10 on ``scenario`` with the planner of
    ``options``, shown in ``meshcat`` if given.

    The joints follow the planned references with Drake's implicit PD
    actuators (the paper's PD + DOB is unstable on this model:
    ``systems/control/joint_servo.py``).

    Raises:
        ScenarioError: for a scenario with lateral feet (``require_sagittal``).
    """
    require_sagittal(scenario)
    options = options or PlanarWalkOptions()
    builder = DiagramBuilder()
    _, plant, scene_graph, robot = MakePlanar10Plant(
        options.plant.time_step,
        builder=builder,
        discrete_contact_approximation=options.plant.discrete_contact_approximation,
    )
    plan = MakeSagittalPlan(scenario, options.planner, SOLE)
    # The nominal model the pattern is planned on: planar10 alone, the same
    # PD gains.
    _, nominal, _, nominal_robot = MakePlanar10Plant(add_ground=False)
    pattern = PlanPlanarPattern(
        plan,
        CONTROL_PERIOD,
        scenario.com_height,
        PlanarWaistIk(nominal, nominal_robot),
        options.pattern,
        scenario.gravity,
    )
    plan_ports = _AddPlanSources(builder, plan, pattern.t, scenario.com_height)
    joints = builder.AddNamedSystem(
        "joint_pattern", TrajectorySource(pattern.JointStateTrajectory())
    )
    builder.Connect(
        joints.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    zmp_multibody = builder.AddNamedSystem(
        "zmp_multibody_pattern",
        TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(pattern.t, pattern.zmp_multibody.T)
        ),
    )
    # The F/T ZMP is read at the log's period: sampled then, not at 1 kHz.
    ft = FootWrenchSensorParams(
        period=CONTROL_PERIOD,
        offset=sample_offset(CONTROL_PERIOD, options.plant.time_step),
    )
    _, zmp = AddFootWrenchZmp(builder, plant, robot, ft)
    truth = AddContactZmp(builder, plant, planar_feet(robot))

    ports = {
        "state": plant.get_state_output_port(robot.model_instance),
        **plan_ports,
        "zmp_multibody_planned": zmp_multibody.get_output_port(),
        "zmp_measured": zmp.get_zmp_measured_output_port(),
        "zmp_valid": zmp.get_zmp_valid_output_port(),
        "foot_normal_forces": zmp.get_foot_normal_forces_output_port(),
        "zmp_true": truth.get_zmp_output_port(),
        "zmp_true_valid": truth.get_zmp_valid_output_port(),
        "joint_torque": plant.get_net_actuation_output_port(robot.model_instance),
    }
    for name in ("com_ref", "zmp_ref", "schedule", "zmp_measured", "zmp_true"):
        builder.ExportOutput(ports[name], name)
    builder.ExportOutput(joints.get_output_port(), "joint_state_ref")
    builder.ExportOutput(ports["state"], "robot_state")
    logs = {
        name: LogVectorOutput(port, builder, publish_period=CONTROL_PERIOD)
        for name, port in ports.items()
    }
    for name, log in logs.items():
        log.set_name(f"log_{name}")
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
        diagram, plant, robot, plan, pattern, logs, visualizer, options
    )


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


def run_planar_walk(h: PlanarWalkHandles, scenario: Scenario, meshcat=None):
    """Simulates the walk ``h`` of ``scenario`` from the planned posture of
    t = 0, at rest, until the plan ends or the robot falls, recording the
    replay in ``meshcat`` if the options say so. Returns (the logs, name ->
    VectorLog; the FallDetector; the simulated and wall time, s; the
    replay's HTML or None)."""
    simulator = Simulator(h.diagram)
    context = simulator.get_mutable_context()
    plant_context = h.plant.GetMyMutableContextFromRoot(context)
    h.plant.SetPositions(plant_context, h.pattern.motion.q[0])
    simulator.Initialize()
    base = h.robot.floating_joint.position_start()

    def trunk_pose(root_context):
        q = h.plant.GetPositions(h.plant.GetMyContextFromRoot(root_context))
        return q[base + 1], q[base + 2]

    detector = FallDetector(
        trunk_pose, FALL_HEIGHT, FALL_TILT, check_period=CONTROL_PERIOD
    )
    simulator.set_monitor(detector)
    simulated, wall, replay = simulate_recorded(
        simulator,
        h.plan.duration,
        h.visualizer,
        meshcat,
        h.options.record,
        scenario.name,
        h.options.quiet,
    )
    logs = {name: log.FindLog(context) for name, log in h.logs.items()}
    return logs, detector, simulated, wall, replay
