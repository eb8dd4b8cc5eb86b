"""``zmpwalk bench``'s humanoid walk figures: how fast the default walk runs
against the plant alone, and what a walk costs besides its simulation.

- **Walk against plant.** The default walk (kaynov-ten-steps, stabilizer,
  sensor noise, the 2 cm trunk CoM offset) is simulated without the replay
  recording; then the plant alone, at the same step and with the same model
  error, replays the joint references the motors got (logged every control
  period, a first-order hold) open-loop from a ``TrajectorySource``. The
  walk's speed over the replay's is what the walk's systems cost; measured
  in the same run, the ratio holds under the machine's load. Both are given
  as realtime factors of the wall time and of the process's CPU time.
- **Process overhead.** ``zmpwalk walk`` run as a user runs it, in a fresh
  interpreter: its wall time less its simulation's is the overhead; the
  imports alone, in another fresh interpreter; and in this process the
  diagram build (the pattern planned) and the post-run work: the metrics
  and the figure, then the files (log.csv, walk.png, replay.html,
  options.yaml, metrics.json).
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
from zmpwalk.diagrams.walk_result import write_walk_result
from zmpwalk.models.humanoid import SIDES
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.systems.planning.scenario import load_scenario

SCENARIO = "kaynov-ten-steps"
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


def replay_joint_references(h, run) -> dict:
    """The plant of the walk ``h`` (same step, same model error) replaying
    the desired state its motors got in ``run`` (the log, a first-order
    hold), open-loop from the same initial posture. Returns the simulated
    and the wall and CPU time (s) and the distance its feet walked (m)."""
    log = run.logs["desired_state"]
    builder = DiagramBuilder()
    parts = AddHumanoidPlant(builder, h.options)
    source = builder.AddNamedSystem(
        "joint_references",
        TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(log.sample_times(), log.data())
        ),
    )
    builder.Connect(
        source.get_output_port(),
        parts.plant.get_desired_state_input_port(parts.robot.model_instance),
    )
    simulator = Simulator(builder.Build())
    context = parts.plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    SetHumanoidPosture(parts.plant, context, parts.robot, h.q0, h.X_WPelvis0)
    simulator.Initialize()
    start = _feet_x(parts.robot, context)
    end_time = run.simulated
    _, wall, cpu = _timed(lambda: simulator.AdvanceTo(end_time))
    return {
        "simulated_s": end_time,
        "wall_s": wall,
        "cpu_s": cpu,
        "distance_m": _feet_x(parts.robot, context) - start,
    }


def humanoid_walk_against_plant(options: HumanoidWalkOptions | None = None) -> dict:
    """The walk of SCENARIO with ``options`` (default: the default walk)
    without the replay recording, and the plant alone replaying its joint
    references: their realtime factors (wall and CPU), the walk's over the
    replay's, and the distances both walked."""
    options = dataclasses.replace(options or HumanoidWalkOptions(), record=False)
    h = MakeHumanoidWalkDiagram(load_scenario(SCENARIO), options)
    run, _, cpu = _timed(lambda: run_humanoid(h, None, SCENARIO))
    replay = replay_joint_references(h, run)
    walk = {"simulated_s": run.simulated, "wall_s": run.wall, "cpu_s": cpu}
    out = {"plant_time_step_s": options.plant.time_step}
    for name, timing in (("walk", walk), ("replay", replay)):
        out[f"{name}_realtime_factor"] = timing["simulated_s"] / timing["wall_s"]
        out[f"{name}_realtime_factor_cpu"] = timing["simulated_s"] / timing["cpu_s"]
    out["walk_over_replay"] = (
        out["walk_realtime_factor"] / out["replay_realtime_factor"]
    )
    out["walk_over_replay_cpu"] = (
        out["walk_realtime_factor_cpu"] / out["replay_realtime_factor_cpu"]
    )
    out["replay_distance_m"] = replay["distance_m"]
    out["simulated_s"] = run.simulated
    return out


def _fresh_interpreter(arguments) -> float:
    """Wall seconds of ``python arguments`` in a fresh interpreter."""
    start = time.perf_counter()
    subprocess.run([sys.executable, *arguments], check=True, capture_output=True)
    return time.perf_counter() - start


def walk_overhead() -> dict:
    """The overhead of a walk (module docstring), in seconds: ``total``
    (a fresh ``zmpwalk walk`` less its simulation), and its parts:
    ``imports`` (a fresh interpreter), ``build``, ``post_run`` (metrics and
    figure) and ``files``."""
    with tempfile.TemporaryDirectory() as folder:
        out = Path(folder) / "walk"
        command = ["-m", "zmpwalk.diagrams.cli", "walk", SCENARIO, "--out", str(out)]
        total = _fresh_interpreter(command)
        simulated = json.loads((out / "metrics.json").read_text())["wall_time_s"]
        imports = _fresh_interpreter(["-c", WALK_IMPORTS])
        scenario = load_scenario(SCENARIO)
        _, build, _ = _timed(lambda: MakeHumanoidWalkDiagram(scenario))
        result, whole, _ = _timed(lambda: simulate_humanoid_walk(scenario))
        _, files, _ = _timed(lambda: write_walk_result(Path(folder) / "again", result))
    return {
        "total_s": total - simulated,
        "imports_s": imports,
        "build_s": build,
        "post_run_s": whole - build - result.metrics["wall_time_s"],
        "files_s": files,
    }
