"""The command-line contract: files, columns, metrics, exit statuses and
one-line errors."""

import argparse
import csv
import importlib.metadata
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from zmpwalk.diagrams.cli.commands import EXIT_BAD_INPUT
from zmpwalk.diagrams.cli.flags import default_folder
from zmpwalk.diagrams.cli.help import METHOD_HELP, ROBOTS
from zmpwalk.diagrams.cli.main import main, make_parser
from zmpwalk.diagrams.humanoid_balance import BalanceOptions
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
from zmpwalk.diagrams.options import load_options
from zmpwalk.diagrams.planar_walk import PlanarWalkOptions
from zmpwalk.diagrams.results.folders import significant
from zmpwalk.systems.pattern.generators import METHODS
from zmpwalk.systems.planning.scenario import SCENARIO_DIR, builtin_scenarios


def run_cli(*args):
    return subprocess.run(
        [sys.executable, "-m", "zmpwalk.diagrams.cli.main", *args],
        capture_output=True,
        text=True,
    )


def test_pattern_writes_csv_metrics_and_plot(tmp_path, capsys):
    out = tmp_path / "run"
    assert (
        main(
            [
                "pattern",
                "kim-three-steps",
                "--method",
                "convolution-exact",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    with open(out / "pattern.csv") as f:
        rows = list(csv.DictReader(f))
    for column in (
        "t",
        "zmp_ref_x",
        "zmp_ref_y",
        "com_x",
        "com_y",
        "com_vx",
        "com_vy",
        "com_ax",
        "com_ay",
    ):
        assert column in rows[0]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["method"] == "convolution-exact"
    assert metrics["samples"] == len(rows) == 1225
    assert metrics["mean_zmp_error_m"] < 5e-9 and metrics["generation_time_s"] > 0
    # The printed error shows its digits (about 1e-10 mm), not 0.000000 mm.
    printed = significant(metrics["mean_zmp_error_m"] * 1e3)
    assert f"mean ZMP error {printed} mm" in capsys.readouterr().out
    assert float(printed) == pytest.approx(metrics["mean_zmp_error_m"] * 1e3, rel=1e-3)
    assert (out / "pattern.png").stat().st_size > 10_000
    # The CSV reproduces the metric: it holds the pattern, at full precision.
    com = np.array([[float(r["com_x"]), float(r["com_y"])] for r in rows])
    ref = np.array([[float(r["zmp_ref_x"]), float(r["zmp_ref_y"])] for r in rows])
    zmp = com[1:-1] - 0.814 / 9.81 * (com[2:] - 2 * com[1:-1] + com[:-2]) / 0.005**2
    error = np.linalg.norm(zmp - ref[1:-1], axis=1)
    assert error.mean() == pytest.approx(
        metrics["mean_zmp_error_m"], rel=1e-6, abs=1e-15
    )


@pytest.mark.parametrize(
    "args, needle",
    [
        (
            ["pattern", "nowhere.yaml", "--method", "convolution-exact"],
            "nowhere.yaml: cannot read",
        ),
        (
            ["pattern", "kim-three-steps", "--method", "magic"],
            "invalid choice: 'magic'",
        ),
        (
            ["pattern", "kim-three-steps", "--method", "preview", "--preview", "-1"],
            "positive",
        ),
        (["pattern", "kim-three-steps"], "--method"),
        (["walkabout"], "invalid choice"),
        (["walk", "--step-adjustment", "maybe"], "--step-adjustment"),
        (
            ["walk", "--step-adjustment", "on", "--generator", "convolution-online"],
            "field 'step_adjustment': needs an offline generator",
        ),
        (
            ["balance", "--excite", "none", "--step-adjustment", "on"],
            "field 'step_adjustment': a balance test takes no recovery steps yet",
        ),
    ],
)
def test_bad_input_is_one_line_exit_2(args, needle, tmp_path):
    result = (
        run_cli(*args, "--out", str(tmp_path / "x"))
        if args[0] == "pattern"
        else run_cli(*args)
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in result.stderr


def test_bad_scenario_file_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    text = (SCENARIO_DIR / "kim-three-steps.yaml").read_text()
    bad.write_text(text.replace("com_height: 0.814", "com_height: -1"))
    result = run_cli(
        "pattern",
        str(bad),
        "--method",
        "convolution-offline",
        "--out",
        str(tmp_path / "o"),
    )
    assert result.returncode == 2
    assert (
        result.stderr.strip()
        == f"error: {bad}: field 'com_height': must be positive, got -1.0"
    )
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_walk_without_stabilizer_falls_with_exit_3(tmp_path):
    """The main job's contract for a fall: with a 15 cm trunk CoM error the
    pattern does not know and no stabilizer, Kaynov's walk loses balance;
    the run ends early with fell: true and exit status 3."""
    out = tmp_path / "fall"
    args = ["walk", "--no-stabilizer", "--com-offset", "0.15,0", "--out", str(out)]
    assert main(args) == 3
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["fell"] is True and metrics["fall_time"] > 0
    assert metrics["steps_completed"] < metrics["steps_planned"]
    assert (out / "log.csv").exists() and (out / "replay.html").exists()
    ran = load_options(out / "options.yaml", HumanoidWalkOptions())
    assert ran.stabilizer is False and ran.com_offset == [0.15, 0.0]


@pytest.mark.parametrize(
    "args, needle",
    [
        (["walk", "shibuya-table3-lpm"], "foot_separation"),
        (["walk", "--com-offset", "0.02"], "DX,DY"),
        (["walk", "--payload", "-3"], ">= 0"),
        (["walk", "--sensor-noise", "maybe"], "invalid choice"),
        (
            [
                "balance",
                "--excite",
                "knee",
                "--amplitude-deg",
                "5",
                "--frequency-hz",
                "1",
            ],
            "invalid choice",
        ),
        (
            [
                "balance",
                "--excite",
                "ankle",
                "--amplitude-deg",
                "0",
                "--frequency-hz",
                "1",
            ],
            "positive",
        ),
        (["balance", "--excite", "zmp-step", "--amplitude-m", "0.2"], "sole's toe"),
        (["balance", "--excite", "zmp-step", "--amplitude-m", "-0.01"], "positive"),
        (
            ["balance", "--excite", "zmp-step", "--frequency-hz", "1"],
            "--frequency-hz does not apply to --excite zmp-step",
        ),
        (
            "balance --excite hip --amplitude-deg 3 --frequency-hz 0.5 "
            "--amplitude-m 0.03".split(),
            "--amplitude-m does not apply to --excite hip",
        ),
        (["balance"], "required: --excite"),
        (["balance", "--excite", "zmp-step", "--com-offset", "2,0"], "< 1 m"),
        (["balance", "--excite", "zmp-step", "--payload", "x"], "not a number"),
        (["balance", "--excite", "zmp-step", "--push", "1,2"], "T,FX,FY[,DURATION]"),
        (["walk", "--push", "6,10,0,0"], "a push's duration must be > 0"),
        (["walk", "--push=-1,10,0"], "a finite time >= 0"),
    ],
)
def test_walk_and_balance_bad_input(args, needle, tmp_path):
    result = run_cli(*args, "--out", str(tmp_path / "x"))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in result.stderr
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    "args, needle",
    [
        (
            ["walk", "--robot", "planar10", "--no-stabilizer"],
            "--no-stabilizer does not apply",
        ),
        (["walk", "--planner", "lpm"], "--planner does not apply to --robot humanoid"),
        (
            ["walk", "--servo", "pd", "--knee-disturbance", "5"],
            "--servo, --knee-disturbance does not apply to --robot humanoid",
        ),
    ],
)
def test_options_of_the_other_robot_are_refused(args, needle, tmp_path, capsys):
    assert main([*args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0]


def test_version(capsys):
    """--version prints the installed package's version and exits 0."""
    with pytest.raises(SystemExit) as exit:
        main(["--version"])
    assert exit.value.code == 0
    assert capsys.readouterr().out.strip() == (
        f"zmpwalk {importlib.metadata.version('zmpwalk')}"
    )


def _help(*args):
    with pytest.raises(SystemExit) as exit:
        main([*args, "--help"])
    assert exit.value.code == 0
    return exit


def test_help_lists_scenarios_robots_and_where_output_goes(capsys):
    """zmpwalk --help names every built-in scenario, every robot, the default
    results folder and the exit statuses; each command's --help names its
    output folder, and those taking a scenario list the built-in ones."""
    _help()
    text = " ".join(capsys.readouterr().out.split())
    for name in (*builtin_scenarios(), *ROBOTS, "results/", "--out DIR"):
        assert name in text
    assert "3 the simulated robot fell" in text
    for command in ("pattern", "compare", "walk", "balance", "bench"):
        _help(command)
        text = " ".join(capsys.readouterr().out.split())
        assert f"results/{command}" in text, command
        if command in ("pattern", "compare", "walk"):
            assert all(name in text for name in builtin_scenarios()), command


def test_every_option_has_help():
    """No flag without a help text, on any subcommand; the method list of the
    help covers every method."""
    parser = make_parser()
    subcommands = next(
        a for a in parser._actions if isinstance(a, argparse._SubParsersAction)
    )
    for name, sub in subcommands.choices.items():
        for action in sub._actions:
            assert action.help, f"zmpwalk {name} {action.option_strings or action.dest}"
    assert set(METHOD_HELP) == set(METHODS)


@pytest.mark.parametrize(
    "argv, folder",
    [
        (["walk"], "walk-humanoid-kaynov-ten-steps"),
        (
            ["walk", "--no-stabilizer", "--com-offset", "0.03,0"],
            "walk-humanoid-kaynov-ten-steps-no-stabilizer-com-offset-0.03,0",
        ),
        (
            ["walk", "--com-offset", "0.02,0", "--seed", "0"],
            "walk-humanoid-kaynov-ten-steps",
        ),
        (
            [
                "walk",
                "--generator",
                "preview",
                "--no-attitude-control",
                "--payload",
                "2.5",
                "--sensor-noise",
                "off",
                "--seed",
                "3",
            ],
            "walk-humanoid-kaynov-ten-steps-generator-preview-no-attitude-control-"
            "payload-2.5-sensor-noise-off-seed-3",
        ),
        (["walk", "--meshcat"], "walk-humanoid-kaynov-ten-steps"),
        (["walk", "--robot", "planar10"], "walk-planar10-shibuya-table3-lpm"),
        (
            ["walk", "--robot", "planar10", "shibuya-table4-stop", "--planner", "lipm"],
            "walk-planar10-shibuya-table4-stop-planner-lipm",
        ),
        (
            [
                "balance",
                "--excite",
                "ankle",
                "--amplitude-deg",
                "5",
                "--frequency-hz",
                "0.1",
            ],
            "balance-ankle-amplitude-deg-5-frequency-hz-0.1",
        ),
        (
            [
                "balance",
                "--excite",
                "hip",
                "--amplitude-deg",
                "2.5",
                "--frequency-hz",
                "0.5",
                "--no-stabilizer",
            ],
            "balance-hip-amplitude-deg-2.5-frequency-hz-0.5-no-stabilizer",
        ),
        (
            ["balance", "--excite", "zmp-step", "--amplitude-m", "0.03"],
            "balance-zmp-step-amplitude-m-0.03",
        ),
        (["balance", "--excite", "zmp-step"], "balance-zmp-step-amplitude-m-0.03"),
        (
            (
                "balance --excite zmp-step --amplitude-m 0.05 --no-zmp-control "
                "--no-attitude-control --com-offset 0.01,0 --payload 2 "
                "--sensor-noise off --seed 4"
            ).split(),
            "balance-zmp-step-amplitude-m-0.05-no-zmp-control-com-offset-0.01,0-"
            "payload-2-sensor-noise-off-seed-4",
        ),
        (
            (
                "balance --excite ankle --amplitude-deg 5 --frequency-hz 0.1 "
                "--no-zmp-control --com-offset 0,0 --sensor-noise on"
            ).split(),
            "balance-ankle-amplitude-deg-5-frequency-hz-0.1",
        ),
        (
            ["pattern", "kim-three-steps", "--method", "preview"],
            "pattern-kim-three-steps-preview",
        ),
        (["compare", "--preview", "2"], "compare-kim-three-steps-preview-2"),
        (["bench"], "bench"),
        (["bench", "--quick"], "bench-quick"),
        (
            (
                "walk --robot planar10 --servo pd --nominal-inertia mass-matrix "
                "--payload 2 --knee-disturbance 5"
            ).split(),
            "walk-planar10-shibuya-table3-lpm-servo-pd-nominal-inertia-mass-matrix-"
            "payload-2-knee-disturbance-5",
        ),
        (
            "walk --robot planar10 --servo pd-dob --knee-disturbance 0".split(),
            "walk-planar10-shibuya-table3-lpm",
        ),
    ],
)
def test_default_results_folder_names_what_differs(argv, folder):
    """The default folder is results/ + the command, what it ran and each
    option that differs from its default (an option given at its default
    value adds nothing; --meshcat changes no result and adds nothing); a
    balance test always names its figures, and a loop's switch only when it
    turns off a loop the test runs (the ZMP step runs no attitude loop, the
    ankle test no ZMP loop)."""
    assert default_folder(make_parser().parse_args(argv)) == Path("results") / folder


def test_options_file_under_the_flags_names_the_folder(tmp_path):
    """--options FILE is the base the flags override: the folder names each
    option that differs from its default (from the file or a flag) and then
    the file's stem; balance takes --excite and its figures from the file."""
    walk = tmp_path / "slow.yaml"
    walk.write_text("seed: 5\nplant: {time_step: 0.0005}\n")
    args = make_parser().parse_args(["walk", "--options", str(walk), "--payload", "1"])
    assert default_folder(args) == Path(
        "results/walk-humanoid-kaynov-ten-steps-payload-1-seed-5-options-slow"
    )
    planar = tmp_path / "lipm.yaml"
    planar.write_text("planner: lipm\n")
    args = make_parser().parse_args(
        ["walk", "--robot", "planar10", "--options", str(planar)]
    )
    assert default_folder(args) == Path(
        "results/walk-planar10-shibuya-table3-lpm-planner-lipm-options-lipm"
    )
    balance = tmp_path / "hip.yaml"
    balance.write_text("excite: hip\namplitude_deg: 3.0\nfrequency_hz: 0.5\n")
    args = make_parser().parse_args(["balance", "--options", str(balance)])
    assert default_folder(args) == Path(
        "results/balance-hip-amplitude-deg-3-frequency-hz-0.5-options-hip"
    )


@pytest.mark.parametrize(
    "args, needle",
    [
        (["walk", "--options", "FILE"], "field 'bogus': unknown field"),
        (["walk", "--options", "FILE:seed: banana"], "field 'seed': invalid literal"),
        (
            ["walk", "--options", "FILE:imu_noise:\n  gyro_limit: fast"],
            "field 'imu_noise.gyro_limit': could not convert",
        ),
        (
            ["balance", "--options", "FILE"],
            "field 'excite': must be 'ankle', 'hip', 'zmp-step'",
        ),
        (
            ["balance", "--excite", "hip", "--frequency-hz", "1"],
            "required: --amplitude-deg",
        ),
        (["walk", "--options", "nowhere.yaml"], "nowhere.yaml: cannot read"),
    ],
)
def test_bad_options_are_one_line_exit_2(args, needle, tmp_path, capsys):
    """An options file with an unknown field or a bad value (named, nested
    too), a missing file, and balance without a required figure and no
    file: exit 2, one line, before any simulation."""
    bad = tmp_path / "bad.yaml"
    bad.write_text("excite: knee\n" if args[0] == "balance" else "bogus: 1\n")
    for a in args:  # FILE:TEXT writes TEXT into the file
        if a.startswith("FILE:"):
            bad.write_text(a[len("FILE:") :] + "\n")
    argv = [str(bad) if a.startswith("FILE") else a for a in args]
    assert main([*argv, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and needle in err[0]
    assert not (tmp_path / "x").exists()


def test_help_names_the_options_defaults():
    """The defaults the help texts name are those of the options
    dataclasses."""
    walk, planar = HumanoidWalkOptions(), PlanarWalkOptions()
    parser = make_parser()
    subcommands = next(
        a for a in parser._actions if isinstance(a, argparse._SubParsersAction)
    )
    helps = {
        (name, action.dest): action.help
        for name, sub in subcommands.choices.items()
        for action in sub._actions
    }
    assert f"default {planar.planner}" in helps["walk", "planner"]
    assert f"default {walk.generator}" in helps["walk", "generator"]
    dx, dy = walk.com_offset
    assert f"default {dx:g},{dy:g}" in helps["walk", "com_offset"]
    assert f"default {walk.payload:g}" in helps["walk", "payload"]
    assert f"default {walk.seed}" in helps["walk", "seed"]
    balance = BalanceOptions()
    assert f"default {balance.seed}" in helps["balance", "seed"]
    dx, dy = balance.com_offset
    assert f"default {dx:g},{dy:g}" in helps["balance", "com_offset"]
    assert f"default {balance.payload:g}" in helps["balance", "payload"]
    assert "default on" in helps["balance", "sensor_noise"] and balance.sensor_noise
    assert f"default {balance.amplitude_m:g}" in helps["balance", "amplitude_m"]


def test_out_folder_of_other_files_is_refused_exit_2(tmp_path):
    """--out at a folder holding files that are not zmpwalk results: exit 2,
    one line, the folder untouched."""
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("keep me")
    result = run_cli(
        "pattern", "kim-three-steps", "--method", "convolution-exact", "--out", str(out)
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "not zmpwalk results" in lines[0]
    assert "Traceback" not in result.stderr
    assert [p.name for p in out.iterdir()] == ["notes.txt"]


@pytest.mark.slow
def test_balance_zmp_step_writes_the_reference_and_measured_zmp(tmp_path):
    """zmpwalk balance --excite zmp-step --amplitude-m 0.03 (its hold
    shortened to 1 s by an options file): exit 0, log.csv with the reference
    and measured ZMP (the reference steps from 0 to 3 cm at the excitation's
    start, 5 s: standing 4 s, level 1 s), metrics.json with the step's
    figures and the ZMP loop's, and the options as run."""
    short = tmp_path / "short.yaml"
    short.write_text("cycles: 0.1\nsettle_time: 0.2\nrecord: false\n")
    out = tmp_path / "step"
    argv = ["balance", "--excite", "zmp-step", "--amplitude-m", "0.03"]
    assert main([*argv, "--options", str(short), "--out", str(out)]) == 0
    with open(out / "log.csv") as f:
        rows = list(csv.DictReader(f))
    for column in ("t", "zmp_ref_x", "zmp_ref_y", "zmp_meas_x", "zmp_meas_y"):
        assert column in rows[0], column
    t = np.array([float(r["t"]) for r in rows])
    reference = np.array([float(r["zmp_ref_x"]) for r in rows])
    np.testing.assert_array_equal(reference[t < 5.0 - 1e-9], 0.0)
    np.testing.assert_array_equal(reference[t > 5.0 + 1e-9], 0.03)
    assert t[-1] == pytest.approx(6.2, abs=1e-9)
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["excite"] == "zmp-step" and metrics["amplitude_m"] == 0.03
    for name in (
        "zmp_step_settle_time_s",
        "zmp_step_undershoot_m",
        "zmp_loop_sensitivity_dc",
        "zmp_loop_sensitivity_peak",
        "zmp_loop_step_settle_time_s",
        "zmp_loop_step_undershoot_m",
    ):
        assert name in metrics, name
    assert metrics["zmp_step_undershoot_m"] > 0.0
    ran = load_options(out / "options.yaml", BalanceOptions())
    assert ran.excite == "zmp-step" and ran.zmp_control and not ran.attitude_control


def test_planar10_servo_flags_set_the_walk_options():
    """--servo, --nominal-inertia, --payload and --knee-disturbance land in
    PlanarWalkOptions; the knee step keeps its default support."""
    from zmpwalk.diagrams.cli.flags import walk_options

    args = make_parser().parse_args(
        "walk --robot planar10 --servo pd-no-dob --nominal-inertia mass-matrix "
        "--payload 1.5 --knee-disturbance -3".split()
    )
    options, defaults = walk_options(args)
    assert (options.servo, options.nominal_inertia) == ("pd-no-dob", "mass-matrix")
    assert options.payload == 1.5
    assert options.knee_disturbance.torque == -3.0
    assert options.knee_disturbance.step == defaults.knee_disturbance.step
    assert defaults.servo == "pd-dob" and defaults.payload == 0.0


@pytest.mark.parametrize(
    "text, needle",
    [
        (
            "parameters: {grid: {payloadd: [1]}}",
            "field 'parameters.grid.payloadd': 'payloadd': unknown parameter",
        ),
        (
            "parameters: {grid: {payload: !Range {start: 0, stop: 1, num: 0}}}",
            "field 'parameters.grid.payload': empty range (num = 0)",
        ),
        (
            "parameters: {random: {count: -3}}",
            "field 'parameters.random.count': must not be negative, got -3",
        ),
    ],
)
def test_bad_study_file_is_one_line_exit_2(text, needle, tmp_path, capsys):
    """An unknown parameter, an empty range, a negative count: exit 2 and
    one line naming the file and the field; no study folder."""
    study = tmp_path / "bad.yaml"
    study.write_text(text)
    assert main(["study", str(study), "--out", str(tmp_path / "x")]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines == [f"error: {study}: {needle}"]
    assert not (tmp_path / "x").exists()


@pytest.mark.slow
def test_unreachable_scheduler_is_one_line_exit_2(tmp_path, capsys):
    """Nothing listening at --scheduler: exit 2 and one line naming it, after
    the connection timeout; no study folder."""
    import socket

    with socket.socket() as s:  # a port nothing listens on
        s.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{s.getsockname()[1]}"
    out = tmp_path / "x"
    assert (
        main(["study", "walk-scaling", "--scheduler", address, "--out", str(out)]) == 2
    )
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"error: --scheduler {address}: cannot reach the scheduler")
    assert not out.exists()


def test_console_script_flushes_its_output_and_keeps_the_status(tmp_path):
    """``run`` ends the process without the interpreter's teardown: output
    block-buffered into a pipe still arrives whole, the written results are
    complete, and the status is main's."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    command = [sys.executable, "-m", "zmpwalk.diagrams.cli.main"]
    out = tmp_path / "kim"
    done = subprocess.run(
        [*command, "pattern", "kim-three-steps", "--method", "convolution-exact"]
        + ["--out", str(out)],
        capture_output=True,
        text=True,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.rstrip().endswith(f"results written to {out}")
    assert json.loads((out / "metrics.json").read_text())
    bad = subprocess.run(
        [*command, "pattern", str(tmp_path / "missing.yaml"), "--method", "preview"],
        capture_output=True,
        text=True,
        env=env,
    )
    assert bad.returncode == EXIT_BAD_INPUT
    assert bad.stderr.startswith("error: ") and bad.stderr.count("\n") == 1
