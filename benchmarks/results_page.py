"""Regenerates the tables of docs/results.md and its figures in docs/figures/.

    python benchmarks/results_page.py [--quick] [--only PART,...] [--skip PART,...]
        [--jobs N] [--results DIR] [--reuse] [--zmpwalk COMMAND] [--source TEXT]

Every number and figure comes from zmpwalk's command line, run by subprocess
(``zmpwalk walk``, ``balance``, ``compare``, ``robot`` and ``study``, with
their documented flags and ``--options FILE`` for the few options that have
no flag): the script reads the metrics.json, CSV and report.txt files the
commands write, copies their PNGs into docs/figures/ and rewrites the blocks
of docs/results.md between its markers

    <!-- results_page: begin NAME -->
    ...
    <!-- results_page: end NAME -->

leaving the prose outside them alone. A block is rewritten only when every
run it needs has run here and succeeded (a walk that falls has succeeded:
exit status 3); the others keep what they held, each block saying which
command and which run made it. docs/results.md and every PNG are written
atomically (a temporary file, then os.replace).

Parts, in the order they run (--only and --skip take their names):

    compare        zmpwalk compare: the pattern generators on kim-three-steps
    planar10       Shibuya's three scenarios with each joint servo, a payload,
                   a knee torque step, the mass-matrix nominal inertia
    humanoid       the humanoid's walk variants on kaynov-ten-steps
    push           the default walk pushed, with and without the stabilizer
    static         Kaynov's static tests and the ZMP step (zmpwalk balance)
    jvrc1          JVRC-1's design report, walk variants and static tests
    margins        the com-offset-margin and payload-margin studies
    jvrc1-margins  the same margin searches on JVRC-1
    push-recovery  the push-recovery study
    monte-carlo    the noise-monte-carlo study (100 ten-step walks)
    scaling        the walk-scaling study on one worker, then two

The walks take about 10 minutes on two cores, the studies 25 to 35 more.
``--quick`` runs only the compare, the humanoid's default walk, its pushed
walk and planar10's default walk: their figures and the compare table.
The runs' folders go to results/results-page/ (``--results``). Every
command runs again, and a study's folder is emptied first, unless
``--reuse``: then the runs an earlier call left there are kept, and a study
runs only what is missing in its folder, as ``zmpwalk study`` does.
"""

import argparse
import concurrent.futures
import csv
import dataclasses
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import date
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
PAGE = REPO / "docs" / "results.md"
FIGURES = REPO / "docs" / "figures"
COMMAND = "python benchmarks/results_page.py"
PARTS = (
    "compare",
    "planar10",
    "humanoid",
    "push",
    "stepping",
    "static",
    "jvrc1",
    "margins",
    "jvrc1-margins",
    "push-recovery",
    "push-map",
    "push-map-seeds",
    "monte-carlo",
    "scaling",
)
STUDY_PARTS = (
    "margins",
    "jvrc1-margins",
    "push-recovery",
    "push-map",
    "push-map-seeds",
    "monte-carlo",
    "scaling",
)
# The runs --quick makes: the page's walk figures and the compare.
QUICK_RUNS = ("compare", "walk-humanoid", "push-on", "push-off", "planar10-lpm-pd-dob")


# --- the runs -------------------------------------------------------------


@dataclasses.dataclass
class Run:
    """One zmpwalk command.

    Args:
        name: its folder under the results root.
        part: the part it belongs to.
        args: zmpwalk's arguments, without --out and --options.
        options: the fields of an options file given with --options (the
            options without a flag), or empty.
    """

    name: str
    part: str
    args: list
    options: dict = dataclasses.field(default_factory=dict)


# The humanoid's walk variants on kaynov-ten-steps (benchmarks/humanoid_walk.yaml):
# the default walk has the stabilizer, sensor noise and a 2 cm trunk CoM error.
WALK_VARIANTS = {
    "stabilizer (default)": [],
    "no stabilizer": ["--no-stabilizer"],
    "ZMP loop only": ["--no-attitude-control"],
    "attitude loop only": ["--no-zmp-control"],
    "stabilizer, no sensor noise": ["--sensor-noise", "off"],
    "stabilizer, no model error": ["--com-offset", "0,0"],
    "no stabilizer, no model error": ["--no-stabilizer", "--com-offset", "0,0"],
    "no stabilizer, no model error, no noise (the nominal open loop)": [
        "--no-stabilizer",
        "--com-offset",
        "0,0",
        "--sensor-noise",
        "off",
    ],
}
JVRC1_WALKS = list(WALK_VARIANTS)[:7]

ANKLE_01 = ["--excite", "ankle", "--amplitude-deg", "5", "--frequency-hz", "0.1"]
ANKLE_02 = ["--excite", "ankle", "--amplitude-deg", "5", "--frequency-hz", "0.2"]
HIP = ["--excite", "hip", "--amplitude-deg", "3", "--frequency-hz", "0.5"]
ZMP_STEP = ["--excite", "zmp-step", "--amplitude-m", "0.03"]
# The ankle tests run one period of the sinusoid, the hip tests two and then
# stand 2 s (benchmarks/humanoid_walk.yaml); the command's defaults are two
# periods and 1 s.
ANKLE_OPTIONS = {"cycles": 1.0}
HIP_OPTIONS = {"cycles": 2.0, "settle_time": 2.0}
NO_NOISE, OFF = ["--sensor-noise", "off"], ["--no-stabilizer"]
STATIC_TESTS = {
    "ankle 5 deg 0.1 Hz, stabilizer": (ANKLE_01, ANKLE_OPTIONS),
    "ankle 5 deg 0.1 Hz, stabilizer, no noise": (ANKLE_01 + NO_NOISE, ANKLE_OPTIONS),
    "ankle 5 deg 0.1 Hz, off": (ANKLE_01 + OFF, ANKLE_OPTIONS),
    "ankle 5 deg 0.2 Hz, stabilizer": (ANKLE_02, ANKLE_OPTIONS),
    "ankle 5 deg 0.2 Hz, off": (ANKLE_02 + OFF, ANKLE_OPTIONS),
    "hip 3 deg 0.5 Hz, stabilizer": (HIP, HIP_OPTIONS),
    "hip 3 deg 0.5 Hz, stabilizer, no noise": (HIP + NO_NOISE, HIP_OPTIONS),
    "hip 3 deg 0.5 Hz, off": (HIP + OFF, HIP_OPTIONS),
    "ZMP step 3 cm, stabilizer": (ZMP_STEP, {}),
    "ZMP step 3 cm, stabilizer, no noise": (ZMP_STEP + NO_NOISE, {}),
}
JVRC1_STATIC = [
    name
    for name in STATIC_TESTS
    if name
    not in (
        "hip 3 deg 0.5 Hz, stabilizer, no noise",
        "ZMP step 3 cm, stabilizer, no noise",
    )
]

PLANAR_SCENARIOS = {
    "shibuya-table3-lpm": "lpm",
    "shibuya-table3-lipm": "lipm",
    "shibuya-table4-stop": "lpm",
}
SERVOS = ("pd-dob", "pd-no-dob", "pd")
KNEE_TORQUE = "5"  # N m, the torque step on the stance knee
PAYLOAD = "2"  # kg on the trunk
LPM = "shibuya-table3-lpm"

# A forward push of 0.1 s on the trunk in the third step's single support.
PUSH = "6.8,40,0"
PUSH_RUNS = {"push-on": ("stabilizer", []), "push-off": ("no stabilizer", OFF)}

# The pushes at 8.5 s (the left foot stands, so -y is the swing
# side), with and without online step adjustment; "none" is the unpushed
# walk whose final CoM the pushed ones are held to.
STEPPING_PUSHES = {
    "none": None,
    "150 N forward": "8.5,150,0",
    "150 N toward -y": "8.5,0,-150",
    "250 N forward": "8.5,250,0",
}
STEPPING_ROBOTS = {
    "humanoid": tuple(STEPPING_PUSHES),
    "jvrc1": ("none", "150 N forward"),
}


def stepping_name(robot, push, on):
    return f"stepping-{robot}-{_slug(push)}-{'on' if on else 'off'}"


# No replay: the page shows none, and it is the slowest file to write.
NO_REPLAY = {"record": False}


def _slug(text):
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


def all_runs() -> dict:
    """name -> Run of every command the parts make but the studies."""
    runs = [Run("compare", "compare", ["compare"])]
    for scenario, planner in PLANAR_SCENARIOS.items():
        short = scenario.removeprefix("shibuya-table")
        base = ["walk", "--robot", "planar10", scenario, "--planner", planner]
        for servo in SERVOS:
            runs.append(
                Run(f"planar10-{short}-{servo}", "planar10", [*base, "--servo", servo])
            )
    base = ["walk", "--robot", "planar10", LPM, "--planner", "lpm"]
    runs.append(
        Run(
            "planar10-3-lpm-pd-dob-mass-matrix",
            "planar10",
            [*base, "--servo", "pd-dob", "--nominal-inertia", "mass-matrix"],
        )
    )
    for servo in SERVOS:
        runs.append(
            Run(
                f"planar10-3-lpm-{servo}-knee",
                "planar10",
                [*base, "--servo", servo, "--knee-disturbance", KNEE_TORQUE],
            )
        )
        runs.append(
            Run(
                f"planar10-3-lpm-{servo}-payload",
                "planar10",
                [*base, "--servo", servo, "--payload", PAYLOAD],
            )
        )
    for label, flags in WALK_VARIANTS.items():
        runs.append(Run(f"walk-humanoid-{_slug(label)}", "humanoid", ["walk", *flags]))
    for name, (_, flags) in PUSH_RUNS.items():
        runs.append(Run(name, "push", ["walk", "--push", PUSH, *flags]))
    for robot, pushes in STEPPING_ROBOTS.items():
        for push in pushes:
            for on in (False, True):
                args = [
                    "walk",
                    "--robot",
                    robot,
                    "--step-adjustment",
                    "on" if on else "off",
                ]
                if STEPPING_PUSHES[push]:
                    args += ["--push", STEPPING_PUSHES[push]]
                runs.append(Run(stepping_name(robot, push, on), "stepping", args))
    for label, (flags, options) in STATIC_TESTS.items():
        runs.append(
            Run(
                f"balance-humanoid-{_slug(label)}",
                "static",
                ["balance", *flags],
                options,
            )
        )
    runs.append(Run("robot-humanoid", "jvrc1", ["robot", "humanoid"]))
    runs.append(Run("robot-humanoid-limits", "push-map", ["robot", "humanoid"]))
    runs.append(Run("robot-jvrc1", "jvrc1", ["robot", "jvrc1"]))
    for label in JVRC1_WALKS:
        flags = WALK_VARIANTS[label]
        runs.append(
            Run(
                f"walk-jvrc1-{_slug(label)}",
                "jvrc1",
                ["walk", "--robot", "jvrc1", *flags],
            )
        )
    for label in JVRC1_STATIC:
        flags, options = STATIC_TESTS[label]
        runs.append(
            Run(
                f"balance-jvrc1-{_slug(label)}",
                "jvrc1",
                ["balance", "--robot", "jvrc1", *flags],
                options,
            )
        )
    named = {}
    for run in runs:
        if run.args[0] in ("walk", "balance"):
            run.options = {**NO_REPLAY, **run.options}
        named[run.name] = run
    # The default walk's folder is named after the command's own default.
    named["walk-humanoid"] = named.pop(f"walk-humanoid-{_slug('stabilizer (default)')}")
    named["walk-humanoid"].name = "walk-humanoid"
    named["planar10-lpm-pd-dob"] = named.pop("planar10-3-lpm-pd-dob")
    named["planar10-lpm-pd-dob"].name = "planar10-lpm-pd-dob"
    return named


def humanoid_walk_name(label, robot="humanoid"):
    if robot == "humanoid" and label == "stabilizer (default)":
        return "walk-humanoid"
    return f"walk-{robot}-{_slug(label)}"


def planar_name(scenario, servo, kind=""):
    short = scenario.removeprefix("shibuya-table")
    name = f"planar10-{short}-{servo}" + (f"-{kind}" if kind else "")
    return "planar10-lpm-pd-dob" if name == "planar10-3-lpm-pd-dob" else name


@dataclasses.dataclass
class Study:
    """One zmpwalk study command.

    Args:
        name: its folder under the results root.
        part: the part it belongs to.
        study: a built-in study's name, or the text of a study file.
        workers: the local cluster's workers (None: --jobs).
    """

    name: str
    part: str
    study: str
    workers: int | None = None


# JVRC-1's margin searches: the built-in studies with the robot file set, and
# the CoM offset searched up to 0.4 m (its 10 kg chest survives more than the
# built-in's 0.24 m). The format is docs/studies.md's.
JVRC1_OFFSET_STUDY = """\
name: com-offset-margin-jvrc1
job:
  command: walk
  scenario: kaynov-ten-steps
  options: {robot: jvrc1}
  log: false
parameters:
  grid:
    stabilizer: [true, false]
margin: {parameter: 'com_offset[0]', low: 0.0, high: 0.4, tolerance: 0.002, probes: 2}
"""
JVRC1_PAYLOAD_STUDY = """\
name: payload-margin-jvrc1
job:
  command: walk
  scenario: kaynov-ten-steps
  options: {robot: jvrc1, com_offset: [0.0, 0.0]}
  log: false
parameters:
  grid:
    stabilizer: [true, false]
margin: {parameter: payload, low: 0.0, high: 40.0, tolerance: 0.5, probes: 2}
"""


def all_studies() -> dict:
    studies = [
        Study("study-com-offset-margin", "margins", "com-offset-margin"),
        Study("study-payload-margin", "margins", "payload-margin"),
        Study("study-com-offset-margin-jvrc1", "jvrc1-margins", JVRC1_OFFSET_STUDY),
        Study("study-payload-margin-jvrc1", "jvrc1-margins", JVRC1_PAYLOAD_STUDY),
        Study("study-push-recovery", "push-recovery", "push-recovery"),
        Study("study-push-map", "push-map", "push-map"),
        Study("study-push-map-seeds", "push-map-seeds", "push-map-seeds"),
        Study("study-noise-monte-carlo", "monte-carlo", "noise-monte-carlo"),
        Study("study-walk-scaling-1", "scaling", "walk-scaling", workers=1),
        Study("study-walk-scaling-2", "scaling", "walk-scaling", workers=2),
    ]
    return {s.name: s for s in studies}


# --- running them ----------------------------------------------------------


class Runner:
    """Runs zmpwalk commands into ``root`` and keeps what they wrote."""

    def __init__(self, zmpwalk, root: Path, jobs: int, reuse: bool):
        self.zmpwalk, self.root, self.jobs, self.reuse = zmpwalk, root, jobs, reuse
        self.logs = root / "logs"
        self.logs.mkdir(parents=True, exist_ok=True)
        self.done = {}  # name -> folder of each command that succeeded
        self.wall = {}  # name -> s
        self.failed = []

    def _argv(self, run: Run) -> list:
        argv = [*self.zmpwalk, *run.args, "--out", str(self.root / run.name)]
        if run.options:
            path = self.root / "options" / f"{run.name}.yaml"
            path.parent.mkdir(parents=True, exist_ok=True)
            # JSON is YAML: the options file as a flow mapping.
            path.write_text(json.dumps(run.options) + "\n")
            argv += ["--options", str(path)]
        return argv

    def _one(self, run: Run):
        start = time.perf_counter()
        with open(self.logs / f"{run.name}.txt", "w") as log:
            status = subprocess.run(
                self._argv(run), stdout=log, stderr=subprocess.STDOUT, cwd=self.root
            ).returncode
        return status, time.perf_counter() - start

    def run_all(self, runs: list):
        """Runs ``runs``, ``jobs`` at a time, printing each as it ends."""
        if self.reuse:
            kept = [run for run in runs if (self.root / run.name).is_dir()]
            for run in kept:
                print(f"reused {self.root / run.name}", flush=True)
                self.done[run.name] = self.root / run.name
            runs = [run for run in runs if run not in kept]
        if not runs:
            return
        print(f"{len(runs)} commands, {self.jobs} at a time", flush=True)
        with concurrent.futures.ThreadPoolExecutor(self.jobs) as pool:
            futures = {pool.submit(self._one, run): run for run in runs}
            for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
                run = futures[future]
                status, wall = future.result()
                self.wall[run.name] = wall
                # 3: the robot fell, which the tables report.
                ok = status in (0, 3) and (self.root / run.name).is_dir()
                note = "fell" if status == 3 else ("ok" if ok else f"FAILED ({status})")
                print(
                    f"[{k}/{len(runs)}] zmpwalk {' '.join(run.args)}: {note}, "
                    f"{wall:.1f} s",
                    flush=True,
                )
                if ok:
                    self.done[run.name] = self.root / run.name
                else:
                    self.failed.append(run.name)
                    print(f"    see {self.logs / (run.name + '.txt')}", flush=True)

    def run_study(self, study: Study):
        out = self.root / study.name
        if out.exists() and not self.reuse:
            shutil.rmtree(out)
        spec = study.study
        if "\n" in spec:  # the text of a study file
            path = self.root / "studies" / f"{study.name}.yaml"
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(spec)
            spec = str(path)
        workers = study.workers or self.jobs
        argv = [
            *self.zmpwalk,
            "study",
            spec,
            "--workers",
            str(workers),
            "--out",
            str(out),
        ]
        label = f"zmpwalk study {spec}"
        print(f"{label} --workers {workers}: started", flush=True)
        start = time.perf_counter()
        with open(self.logs / f"{study.name}.txt", "w") as log:
            process = subprocess.Popen(
                argv, stdout=log, stderr=subprocess.STDOUT, cwd=self.root
            )
            while True:
                try:
                    status = process.wait(timeout=30)
                    break
                except subprocess.TimeoutExpired:
                    rows = len(read_csv(out / "table.csv")) if out.is_dir() else 0
                    elapsed = time.perf_counter() - start
                    print(
                        f"    {study.name}: {rows} runs done, {elapsed:.0f} s",
                        flush=True,
                    )
        wall = time.perf_counter() - start
        self.wall[study.name] = wall
        if status == 0 and (out / "table.csv").is_file():
            self.done[study.name] = out
            print(f"{label}: done, {wall:.0f} s", flush=True)
        else:
            self.failed.append(study.name)
            print(
                f"{label}: FAILED ({status}), see {self.logs / (study.name + '.txt')}",
                flush=True,
            )


def read_csv(path: Path) -> list:
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        return []


# --- the page's blocks --------------------------------------------------------


class Missing(Exception):
    """A block needs a run that did not run here."""


class Results:
    def __init__(self, runner: Runner):
        self.runner = runner

    def folder(self, name) -> Path:
        if name not in self.runner.done:
            raise Missing(name)
        return self.runner.done[name]

    def metrics(self, name) -> dict:
        return json.loads((self.folder(name) / "metrics.json").read_text())

    def table(self, name, file="table.csv") -> list:
        return read_csv(self.folder(name) / file)


def _mm(value, digits=1):
    return "-" if value is None else f"{value * 1e3:.{digits}f}"


def _num(value, digits=2):
    return "-" if value is None else f"{value:.{digits}f}"


def _g(value, digits=3):
    return "-" if value is None else f"{value:.{digits}g}"


def _e(value, digits=2):
    """``value`` to ``digits`` significant digits, exponents without padding
    (6.1e-6, not 6.1e-06)."""
    if value is None:
        return "-"
    return re.sub(
        r"e([+-])0*(\d)", lambda m: f"e{m[1].lstrip('+')}{m[2]}", f"{value:.{digits}g}"
    )


def _yes(value):
    return "yes" if value else "no"


def _steps(m):
    return f"{m['steps_completed']}/{m['steps_planned']}"


def _table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


# Kim's Fig. 4 and Table I: what each method is, and the paper's mean error.
METHODS = {
    "convolution-offline": ("Kim's offline form (eqs. 31-34, corrected)", "0.018 mm"),
    "convolution-online": (
        "Kim's online form, N = 320 (eq. 30, corrected)",
        "1.351 mm",
    ),
    "convolution-exact": ("exact kernel of the sampled ZMP equation", ""),
    "convolution-online-tail": (
        "online, N = 320, with the truncated tail put back",
        "",
    ),
    "preview": (
        "Kajita's preview control, Kim's settings (Qe = 1, Qx = 0, R = 1e-6, "
        "G_i dropped)",
        "2.619 mm",
    ),
    "preview-integral": ("Kajita's preview control with integral action", ""),
    "drake-zmp": ("Drake's ZmpPlanner at its best setting (Qy = I, R = 1e-8)", ""),
}


def block_compare(r: Results) -> str:
    rows = []
    for row in r.table("compare", "compare.csv"):
        what, paper = METHODS.get(row["method"], ("", ""))
        rows.append(
            [
                f"`{row['method']}`",
                what,
                f"{_g(float(row['mean_zmp_error_m']) * 1e3)} mm",
                f"{_g(float(row['max_zmp_error_m']) * 1e3)} mm",
                paper,
                f"{_g(float(row['generation_time_s']) * 1e3)} ms",
            ]
        )
    header = ["method", "what", "mean error", "max error", "paper (mean)", "time"]
    return _table(header, rows)


def block_planar10_walks(r: Results) -> str:
    rows = []
    for scenario, planner in PLANAR_SCENARIOS.items():
        m = r.metrics(planar_name(scenario, "pd-dob"))
        rows.append(
            [
                f"`{scenario}`",
                f"`{planner}`",
                _yes(m["fell"]),
                m["steps_completed"],
                f"{m['distance_traveled_m']:.3f} m",
                f"{m['zmp_inside_support_fraction']:.3f}",
                f"{_e(m['max_com_accel_jump_at_switch_planned'], 3)} / "
                f"{_e(m['max_com_accel_jump_at_switch_simulated'])} m/s²",
                f"{_e(m['final_com_speed_mps'])} m/s",
            ]
        )
    header = [
        "scenario",
        "planner",
        "fell",
        "steps",
        "distance",
        "ZMP inside polygon",
        "max accel jump at a switch (planned / simulated)",
        "final CoG speed",
    ]
    return _table(header, rows)


def block_planar10_servos(r: Results) -> str:
    keys = [(s, servo, "") for s in PLANAR_SCENARIOS for servo in SERVOS]
    keys.append((LPM, "pd-dob", "mass-matrix"))
    keys += [(LPM, servo, "payload") for servo in SERVOS]
    rows = []
    for scenario, servo, kind in keys:
        m = r.metrics(planar_name(scenario, servo, kind))
        label = {
            "": servo,
            "mass-matrix": f"{servo}, J_n = M_jj(q)",
            "payload": f"{servo}, +{PAYLOAD} kg trunk",
        }[kind]
        rows.append(
            [
                scenario,
                label,
                _yes(m["fell"]),
                _steps(m),
                _mm(m["rms_zmp_error_walking_m"]),
                _mm(m["min_support_margin_m"]),
                _mm(m["p05_support_margin_m"]),
                _mm(m["rms_joint_error_rad"], 2),
                _mm(m["max_joint_error_rad"], 2),
                f"{m['final_com_speed_mps'] * 1e3:.4f}",
                f"{m['realtime_factor']:.2f}x",
            ]
        )
    header = [
        "scenario",
        "servo",
        "fell",
        "steps",
        "RMS ZMP error (mm)",
        "min margin (mm)",
        "p05 margin (mm)",
        "RMS joint error (mrad)",
        "max joint error (mrad)",
        "final CoG speed (mm/s)",
        "realtime",
    ]
    return _table(header, rows)


def block_planar10_knee(r: Results) -> str:
    shift, fell = {}, {}
    for servo in SERVOS:
        knee = r.metrics(planar_name(LPM, servo, "knee"))
        walk = r.metrics(planar_name(LPM, servo))
        shift[servo] = knee["stance_knee_error_rad"] - walk["stance_knee_error_rad"]
        fell[servo] = knee["fell"]
    rows = [
        [
            servo,
            _yes(fell[servo]),
            f"{value * 1e3:.4f}",
            f"{value / shift['pd-no-dob']:.2g}",
            f"{value / shift['pd']:.2g}",
        ]
        for servo, value in shift.items()
    ]
    header = [
        "servo",
        "fell",
        "knee error from the step (mrad)",
        "ratio to pd-no-dob",
        "ratio to pd",
    ]
    return _table(header, rows)


def _flags(flags):
    return f" (`{' '.join(flags)}`)" if flags else ""


def _walk_rows(r: Results, robot, labels):
    rows = []
    for label in labels:
        m = r.metrics(humanoid_walk_name(label, robot))
        rows.append(
            [
                label + _flags(WALK_VARIANTS[label]),
                _yes(m["fell"]),
                _steps(m),
                f"{m['distance_traveled_m']:.3f}",
                _mm(m["rms_zmp_error_walking_m"]),
                _mm(m["max_zmp_error_walking_m"]),
                _mm(m["min_support_margin_m"]),
                _mm(m["p05_support_margin_m"]),
                _num(m["max_trunk_pitch_deg"]),
                _num(m["max_trunk_roll_deg"]),
                _mm(m["rms_ft_vs_contact_zmp_m"]),
                f"{m['realtime_factor']:.2f}x",
            ]
        )
    header = [
        "variant",
        "fell",
        "steps",
        "distance (m)",
        "RMS ZMP error (mm)",
        "max ZMP error (mm)",
        "min margin (mm)",
        "p05 margin (mm)",
        "max pitch (deg)",
        "max roll (deg)",
        "F/T vs contact ZMP (mm)",
        "realtime",
    ]
    return _table(header, rows)


def block_humanoid_walks(r: Results) -> str:
    return _walk_rows(r, "humanoid", WALK_VARIANTS)


def block_jvrc1_walks(r: Results) -> str:
    return _walk_rows(r, "jvrc1", JVRC1_WALKS)


def _static_rows(r: Results, robot, labels):
    rows = []
    for label in labels:
        m = r.metrics(f"balance-{robot}-{_slug(label)}")
        low, high = m["zmp_x_range_m"]
        rows.append(
            [
                label,
                _yes(m["fell"]),
                _num(m["trunk_pitch_variation_deg"], 3),
                _mm(m["min_support_margin_standing_m"]),
                f"[{_mm(low)}, {_mm(high)}]",
                _num(m["zmp_settle_time_s"]),
                _num(m.get("zmp_step_settle_time_s")),
                _mm(m.get("zmp_step_undershoot_m")),
            ]
        )
    header = [
        "test",
        "fell",
        "trunk pitch variation (deg)",
        "min margin (mm)",
        "ZMP x range (mm)",
        "ZMP settling (s)",
        "step settling (s)",
        "step undershoot (mm)",
    ]
    return _table(header, rows)


def block_humanoid_static(r: Results) -> str:
    return _static_rows(r, "humanoid", STATIC_TESTS)


def block_jvrc1_static(r: Results) -> str:
    return _static_rows(r, "jvrc1", JVRC1_STATIC)


def block_push_walk(r: Results) -> str:
    rows = []
    for name, (label, _) in PUSH_RUNS.items():
        m = r.metrics(name)
        fell = f"yes, at {m['fall_time']:.2f} s" if m["fell"] else "no"
        rows.append(
            [
                label,
                f"{m['push_impulse_Ns']:.1f} N s at {m['push_time_s']:.2f} s",
                f"{m['push_phase']}, step {m['push_step']}, "
                f"{m['push_gait_phase']:.2f} of its cycle",
                fell,
                _steps(m),
                f"{m['distance_traveled_m']:.3f}",
                _mm(m["rms_zmp_error_walking_m"]),
                _mm(m["min_support_margin_m"]),
                _num(m["max_trunk_pitch_deg"]),
            ]
        )
    header = [
        "walk",
        "push",
        "lands in",
        "fell",
        "steps",
        "distance (m)",
        "RMS ZMP error (mm)",
        "min margin (mm)",
        "max pitch (deg)",
    ]
    return _table(header, rows)


def _final_com(r: Results, name):
    rows = read_csv(r.folder(name) / "log.csv")
    return float(rows[-1]["com_x"]), float(rows[-1]["com_y"])


def block_stepping(r: Results) -> str:
    """The issue's pushes with step adjustment off and on: the verdict,
    the final CoM against the unpushed walk's (off), and what moved."""
    header = [
        "robot",
        "push",
        "step adjustment",
        "fell",
        "steps",
        "final CoM off the unpushed walk's (cm)",
        "largest landing change (cm)",
        "RMS ZMP error walking (mm)",
    ]
    rows = []
    for robot, pushes in STEPPING_ROBOTS.items():
        end = _final_com(r, stepping_name(robot, "none", False))
        for push in pushes:
            for on in (False, True):
                name = stepping_name(robot, push, on)
                m = r.metrics(name)
                fell = f"yes, at {m['fall_time']:.2f} s" if m["fell"] else "no"
                x, y = _final_com(r, name)
                moved = m.get("max_step_adjustment_m")
                rows.append(
                    [
                        robot,
                        push,
                        "on" if on else "off",
                        fell,
                        _steps(m),
                        f"{100 * ((x - end[0]) ** 2 + (y - end[1]) ** 2) ** 0.5:.1f}",
                        "-" if moved is None else f"{100 * moved:.1f}",
                        _mm(m["rms_zmp_error_walking_m"]),
                    ]
                )
    return _table(header, rows)


# report.txt's lines (zmpwalk robot), label -> pattern of the figures.
REPORT = {
    "mass": r"mass\s+([\d.]+) kg",
    "com": r"CoM height\s+([\d.]+) m",
    "feet": r"F/T sensors carry\s+all but ([\d.]+) kg",
    "pendulum": r"pitch pendulum\s+m ([\d.]+) kg, l ([\d.]+) m",
    "bandwidth": r"ZMP loop bandwidth\s+([\d.]+) rad/s",
    "double": r"double pendulum\s+m1 ([\d.]+) kg at l1 ([\d.]+) m, "
    r"m2 ([\d.]+) kg at l2 ([\d.]+) m",
    "ratio": r"frequency ratio\s+([\d.]+) \(Drake\), ([\d.]+) \(eq. 9\)",
    "welded": r"other joints\s+(\d+) welded, (\d+) PD-held",
}


def _report(r: Results, robot) -> dict:
    text = (r.folder(f"robot-{robot}") / "report.txt").read_text()
    figures = {}
    for key, pattern in REPORT.items():
        match = re.search(pattern, text)
        if match is None:
            raise Missing(f"robot-{robot}/report.txt: no '{key}' line")
        figures[key] = match.groups()
    return figures


def block_jvrc1_figures(r: Results) -> str:
    j, h = _report(r, "jvrc1"), _report(r, "humanoid")

    def row(label, key, form):
        return [label, form(*j[key]), form(*h[key])]

    rows = [
        row("mass (kg)", "mass", lambda m: m),
        row("below each F/T sensor (kg)", "feet", lambda m: m),
        row("CoM height (m)", "com", lambda z: z),
        row("pendulum m, l (kg, m)", "pendulum", lambda m, length: f"{m}, {length}"),
        row("ZMP loop bandwidth (rad/s)", "bandwidth", lambda w: w),
        row(
            "double pendulum m1, l1, m2, l2",
            "double",
            lambda m1, l1, m2, l2: f"{m1} kg, {l1} m, {m2} kg, {l2} m",
        ),
        row("frequency ratio, Drake (eq. 9)", "ratio", lambda a, b: f"{a} ({b})"),
        row("other joints welded, PD-held", "welded", lambda w, p: f"{w}, {p}"),
    ]
    return _table(["figure", "JVRC-1", "built-in humanoid"], rows)


def _margin(row, scale=1.0) -> str:
    if not row.get("margin"):
        return "none (even the lowest value falls)"
    value = float(row["margin"]) * scale
    bounded = row["bounded"] == "True"
    return f"{value:.4g}" if bounded else f">= {value:.4g}"


def _margin_row(r: Results, label, study):
    rows = {row["stabilizer"]: row for row in r.table(study, "margins.csv")}
    on, off = rows["True"], rows["False"]
    ratio = "-"
    # A ratio needs the margin without the stabilizer bounded; with it
    # unbounded, the ratio is a lower bound.
    if on.get("margin") and off.get("margin") and off["bounded"] == "True":
        prefix = "" if on["bounded"] == "True" else ">= "
        ratio = f"{prefix}{float(on['margin']) / float(off['margin']):.2g}"
    runs = int(float(on["runs"])) + int(float(off["runs"]))
    return [label, _margin(on), _margin(off), ratio, runs]


MARGIN_HEADER = ["model error", "with stabilizer", "without", "ratio", "runs"]


def block_humanoid_margins(r: Results) -> str:
    rows = [
        _margin_row(r, "forward trunk CoM offset (m)", "study-com-offset-margin"),
        _margin_row(r, "trunk payload (kg), no offset", "study-payload-margin"),
    ]
    return _table(MARGIN_HEADER, rows)


def block_jvrc1_margins(r: Results) -> str:
    rows = [
        _margin_row(r, "forward trunk CoM offset (m)", "study-com-offset-margin-jvrc1"),
        _margin_row(r, "trunk payload (kg), no offset", "study-payload-margin-jvrc1"),
    ]
    return _table(MARGIN_HEADER, rows)


def block_push_recovery(r: Results) -> str:
    table = r.table("study-push-recovery")
    # The push's duration, from a run that pushed: impulse / force.
    pushed = [row for row in table if float(row["pushes[0].fx"]) > 0.0]
    duration = float(pushed[0]["push_impulse_Ns"]) / float(pushed[0]["pushes[0].fx"])

    def at(row):  # the push time, as a key
        return round(float(row["pushes[0].time"]), 6)

    phase = {at(row): float(row["push_gait_phase"]) for row in pushed}
    margins = r.table("study-push-recovery", "margins.csv")
    times = sorted({at(row) for row in margins})
    by = {(row["stabilizer"], at(row)): row for row in margins}
    header = ["push at (s)", "gait phase", "with the stabilizer (N s)", "without (N s)"]
    rows = []
    for t in times:
        cells = [f"{t:.2f}", f"{phase.get(t, float('nan')):.3f}"]
        for stabilizer in ("True", "False"):
            row = by[(stabilizer, t)]
            low = _margin(row, duration)
            high = row.get("high")
            cells.append(
                low + (f" (falls at {float(high) * duration:.3g})" if high else "")
            )
        rows.append(cells)
    return _table(header, rows)


PUSH_MAP_CASES = ("no-stabilizer", "stabilizer", "stepping")


def _capture_limits(r: Results, name) -> dict:
    """(steps label, direction) -> N s, from ``zmpwalk robot``'s report."""
    text = (r.folder(name) / "report.txt").read_text()
    pattern = (
        r"capture limit (standing|1-step) (forward|backward|lateral)\s+([\d.]+) N s"
    )
    return {(a, b): float(v) for a, b, v in re.findall(pattern, text)}


def _theory(limits, steps, degrees):
    """N s, the rectangle-support limit along ``degrees`` (push_map_plot)."""
    heading = math.radians(degrees)
    c, s = math.cos(heading), abs(math.sin(heading))
    along = limits[(steps, "forward" if c >= 0 else "backward")]
    lateral = limits[("standing", "lateral")]
    return min(along / max(abs(c), 1e-9), lateral / max(s, 1e-9))


def block_push_map(r: Results) -> str:
    """Per direction, the LIPM's limits (standing, one step), each
    controller's largest surviving impulse over the six push times
    (median, [least, largest]), and at how many of them stepping survives
    1.5x the stabilizer's without steps."""
    margins = r.table("study-push-map", "margins.csv")
    limits = _capture_limits(r, "robot-humanoid-limits")
    duration = 0.1  # s, the study's push

    def impulse(row):
        return float(row["margin"] or 0.0) * duration

    by = {}
    for row in margins:
        key = (round(float(row["pushes[0].direction_deg"])), row["case"])
        by.setdefault(key, []).append((float(row["pushes[0].time"]), impulse(row)))
    directions = sorted({d for d, _ in by})
    header = [
        "direction (deg)",
        "theory standing (N s)",
        "theory one step (N s)",
        *(f"{c} (N s)" for c in PUSH_MAP_CASES),
        "stepping >= 1.5x stabilizer",
    ]
    rows = []
    for d in directions:
        cells = [str(d)]
        cells += [f"{_theory(limits, n, d):.1f}" for n in ("standing", "1-step")]
        for case in PUSH_MAP_CASES:
            values = [v for _, v in by.get((d, case), [])]
            if not values:
                cells.append("-")
                continue
            ordered = sorted(values)
            median = (
                ordered[len(ordered) // 2]
                if len(ordered) % 2
                else 0.5 * (ordered[len(ordered) // 2 - 1] + ordered[len(ordered) // 2])
            )
            cells.append(f"{median:.1f} [{ordered[0]:.1f}-{ordered[-1]:.1f}]")
        base = dict(by.get((d, "stabilizer"), []))
        stepping = dict(by.get((d, "stepping"), []))
        wins = sum(
            stepping[t] >= 1.5 * base[t] and stepping[t] > 0.0
            for t in stepping
            if t in base
        )
        cells.append(f"{wins} of {len(stepping)}")
        rows.append(cells)
    return _table(header, rows)


def block_push_map_seeds(r: Results) -> str:
    """Per direction and push time, each controller's largest surviving
    impulse over the noise seeds: median [least-largest]."""
    margins = r.table("study-push-map-seeds", "margins.csv")
    by = {}
    for row in margins:
        key = (
            round(float(row["pushes[0].direction_deg"])),
            round(float(row["pushes[0].time"]), 2),
            row["case"],
        )
        by.setdefault(key, []).append(float(row["margin"] or 0.0) * 0.1)
    header = ["direction (deg)", "push at (s)", *(f"{c} (N s)" for c in PUSH_MAP_CASES)]
    rows = []
    for d, t in sorted({(d, t) for d, t, _ in by}):
        cells = [str(d), f"{t:.2f}"]
        for case in PUSH_MAP_CASES:
            values = sorted(by.get((d, t, case), []))
            if not values:
                cells.append("-")
                continue
            median = values[len(values) // 2]
            cells.append(
                f"{median:.1f} [{values[0]:.1f}-{values[-1]:.1f}] ({len(values)} seeds)"
            )
        rows.append(cells)
    return _table(header, rows)


def _percentile(values, q):
    ordered = sorted(values)
    position = q * (len(ordered) - 1)
    below = int(position)
    above = min(below + 1, len(ordered) - 1)
    return ordered[below] + (ordered[above] - ordered[below]) * (position - below)


def block_monte_carlo(r: Results) -> str:
    table = r.table("study-noise-monte-carlo")
    fell = sum(row["status"] == "fell" for row in table)
    errors = sum(row["status"].startswith("error") for row in table)
    header = ["metric (walking window)", "median", "5%", "95%", "least", "largest"]
    rows = []
    for label, column, scale in (
        ("RMS ZMP error (cm)", "rms_zmp_error_walking_m", 100.0),
        ("largest ZMP error (cm)", "max_zmp_error_walking_m", 100.0),
        ("smallest support margin (cm)", "min_support_margin_m", 100.0),
        ("max trunk pitch (deg)", "max_trunk_pitch_deg", 1.0),
    ):
        values = [float(row[column]) * scale for row in table if row.get(column)]
        if not values:
            continue
        rows.append(
            [
                label,
                f"{statistics.median(values):.3g}",
                f"{_percentile(values, 0.05):.3g}",
                f"{_percentile(values, 0.95):.3g}",
                f"{min(values):.3g}",
                f"{max(values):.3g}",
            ]
        )
    summary = f"{len(table)} runs, {fell} fell" + (
        f", {errors} errors" if errors else ""
    )
    return summary + ".\n\n" + _table(header, rows)


# Columns that differ between two runs of the same point.
RUN_COLUMNS = ("run_time_s", "worker", "realtime_factor", "wall_time_s", "key")


def block_scaling(r: Results) -> str:
    tables = {w: r.table(f"study-walk-scaling-{w}") for w in (1, 2)}
    wall = {w: r.runner.wall[f"study-walk-scaling-{w}"] for w in (1, 2)}
    busy = {w: sum(float(row["run_time_s"]) for row in tables[w]) for w in (1, 2)}

    def same(rows):
        return sorted(
            tuple((k, v) for k, v in row.items() if k not in RUN_COLUMNS)
            for row in rows
        )

    agree = same(tables[1]) == same(tables[2])
    rows = [
        [
            w,
            f"{wall[w]:.1f}",
            f"{busy[w]:.1f}",
            f"{wall[w] / wall[1]:.2f}",
            len(tables[w]),
        ]
        for w in (1, 2)
    ]
    header = [
        "workers",
        "wall time (s)",
        "sum of run times (s)",
        "ratio to 1 worker",
        "runs",
    ]
    verdict = "agree" if agree else "DIFFER"
    return (
        _table(header, rows)
        + f"\n\nThe two tables {verdict} in every column but the run times and workers."
    )


# name -> (the function that makes it, the figure it copies: (run, file, name)).
BLOCKS = {
    "compare": (block_compare, None),
    "figure-compare": (None, ("compare", "compare.png", "compare.png")),
    "planar10-walks": (block_planar10_walks, None),
    "figure-planar10-walk": (
        None,
        ("planar10-lpm-pd-dob", "walk.png", "planar10-walk.png"),
    ),
    "planar10-servos": (block_planar10_servos, None),
    "planar10-knee": (block_planar10_knee, None),
    "humanoid-walks": (block_humanoid_walks, None),
    "figure-humanoid-walk": (None, ("walk-humanoid", "walk.png", "humanoid-walk.png")),
    "push-walk": (block_push_walk, None),
    "stepping": (block_stepping, None),
    "figure-push-walk": (None, ("push-on", "walk.png", "humanoid-push-walk.png")),
    "humanoid-static": (block_humanoid_static, None),
    "figure-balance-hip": (
        None,
        (
            "balance-humanoid-hip-3-deg-0-5-hz-stabilizer",
            "balance.png",
            "humanoid-balance-hip.png",
        ),
    ),
    "jvrc1-figures": (block_jvrc1_figures, None),
    "figure-jvrc1-robot": (None, ("robot-jvrc1", "robot.png", "jvrc1-robot.png")),
    "jvrc1-walks": (block_jvrc1_walks, None),
    "figure-jvrc1-walk": (
        None,
        ("walk-jvrc1-stabilizer-default", "walk.png", "jvrc1-walk.png"),
    ),
    "jvrc1-static": (block_jvrc1_static, None),
    "humanoid-margins": (block_humanoid_margins, None),
    "figure-com-offset-margins": (
        None,
        ("study-com-offset-margin", "margins.png", "humanoid-com-offset-margins.png"),
    ),
    "jvrc1-margins": (block_jvrc1_margins, None),
    "push-recovery": (block_push_recovery, None),
    "figure-push-recovery": (
        None,
        ("study-push-recovery", "margins.png", "push-recovery-margins.png"),
    ),
    "push-map": (block_push_map, None),
    "push-map-seeds": (block_push_map_seeds, None),
    "figure-push-map": (None, ("study-push-map", "push_map.png", "push-map.png")),
    "monte-carlo": (block_monte_carlo, None),
    "figure-monte-carlo": (
        None,
        (
            "study-noise-monte-carlo",
            "distributions.png",
            "monte-carlo-distributions.png",
        ),
    ),
    "scaling": (block_scaling, None),
}


def _marker(name, end=False):
    return f"<!-- results_page: {'end' if end else 'begin'} {name} -->"


def _block_re(name):
    return re.compile(
        re.escape(_marker(name)) + r"\n(.*?)" + re.escape(_marker(name, end=True)), re.S
    )


def write_atomic(path: Path, data: bytes):
    """Writes ``data`` into ``path`` through a temporary file beside it."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _command_of(r: Results, name) -> str:
    runs = all_runs()
    if name in runs:
        run = runs[name]
        options = f" --options {name}.yaml" if run.options else ""
        return f"zmpwalk {' '.join(run.args)}{options}"
    study = all_studies()[name]
    spec = study.study if "\n" not in study.study else f"{name}.yaml"
    return f"zmpwalk study {spec}"


def update_page(page: Path, r: Results, source: str, written: set) -> list:
    """Rewrites the page's blocks that every run they need has made, and
    copies their figures; returns the names of those rewritten."""
    text = page.read_text()
    today = date.today().isoformat()
    rewritten = []
    for name, (make, figure) in BLOCKS.items():
        if name in written:
            continue
        try:
            if make is not None:
                body = make(r)
                note = f"<sub>Made by `{COMMAND}` on {today} ({source}).</sub>"
                body = f"{note}\n\n{body}\n"
            else:
                run, file, target = figure
                data = (r.folder(run) / file).read_bytes()
                write_atomic(FIGURES / target, data)
                body = (
                    f"![{target}](figures/{target})\n\n"
                    f"<sub>`{_command_of(r, run)}`, by `{COMMAND}` on {today} "
                    f"({source}).</sub>\n"
                )
        except (Missing, KeyError, FileNotFoundError):
            continue
        new = f"{_marker(name)}\n{body}{_marker(name, end=True)}"
        # A function, so that the body's backslashes are not read as escapes.
        text, count = _block_re(name).subn(lambda _, new=new: new, text)
        if count != 1:
            raise SystemExit(f"error: {page}: {count} blocks named '{name}'")
        rewritten.append(name)
        written.add(name)
    if rewritten:
        write_atomic(page, text.encode())
    return rewritten


def _source_label(zmpwalk) -> str:
    version = subprocess.run(
        [*zmpwalk, "--version"], capture_output=True, text=True
    ).stdout.strip()
    env = {**os.environ, "GIT_OPTIONAL_LOCKS": "0"}  # git status writes no index
    git = ["git", "-C", str(REPO)]
    commit = subprocess.run(
        [*git, "rev-parse", "--short", "HEAD"], capture_output=True, text=True, env=env
    ).stdout.strip()
    if not commit:
        return version
    changed = subprocess.run(
        [
            *git,
            "status",
            "--porcelain",
            "--untracked-files=no",
            "--",
            ".",
            ":!docs",
            ":!README.md",
            ":!CHANGELOG.md",
        ],
        capture_output=True,
        text=True,
        env=env,
    ).stdout.strip()
    return f"{version} at commit {commit}" + (
        " with uncommitted changes" if changed else ""
    )


def main(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
        epilog="parts: " + ", ".join(PARTS),
    )
    parser.add_argument("--quick", action="store_true", help="a couple of walks only")
    parser.add_argument("--only", help="comma-separated parts to run")
    parser.add_argument("--skip", help="comma-separated parts not to run")
    parser.add_argument(
        "--jobs",
        type=int,
        default=os.cpu_count() or 2,
        help="commands at a time, and a study's workers",
    )
    parser.add_argument(
        "--results",
        type=Path,
        default=REPO / "results" / "results-page",
        help="the runs' folders",
    )
    parser.add_argument(
        "--reuse",
        action="store_true",
        help="keep the runs an earlier call left in --results, and the studies' "
        "finished runs",
    )
    parser.add_argument("--zmpwalk", default="zmpwalk", help="the command to run")
    parser.add_argument(
        "--source", help="what ran, for the page (default: the version and git commit)"
    )
    parser.add_argument("--page", type=Path, default=PAGE)
    args = parser.parse_args(argv)

    def names(text):
        chosen = [p.strip() for p in (text or "").split(",") if p.strip()]
        unknown = [p for p in chosen if p not in PARTS]
        if unknown:
            parser.error(
                f"unknown part(s) {', '.join(unknown)}; parts: {', '.join(PARTS)}"
            )
        return chosen

    parts = names(args.only) or list(PARTS)
    parts = [p for p in parts if p not in names(args.skip)]
    zmpwalk = args.zmpwalk.split()
    if shutil.which(zmpwalk[0]) is None:
        parser.error(f"no command '{zmpwalk[0]}' (pip install -e . first)")
    if not args.page.is_file():
        parser.error(f"no page {args.page}")
    text = args.page.read_text()
    missing = [n for n in BLOCKS if not _block_re(n).search(text)]
    if missing:
        parser.error(f"{args.page}: no markers for {', '.join(missing)}")

    runs = all_runs()
    if args.quick:
        chosen = [runs[n] for n in QUICK_RUNS]
        studies = []
    else:
        chosen = [run for run in runs.values() if run.part in parts]
        studies = [s for s in all_studies().values() if s.part in parts]
    args.results.mkdir(parents=True, exist_ok=True)
    source = args.source or _source_label(zmpwalk)
    print(f"{COMMAND}: {source}; runs in {args.results}", flush=True)
    start = time.perf_counter()
    runner = Runner(zmpwalk, args.results.resolve(), args.jobs, args.reuse)
    results = Results(runner)
    written = set()
    runner.run_all(chosen)

    def update():
        done = update_page(args.page, results, source, written)
        if done:
            print(f"{args.page.name}: rewrote {', '.join(done)}", flush=True)

    update()
    for study in studies:
        runner.run_study(study)
        update()
    left = [n for n in BLOCKS if n not in written]
    if left:
        print(f"left as they were: {', '.join(left)}")
    if runner.failed:
        print(f"FAILED: {', '.join(runner.failed)} (logs in {runner.logs})")
    print(f"done in {time.perf_counter() - start:.0f} s")
    return 1 if runner.failed else 0


if __name__ == "__main__":
    sys.exit(main())
