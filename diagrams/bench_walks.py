"""``zmpwalk bench``'s walk figures: how fast each walk runs against its
plant alone, and what a walk costs besides its simulation.

- **Walk against plant.** Each walk is simulated without the replay
  recording; then its plant alone, at the same step and with the same model
  error, replays the joint references the motors got open-loop from a
  ``TrajectorySource``, from the same initial posture: for the humanoid's
  default walk (kaynov-ten-steps, stabilizer, sensor noise, the 2 cm trunk
  CoM offset) the references logged every control period (a first-order
  hold), for planar10's shibuya-table3-lpm walk its planned joint pattern
  (on Drake's implicit PD).
  The walk's speed over the replay's is what the walk's systems cost;
  measured in the same run, the ratio holds under the machine's load. Both
  are given as realtime factors of the wall time and of the process's CPU
  time: on a machine whose cores other work shares, the wall time counts
  the waits and the CPU time does not. Each is the least of ``REPEATS``
  runs, the walk's and the replay's interleaved: another process on the
  machine can slow a single run down by more than 2x.
- **Where the walk's time goes.** In the same runs (the humanoid's walk
  and its bare plant alone are those of the figure above), the plant alone
  also replays the walk's references with each of the walk's sensor groups
  added (their outputs unused): the ankle F/T sensors and their ZMP; the
  IMU (Drake's gyroscope and accelerometer, integrated every plant step,
  the noise model and the attitude filter, without the walk's
  planned-acceleration subtraction); the fall detector. Each group's cost
  is its CPU time per simulated second over the bare plant's, the least of
  ``REPEATS`` runs; the walk's own figure (its stabilizer, the pattern
  sources, the logs, and all of the above) is its runs' least.
- **Process overhead**, each part the least of ``REPEATS`` runs.
  ``zmpwalk walk`` run as a user runs it, in a fresh
  interpreter: its wall time less its simulation's is the overhead; the
  imports alone, in another fresh interpreter; and in this process the
  diagram build (the pattern planned) and the metrics, then the files
  (log.csv, walk.png, replay.html, options.yaml, metrics.json), the figure
  drawn by a ``painter.Painter`` as ``zmpwalk walk`` draws it, and again in
  this process.
"""

import dataclasses
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.humanoid_loop import AddHumanoidPlant, run_humanoid
from zmpwalk.diagrams.humanoid_walk import (
    HumanoidWalkOptions,
    MakeHumanoidWalkDiagram,
    simulate_humanoid_walk,
)
from zmpwalk.diagrams.painter import Painter
from zmpwalk.diagrams.planar_walk import (
    MakePlanarWalkDiagram,
    PlanarWalkOptions,
    run_planar_walk,
)
from zmpwalk.diagrams.walk_result import write_walk_result
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.planar10 import MakePlanar10Plant
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.sensors.attitude_estimator import AddImuAttitudeEstimator
from zmpwalk.systems.sensors.fall_detector import (
    AddFallDetector,
    QuaternionBaseTrunkPose,
)
from zmpwalk.systems.sensors.ft_zmp import AddFootWrenchZmp

SCENARIO = "kaynov-ten-steps"
REPEATS = 3
PLANAR_SCENARIO = "shibuya-table3-lpm"
# What `zmpwalk walk` imports before it runs a humanoid walk.
WALK_IMPORTS = (
    "import zmpwalk.diagrams.cli, zmpwalk.diagrams.commands, "
    "zmpwalk.diagrams.humanoid_walk"
)


def _timed(f):
    """(f(), wall s, CPU s of this process)."""
    wall, cpu = time.perf_counter(), time.process_time()
    value = f()
    return value, time.perf_counter() - wall, time.process_time() - cpu


def _feet_x(robot, context) -> float:
    """m, the forward position of the feet's midpoint."""
    x = [robot.sole[s].EvalPoseInWorld(context).translation()[0] for s in SIDES]
    return sum(x) / len(x)


def _replay(builder, plant, robot, trajectory, set_posture, end_time) -> dict:
    """Simulates ``plant`` (of ``robot``, in ``builder``) following the
    desired state ``trajectory`` open-loop for ``end_time`` s from the
    posture ``set_posture(plant_context)`` sets. Returns the simulated and
    the wall and CPU time (s) and the distance the feet walked (m)."""
    source = builder.AddNamedSystem("joint_references", TrajectorySource(trajectory))
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    set_posture(context)
    simulator.Initialize()
    start = _feet_x(robot, context)
    _, wall, cpu = _timed(lambda: simulator.AdvanceTo(end_time))
    return {
        "simulated_s": end_time,
        "wall_s": wall,
        "cpu_s": cpu,
        "distance_m": _feet_x(robot, context) - start,
    }


def _least(timings: list) -> dict:
    """The first of ``timings`` (dicts of simulated_s, wall_s, cpu_s, ...)
    with the least wall and the least CPU time of them all."""
    least = dict(timings[0])
    for key in ("wall_s", "cpu_s"):
        least[key] = min(t[key] for t in timings)
    return least


def _against(walk: dict, replay: dict, plant_step: float) -> dict:
    """The realtime factors (wall and CPU) of the timings ``walk`` and
    ``replay`` (simulated_s, wall_s, cpu_s), the walk's over the replay's,
    and the distance the replay walked."""
    out = {"plant_time_step_s": plant_step, "simulated_s": walk["simulated_s"]}
    for name, timing in (("walk", walk), ("replay", replay)):
        for clock, key in (("", "wall_s"), ("_cpu", "cpu_s")):
            factor = timing["simulated_s"] / timing[key]
            out[f"{name}_realtime_factor{clock}"] = factor
    for clock in ("", "_cpu"):
        out[f"walk_over_replay{clock}"] = (
            out[f"walk_realtime_factor{clock}"] / out[f"replay_realtime_factor{clock}"]
        )
    out["replay_distance_m"] = replay["distance_m"]
    return out


def _humanoid_replay(h, run, add_sensors=None) -> dict:
    """``_replay`` of the plant of the humanoid walk ``h`` (with
    ``add_sensors(builder, HumanoidPlant)`` if given) replaying the desired
    state of its ``run`` (the log, a first-order hold) from its posture."""
    log = run.logs["desired_state"]
    builder = DiagramBuilder()
    parts = AddHumanoidPlant(builder, h.options)
    if add_sensors is not None:
        add_sensors(builder, parts)
    return _replay(
        builder,
        parts.plant,
        parts.robot,
        PiecewisePolynomial.FirstOrderHold(log.sample_times(), log.data()),
        lambda c: SetHumanoidPosture(parts.plant, c, parts.robot, h.q0, h.X_WPelvis0),
        run.simulated,
    )


def planar_walk_against_plant(
    options: PlanarWalkOptions | None = None,
    scenario_name: str = PLANAR_SCENARIO,
    repeats: int = REPEATS,
) -> dict:
    """planar10's walk of ``scenario_name`` with ``options`` (default: the
    ``lpm`` planner, the PD + DOB servo) without the replay recording, and
    planar10 alone, its joints on Drake's implicit PD at Table II's gains
    whatever the walk's servo, replaying the planned joint pattern, the
    least of REPEATS interleaved runs each: ``_against``."""
    options = dataclasses.replace(options or PlanarWalkOptions(), record=False)
    scenario = load_scenario(scenario_name)
    h = MakePlanarWalkDiagram(scenario, options)
    walks, replays = [], []
    for _ in range(repeats):
        (_, _, simulated, (wall, _), _), _, cpu = _timed(
            lambda: run_planar_walk(h, scenario)
        )
        walks.append({"simulated_s": simulated, "wall_s": wall, "cpu_s": cpu})
        builder = DiagramBuilder()
        _, plant, _, robot = MakePlanar10Plant(
            options.plant.time_step,
            builder=builder,
            payload=options.payload,
            discrete_contact_approximation=options.plant.discrete_contact_approximation,
        )
        replays.append(
            _replay(
                builder,
                plant,
                robot,
                h.pattern.JointStateTrajectory(),
                lambda c, p=plant: p.SetPositions(c, h.pattern.motion.q[0]),
                simulated,
            )
        )
    return _against(_least(walks), _least(replays), options.plant.time_step)


def _sensor_groups(options, duration):
    """name -> adds that sensor group of the walk's ``options`` (as run),
    running for ``duration`` s, to (builder, HumanoidPlant)."""
    return {
        "ft_zmp": lambda b, parts: AddFootWrenchZmp(
            b, parts.plant, parts.robot, options.ft_sensor, duration=duration
        ),
        "imu": lambda b, parts: AddImuAttitudeEstimator(
            b,
            parts.plant,
            parts.robot.imu_frame,
            options.imu_noise,
            options.attitude_estimator,
            duration=duration,
        ),
        "fall_detector": lambda b, parts: AddFallDetector(
            b,
            parts.plant,
            QuaternionBaseTrunkPose(parts.robot.floating_joint.position_start()),
            0.0,
            1.0,
        ),
    }


def humanoid_walk_timings(
    options: HumanoidWalkOptions | None = None, repeats: int = REPEATS
) -> dict:
    """The walk of SCENARIO with ``options`` (default: the default walk)
    without the replay recording, ``repeats`` times, each run followed by
    its plant alone replaying the desired state its motors got (the log, a
    first-order hold), bare and with each sensor group (module docstring).
    The walk's timings serve both figures, so that they agree:

    - ``against``: the walk against its bare plant alone, the least of the
      runs each (``_against``);
    - ``costs``: CPU ms per simulated second of the walk and of the bare
      plant alone (``walk``, ``plant_alone``), and each group's cost over
      the bare plant (``ft_zmp``, ``imu``, ``fall_detector``), the least of
      the runs each.
    """
    options = dataclasses.replace(options or HumanoidWalkOptions(), record=False)
    h = MakeHumanoidWalkDiagram(load_scenario(SCENARIO), options)
    variants = {"plant_alone": None, **_sensor_groups(h.options, h.duration)}
    walks, replays = [], {name: [] for name in variants}
    run = None
    for _ in range(repeats):
        walk, _, cpu = _timed(lambda: run_humanoid(h, None, SCENARIO))
        walks.append({"simulated_s": walk.simulated, "wall_s": walk.wall, "cpu_s": cpu})
        run = run or walk  # its log gives the references every replay follows
        for name, add in variants.items():
            replays[name].append(_humanoid_replay(h, run, add))
    least = {name: _least(timings) for name, timings in replays.items()}
    walk = _least(walks)
    per_second = {
        name: 1e3 * timing["cpu_s"] / timing["simulated_s"]
        for name, timing in (("walk", walk), *least.items())
    }
    costs = {"plant_alone": per_second["plant_alone"], "walk": per_second["walk"]}
    for name in variants:
        if name != "plant_alone":
            costs[name] = per_second[name] - per_second["plant_alone"]
    return {
        "against": _against(walk, least["plant_alone"], options.plant.time_step),
        "costs": costs,
    }


def _fresh_interpreter(arguments) -> float:
    """Wall seconds of ``python arguments`` in a fresh interpreter."""
    start = time.perf_counter()
    subprocess.run([sys.executable, *arguments], check=True, capture_output=True)
    return time.perf_counter() - start


def walk_overhead() -> dict:
    """The overhead of a walk (module docstring), in seconds, each the least
    of REPEATS interleaved runs (the host's load swings a fresh process's
    time by half): ``total`` (a fresh ``zmpwalk walk`` less its
    simulation), and its parts: ``imports`` (a fresh interpreter),
    ``build`` (alone), ``build_and_metrics`` (a walk in this process less
    its simulation, timed in one call), and the files: ``files_painted`` as
    ``zmpwalk walk`` writes them, the figure drawn by a Painter started
    before the walk, and ``files`` with the figure drawn in this process
    (the first run's alone)."""
    scenario = load_scenario(SCENARIO)
    with tempfile.TemporaryDirectory() as folder:
        runs = [_overhead_run(scenario, Path(folder)) for _ in range(REPEATS)]
    times = {key: min(run[key] for run in runs) for key in runs[0]}
    # The first run's: later runs draw in a process that has imported
    # matplotlib and drawn, which a fresh `zmpwalk walk` has not.
    times["files_s"] = runs[0]["files_s"]
    return times


def _overhead_run(scenario, folder: Path) -> dict:
    """One run of each of ``walk_overhead``'s timings, in seconds."""
    out = folder / "walk"
    command = ["-m", "zmpwalk.diagrams.cli", "walk", SCENARIO, "--out", str(out)]
    wall = _fresh_interpreter(command)
    simulated = json.loads((out / "metrics.json").read_text())["wall_time_s"]
    run = {
        "total_s": wall - simulated,
        "imports_s": _fresh_interpreter(["-c", WALK_IMPORTS]),
        "build_s": _timed(lambda: MakeHumanoidWalkDiagram(scenario))[1],
    }
    with Painter() as painter:
        result, whole, _ = _timed(lambda: simulate_humanoid_walk(scenario))
        run["build_and_metrics_s"] = whole - result.metrics["wall_time_s"]
        run["files_painted_s"] = _timed(
            lambda: write_walk_result(folder / "painted", result, painter)
        )[1]
    run["files_s"] = _timed(lambda: write_walk_result(folder / "again", result))[1]
    return run
