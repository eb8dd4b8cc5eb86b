"""What one run of a study is, and how a worker runs it.

A ``RunSpec`` is everything a run needs, as plain data: the job (command,
robot), the scenario's YAML text and the options' YAML text (Drake's config
structs in the options do not pickle, so workers get text). ``run_task`` is
the Dask task: it runs the job, never raises (a Drake failure is a row with
``status`` ``error: ...``) and returns a ``RunOutcome`` with the row's
fields and the files of the run's results folder, which the client writes
(a worker on another machine needs no shared file system).

A run is deterministic in its spec: the options carry every setting and the
noise seed; its ``key`` is a hash of the spec's job, scenario and options.
"""

import dataclasses
import hashlib
import io
import json
import os
import socket
import time

SCENARIO_FILE = "scenario.yaml"  # a run's scenario, its parameters set
JOBS = {
    # (command, robot): (module, options class, simulate function)
    ("walk", "humanoid"): (
        "zmpwalk.diagrams.humanoid_walk",
        "HumanoidWalkOptions",
        "simulate_humanoid_walk",
    ),
    ("walk", "planar10"): (
        "zmpwalk.diagrams.planar_walk",
        "PlanarWalkOptions",
        "simulate_planar_walk",
    ),
    ("balance", "humanoid"): (
        "zmpwalk.diagrams.humanoid_balance",
        "BalanceOptions",
        "simulate_balance",
    ),
}


def job_module(command: str, robot: str):
    import importlib

    module, _, _ = JOBS[(command, robot)]
    return importlib.import_module(module)


def options_class(command: str, robot: str):
    return getattr(job_module(command, robot), JOBS[(command, robot)][1])


def study_defaults(command: str, robot: str):
    """The options a study's job starts from: the job's defaults with the
    replay and the progress line off."""
    return options_class(command, robot)(record=False, quiet=True)


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run.

    Args:
        command, robot: the job (JOBS).
        scenario_text: the scenario's YAML (None for balance).
        options_text: the options' YAML, every field.
        parameters: parameter path -> value, as the row shows them.
        log, figures: return the log.csv and the figure files.
        final_tolerance: m, of the survival verdict (``survived``).
    """

    command: str
    robot: str
    scenario_text: str | None
    options_text: str
    parameters: tuple = ()
    log: bool = True
    figures: bool = False
    final_tolerance: float | None = None

    @property
    def key(self) -> str:
        """16 hex digits of the SHA-256 of the job, scenario and options."""
        text = "\n---\n".join(
            [self.command, self.robot, self.scenario_text or "", self.options_text]
        )
        return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclasses.dataclass
class RunOutcome:
    """What a run returns to the client.

    Args:
        key: the RunSpec's key.
        status: ``ok``, ``fell`` or ``error: TYPE: message``.
        metrics: the metrics.json of the run (empty on an error).
        files: results file name -> its text or bytes.
        run_time_s: wall time of the whole task (building, simulating,
            measuring), s.
        worker: host:pid of the worker.
    """

    key: str
    status: str
    metrics: dict
    files: dict
    run_time_s: float
    worker: str


def survived(status: str, metrics: dict, final_tolerance=None) -> bool:
    """No fall and, for a walk, every planned step completed and, with a
    ``final_tolerance`` (m), the CoM at the end within it of the plan's
    (``final_com_error_m``): the robot walked on, not merely stayed up."""
    if status != "ok":
        return False
    planned = metrics.get("steps_planned")
    if planned is not None and metrics.get("steps_completed") != planned:
        return False
    error = metrics.get("final_com_error_m")
    return final_tolerance is None or error is None or error <= final_tolerance


def _simulate(spec: RunSpec):
    from pydrake.common.yaml import yaml_load_typed

    from zmpwalk.systems.planning.scenario import parse_scenario

    module = job_module(spec.command, spec.robot)
    _, options_name, simulate_name = JOBS[(spec.command, spec.robot)]
    options = yaml_load_typed(
        schema=getattr(module, options_name), data=spec.options_text
    )
    simulate = getattr(module, simulate_name)
    if spec.scenario_text is None:
        return simulate(options)
    return simulate(parse_scenario(spec.scenario_text, "the study's scenario"), options)


def _files(spec: RunSpec, result) -> dict:
    from zmpwalk.diagrams.options import OPTIONS_FILE, options_text
    from zmpwalk.diagrams.results.folders import csv_text, save_figure

    files = {"metrics.json": json.dumps(result.metrics, indent=2) + "\n"}
    if result.options is not None:
        files[OPTIONS_FILE] = options_text(result.options)
    if spec.scenario_text is not None:  # to replay: walk scenario.yaml --options
        files[SCENARIO_FILE] = spec.scenario_text
    if spec.log:
        files["log.csv"] = csv_text(result.columns)
    if spec.figures:
        for name, figure in result.figures.items():
            buffer = io.BytesIO()
            save_figure(figure, buffer, "png")
            files[name] = buffer.getvalue()
    return files


def run_task(spec: RunSpec) -> RunOutcome:
    """Runs ``spec`` (the Dask task). Never raises: an exception is the
    outcome's ``error: ...`` status."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from zmpwalk.yaml_file import one_line

    start = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    try:
        result = _simulate(spec)
        status = "fell" if result.fell else "ok"
        metrics, files = result.metrics, _files(spec, result)
    except Exception as e:  # a Drake failure is the run's result, not a crash
        message = one_line(e)[:300]
        status, metrics, files = f"error: {type(e).__name__}: {message}", {}, {}
    finally:
        plt.close("all")
    return RunOutcome(
        spec.key, status, metrics, files, time.perf_counter() - start, worker
    )
