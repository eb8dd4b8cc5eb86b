"""Study files: a job, the parameters it runs over, and margin searches.

A study file is YAML whose fields are those of ``Study``, read with Drake's
``yaml_load_typed``; ``load_study`` reads and checks it and refuses a bad one
with a ``StudyError`` whose one line names the file and the field. The
format is documented in ``docs/studies.md``; the built-in studies are the
files of ``studies/`` beside this module (``builtin_studies()``).

A parameter is named by its path in the job's options, as their YAML writes
them (``payload``, ``stabilizer_params.measurement_noise``,
``com_offset[0]``, ``pushes[0].fx``), or in the scenario (``scenario.stride``,
``scenario.lpm.alpha``); its values are scalars.
"""

# No postponed annotations here: yaml_load_typed reads the field types.
import dataclasses
import functools
import math
from pathlib import Path

from pydrake.common.schema import Deterministic, Gaussian, Uniform, UniformDiscrete
from pydrake.common.yaml import yaml_dump_typed, yaml_load

from zmpwalk.diagrams.options import OptionsError
from zmpwalk.diagrams.studies.study_jobs import JOBS, options_class, study_defaults
from zmpwalk.systems.planning.scenario import resolve_builtin_path
from zmpwalk.yaml_file import check_values, load_typed, one_line, read_text

STUDY_DIR = Path(__file__).resolve().parent  # the built-in study files
Scalar = float | int | bool | str
# Drake's distributions (pydrake.common.schema), by their YAML tags; a bare
# number is a constant.
Distribution = float | Deterministic | Gaussian | Uniform | UniformDiscrete


class StudyError(OptionsError):
    """A study that cannot run; the message is one line for the user."""


@dataclasses.dataclass
class Range:
    """Grid values from ``start`` to ``stop`` (both included): ``num``
    values evenly spaced (geometrically with ``log``), or every ``step``.
    Integers when start, stop and step are (noise seeds)."""

    start: float = math.nan
    stop: float = math.nan
    num: int | None = None
    step: float | None = None
    log: bool = False


@dataclasses.dataclass
class RandomSample:
    """Args:
    count: runs, each with its own draw of every distribution (>= 0).
    seed: the seed of the draws (RandomGenerator), so a study is the same
        every time.
    distributions: parameter -> a Drake distribution (``!Uniform {min,
        max}``, ``!Gaussian {mean, stddev}``, ``!UniformDiscrete
        {values}``) or a number.
    noise_seeds: the k-th run (k from 0) also runs with the noise seed
        ``seed`` of the job's options plus k (unless ``seed`` is a
        parameter): a Monte Carlo over sensor noise.
    """

    count: int = 0
    seed: int = 0
    distributions: dict[str, Distribution] = dataclasses.field(default_factory=dict)
    noise_seeds: bool = True


@dataclasses.dataclass
class Parameters:
    """What varies from run to run: every combination of the ``grid``
    (parameter -> a list of values or a ``!Range``), of the ``cases`` (a
    label -> parameter -> value, one axis named ``case``) and of the
    ``random`` sample's runs; no parameter at all is one run."""

    grid: dict[str, list[Scalar] | Range] = dataclasses.field(default_factory=dict)
    cases: dict[str, dict[str, Scalar]] = dataclasses.field(default_factory=dict)
    random: RandomSample | None = None


@dataclasses.dataclass
class MarginSearch:
    """The largest value of ``parameter`` in [low, high] that the job
    survives, for each point of the parameters, assuming survival is
    monotone: ``probes`` runs per round split the bracket until it is no
    wider than ``tolerance`` (one probe is the plain bisection).

    Args:
        parameter: the parameter searched (not one of the others).
        low, high: the search interval, in the parameter's unit.
        tolerance: the final bracket's width (> 0).
        probes: runs per round (>= 1), run in parallel.
    """

    parameter: str = ""
    low: float = math.nan
    high: float = math.nan
    tolerance: float = math.nan
    probes: int = 1


@dataclasses.dataclass
class Job:
    """Args:
    command: ``walk`` or ``balance``.
    robot: ``humanoid`` or ``planar10`` (walk only).
    scenario: a scenario file (relative to the study file) or a built-in
        name; the robot's default when empty; none for balance.
    options: (in a study file) the job's options, HumanoidWalkOptions,
        PlanarWalkOptions or BalanceOptions fields, over their defaults with
        the replay off (``typed_study_schema``).
    log: keep each run's log.csv.
    figures: keep each run's figure (walk.png, balance.png).
    final_tolerance: m, a walk survives only if it also ends with its CoM
        within this of the plan's final CoM (``final_com_error_m``): it
        walked on rather than merely stayed up; None: no such condition.
    """

    command: str = "walk"
    robot: str = "humanoid"
    scenario: str = ""
    log: bool = True
    figures: bool = False
    final_tolerance: float | None = None


@dataclasses.dataclass
class Plots:
    """Args:
    survival: two parameters for the survival map (default: the first two
        grid parameters with several values).
    margin: the x axis of the margin curves (default: the first grid
        parameter).
    distributions: the metrics whose distributions a random sample shows.
    """

    survival: list[str] = dataclasses.field(default_factory=list)
    margin: str = ""
    distributions: list[str] = dataclasses.field(
        default_factory=lambda: [
            "rms_zmp_error_walking_m",
            "max_zmp_error_walking_m",
            "min_support_margin_m",
        ]
    )


@dataclasses.dataclass
class Study:
    """A study file's fields (``docs/studies.md``)."""

    job: Job = dataclasses.field(default_factory=Job)
    parameters: Parameters = dataclasses.field(default_factory=Parameters)
    margin: MarginSearch | None = None
    plots: Plots = dataclasses.field(default_factory=Plots)
    name: str = ""


def builtin_studies() -> list[str]:
    return sorted(p.stem for p in STUDY_DIR.glob("*.yaml"))


def resolve_study_path(path) -> Path:
    """``path``, or the built-in study of that bare name."""
    return resolve_builtin_path(path, STUDY_DIR)


def load_study(path) -> Study:
    """Reads and checks the study file ``path`` (or a built-in name).

    Raises:
        StudyError: naming the file and the field.
    """
    path = resolve_study_path(path)
    return parse_study(read_text(path, StudyError), str(path), name=path.stem)


def parse_study(text: str, source: str = "<string>", name: str = "study") -> Study:
    """Parses study YAML text; ``source`` names it in error messages and
    relative scenario paths start from its folder."""
    try:
        raw = yaml_load(data=text) or {}
    except Exception as e:  # Drake's YAML parser raises RuntimeError.
        raise StudyError(f"{source}: not valid YAML: {one_line(e)}") from None
    if not isinstance(raw, dict):
        raise StudyError(f"{source}: expected a mapping of fields at the top level")
    job = raw.get("job") or {}
    command, robot = job.get("command", "walk"), job.get("robot", "humanoid")
    if (command, robot) not in JOBS:
        field = "job.command" if command not in ("walk", "balance") else "job.robot"
        known = ", ".join(f"{c} on {r}" for c, r in JOBS)
        raise StudyError(
            f"{source}: field '{field}': no job '{command}' on '{robot}' "
            f"(known: {known})"
        )
    study = load_typed(typed_study_schema(command, robot), text, source, StudyError)
    study.source = source
    study.name = study.name or name
    _check(study, source)
    return study


def study_yaml(study: Study) -> str:
    """The study as it runs, every field written out (changes made to it
    after loading included), as a study file that loads back to it."""
    schema = typed_study_schema(study.job.command, study.job.robot)
    return yaml_dump_typed(study, schema=schema)


@functools.cache
def typed_study_schema(command: str, robot: str):
    """The Study dataclass whose job's ``options`` are the job's options
    class (study_jobs.JOBS), by default ``study_defaults``."""
    options = options_class(command, robot)
    typed_job = dataclasses.make_dataclass(
        "Job",
        [
            (
                "options",
                options,
                dataclasses.field(
                    default_factory=lambda: study_defaults(command, robot)
                ),
            )
        ],
        bases=(Job,),
    )
    return dataclasses.make_dataclass(
        "Study",
        [("job", typed_job, dataclasses.field(default_factory=typed_job))],
        bases=(Study,),
    )


def _check(study: Study, source: str) -> None:
    def fail(field, reason):
        raise StudyError(f"{source}: field '{field}': {reason}")

    job = study.job
    if job.command == "balance" and job.scenario:
        fail("job.scenario", "balance takes no scenario")
    check_values(job.options, source, StudyError, "job.options.")
    sample = study.parameters.random
    if sample is not None and sample.count < 0:
        fail("parameters.random.count", f"must not be negative, got {sample.count}")
    for name, value in study.parameters.grid.items():
        if isinstance(value, list) and not value:
            fail(f"parameters.grid.{name}", "empty list of values")
    for name in study.parameters.cases:
        if not isinstance(name, str):  # YAML reads off, no, on, yes as switches
            fail(f"parameters.cases.{name}", "a case's name must be text: quote it")
    margin = study.margin
    if margin is not None:
        if not margin.parameter:
            fail("margin.parameter", "missing")
        if not (math.isfinite(margin.low) and math.isfinite(margin.high)):
            fail("margin", "low and high must be finite numbers")
        if not margin.low < margin.high:
            fail(
                "margin.high", f"must exceed low ({margin.low:g}), got {margin.high:g}"
            )
        if not margin.tolerance > 0.0:
            fail("margin.tolerance", f"must be positive, got {margin.tolerance}")
        if margin.probes < 1:
            fail("margin.probes", f"must be at least 1, got {margin.probes}")
