"""What each ``zmpwalk`` subcommand runs and where it writes (the parser is
in ``main.py``, the help in ``help.py``, what the flags mean for each job's
options in ``flags.py``)."""

from pathlib import Path

from zmpwalk.diagrams.cli.flags import (
    PLANAR,
    balance_options,
    default_folder,
    robot_kind,
    walk_options,
    walk_scenario,
)
from zmpwalk.diagrams.results.folders import (
    RESULTS_ROOT,
    check_replaceable,
    significant,
)
from zmpwalk.diagrams.results.painter import Painter
from zmpwalk.systems.planning.scenario import load_scenario

EXIT_BAD_INPUT = 2
EXIT_FELL = 3


def _out_dir(args) -> Path:
    """``--out`` or the default folder, refused now (before a long run) if
    it holds anything but results."""
    out = Path(args.out) if args.out else default_folder(args)
    check_replaceable(out)
    return out


def pattern(args) -> int:
    from zmpwalk.diagrams.jobs.pattern_job import run_pattern

    scenario = load_scenario(args.scenario)
    out = _out_dir(args)
    metrics = run_pattern(scenario, args.method, args.preview, out)
    print(
        f"{metrics['method']} on {scenario.name}: mean ZMP error "
        f"{significant(metrics['mean_zmp_error_m'] * 1e3)} mm, max "
        f"{significant(metrics['max_zmp_error_m'] * 1e3)} mm"
    )
    print(f"results written to {out}")
    return 0


def compare(args) -> int:
    from zmpwalk.diagrams.jobs.pattern_job import format_table, run_compare

    scenario = load_scenario(args.scenario)
    out = _out_dir(args)
    rows = run_compare(scenario, args.preview, out)
    print(f"{scenario.name}: ZMP error of each generator (Kim's measure)")
    print(format_table(rows))
    print(f"results written to {out}")
    return 0


# The metrics a walk and a balance test print (those the run has).
WALK_SUMMARY = (
    "steps_completed",
    "distance_traveled_m",
    "rms_zmp_error_walking_m",
    "max_zmp_error_walking_m",
    "min_support_margin_m",
    "realtime_factor",
)
BALANCE_SUMMARY = (
    "trunk_pitch_variation_deg",
    "zmp_settle_time_s",
    "zmp_step_settle_time_s",
    "zmp_step_undershoot_m",
    "min_support_margin_standing_m",
    "realtime_factor",
)


def _finish_walk(result, out: Path, meshcat, painter, keys=WALK_SUMMARY) -> int:
    from zmpwalk.diagrams.results.replay import serve_until_enter
    from zmpwalk.diagrams.results.walk_result import write_walk_result

    write_walk_result(out, result, painter)
    m = result.metrics
    if m["fell"]:
        print(f"the robot FELL at t = {m['fall_time']:.2f} s")
    summary = ", ".join(
        f"{k} {m[k]:.4g}" if isinstance(m[k], float) else f"{k} {m[k]}"
        for k in keys
        if k in m
    )
    print(summary)
    if m.get("push_time_s") is not None:
        where = m["push_phase"] + (
            f", step {m['push_step']} at {m['push_gait_phase']:.0%} of its cycle"
            if m.get("push_step") is not None
            else ""
        )
        print(
            f"push at t = {m['push_time_s']:g} s ({where}): impulse "
            f"{m['push_impulse_Ns']:.4g} N s"
        )
    print(f"results written to {out}")
    if meshcat is not None:
        serve_until_enter(meshcat)
    return EXIT_FELL if result.fell else 0


def _live_meshcat(args):
    if not args.meshcat:
        return None
    from zmpwalk.diagrams.results.replay import start_live_meshcat

    return start_live_meshcat()


def walk(args) -> int:
    scenario = walk_scenario(args)
    options, _ = walk_options(args)
    out = _out_dir(args)
    meshcat = _live_meshcat(args)
    with Painter() as painter:
        if robot_kind(args) == PLANAR:
            from zmpwalk.diagrams.planar_walk import simulate_planar_walk

            result = simulate_planar_walk(scenario, options, meshcat)
        else:
            from zmpwalk.diagrams.humanoid_walk import simulate_humanoid_walk

            result = simulate_humanoid_walk(scenario, options, meshcat)
        return _finish_walk(result, out, meshcat, painter)


def balance(args) -> int:
    from zmpwalk.diagrams.humanoid_balance import simulate_balance

    options, _ = balance_options(args)
    out = _out_dir(args)
    meshcat = _live_meshcat(args)
    with Painter() as painter:
        result = simulate_balance(options, meshcat)
        return _finish_walk(result, out, meshcat, painter, BALANCE_SUMMARY)


def bench(args) -> int:
    from zmpwalk.benchmarks.bench import run_bench

    out = _out_dir(args)
    print(run_bench(out, quick=args.quick))
    print(f"results written to {out}")
    return 0


def robots(args) -> int:
    from zmpwalk.models.robot_file import builtin_robots

    for name, path in builtin_robots().items():
        print(f"{name:<10} {path}")
    print(f"{'planar10':<10} Shibuya's sagittal biped (zmpwalk.models.planar10)")
    return 0


def robot(args) -> int:
    from zmpwalk.diagrams.jobs.robot_report import design_report
    from zmpwalk.diagrams.results.folders import save_figure, staged_folder, write_text

    out = _out_dir(args)
    text, figure = design_report(args.robot)
    with staged_folder(out) as stage:
        write_text(stage / "report.txt", text + "\n")
        save_figure(figure, stage / "robot.png")
    print(text)
    print(f"results written to {out}")
    return 0


def study(args) -> int:
    from zmpwalk.diagrams.studies.study_file import load_study
    from zmpwalk.diagrams.studies.study_run import run_study

    study = load_study(args.study)
    out = Path(args.out) if args.out else RESULTS_ROOT / f"study-{study.name}"
    result = run_study(study, out, workers=args.workers, scheduler=args.scheduler)
    table = result.table
    counts = table["status"].map(lambda s: s.split(":")[0]).value_counts()
    print(
        f"{len(table)} runs ({result.computed} computed now, {result.reused} "
        "found finished): "
        + ", ".join(f"{counts.get(s, 0)} {s}" for s in ("ok", "fell", "error"))
    )
    if result.margins is not None:
        print(result.margins.to_string(index=False))
    print(f"results written to {result.out}")
    return 0
