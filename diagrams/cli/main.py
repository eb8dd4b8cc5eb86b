"""The ``zmpwalk`` command line: its parser and exit statuses (the walk's
and the balance test's parsers are in ``walk_parsers.py``, the help texts in
``help.py``, what each command runs in ``commands.py``)."""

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
from zmpwalk.diagrams.cli.flags import BadInput, positive
from zmpwalk.diagrams.cli.help import (
    EXIT_STATUS,
    OUTPUT,
    ROBOTS,
    HelpFormatter,
    add_output,
    help_list,
    method_list,
    scenarios_text,
)
from zmpwalk.diagrams.cli.walk_parsers import add_balance_command, add_walk_command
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
    add_walk_command(subcommands, METHODS)
    add_balance_command(subcommands)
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
