"""The options of a run from the command line: defaults < --options FILE <
flags < --set PATH=VALUE, each layer checked as it is applied, and the
flags of one robot kind refused on the other."""

import time

import pytest
from pydrake.common.yaml import yaml_load

from zmpwalk.diagrams.cli.flags import default_folder, walk_options, walk_scenario
from zmpwalk.diagrams.cli.main import main, make_parser
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.option_paths import parse_setting, with_setting
from zmpwalk.diagrams.options import OptionsError, load_options


def _walk(*argv):
    return walk_options(make_parser().parse_args(["walk", *argv]))[0]


def test_set_reaches_nested_fields_and_drake_config_structs():
    options = _walk(
        "--set", "stabilizer_params.zmp_weight=7", "--set", "plant.time_step=0.0005"
    )
    assert options.stabilizer_params.zmp_weight == 7.0
    assert options.plant.time_step == 0.0005
    # Everything else is the defaults'.
    defaults = HumanoidWalkOptions()
    assert options.stabilizer_params.command_weight == (
        defaults.stabilizer_params.command_weight
    )
    assert options.plant.discrete_contact_approximation == (
        defaults.plant.discrete_contact_approximation
    )


def test_layers_apply_in_order_file_flags_set_left_to_right(tmp_path):
    """defaults < --options FILE < flags < --set, the --set's left to right."""
    file = tmp_path / "o.yaml"
    file.write_text("seed: 5\npayload: 1.0\ncom_offset: [0.03, 0.0]\n")
    options = _walk("--options", str(file), "--seed", "6")
    assert (options.seed, options.payload, options.com_offset) == (6, 1.0, [0.03, 0.0])
    options = _walk(
        "--options", str(file), "--seed", "6", "--set", "seed=7", "--set", "seed=8"
    )
    assert options.seed == 8
    # A flag's list is there for --set to reach into.
    options = _walk("--push", "8,10,0", "--set", "pushes[0].fx=80")
    assert (options.pushes[0].time, options.pushes[0].fx) == (8.0, 80.0)


def test_set_value_is_yaml():
    assert parse_setting("sensor_noise=false") == ("sensor_noise", False)
    assert parse_setting("com_offset[0]=0.05") == ("com_offset[0]", 0.05)
    assert parse_setting("generator=preview") == ("generator", "preview")
    options = _walk("--set", "sensor_noise=false", "--set", "com_offset[1]=-0.01")
    assert options.sensor_noise is False and options.com_offset == [0.02, -0.01]


@pytest.mark.parametrize(
    "setting, needle",
    [
        (
            "stabilizer_params.zmp_weigth=7",
            "--set stabilizer_params.zmp_weigth=7: 'stabilizer_params.zmp_weigth': "
            "unknown parameter",
        ),
        ("pushes[0].fx=80", "'pushes[0].fx': has no element 0"),
        ("plant.time_step=fast", "--set plant.time_step=fast: 'plant.time_step':"),
        ("plant.time_step=-1", "--set plant.time_step=-1: field 'plant.time_step'"),
        ("generator=nope", "--set generator=nope: field 'generator': 'nope' is not"),
        ("stabilizer_params=1", "is not a number, a switch or a name"),
        ("payload", "expected PATH=VALUE"),
        ("scenario.strid=0.3", "field 'strid': unknown field"),
        ("scenario.steps=0", "field 'steps': must be at least 1"),
    ],
)
def test_bad_setting_is_one_line_exit_2(setting, needle, tmp_path, capsys):
    """A path the options lack, a list element that doesn't exist, a value
    of the wrong type or one the options' checks refuse, a group of fields,
    a setting without ``=``, a scenario field unknown or refused: exit 2 and
    one line naming the setting, before any output folder is made."""
    out = tmp_path / "never"
    assert main(["walk", "--set", setting, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err
    assert not out.exists()


def test_bad_generator_in_a_file_is_refused_at_load(tmp_path, capsys):
    """``generator: nope`` exits 2 within seconds with the file and the
    field named, before any diagram is built."""
    file = tmp_path / "bad.yaml"
    file.write_text("generator: nope\n")
    with pytest.raises(OptionsError, match=rf"{file}: field 'generator': 'nope'"):
        load_options(file, HumanoidWalkOptions())
    start = time.monotonic()
    assert main(["walk", "--options", str(file), "--out", str(tmp_path / "x")]) == 2
    assert time.monotonic() - start < 5.0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        f"error: {file}: field 'generator': 'nope' is not one of "
        "convolution-offline, convolution-online, convolution-exact, "
        "convolution-online-tail, preview, preview-integral, drake-zmp"
    ]


def test_nested_value_checks_name_the_nested_field(tmp_path):
    file = tmp_path / "bad.yaml"
    file.write_text("pattern:\n  corrections: -1\n")
    with pytest.raises(OptionsError, match="field 'pattern.corrections'"):
        load_options(file, HumanoidWalkOptions())


def test_with_setting_leaves_its_input_unchanged():
    options = HumanoidWalkOptions()
    changed = with_setting(options, "stabilizer_params.zmp_weight", 7, "test")
    assert changed.stabilizer_params.zmp_weight == 7.0
    assert options.stabilizer_params.zmp_weight == 100.0


def test_scenario_settings_change_the_walked_scenario():
    args = make_parser().parse_args(
        ["walk", "--set", "scenario.stride=0.25", "--set", "scenario.steps=4"]
    )
    scenario = walk_scenario(args)
    assert (scenario.stride, scenario.steps) == (0.25, 4)
    assert str(default_folder(args)) == (
        "results/walk-humanoid-kaynov-ten-steps-scenario.stride-0.25-scenario.steps-4"
    )


def test_set_names_the_folder_unless_a_flag_names_it():
    args = make_parser().parse_args(
        ["walk", "--set", "stabilizer_params.zmp_weight=7", "--set", "payload=2"]
    )
    assert str(default_folder(args)) == (
        "results/walk-humanoid-kaynov-ten-steps-payload-2-"
        "stabilizer_params.zmp_weight-7"
    )
    # A setting at its default value names nothing.
    args = make_parser().parse_args(["walk", "--set", "seed=0"])
    assert str(default_folder(args)) == "results/walk-humanoid-kaynov-ten-steps"


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--robot", "planar10", "--seed", "3"], "--seed does not apply to --robot"),
        (["--robot", "planar10", "--no-stabilizer"], "--no-stabilizer does not"),
        (["--servo", "pd"], "--servo does not apply to --robot humanoid"),
        (["--knee-disturbance", "4"], "--knee-disturbance does not apply"),
    ],
)
def test_flags_of_the_other_robot_kind_are_refused(argv, needle, tmp_path, capsys):
    assert main(["walk", *argv, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0], err


def test_planar_set_reaches_its_options():
    options = _walk("--robot", "planar10", "--set", "knee_disturbance.torque=3")
    assert options.knee_disturbance.torque == 3.0
    options = _walk("--robot", "planar10", "--knee-disturbance", "4")
    assert options.knee_disturbance.torque == 4.0


@pytest.mark.slow
def test_walk_with_settings_writes_them_to_its_options(tmp_path):
    """The issue's command completes and its options.yaml shows both values."""
    out = tmp_path / "walk"
    argv = [
        "walk",
        "--set",
        "scenario.steps=2",
        "--set",
        "stabilizer_params.zmp_weight=7",
        "--set",
        "plant.time_step=0.0005",
        "--out",
        str(out),
    ]
    assert main(argv) == 0
    written = yaml_load(filename=str(out / "options.yaml"))
    assert written["stabilizer_params"]["zmp_weight"] == 7.0
    assert written["plant"]["time_step"] == 0.0005
