"""Tests of run options as YAML (zmpwalk.diagrams.options): every job's
options dataclass round-trips through Drake's YAML, and a bad file is a
one-line OptionsError."""

import pytest
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

from zmpwalk.diagrams.humanoid_balance import BalanceOptions
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.options import OptionsError, load_options, options_text
from zmpwalk.diagrams.planar_walk import PlanarWalkOptions
from zmpwalk.systems.pattern.planar_pattern import PlanarPatternOptions

CHANGED = {
    HumanoidWalkOptions: dict(generator="preview", com_offset=[0.03, -0.01], seed=4),
    BalanceOptions: dict(excite="hip", amplitude_deg=2.5, zmp_control=False),
    PlanarWalkOptions: dict(
        planner="lipm",
        pattern=PlanarPatternOptions(corrections=2, compensate_compliance=False),
        record=False,
    ),
}


@pytest.mark.parametrize("schema", list(CHANGED))
def test_options_round_trip_through_yaml(schema):
    """dump -> load gives back every field (the dumps of both agree, nested
    Drake structs and floats such as the IMU's biases in radians included),
    for the defaults and for changed fields (the balance test's default
    attitude bandwidth of None, the robot's own, included)."""
    for options in [schema(), schema(**CHANGED[schema])]:
        text = yaml_dump_typed(options)
        loaded = yaml_load_typed(schema=schema, data=text)
        assert yaml_dump_typed(loaded) == text
        for name, value in vars(options).items():
            if not hasattr(value, "__fields__"):  # Drake structs lack ==.
                assert getattr(loaded, name) == value, name
        assert repr(loaded.plant) == repr(options.plant)


def test_a_file_overrides_its_fields_only(tmp_path):
    """load_options puts the file's fields over the defaults given and keeps
    the rest; a nested struct may be given in part."""
    path = tmp_path / "walk.yaml"
    path.write_text("seed: 3\nplant: {time_step: 0.0005}\n")
    options = load_options(path, HumanoidWalkOptions(payload=2.0))
    assert options.seed == 3 and options.payload == 2.0
    assert options.plant.time_step == 0.0005
    assert options.plant.discrete_contact_approximation == "lagged"
    assert options_text(options).startswith("robot: humanoid\nstabilizer: true\n")


@pytest.mark.parametrize(
    "text, needle",
    [
        ("bogus: 1\n", "field 'bogus': unknown field"),
        ("seed: [1\n", "expected ',' or ']'"),
        ("seed: abc\n", "invalid literal"),
    ],
)
def test_a_bad_file_is_one_line(tmp_path, text, needle):
    """An unknown field, bad YAML or a bad value: an OptionsError of one
    line naming the file; a missing file likewise."""
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(OptionsError) as error:
        load_options(path, HumanoidWalkOptions())
    message = str(error.value)
    assert "\n" not in message and message.startswith(str(path)) and needle in message
    with pytest.raises(OptionsError, match="cannot read"):
        load_options(tmp_path / "missing.yaml", HumanoidWalkOptions())
