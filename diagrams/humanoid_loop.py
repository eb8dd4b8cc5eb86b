"""What the humanoid's jobs (the walk, the balance tests) wire around the
plant, and how they run.

The plant carries the model error (``com_offset``, ``payload``); the sensors
are the ankle F/T sensors -> measured ZMP, the chest IMU -> trunk attitude,
and, as ground truth, the ZMP of the plant's contact forces (logged, and
computed after the run: ``true_zmp``); Kaynov's stabilizer adds
its corrections to the joint references of the job's pattern
(``joint_reference_adder``) before the plant's PD motors. The fall detector
ends a run when the pelvis drops or the trunk tips over.

The options are ``humanoid_options.HumanoidLoopOptions``; a run stands for
``standing_time`` first (the start-up sway, then the IMU's alignment). What
a run derives from them at its control period (``run_timing``), the
sensors as run (``sensor_params_as_run``) and the loops that run
(``stabilizer_on``) are handed to the systems here.
"""

import dataclasses

import numpy as np
from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.primitives import Adder

from zmpwalk.diagrams.humanoid_options import (
    HumanoidLoopOptions,
    RunTiming,
    run_timing,
    stabilizer_on,
)
from zmpwalk.diagrams.humanoid_sensors import (
    AddHumanoidDcmEstimator,
    AddHumanoidFootWrenchZmp,
    AddHumanoidImu,
)
from zmpwalk.diagrams.results.signal_log import FindLogs, LogSignals
from zmpwalk.diagrams.results.walk_result import simulate_recorded
from zmpwalk.models.humanoid import MakeHumanoidPlant
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.robot_figures import RobotFigures
from zmpwalk.systems.control.stabilizer import (
    DecoupledStabilizer,
    DesignDecoupledStabilizer,
)
from zmpwalk.systems.control.stabilizer_params import resolved_stabilizer_params
from zmpwalk.systems.sensors.contact_zmp import (
    BasePositionAtStepStart,
    ZmpFromBaseContactWrench,
)
from zmpwalk.systems.sensors.fall_detector import (
    AddFallDetector,
    QuaternionBaseTrunkPose,
)

FALL_DROP = 0.2  # m, of the pelvis below its initial height (0.65 m -> 0.45 m)
FALL_TILT = 0.6  # rad, trunk tilt
N_JOINT_STATE = 24  # [q (12); v (12)] of the leg motors, leg_joints order


def AddHumanoidPlant(builder, options: HumanoidLoopOptions):
    """The humanoid of ``options.robot`` with the model error of ``options``
    (HumanoidPlant)."""
    return MakeHumanoidPlant(
        options.robot,
        time_step=options.plant.time_step,
        com_offset=[float(v) for v in options.com_offset],
        payload=float(options.payload),
        builder=builder,
        plant_config=options.plant,
    )


@dataclasses.dataclass
class HumanoidLoop:
    """What AddHumanoidLoop added around the plant.

    Args:
        parts: the HumanoidPlant.
        options: the job's options.
        zmp: the F/T sensors' ZmpFromFootWrenches (measured ZMP).
        imu: the chest IMU's ImuAttitude (estimated trunk roll and pitch).
        fall_detector: the FallDetector.
        stabilizer: the DecoupledStabilizer, or None when it is off.
        design: its StabilizerDesign, or None.
        desired_state: the output port the motors' desired state comes from.
        timing: the RunTiming the sensors and the stabilizer run at.
        dcm_estimator: the DcmEstimator, or None without footholds.
    """

    parts: object
    options: HumanoidLoopOptions
    zmp: object
    imu: object
    fall_detector: object
    stabilizer: object
    design: object
    desired_state: object
    timing: RunTiming
    dcm_estimator: object = None


def AddHumanoidLoop(
    builder,
    parts,
    options,
    figures: RobotFigures,
    zmp_ref_port,
    desired_port,
    foot_shares_port,
    imu_acceleration_port=None,
    zmp_planned_port=None,
    *,
    period,
    duration,
    footholds_port=None,
) -> HumanoidLoop:
    """Adds the sensors and the stabilizer of ``options`` at the control
    ``period`` (s; as run: ``run_timing``, ``sensor_params_as_run``), the
    loops ``stabilizer_on`` says, designed from the nominal robot's
    ``figures`` in the job's posture (its attitude bandwidth resolved for
    the robot: ``resolved_stabilizer_params``) and following
    ``zmp_ref_port``, and drives the motors with ``desired_port`` plus the
    stabilizer's correction, which the feet share as ``foot_shares_port``
    plans ([right, left], summing to 1). The IMU's planned acceleration, if
    given, is taken out of its accelerometer (``AddImuAttitudeEstimator``).
    The ZMP the pattern gives on its own is ``zmp_planned_port``
    (``DecoupledStabilizer``), by default the reference. The job runs for
    ``duration`` s (the IMU's noise is drawn up to then). With
    ``footholds_port`` (where the feet rest: [right x, y, left x, y]) the
    DCM estimator reads the sensors (``AddHumanoidDcmEstimator``).

    Raises:
        OptionsError: for a control period off the plant's steps
            (``run_timing``).
    """
    timing = run_timing(options, period)
    plant, robot = parts.plant, parts.robot
    _, zmp = AddHumanoidFootWrenchZmp(builder, parts, options, timing, duration)
    imu = AddHumanoidImu(
        builder, parts, options, timing, duration, imu_acceleration_port
    )
    dcm_estimator = None
    if footholds_port is not None:
        dcm_estimator = AddHumanoidDcmEstimator(
            builder,
            parts,
            options,
            timing,
            figures.com_height,
            zmp,
            imu,
            footholds_port,
        )
    fall_detector = AddFallDetector(
        builder,
        plant,
        QuaternionBaseTrunkPose(robot.floating_joint.position_start()),
        figures.X_WPelvis.translation()[2] - FALL_DROP,
        FALL_TILT,
    )
    stabilizer = design = None
    on = stabilizer_on(options)
    if on["zmp_control"] or on["attitude_control"]:
        params = resolved_stabilizer_params(options.stabilizer_params, options.robot)
        # The stabilizer knows the nominal robot, not the model error.
        design = DesignDecoupledStabilizer(params, figures, period=timing.period)
        stabilizer = builder.AddNamedSystem(
            "stabilizer",
            DecoupledStabilizer(
                design,
                params,
                zmp_control=on["zmp_control"],
                attitude_control=on["attitude_control"],
                attitude_start_time=timing.attitude_start_time,
            ),
        )
        planned = zmp_ref_port if zmp_planned_port is None else zmp_planned_port
        _connect_stabilizer(
            builder, zmp, imu, (zmp_ref_port, planned, foot_shares_port), stabilizer
        )
    target = parts.leg_desired_state
    if stabilizer is None:
        builder.Connect(desired_port, target)
        desired_state = desired_port
    else:
        adder = builder.AddNamedSystem("joint_reference_adder", Adder(2, N_JOINT_STATE))
        builder.Connect(desired_port, adder.get_input_port(0))
        builder.Connect(
            stabilizer.get_desired_state_correction_output_port(),
            adder.get_input_port(1),
        )
        builder.Connect(adder.get_output_port(), target)
        desired_state = adder.get_output_port()
    return HumanoidLoop(
        parts,
        options,
        zmp,
        imu,
        fall_detector,
        stabilizer,
        design,
        desired_state,
        timing,
        dcm_estimator,
    )


def _connect_stabilizer(builder, zmp, imu, plan_ports, stabilizer):
    zmp_ref_port, planned_port, foot_shares_port = plan_ports
    for output, input in (
        (zmp.get_zmp_measured_output_port(), stabilizer.get_zmp_measured_input_port()),
        (foot_shares_port, stabilizer.get_foot_shares_input_port()),
        (zmp_ref_port, stabilizer.get_zmp_ref_input_port()),
        (planned_port, stabilizer.get_zmp_planned_input_port()),
        (
            imu.estimator.get_roll_pitch_output_port(),
            stabilizer.get_trunk_roll_pitch_input_port(),
        ),
    ):
        builder.Connect(output, input)


def AddHumanoidLogsAndPorts(builder, loop, zmp_ref_port, period, extra):
    """Logs (one sample per ``period`` s) of the loop's signals, the job's
    ``zmp_ref_port`` and its ``extra`` ports (name -> port), and exports
    ``zmp_ref``, ``zmp_measured``, ``trunk_roll_pitch``, ``desired_state`` (the
    references the motors get) and ``plant_state``. Returns name ->
    LoggedSignal (one logger, ``signal_log.LogSignals``)."""
    plant = loop.parts.plant
    zmp = loop.zmp
    attitude = loop.imu.estimator.get_roll_pitch_output_port()
    ports = {
        "state": plant.get_state_output_port(),
        "zmp_measured": zmp.get_zmp_measured_output_port(),
        "zmp_valid": zmp.get_zmp_valid_output_port(),
        "foot_normal_forces": zmp.get_foot_normal_forces_output_port(),
        "contact_forces": plant.get_generalized_contact_forces_output_port(
            loop.parts.robot.model_instance
        ),
        "attitude": attitude,
        "zmp_ref": zmp_ref_port,
        **extra,
        "desired_state": loop.desired_state,
    }
    if (stabilizer := loop.stabilizer) is not None:
        ports["correction"] = stabilizer.get_desired_state_correction_output_port()
    if (estimator := loop.dcm_estimator) is not None:
        ports["dcm_estimate"] = estimator.get_estimate_output_port()
    logs = LogSignals(builder, ports, period)
    for name in ("zmp_ref", "zmp_measured", "desired_state"):
        builder.ExportOutput(ports[name], name)
    builder.ExportOutput(attitude, "trunk_roll_pitch")
    builder.ExportOutput(plant.get_state_output_port(), "plant_state")
    return logs


@dataclasses.dataclass
class HumanoidDiagram:
    """What a humanoid job's builder returns (the walk's and the balance
    test's add their own fields).

    Args:
        loop: the HumanoidLoop around the plant.
        logs: name -> LoggedSignal (AddHumanoidLogsAndPorts).
        options: the job's options (as run, the derived values aside:
            ``HumanoidLoop.timing``).
        q0, X_WPelvis0: the initial posture (joint angles rad, pelvis pose).
        duration: s, how long the job runs.
    """

    diagram: object
    plant: object
    robot: object
    loop: HumanoidLoop
    logs: dict
    visualizer: object
    options: HumanoidLoopOptions
    q0: np.ndarray
    X_WPelvis0: RigidTransform
    duration: float


def BuildHumanoidDiagram(
    builder, name, loop, logs, meshcat, posture, duration
) -> HumanoidDiagram:
    """Adds Meshcat (at 30 Hz, if ``meshcat`` is given), builds the diagram,
    names it ``name`` and returns its HumanoidDiagram; ``posture`` is
    (q0, X_WPelvis0)."""
    parts = loop.parts
    visualizer = None
    if meshcat is not None:
        visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            parts.scene_graph,
            meshcat,
            MeshcatVisualizerParams(publish_period=1 / 30),
        )
    diagram = builder.Build()
    diagram.set_name(name)
    q0, X_WPelvis0 = posture
    return HumanoidDiagram(
        diagram=diagram,
        plant=parts.plant,
        robot=parts.robot,
        loop=loop,
        logs=logs,
        visualizer=visualizer,
        options=loop.options,
        q0=q0,
        X_WPelvis0=X_WPelvis0,
        duration=duration,
    )


@dataclasses.dataclass
class HumanoidRun:
    """What run_humanoid returns: the logs (name -> SignalSamples), when the
    robot fell (s, or None), the simulated and wall time (s) and the
    replay's HTML or None."""

    logs: dict
    fall_time: float | None
    simulated: float
    wall: float
    replay_html: str | None


def true_zmp(h: HumanoidDiagram, logs) -> np.ndarray:
    """The ground-truth ZMP (n, 2), m, at each row of the logs (name ->
    SignalSamples) of ``h``'s run: ``contact_zmp.ZmpFromBaseContactWrench`` of
    the contact wrench on the pelvis's floating joint, moment about where
    the pelvis was when the plant computed it."""
    plant, joint = h.plant, h.robot.floating_joint
    rows = plant.GetVelocitiesFromArray(
        h.robot.model_instance, np.arange(plant.num_velocities(), dtype=float)
    ).astype(int)
    i = list(rows).index(joint.velocity_start())
    wrench = logs["contact_forces"].data()[i : i + 6].T
    state = logs["state"].data()
    # [qw, qx, qy, qz, x, y, z] and [w (3), v (3)] of the floating joint.
    p_start = joint.position_start() + 4
    v_start = plant.num_positions() + joint.velocity_start() + 3
    p_WPelvis = BasePositionAtStepStart(
        plant, state[p_start : p_start + 3].T, state[v_start : v_start + 3].T
    )
    return ZmpFromBaseContactWrench(wrench, p_WPelvis)[0]


def humanoid_simulator(h: HumanoidDiagram) -> Simulator:
    """An initialized Simulator of ``h`` in its initial posture."""
    simulator = Simulator(h.diagram)
    plant_context = h.plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    SetHumanoidPosture(h.plant, plant_context, h.robot, h.q0, h.X_WPelvis0)
    simulator.Initialize()
    return simulator


def run_humanoid(h: HumanoidDiagram, meshcat, label: str) -> HumanoidRun:
    """Simulates ``h`` from its initial posture for ``h.duration`` (a fall
    ends it), recording the replay in ``meshcat`` if the options say so."""
    simulator = humanoid_simulator(h)
    context = simulator.get_context()
    simulated, wall, replay = simulate_recorded(
        simulator,
        h.duration,
        h.visualizer,
        meshcat,
        h.options.record,
        label,
        h.options.quiet,
    )
    logs = FindLogs(h.logs, context)
    detector = h.loop.fall_detector
    fall_time = detector.fall_time(detector.GetMyContextFromRoot(context))
    if fall_time is None and simulated < h.duration - 1e-9:
        fall_time = simulated  # the solver failed (run_with_progress)
    return HumanoidRun(logs, fall_time, simulated, wall, replay)


def fell_first(metrics: dict) -> dict:
    """``fell`` first, then the rest, in a stable order."""
    return {"fell": metrics.pop("fell"), **metrics}
