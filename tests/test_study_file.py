"""Study files (zmpwalk.diagrams.studies.study_file): the typed fields a study file
gives, the built-in studies, and one line naming the field of a bad one."""

import pytest

from zmpwalk.diagrams.studies.study_file import (
    Range,
    StudyError,
    builtin_studies,
    load_study,
    parse_study,
)

GOOD = """
job:
  command: balance
  options:
    excite: zmp-step
    payload: 2.0
    stabilizer_params: {measurement_noise: 0.2}
parameters:
  grid:
    stabilizer: [true, false]
    seed: !Range {start: 0, stop: 3, step: 1}
  random:
    count: 3
    seed: 5
    distributions:
      com_offset[0]: !Uniform {min: 0.0, max: 0.01}
      com_offset[1]: !Gaussian {mean: 0.0, stddev: 0.001}
      amplitude_m: 0.02
margin: {parameter: "pushes[0].fx", low: 0, high: 100, tolerance: 5}
"""


def test_fields_are_typed_with_the_jobs_options():
    """The job's options are the job's options dataclass (BalanceOptions)
    over the study defaults (the replay off); the grid's range, the sample
    and the margin search are their dataclasses; the name is the stem."""
    study = parse_study(GOOD, "x/my-study.yaml", name="my-study")
    options = study.job.options
    assert type(options).__name__ == "BalanceOptions"
    assert (options.excite, options.payload, options.record) == (
        "zmp-step",
        2.0,
        False,
    )
    assert options.stabilizer_params.measurement_noise == 0.2
    assert study.parameters.grid["stabilizer"] == [True, False]
    assert study.parameters.grid["seed"] == Range(start=0.0, stop=3.0, step=1.0)
    assert study.parameters.random.count == 3
    assert study.parameters.random.distributions["amplitude_m"] == 0.02
    assert study.margin.parameter == "pushes[0].fx"
    assert study.name == "my-study"


def test_builtin_studies_load():
    """Every built-in study loads by its name."""
    names = builtin_studies()
    assert {"com-offset-margin", "push-recovery", "noise-monte-carlo"} <= set(names)
    for name in names:
        assert load_study(name).name == name


@pytest.mark.parametrize(
    "text, message",
    [
        ("foo: 1", "field 'foo': unknown field"),
        ("job: {options: {payloadx: 1}}", "field 'job.options.payloadx': unknown"),
        (
            "job: {options: {stabilizer_params: {foo: 1}}}",
            "field 'job.options.stabilizer_params.foo': unknown field",
        ),
        ("job: {options: {payload: abc}}", "field 'job.options.payload'"),
        ("job: {command: run}", "field 'job.command': no job 'run'"),
        ("job: {command: balance, robot: planar10}", "field 'job.robot'"),
        ("parameters: {grid: {payload: 3}}", "field 'parameters.grid.payload'"),
        ("parameters: {grid: {payload: []}}", "'parameters.grid.payload': empty list"),
        (
            "parameters: {random: {count: -1}}",
            "field 'parameters.random.count': must not be negative",
        ),
        (
            "parameters: {random: {distributions: {payload: !Unif {min: 0}}}}",
            "field 'parameters.random.distributions.payload'",
        ),
        (
            "parameters: {cases: {off: {stabilizer: false}}}",
            "field 'parameters.cases.False': a case's name must be text",
        ),
        ("margin: {parameter: payload, low: 1, high: 0, tolerance: 1}", "margin.high"),
        ("margin: {parameter: payload, low: 0, high: 1}", "margin.tolerance"),
        ("[1, 2]", "expected a mapping"),
        ("job: {", "not valid YAML"),
    ],
)
def test_bad_files_name_the_field(text, message):
    """Each bad file is one line naming the file and the field."""
    with pytest.raises(StudyError) as error:
        parse_study(text, "bad.yaml")
    line = str(error.value)
    assert "\n" not in line
    assert line.startswith("bad.yaml: ")
    assert message in line


def test_missing_file():
    """A file that is not there is a StudyError naming it."""
    with pytest.raises(StudyError, match="nothere.yaml: cannot read"):
        load_study("nothere.yaml")
