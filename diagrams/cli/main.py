"""The ``zmpwalk`` command line: its parser, help and exit statuses (what
each command runs is in ``commands.py``)."""

import argparse
import atexit
import os
import sys

# One OpenBLAS thread, set before the imports below load numpy (a user's own
# setting stands). The walks' products are many and small: a second BLAS
# thread only spins, on the core the figure process draws on (a walk's
# build took 0.64-0.67 s with one thread, 0.69-0.99 s with two, and
# `zmpwalk walk` spent 0.2 s less besides its simulation; bit-identical).
# Dask's workers get the same from their nannies.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import zmpwalk
from zmpwalk.diagrams.cli import commands
from zmpwalk.diagrams.cli.commands import EXIT_BAD_INPUT
from zmpwalk.diagrams.cli.flags import (
    DEFAULT_SCENARIOS,
    BadInput,
    positive,
)
from zmpwalk.diagrams.cli.help import (
    EXIT_STATUS,
    MESHCAT_HELP,
    OPTIONS_HELP,
    OUTPUT,
    ROBOT_HELP,
    ROBOTS,
    HelpFormatter,
    add_humanoid_flags,
    add_output,
    add_planar_flags,
    help_list,
    method_list,
    scenarios_text,
)
from zmpwalk.diagrams.options import OptionsError
from zmpwalk.diagrams.results.folders import ResultsFolderError
from zmpwalk.models.robot_file import RobotFileError
from zmpwalk.systems.planning.scenario import ScenarioError

DESCRIPTION = (
    "ZMP-based biped walking in Drake: CoM pattern generators (Kim's "
    "convolution sum, Kajita's preview control, Drake's ZmpPlanner), "
    "Shibuya's LIPM + Linear Pendulum Mode planner on the sagittal robot "
    "planar10, and Kaynov's decoupled stabilizer on an HRP-2 class humanoid."
)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, formatter_class=HelpFormatter, **kwargs)

    def error(self, message):
        raise BadInput(f"{self.prog}: {message}")


def _add_preview(parser, default_preview):
    parser.add_argument(
        "--preview",
        type=positive,
        default=default_preview,
        metavar="SECONDS",
        help=f"preview / future window of the generators (s), default "
        f"{default_preview}",
    )


def _add_pattern_commands(subcommands, methods, default_preview):
    pattern = subcommands.add_parser(
        "pattern",
        help="one CoM pattern generator on one scenario",
        description="Generates the CoM pattern of a scenario's ZMP reference "
        "with one method and measures its ZMP error (Kim's measure: the "
        "cart-table ZMP of the sampled CoM against the reference).\n\n"
        + method_list(methods),
    )
    pattern.add_argument("scenario", metavar="SCENARIO", help=scenarios_text(None))
    pattern.add_argument(
        "--method",
        required=True,
        choices=methods,
        metavar="METHOD",
        help="the pattern generator (listed above)",
    )
    _add_preview(pattern, default_preview)
    add_output(
        pattern,
        commands.pattern,
        "pattern-SCENARIO-METHOD[-OPTIONS]",
        "pattern-kim-three-steps-convolution-exact",
        "pattern.csv (t, zmp_ref, com, com_v, com_a), metrics.json, pattern.png",
    )

    compare = subcommands.add_parser(
        "compare",
        help="every pattern generator on one scenario",
        description="Runs every pattern generator on one scenario and prints "
        "their ZMP errors and generation times (Kim's Fig. 4, extended).\n\n"
        + method_list(methods),
    )
    compare.add_argument(
        "scenario",
        nargs="?",
        default="kim-three-steps",
        metavar="SCENARIO",
        help=scenarios_text("kim-three-steps"),
    )
    _add_preview(compare, default_preview)
    add_output(
        compare,
        commands.compare,
        "compare-SCENARIO[-OPTIONS]",
        "compare-kim-three-steps",
        "compare.csv (one row per method), compare.png",
    )


def _add_walk_command(subcommands, methods):
    from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions
    from zmpwalk.systems.pattern.sagittal_planner import PLANNERS

    planners = {
        "lpm": "Shibuya's LIPM single support + Linear Pendulum Mode double support",
        "lipm": "Shibuya's LIPM throughout",
        "METHOD": "any pattern generator (methods)",
    }
    walk = subcommands.add_parser(
        "walk",
        help="simulate a robot walking a scenario",
        description="Simulates a robot walking a scenario in Drake and "
        "measures how well its ZMP follows the reference. A fall ends the run "
        f"(exit status 3).\n\n{help_list('robots', ROBOTS)}\n\n"
        f"{help_list('planar10 planners', planners)}\n\n{method_list(methods)}",
    )
    walk.add_argument(
        "scenario",
        nargs="?",
        metavar="SCENARIO",
        help=scenarios_text(None)
        + "; default "
        + ", ".join(f"{s} for {r}" for r, s in DEFAULT_SCENARIOS.items()),
    )
    walk.add_argument("--robot", default="humanoid", metavar="ROBOT", help=ROBOT_HELP)
    walk.add_argument(
        "--planner",
        choices=PLANNERS,
        metavar="PLANNER",
        help="planar10 only: its planner (listed above), default lpm",
    )
    walk.add_argument(
        "--generator",
        choices=methods,
        metavar="METHOD",
        help="humanoid only: the CoM pattern generator (listed above), default "
        "convolution-exact",
    )
    add_humanoid_flags(
        walk, HumanoidWalkOptions(), "humanoid only: ", payload_prefix=""
    )
    add_planar_flags(walk)
    walk.add_argument("--options", metavar="FILE", help=OPTIONS_HELP)
    walk.add_argument("--meshcat", action="store_true", help=MESHCAT_HELP)
    add_output(
        walk,
        commands.walk,
        "walk-ROBOT-SCENARIO[-OPTIONS]",
        "walk-humanoid-kaynov-ten-steps",
        "log.csv (one row per 5 ms control period), metrics.json, walk.png, "
        "replay.html (a self-contained Meshcat replay), options.yaml (the "
        "options it ran with)",
    )


def _add_balance_command(subcommands):
    from zmpwalk.diagrams.humanoid_balance import BalanceOptions

    defaults = BalanceOptions()
    hold = defaults.cycles / defaults.frequency_hz
    tests = {
        "ankle": "a sinusoid drives both ankle pitch references, with the "
        "attitude loop: Kaynov's attitude test (Fig. 8)",
        "hip": "a sinusoid drives both hip pitch references, with the ZMP "
        "loop: Kaynov's ZMP test (Fig. 9)",
        "zmp-step": "the reference ZMP steps forward by --amplitude-m and "
        f"holds for {hold:g} s (the options' cycles / frequency_hz), the "
        "posture unchanged, with the ZMP loop: it must move the ZMP there",
    }
    balance = subcommands.add_parser(
        "balance",
        help="Kaynov's static tests on the humanoid: excite the ankle or the "
        "hip, or step the reference ZMP",
        description="Kaynov's static tests (Figs. 7-9): the humanoid stands in "
        "its walking posture (the built-in humanoid: half-sitting, its CoM at "
        "0.814 m), without model error by default, "
        f"while one of these runs.\n\n{help_list('tests (--excite)', tests)}\n\n"
        "A sinusoid runs for two periods. Each test runs the loop it "
        "exercises (--no-zmp-control and --no-attitude-control turn them "
        "off). A fall ends the run (exit status 3).",
    )
    balance.add_argument(
        "--robot",
        default="humanoid",
        metavar="ROBOT",
        help="humanoid, jvrc1 or a robot file's path; default humanoid",
    )
    balance.add_argument(
        "--excite",
        choices=tuple(tests),
        help="required (unless --options gives it): the test, listed above",
    )
    for flag, unit, text in (
        ("--amplitude-deg", "DEG", "amplitude of the sinusoid (deg), e.g. 5"),
        ("--frequency-hz", "HZ", "frequency of the sinusoid (Hz), e.g. 0.1"),
    ):
        balance.add_argument(
            flag,
            type=positive,
            metavar=unit,
            help=f"ankle and hip only, and required (unless --options gives "
            f"it): {text}",
        )
    balance.add_argument(
        "--amplitude-m",
        type=positive,
        metavar="M",
        help="zmp-step only: the forward step of the reference ZMP (m), less "
        f"than the sole's toe; default {defaults.amplitude_m:g}",
    )
    add_humanoid_flags(
        balance,
        defaults,
        "",
        " (on by default for hip and zmp-step)",
        " (on by default for ankle)",
    )
    balance.add_argument("--options", metavar="FILE", help=OPTIONS_HELP)
    balance.add_argument("--meshcat", action="store_true", help=MESHCAT_HELP)
    add_output(
        balance,
        commands.balance,
        "balance-EXCITE-amplitude-deg-DEG-frequency-hz-HZ[-OPTIONS] or "
        "balance-zmp-step-amplitude-m-M[-OPTIONS]",
        "balance-ankle-amplitude-deg-5-frequency-hz-0.1",
        "log.csv (one row per 5 ms: the reference and measured ZMP, the "
        "trunk attitude, the corrections...), metrics.json (the zmp-step "
        "test adds zmp_step_settle_time_s and zmp_step_undershoot_m), "
        "balance.png, replay.html, options.yaml",
    )


def _add_bench_command(subcommands):
    bench = subcommands.add_parser(
        "bench",
        help="speed benchmarks (the README's tables)",
        description="Times the pattern generators (offline, exact, online in a "
        "Simulator, against Drake's ZmpPlanner), the humanoid's default walk "
        "and the planar10 walk against their plants alone (realtime factors of "
        "the wall and the CPU time), what each of the humanoid walk's sensor "
        "groups costs over its plant alone, and a humanoid walk's start-up and "
        "post-run work, one line per benchmark as it runs (about 5 min).",
    )
    bench.add_argument(
        "--quick", action="store_true", help="sizes up to 1e6 samples, not 1e7"
    )
    add_output(
        bench, commands.bench, "bench[-OPTIONS]", "bench", "bench.json, bench.md"
    )


def _add_robot_commands(subcommands):
    robots = subcommands.add_parser(
        "robots",
        help="list the built-in robot files",
        description="Lists the built-in humanoid robot files (models/robots/), "
        "which --robot takes by name, and planar10.",
    )
    robots.set_defaults(run=commands.robots)
    robot = subcommands.add_parser(
        "robot",
        help="a humanoid's design report, derived from its model",
        description="Prints what zmpwalk derives from a humanoid's model: "
        "mass, CoM height of the walking posture, sole, the compliant-ankle "
        "pendulum, the ZMP loop's poles, the frequency ratio of the "
        "time-scale separation, and the joint map; writes a picture of the "
        "robot in its walking posture with the soles and the CoM.",
    )
    robot.add_argument(
        "robot", metavar="ROBOT", help="humanoid, jvrc1 or a robot file's path"
    )
    add_output(
        robot,
        commands.robot,
        "robot-NAME",
        "robot-jvrc1",
        "report.txt, robot.png",
    )


def _add_study_command(subcommands):
    from zmpwalk.diagrams.studies.study_file import builtin_studies

    study = subcommands.add_parser(
        "study",
        help="a design study: sweeps, Monte Carlo and margin searches on Dask",
        description="Runs a study file's job (a walk or a balance test) over "
        "its parameters (a grid, cases, a random sample) or searches the "
        "largest value of one parameter the job survives at each point, one "
        "Dask task per run, and writes one row per run as it goes. Each run "
        "keeps its results folder (runs/KEY/, with options.yaml and a walk's "
        "scenario.yaml to replay it); the same command again runs only what "
        "is missing. The study file format is in docs/studies.md. Built-in "
        "studies: " + ", ".join(builtin_studies()) + ".",
    )
    study.add_argument(
        "study", metavar="STUDY", help="a study YAML file or a built-in study's name"
    )
    study.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="an existing Dask scheduler (tcp://host:8786) whose workers run "
        "the study; by default a local cluster of process workers",
    )
    study.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="workers of the local cluster (one thread each), default the "
        "number of cores",
    )
    add_output(
        study,
        commands.study,
        "study-NAME",
        "study-com-offset-margin",
        "table.csv and table.parquet (one row per run: key, status, survived, "
        "the parameters, seed, zmpwalk_version, run_time_s, every metric), "
        "margins.csv and margins.parquet (a margin search), survival.png, "
        "margins.png or distributions.png, runs/KEY/ (each run's metrics.json, "
        "options.yaml, scenario.yaml, log.csv, run.json), study.yaml",
    )
    # A study's folder is named by the study alone (no OPTIONS), and it is
    # resumed rather than replaced.
    study.epilog = study.epilog.split(". OPTIONS names")[0] + (
        "; --out DIR writes elsewhere. Each run's folder is written whole as "
        "the run ends; the tables are rewritten whole as runs end. The same "
        "command into the same folder runs only the runs not finished there."
    )


def make_parser() -> argparse.ArgumentParser:
    from zmpwalk.systems.pattern.generators import DEFAULT_PREVIEW_S, METHODS

    parser = _Parser(
        prog="zmpwalk",
        description=DESCRIPTION,
        epilog=f"{help_list('robots', ROBOTS)}\n\nSCENARIO: "
        f"{scenarios_text(None)}.\n\nEach command writes its files into one "
        "folder, by default results/COMMAND-SUBJECTS[-OPTIONS] (zmpwalk "
        f"COMMAND --help tells which). {OUTPUT}\n\n{EXIT_STATUS}",
    )
    parser.add_argument(
        "--version",
        action="version",
        version=f"zmpwalk {zmpwalk.__version__}",
    )
    subcommands = parser.add_subparsers(
        dest="command",
        required=True,
        parser_class=_Parser,
        metavar="COMMAND",
        title="commands (zmpwalk COMMAND --help for each)",
    )
    _add_pattern_commands(subcommands, METHODS, DEFAULT_PREVIEW_S)
    _add_walk_command(subcommands, METHODS)
    _add_balance_command(subcommands)
    _add_bench_command(subcommands)
    _add_robot_commands(subcommands)
    _add_study_command(subcommands)
    return parser


def bad_input_errors() -> tuple:
    """The errors of bad input: one line and exit status 2. Called only
    when an error reaches ``main`` (Python evaluates an ``except`` clause's
    expression then), so that a humanoid walk does not import the planar
    planner's modules for their error classes (20 ms)."""
    from zmpwalk.systems.pattern.lpm_plan import PlanError
    from zmpwalk.systems.pattern.lpm_stop import StopError

    return (
        BadInput,
        OptionsError,
        ScenarioError,
        PlanError,
        StopError,
        ResultsFolderError,
        RobotFileError,
    )


def main(argv=None) -> int:
    try:
        args = make_parser().parse_args(argv)
        return args.run(args)
    except bad_input_errors() as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


def run() -> None:
    """The ``zmpwalk`` console script: ``main``, then the exit handlers and
    an exit that skips the interpreter's teardown of pydrake's modules and
    objects (0.1 s after a walk). Nothing needs it by then: a command has
    written, closed and renamed its files, and stopped its figure process
    and any Dask cluster, before it returns."""
    status = main()
    atexit._run_exitfuncs()  # what a normal exit runs first (logging's, ...)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


if __name__ == "__main__":
    run()
