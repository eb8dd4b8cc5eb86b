"""A study's points (zmpwalk.diagrams.studies.points): the grid, cases and
random sample expanded into runs, parameter paths set in the options and the
scenario, and a StudyError naming the field of a bad parameter."""

import numpy as np
import pytest
from pydrake.common import RandomGenerator
from pydrake.common.schema import Gaussian, Sample, Uniform
from pydrake.common.yaml import yaml_load_typed

from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.studies.points import StudyPoints, parse_path, range_values
from zmpwalk.diagrams.studies.study_file import Range, StudyError, parse_study
from zmpwalk.systems.planning.scenario import parse_scenario


def _points(text):
    return StudyPoints(parse_study(text, "s.yaml"))


def test_grid_is_every_combination_in_file_order():
    """Two grid axes of 2 and 3 values and a sample of 2 draws are 12
    points, the last axis (then the sample) varying fastest."""
    p = _points(
        """
job: {command: walk, options: {pushes: [{time: 6.0, fx: 1.0}]}}
parameters:
  grid:
    stabilizer: [true, false]
    pushes[0].fx: [10.0, 20.0, 30.0]
  random:
    count: 2
    distributions:
      payload: !Uniform {min: 0.0, max: 5.0}
"""
    )
    assert len(p.points) == 12
    assert [(q["stabilizer"], q["pushes[0].fx"]) for q in p.points[::2]] == [
        (s, f) for s in (True, False) for f in (10.0, 20.0, 30.0)
    ]
    assert p.parameters == ["stabilizer", "pushes[0].fx", "payload", "seed"]
    assert [q["seed"] for q in p.points[:2]] == [0, 1]  # noise seeds 0 + k


def test_sample_draws_follow_drakes_generator():
    """The k-th draw is the k-th Sample of the distributions in file order
    from RandomGenerator(seed) (Drake's own sampling, exact), the same for
    every grid point; another seed draws other values."""
    text = """
job: {command: walk}
parameters:
  grid: {stabilizer: [true, false]}
  random:
    count: 3
    seed: SEED
    noise_seeds: false
    distributions:
      com_offset[0]: !Gaussian {mean: 0.02, stddev: 0.01}
      payload: !Uniform {min: 0.0, max: 5.0}
"""
    p = _points(text.replace("SEED", "42"))
    generator = RandomGenerator(42)
    expected = [
        (Sample(Gaussian(0.02, 0.01), generator), Sample(Uniform(0.0, 5.0), generator))
        for _ in range(3)
    ]
    drawn = [(q["com_offset[0]"], q["payload"]) for q in p.points]
    assert drawn[:3] == drawn[3:] == expected
    assert all(0.0 <= payload <= 5.0 for _, payload in drawn)
    assert "seed" not in p.points[0]
    other = _points(text.replace("SEED", "43"))
    assert [q["payload"] for q in other.points[:3]] != [d[1] for d in drawn[:3]]


def test_spec_sets_nested_options_and_scenario_fields():
    """A point's RunSpec carries the options with each path set (a nested
    dataclass field, a list element, a push's force) and the scenario with
    its field set; the rest are the study's options; keys differ by point
    and repeat for the same point."""
    p = _points(
        """
job:
  command: walk
  options: {payload: 1.5, pushes: [{time: 6.0, fx: 1.0}]}
parameters:
  grid:
    stabilizer_params.measurement_noise: [0.05]
    com_offset[1]: [0.004]
    pushes[0].fx: [55.0, 65.0]
    scenario.steps: [4]
"""
    )
    spec = p.spec(p.points[0])
    options = yaml_load_typed(schema=HumanoidWalkOptions, data=spec.options_text)
    assert options.stabilizer_params.measurement_noise == 0.05
    assert options.com_offset == [0.02, 0.004]
    assert (options.pushes[0].fx, options.pushes[0].time) == (55.0, 6.0)
    assert (options.payload, options.record) == (1.5, False)
    scenario = parse_scenario(spec.scenario_text)
    assert (scenario.steps, scenario.name) == (4, "kaynov-ten-steps")
    assert dict(spec.parameters)["pushes[0].fx"] == 55.0
    keys = [p.spec(q).key for q in p.points]
    assert len(set(keys)) == 2 and keys[0] == p.spec(p.points[0]).key


def test_cases_set_their_fields():
    """Each case is a point with the case's fields; the row shows the label."""
    p = _points(
        """
job: {command: walk}
parameters:
  cases:
    default: {}
    slow: {stabilizer_params.measurement_noise: 1.0, payload: 2.0}
"""
    )
    assert [q["case"] for q in p.points] == ["default", "slow"]
    spec = p.spec(p.points[1])
    options = yaml_load_typed(schema=HumanoidWalkOptions, data=spec.options_text)
    assert (options.stabilizer_params.measurement_noise, options.payload) == (1, 2)
    assert dict(spec.parameters) == {
        "stabilizer_params.measurement_noise": 1.0,
        "payload": 2.0,
        "case": "slow",
    }


def test_range_values():
    """num values evenly or geometrically spaced, both ends included; every
    step; integers when the ends and step are (1e-15)."""
    np.testing.assert_allclose(
        range_values(Range(0.0, 1.0, num=5), "w"), [0, 0.25, 0.5, 0.75, 1], atol=1e-15
    )
    np.testing.assert_allclose(
        range_values(Range(0.01, 1.0, num=3, log=True), "w"), [0.01, 0.1, 1.0]
    )
    assert range_values(Range(0.0, 15.0, step=1.0), "w") == list(range(16))
    assert range_values(Range(0.0, 0.25, step=0.1), "w") == pytest.approx([0, 0.1, 0.2])


@pytest.mark.parametrize(
    "grid, message",
    [
        ("{payloadd: [1]}", "'payloadd': unknown parameter"),
        ("{stabilizer_params.foo: [1]}", "unknown parameter"),
        ("{'pushes[0].fx': [1]}", "has no element 0"),
        ("{stabilizer_params: [1]}", "is not a number"),
        ("{scenario.stridee: [0.1]}", "unknown scenario field"),
        ("{payload: !Range {start: 0, stop: 1, num: 0}}", "empty range"),
        ("{payload: !Range {start: 1, stop: 0, step: 1}}", "empty range"),
        ("{payload: [abc]}", "could not convert"),
        ("{payload: [1, 1]}", "given twice"),
        ("{'a..b': [1]}", "is not a parameter path"),
    ],
)
def test_bad_parameters_name_the_field(grid, message):
    """An unknown parameter, an empty range, a value of the wrong type: one
    line naming the file and the field."""
    with pytest.raises(StudyError) as error:
        _points(f"job: {{command: walk}}\nparameters: {{grid: {grid}}}")
    assert str(error.value).startswith("s.yaml: ")
    assert message in str(error.value)
    assert "\n" not in str(error.value)


def test_margin_parameter_must_not_vary():
    """The searched parameter is not also a grid parameter."""
    with pytest.raises(StudyError, match="'margin.parameter': 'payload' also varies"):
        _points(
            "job: {command: walk}\nparameters: {grid: {payload: [1, 2]}}\n"
            "margin: {parameter: payload, low: 0, high: 1, tolerance: 0.1}"
        )


def test_parse_path():
    assert parse_path("pushes[0].fx") == ["pushes", 0, "fx"]
    assert parse_path("com_offset[1]") == ["com_offset", 1]
    assert parse_path("a.[0]") is None
