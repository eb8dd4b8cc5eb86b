"""Benchmark of the humanoid walk: the walk variants and the static tests
of ``humanoid_walk.yaml`` beside this file, and the robustness margins,
printed as markdown tables.

    python benchmarks/humanoid_walk.py [--quick] [--robot ROBOT] [--offset-high M]

``--robot`` runs them all on another humanoid (a built-in robot file's name,
e.g. jvrc1, or a robot file's path). ``--offset-high`` is the top of the
CoM offset's search (the study's 0.24 m by default; JVRC-1's 10 kg chest
survives more).

Margins: the largest forward trunk CoM offset and the largest trunk payload
(with the default 2 cm offset removed) that the 10-step walk survives (no
fall, every step completed), with and without the stabilizer: the built-in
margin-search studies ``com-offset-margin`` and ``payload-margin`` on a local
Dask cluster of two workers, into results/study-NAME (a second run reuses
their finished runs).
"""

import argparse
import dataclasses
import multiprocessing
from pathlib import Path

import pandas as pd
from pydrake.common.yaml import yaml_load_typed

from zmpwalk.diagrams.humanoid_balance import BalanceOptions, simulate_balance
from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions, simulate_humanoid_walk
from zmpwalk.diagrams.options import options_text
from zmpwalk.diagrams.results.folders import RESULTS_ROOT
from zmpwalk.diagrams.studies.margin import Margin
from zmpwalk.diagrams.studies.study_file import load_study
from zmpwalk.diagrams.studies.study_run import run_study
from zmpwalk.systems.planning.scenario import load_scenario

SCENARIO = "kaynov-ten-steps"
# The margins' built-in studies (zmpwalk study NAME runs them alone).
MARGIN_STUDIES = {
    "forward trunk CoM offset (m)": "com-offset-margin",
    "trunk payload (kg), no offset": "payload-margin",
}
RUNS_FILE = Path(__file__).with_name("humanoid_walk.yaml")


@dataclasses.dataclass
class BenchmarkRuns:
    """Args:
    walks: variant name -> HumanoidWalkOptions of the walk of SCENARIO.
    static_tests: test name -> BalanceOptions.
    """

    walks: dict[str, HumanoidWalkOptions] = dataclasses.field(default_factory=dict)
    static_tests: dict[str, BalanceOptions] = dataclasses.field(default_factory=dict)


def load_runs(path: Path = RUNS_FILE) -> BenchmarkRuns:
    return yaml_load_typed(schema=BenchmarkRuns, filename=str(path))


def _walk_metrics(options: HumanoidWalkOptions) -> dict:
    m = simulate_humanoid_walk(load_scenario(SCENARIO), options).metrics
    m["survived"] = (not m["fell"]) and m["steps_completed"] == m["steps_planned"]
    return m


# The pool's workers get the options as YAML text: Drake's config structs
# (MultibodyPlantConfig) do not pickle.
def _walk_of_text(text):
    return _walk_metrics(yaml_load_typed(schema=HumanoidWalkOptions, data=text))


def _balance_of_text(text):
    return simulate_balance(yaml_load_typed(schema=BalanceOptions, data=text)).metrics


def _number(value, digits=2) -> str:
    """``value`` with ``digits`` decimals, or "-" when there is none (a fall
    before the walk, a test without the figure)."""
    return "-" if value is None else f"{value:.{digits}f}"


def _mm(value) -> str:
    return "-" if value is None else f"{value * 1e3:.1f}"


def _texts(options, robot):
    return [
        options_text(dataclasses.replace(o, record=False, robot=robot)) for o in options
    ]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--quick", action="store_true", help="wider margin brackets")
    parser.add_argument("--robot", default="humanoid", help="the humanoid's robot file")
    parser.add_argument(
        "--offset-high", type=float, help="m, the CoM offset's search top"
    )
    args = parser.parse_args()
    pool = multiprocessing.Pool(2)
    runs = load_runs()

    robot = args.robot
    results = pool.map(_walk_of_text, _texts(runs.walks.values(), robot))
    print(f"## {SCENARIO}: walk variants (2 cm trunk CoM offset unless noted)\n")
    print(
        "Over the walking window (first lift-off to last touchdown): the "
        "measured ZMP's error against its reference and its signed margin to "
        "the support polygon's edge (minimum, 5th percentile).\n"
    )
    print(
        "| variant | fell | steps | distance (m) | RMS ZMP error (mm) "
        "| max ZMP error (mm) | min margin (mm) | p05 margin (mm) "
        "| max pitch (deg) | max roll (deg) | F/T vs contact ZMP (mm) | realtime |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, m in zip(runs.walks, results):
        print(
            f"| {name} | {m['fell']} | {m['steps_completed']}/{m['steps_planned']} "
            f"| {m['distance_traveled_m']:.3f} "
            f"| {_mm(m['rms_zmp_error_walking_m'])} "
            f"| {_mm(m['max_zmp_error_walking_m'])} "
            f"| {_mm(m['min_support_margin_m'])} | {_mm(m['p05_support_margin_m'])} "
            f"| {_number(m['max_trunk_pitch_deg'])} "
            f"| {_number(m['max_trunk_roll_deg'])} "
            f"| {_mm(m['rms_ft_vs_contact_zmp_m'])} "
            f"| {_number(m['realtime_factor'])}x |"
        )

    results = pool.map(_balance_of_text, _texts(runs.static_tests.values(), robot))
    print(
        "\n## Static tests (Kaynov Figs. 7-9) and a ZMP step, no model error, "
        "sensor noise on unless noted\n"
    )
    print(
        "| test | fell | trunk pitch variation (deg) | min margin (mm) "
        "| ZMP x range (mm) | ZMP settling (s) | step settling (s) "
        "| step undershoot (mm) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, m in zip(runs.static_tests, results):
        r = m["zmp_x_range_m"]
        print(
            f"| {name} | {m['fell']} | {_number(m['trunk_pitch_variation_deg'], 3)} "
            f"| {_mm(m['min_support_margin_standing_m'])} "
            f"| [{_mm(r[0])}, {_mm(r[1])}] | {_number(m['zmp_settle_time_s'])} "
            f"| {_number(m.get('zmp_step_settle_time_s'))} "
            f"| {_mm(m.get('zmp_step_undershoot_m'))} |"
        )

    pool.close()
    print("\n## Margins (10-step walk survives), by margin-search studies\n")
    print("| model error | with stabilizer | without | ratio |")
    print("|---|---|---|---|")
    for label, name in MARGIN_STUDIES.items():
        study = load_study(name)
        study.job.options.robot = robot
        if args.offset_high is not None and study.margin.parameter == "com_offset[0]":
            study.margin.high = args.offset_high
        if args.quick:  # two rounds fewer: a bracket 9 times wider
            study.margin.tolerance *= 9
        suffix = ("" if robot == "humanoid" else f"-{robot}") + (
            "-quick" if args.quick else ""
        )
        out = RESULTS_ROOT / f"study-{study.name}{suffix}"
        margins = run_study(study, out, workers=2).margins.set_index("stabilizer")
        on, off = (
            Margin(None if pd.isna(r["margin"]) else r["margin"], bool(r["bounded"]))
            for r in (margins.loc[True], margins.loc[False])
        )
        bounded = on.bounded and off.bounded and off.value
        ratio = f"{on.value / off.value:.1f}" if bounded else "-"
        print(f"| {label} | {on} | {off} | {ratio} |")


if __name__ == "__main__":
    main()
