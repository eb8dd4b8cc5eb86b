"""The points of a study: its parameters expanded into runs.

A parameter path (``stabilizer_params.measurement_noise``, ``com_offset[0]``,
``pushes[0].fx``, ``scenario.lpm.alpha``) names a scalar of the job's
options or, after ``scenario.``, of its scenario. ``StudyPoints`` checks every
path against the job (an unknown one is a StudyError naming the field), lists
the points (every combination of the grid, the cases and the random sample's
draws, in the file's order) and turns a point into a ``RunSpec``: the value
set in the options' YAML, read back with Drake's typed loader (which checks
its type).
"""

import dataclasses
import itertools
import math
from pathlib import Path

import numpy as np
from pydrake.common import RandomGenerator
from pydrake.common.schema import Sample
from pydrake.common.yaml import yaml_dump, yaml_load, yaml_load_typed

from zmpwalk.diagrams.option_paths import (
    SCENARIO_PREFIX,
    field_names,
    parse_path,
    path_problem,
    set_in_yaml,
)
from zmpwalk.diagrams.options import DEFAULT_SCENARIOS, check_options, options_text
from zmpwalk.diagrams.studies.study_file import Range, Study, StudyError
from zmpwalk.diagrams.studies.study_jobs import RunSpec, options_class
from zmpwalk.systems.planning.scenario import (
    Scenario,
    ScenarioError,
    parse_scenario,
    resolve_scenario_path,
)
from zmpwalk.yaml_file import one_line

CASE = "case"  # the column of the cases' labels


def range_values(r: Range, where: str) -> list:
    """The values of a ``!Range`` (StudyError naming ``where`` if empty)."""
    if (r.num is None) == (r.step is None):
        raise StudyError(f"{where}: give a range either num or step")
    if not (math.isfinite(r.start) and math.isfinite(r.stop)):
        raise StudyError(f"{where}: start and stop must be finite numbers")
    if r.num is not None:
        if r.num < 1:
            raise StudyError(f"{where}: empty range (num = {r.num})")
        if r.log and not (r.start > 0 and r.stop > 0):
            raise StudyError(f"{where}: a log range needs start and stop > 0")
        space = np.geomspace if r.log else np.linspace
        values = space(r.start, r.stop, r.num).tolist()
        step = 1.0 if r.num == 1 else (r.stop - r.start) / (r.num - 1)
    else:
        step = r.step
        if not step or r.log:
            raise StudyError(f"{where}: step must be non-zero, and not with log")
        n = math.floor((r.stop - r.start) / step + 1e-9) + 1
        if n < 1:
            raise StudyError(f"{where}: empty range (no value from start to stop)")
        values = [r.start + k * step for k in range(n)]
    if not r.log and all(float(v).is_integer() for v in (r.start, r.stop, step)):
        values = [int(round(v)) for v in values]
    return values


class StudyPoints:
    """The study's points and their runs.

    Args:
        study: the Study (load_study).
    """

    def __init__(self, study: Study):
        self.study = study
        job = study.job
        self._options_class = options_class(job.command, job.robot)
        self._options_raw = yaml_load(data=options_text(job.options))
        self._scenario_raw = self._scenario(job)
        params = study.parameters
        self.axes = {}  # path -> values, the grid's and the cases' label
        for path, values in params.grid.items():
            where = f"{study.source}: field 'parameters.grid.{path}'"
            if isinstance(values, Range):
                values = range_values(values, where)
            self._check(path, where)
            if len(set(map(repr, values))) < len(values):
                raise StudyError(f"{where}: a value is given twice")
            self.axes[path] = list(values)
        for label, case in params.cases.items():
            for path in case:
                self._check(path, f"{study.source}: field 'parameters.cases.{label}'")
        if params.cases:
            self.axes[CASE] = list(params.cases)
        self.draws = self._draws()
        margin = study.margin
        if margin is not None:
            where = f"{study.source}: field 'margin.parameter'"
            self._check(margin.parameter, where)
            if margin.parameter in self.parameters:
                raise StudyError(f"{where}: '{margin.parameter}' also varies")
        self.points = self._points()
        for point in self.points:  # every value's type, before any run
            self.spec(point)

    @property
    def parameters(self) -> list[str]:
        """Every parameter path that varies, in order."""
        names = [p for p in self.axes if p != CASE]
        names += [p for case in self.study.parameters.cases.values() for p in case]
        sample = self.study.parameters.random
        if sample is not None:
            names += list(sample.distributions)
            if self._noise_seeds():
                names.append("seed")
        names += [CASE] if CASE in self.axes else []
        return list(dict.fromkeys(names))

    def _scenario(self, job):
        if job.command == "balance":
            return None
        name = job.scenario or DEFAULT_SCENARIOS[job.robot]
        path = resolve_scenario_path(name)
        if not path.is_absolute() and not path.exists() and self.study.source:
            path = Path(self.study.source).parent / path
        try:
            return yaml_load(data=path.read_text())
        except OSError as e:
            raise StudyError(
                f"{self.study.source}: field 'job.scenario': cannot read {path}: "
                f"{e.strerror}"
            ) from None

    def _check(self, path: str, where: str) -> None:
        parts = parse_path(path)
        if parts is None:
            raise StudyError(f"{where}: '{path}' is not a parameter path")
        if path.startswith(SCENARIO_PREFIX):
            if self._scenario_raw is None:
                raise StudyError(f"{where}: '{path}': this job has no scenario")
            names = [f.name for f in dataclasses.fields(Scenario)]
            if parts[1] not in names:
                raise StudyError(f"{where}: '{path}': unknown scenario field")
            return
        reason = path_problem(self.study.job.options, parts)
        if reason:
            raise StudyError(f"{where}: '{path}': {reason}")

    def _noise_seeds(self) -> bool:
        sample = self.study.parameters.random
        return (
            sample is not None
            and sample.noise_seeds
            and "seed" not in self.axes
            and "seed" not in sample.distributions
            and "seed" in (field_names(self.study.job.options) or [])
        )

    def _draws(self) -> list[dict]:
        sample = self.study.parameters.random
        if sample is None:
            return [{}]
        for path in sample.distributions:
            where = f"parameters.random.distributions.{path}"
            self._check(path, f"{self.study.source}: field '{where}'")
        generator = RandomGenerator(sample.seed)
        seed = getattr(self.study.job.options, "seed", 0)
        draws = []
        for k in range(sample.count):
            draw = {
                p: float(Sample(d, generator)) for p, d in sample.distributions.items()
            }
            if self._noise_seeds():
                draw["seed"] = seed + k
            draws.append(draw)
        return draws

    def _points(self) -> list[dict]:
        axes = list(self.axes.items())
        points = []
        for combination in itertools.product(*(values for _, values in axes)):
            grid = dict(zip((path for path, _ in axes), combination))
            for draw in self.draws:
                points.append({**grid, **draw})
        return points

    def values(self, point: dict) -> dict:
        """path -> value that the point sets (a case sets its fields)."""
        out = {p: v for p, v in point.items() if p != CASE}
        if CASE in point:
            out.update(self.study.parameters.cases[point[CASE]])
        return out

    def spec(self, point: dict, **extra) -> RunSpec:
        """The RunSpec of ``point`` with the ``extra`` path -> value (a
        margin search's probe) set too."""
        options = yaml_load(data=yaml_dump(self._options_raw))  # a deep copy
        scenario = None
        if self._scenario_raw is not None:
            scenario = yaml_load(data=yaml_dump(self._scenario_raw))
        values = {**self.values(point), **extra}
        for path, value in values.items():
            if path.startswith(SCENARIO_PREFIX):
                set_in_yaml(scenario, parse_path(path)[1:], value)
            else:
                set_in_yaml(options, parse_path(path), value)
        where = f"{self.study.source}: parameters {values}"
        try:
            typed = yaml_load_typed(schema=self._options_class, data=yaml_dump(options))
            scenario_text = None if scenario is None else yaml_dump(scenario)
            if scenario_text is not None:
                parse_scenario(scenario_text, "the scenario")
        except ScenarioError as e:
            raise StudyError(f"{where}: {e}") from None
        except Exception as e:  # Drake's typed loader raises RuntimeError.
            raise StudyError(f"{where}: {one_line(e)}") from None
        check_options(typed, where, StudyError)
        job = self.study.job
        label = {CASE: point[CASE]} if CASE in point else {}
        shown = {**self.values(point), **label, **extra}
        return RunSpec(
            job.command,
            job.robot,
            scenario_text,
            options_text(typed),
            tuple(shown.items()),
            job.log,
            job.figures,
            job.final_tolerance,
        )
