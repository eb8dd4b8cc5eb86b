"""``zmpwalk bench``'s walk figures: how fast each walk runs against its
plant alone, and what a walk costs besides its simulation.

- **Walk against plant.** Each walk is simulated without the replay
  recording, and beside it its plant alone, at the same step and with the
  same model error, replays the joint references the motors got open-loop
  from a ``TrajectorySource``, from the same initial posture: for the
  humanoid's default walk (kaynov-ten-steps, stabilizer, sensor noise, the
  2 cm trunk CoM offset) the references logged every control period in a
  first run of the walk (a first-order hold), for planar10's
  shibuya-table3-lpm walk its planned joint pattern (on Drake's implicit
  PD). The walk's speed over the replay's is what the walk's systems cost.
  The two run in lockstep (``_lockstep``): each simulator in turn advances
  by SLICE s of simulated time, so that both see the same machine. This
  host's speed drifts by 2x within minutes, which whole runs one after the
  other, even interleaved, do not cancel (the ratio of the least of three
  such runs each swung from 0.50 to 0.70 for the same code); in lockstep
  the ratio holds within a few percent, and a plant against itself gives
  1.00. The figures are realtime factors of the wall time and of the
  process's CPU time (on a machine whose cores other work shares, the wall
  time counts the waits and the CPU time does not), of the totals of
  ``REPEATS`` lockstep rounds.
- **Where the walk's time goes.** In the same lockstep, the plant alone
  also replays the walk's references with each of the walk's sensor groups
  added (their outputs unused): the ankle F/T sensors and their ZMP; the
  IMU (Drake's gyroscope and accelerometer, integrated every plant step,
  the noise model and the attitude filter, without the walk's
  planned-acceleration subtraction); the fall detector. Each group's cost
  is its CPU time per simulated second over the bare plant's; the walk's
  own figure counts its stabilizer, the pattern sources, the logs, and all
  of the above.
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
import math
import subprocess
import sys
import tempfile
import time
from functools import partial
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.humanoid_loop import (
    AddHumanoidPlant,
    humanoid_simulator,
    run_humanoid,
)
from zmpwalk.diagrams.humanoid_sensors import AddHumanoidFootWrenchZmp, AddHumanoidImu
from zmpwalk.diagrams.humanoid_walk import (
    HumanoidWalkOptions,
    MakeHumanoidWalkDiagram,
    simulate_humanoid_walk,
)
from zmpwalk.diagrams.planar_walk import (
    MakePlanarWalkDiagram,
    PlanarWalkOptions,
    planar_walk_simulator,
)
from zmpwalk.diagrams.results.painter import Painter
from zmpwalk.diagrams.results.walk_result import write_walk_result
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.planar10 import MakePlanar10Plant
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.sensors.fall_detector import (
    AddFallDetector,
    QuaternionBaseTrunkPose,
)

SCENARIO = "kaynov-ten-steps"
REPEATS = 3
SLICE = 0.25  # s of simulated time a lockstep advances each simulator by
ENDED = SimulatorStatus.ReturnReason.kReachedTerminationCondition
PLANAR_SCENARIO = "shibuya-table3-lpm"
# What `zmpwalk walk` imports before it runs a humanoid walk.
WALK_IMPORTS = (
    "import zmpwalk.diagrams.cli.main, zmpwalk.diagrams.cli.commands, "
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


def _lockstep(simulators: dict, end_time: float) -> dict:
    """Advances the initialized ``simulators`` (name -> Simulator) to
    ``end_time`` together, SLICE s of simulated time each in turn, so that
    the host's speed, which drifts over seconds, is the same for all of
    them; a simulator that ends early (a fall) stops there. Returns name ->
    {simulated_s, wall_s, cpu_s}, summed over its slices."""
    timings = {name: {"wall_s": 0.0, "cpu_s": 0.0} for name in simulators}
    running = dict(simulators)
    for t in np.arange(1, math.ceil(end_time / SLICE) + 1) * SLICE:
        for name, simulator in list(running.items()):
            status, wall, cpu = _timed(partial(simulator.AdvanceTo, min(t, end_time)))
            timings[name]["wall_s"] += wall
            timings[name]["cpu_s"] += cpu
            if status.reason() == ENDED:
                del running[name]
    for name, simulator in simulators.items():
        timings[name]["simulated_s"] = simulator.get_context().get_time()
    return timings


def _total(rounds: list) -> dict:
    """The sums over ``rounds`` (timings dicts of simulated_s, wall_s,
    cpu_s) of each key."""
    return {key: sum(r[key] for r in rounds) for key in rounds[0]}


def _replay_simulator(builder, plant, robot, trajectory, set_posture):
    """An initialized Simulator of ``plant`` (of ``robot``, in ``builder``)
    following the desired state ``trajectory`` open-loop from the posture
    ``set_posture(plant_context)`` sets, and a function giving the forward
    position of its feet's midpoint (m) in it."""
    source = builder.AddNamedSystem("joint_references", TrajectorySource(trajectory))
    builder.Connect(
        source.get_output_port(),
        plant.get_desired_state_input_port(robot.model_instance),
    )
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    set_posture(context)
    simulator.Initialize()
    return simulator, lambda: _feet_x(robot, context)


def _against(rounds: list, replay_name: str, plant_step: float, distance: float):
    """The realtime factors (wall and CPU) of the ``walk``'s and the
    ``replay_name``'s totals over the lockstep ``rounds`` (each name ->
    timings), the walk's over the replay's, one walk's simulated time and
    the replay's ``distance``."""
    walk, replay = (_total([r[n] for r in rounds]) for n in ("walk", replay_name))
    out = {
        "plant_time_step_s": plant_step,
        "simulated_s": rounds[0]["walk"]["simulated_s"],
    }
    for name, timing in (("walk", walk), ("replay", replay)):
        for clock, key in (("", "wall_s"), ("_cpu", "cpu_s")):
            factor = timing["simulated_s"] / timing[key]
            out[f"{name}_realtime_factor{clock}"] = factor
    for clock in ("", "_cpu"):
        out[f"walk_over_replay{clock}"] = (
            out[f"walk_realtime_factor{clock}"] / out[f"replay_realtime_factor{clock}"]
        )
    out["replay_distance_m"] = distance
    return out


def humanoid_references(h):
    """The desired state the motors of the humanoid walk ``h`` got in a run
    of it (its log, a first-order hold): what its plant alone replays."""
    log = run_humanoid(h, None, SCENARIO).logs["desired_state"]
    return PiecewisePolynomial.FirstOrderHold(log.sample_times(), log.data())


def _humanoid_replay(h, trajectory, add_sensors=None):
    """``_replay_simulator`` of the plant of the humanoid walk ``h`` (with
    ``add_sensors(builder, HumanoidPlant)`` if given) replaying the desired
    state ``trajectory`` from the walk's posture."""
    builder = DiagramBuilder()
    parts = AddHumanoidPlant(builder, h.options)
    if add_sensors is not None:
        add_sensors(builder, parts)
    return _replay_simulator(
        builder,
        parts.plant,
        parts.robot,
        trajectory,
        lambda c: SetHumanoidPosture(parts.plant, c, parts.robot, h.q0, h.X_WPelvis0),
    )


def planar_walk_against_plant(
    options: PlanarWalkOptions | None = None,
    scenario_name: str = PLANAR_SCENARIO,
    repeats: int = REPEATS,
) -> dict:
    """planar10's walk of ``scenario_name`` with ``options`` (default: the
    ``lpm`` planner, the PD + DOB servo) without the replay recording, and
    planar10 alone, its joints on Drake's implicit PD at Table II's gains
    whatever the walk's servo, replaying the planned joint pattern, in
    lockstep ``repeats`` times: ``_against``, with the distance the
    replay's feet walked (m; every round's is the same)."""
    options = dataclasses.replace(options or PlanarWalkOptions(), record=False)
    h = MakePlanarWalkDiagram(load_scenario(scenario_name), options)
    rounds = []
    for _ in range(repeats):
        builder = DiagramBuilder()
        _, plant, _, robot = MakePlanar10Plant(
            options.plant.time_step,
            builder=builder,
            payload=options.payload,
            discrete_contact_approximation=options.plant.discrete_contact_approximation,
        )
        replay, feet_x = _replay_simulator(
            builder,
            plant,
            robot,
            h.pattern.JointStateTrajectory(),
            lambda c, p=plant: p.SetPositions(c, h.pattern.motion.q[0]),
        )
        start = feet_x()
        simulators = {"walk": planar_walk_simulator(h), "replay": replay}
        rounds.append(_lockstep(simulators, h.plan.duration))
        distance = feet_x() - start
    return _against(rounds, "replay", options.plant.time_step, distance)


def _sensor_groups(loop, duration):
    """name -> adds that sensor group of the walk's HumanoidLoop ``loop``
    (its options as run at its timing), running for ``duration`` s, to
    (builder, HumanoidPlant)."""
    options, timing = loop.options, loop.timing
    return {
        "ft_zmp": lambda b, parts: AddHumanoidFootWrenchZmp(
            b, parts, options, timing, duration
        ),
        "imu": lambda b, parts: AddHumanoidImu(b, parts, options, timing, duration),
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
    without the replay recording, and its plant alone replaying the desired
    state its motors got in a first run (the log, a first-order hold),
    bare and with each sensor group (module docstring), all in lockstep,
    ``repeats`` times. From their totals:

    - ``against``: the walk against its bare plant alone (``_against``),
      and the distance the bare replay's feet walked (m; every round's is
      the same);
    - ``costs``: CPU ms per simulated second of the walk and of the bare
      plant alone (``walk``, ``plant_alone``), and each group's cost over
      the bare plant (``ft_zmp``, ``imu``, ``fall_detector``).
    """
    options = dataclasses.replace(options or HumanoidWalkOptions(), record=False)
    h = MakeHumanoidWalkDiagram(load_scenario(SCENARIO), options)
    trajectory = humanoid_references(h)
    variants = {"plant_alone": None, **_sensor_groups(h.loop, h.duration)}
    rounds = []
    for _ in range(repeats):
        replays = {
            name: _humanoid_replay(h, trajectory, add) for name, add in variants.items()
        }
        feet_x = replays["plant_alone"][1]
        start = feet_x()
        simulators = {"walk": humanoid_simulator(h)}
        simulators.update({name: sim for name, (sim, _) in replays.items()})
        rounds.append(_lockstep(simulators, h.duration))
        distance = feet_x() - start
    total = {name: _total([r[name] for r in rounds]) for name in rounds[0]}
    per_second = {
        name: 1e3 * timing["cpu_s"] / timing["simulated_s"]
        for name, timing in total.items()
    }
    costs = {"plant_alone": per_second["plant_alone"], "walk": per_second["walk"]}
    for name in variants:
        if name != "plant_alone":
            costs[name] = per_second[name] - per_second["plant_alone"]
    against = _against(rounds, "plant_alone", options.plant.time_step, distance)
    return {"against": against, "costs": costs}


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
    command = ["-m", "zmpwalk.diagrams.cli.main", "walk", SCENARIO, "--out", str(out)]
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
