"""The parsers of ``zmpwalk walk`` and ``zmpwalk balance``: their flags in
argument groups per robot kind, each flag the option path it sets
(``flags.option_flag``)."""

from zmpwalk.diagrams.cli import commands
from zmpwalk.diagrams.cli.flags import HUMANOID, PLANAR, option_flag, positive
from zmpwalk.diagrams.cli.help import (
    MESHCAT_HELP,
    ROBOT_HELP,
    ROBOTS,
    add_humanoid_model_flags,
    add_humanoid_noise_flags,
    add_humanoid_switches,
    add_knee_disturbance_flag,
    add_options_and_set,
    add_output,
    add_payload_flag,
    add_planar_flags,
    help_list,
    method_list,
    scenarios_text,
)
from zmpwalk.diagrams.options import DEFAULT_SCENARIOS


def add_walk_command(subcommands, methods):
    from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions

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
    humanoid = walk.add_argument_group(
        "humanoid options (--robot humanoid, jvrc1 or a robot file)"
    )
    planar = walk.add_argument_group("planar10 options (--robot planar10)")
    defaults = HumanoidWalkOptions()
    # The order of the command line, which the folder's name follows.
    option_flag(
        walk,
        humanoid,
        {HUMANOID},
        "--generator",
        dest="generator",
        choices=methods,
        metavar="METHOD",
        help=f"the CoM pattern generator (listed above), default {defaults.generator}",
    )
    add_humanoid_switches(walk, humanoid)
    add_humanoid_model_flags(walk, humanoid, defaults)
    add_planar_flags(walk, planar)
    add_payload_flag(walk, walk, {HUMANOID, PLANAR}, defaults)
    add_humanoid_noise_flags(walk, humanoid, defaults)
    add_knee_disturbance_flag(walk, planar)
    add_options_and_set(walk)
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


def add_balance_command(subcommands):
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
        "none": "the robot stands still with both loops for its --push(es), "
        "and 3 s after the last",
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

    def flag(*names, **kwargs):
        option_flag(balance, balance, {HUMANOID}, *names, **kwargs)

    flag(
        "--robot",
        dest="robot",
        metavar="ROBOT",
        help=f"humanoid, jvrc1 or a robot file's path; default {defaults.robot}",
    )
    flag(
        "--excite",
        dest="excite",
        choices=tuple(tests),
        help="required (unless --options gives it): the test, listed above",
    )
    for name, unit, text in (
        ("--amplitude-deg", "DEG", "amplitude of the sinusoid (deg), e.g. 5"),
        ("--frequency-hz", "HZ", "frequency of the sinusoid (Hz), e.g. 0.1"),
    ):
        flag(
            name,
            dest=name[2:].replace("-", "_"),
            type=positive,
            metavar=unit,
            help=f"ankle and hip only, and required (unless --options gives "
            f"it): {text}",
        )
    flag(
        "--amplitude-m",
        dest="amplitude_m",
        type=positive,
        metavar="M",
        help="zmp-step only: the forward step of the reference ZMP (m), less "
        f"than the sole's toe; default {defaults.amplitude_m:g}",
    )
    add_humanoid_switches(
        balance,
        balance,
        " (on by default for hip and zmp-step)",
        " (on by default for ankle)",
    )
    add_humanoid_model_flags(balance, balance, defaults)
    add_payload_flag(balance, balance, {HUMANOID}, defaults)
    add_humanoid_noise_flags(balance, balance, defaults)
    add_options_and_set(balance)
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
