"""What the ``zmpwalk`` command line's flags mean: each job's options, their
checks, and the results folder a run names (the parser is ``main.py``, what
each command runs ``commands.py``).

A walk or balance run maps its flags onto the job's options dataclass
(``HumanoidWalkOptions``, ``PlanarWalkOptions``, ``BalanceOptions``), over
the ``--options FILE`` it may be given. A run's default folder is
``results/`` + ``results_folder_name`` of what it ran and of each option
that differs from its default (``default_folder``); options from a file add
``options-STEM`` (the file may change anything).
"""

import argparse
import dataclasses
from pathlib import Path

from zmpwalk.diagrams.options import DEFAULT_SCENARIOS, load_options
from zmpwalk.diagrams.results.folders import RESULTS_ROOT, results_folder_name
from zmpwalk.systems.planning.scenario import (
    load_scenario,
    require_feet_apart,
    require_sagittal,
)

# Options of one robot only, with their defaults on the other's command line.
HUMANOID_ONLY = (
    "generator",
    "no_stabilizer",
    "no_zmp_control",
    "no_attitude_control",
    "com_offset",
    "push",
    "sensor_noise",
    "seed",
)
PLANAR_ONLY = ("planner", "servo", "nominal_inertia", "knee_disturbance")
# The humanoid's flags of model error and noise that name a results folder:
# (flag, its value in HumanoidLoopOptions), in the order of the command line.
HUMANOID_MODEL_FLAGS = (
    ("com-offset", lambda o: tuple(o.com_offset)),
    ("payload", lambda o: o.payload),
    ("push", lambda o: "+".join(push_text(p) for p in o.pushes)),
    ("sensor-noise", lambda o: "on" if o.sensor_noise else "off"),
    ("seed", lambda o: o.seed),
)
# The humanoid walk's: its generator and switches, then those.
HUMANOID_FLAGS = (
    ("generator", lambda o: o.generator),
    ("no-stabilizer", lambda o: not o.stabilizer),
    ("no-zmp-control", lambda o: not o.zmp_control),
    ("no-attitude-control", lambda o: not o.attitude_control),
    *HUMANOID_MODEL_FLAGS,
)
# The balance flags of each test's figures, always in the folder's name; the
# sinusoids' are required, the ZMP step's has a default.
BALANCE_FIGURES = {
    "ankle": ("amplitude_deg", "frequency_hz"),
    "hip": ("amplitude_deg", "frequency_hz"),
    "zmp-step": ("amplitude_m",),
}


class BadInput(Exception):
    """Bad command-line input; the message is one line for the user."""


def positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: '{text}'") from None
    if not value > 0.0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def non_negative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: '{text}'") from None
    if not 0.0 <= value < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return value


def com_offset(text: str):
    try:
        dx, dy = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected DX,DY in metres, got '{text}'"
        ) from None
    if not all(abs(v) < 1.0 for v in (dx, dy)):
        raise argparse.ArgumentTypeError(f"offsets must be finite and < 1 m: '{text}'")
    return dx, dy


def push(text: str):
    """A Push from ``T,FX,FY[,DURATION]`` (s, N, N, s; 0.1 s by default)."""
    from zmpwalk.systems.disturbance.push import Push

    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) not in (3, 4):
        raise argparse.ArgumentTypeError(
            f"expected T,FX,FY[,DURATION] in s, N, N, s, got '{text}'"
        )
    if not all(abs(v) < float("inf") for v in values) or values[0] < 0.0:
        raise argparse.ArgumentTypeError(
            f"a push needs a finite time >= 0 and finite forces: '{text}'"
        )
    if len(values) == 4 and not values[3] > 0.0:
        raise argparse.ArgumentTypeError(f"a push's duration must be > 0: '{text}'")
    return Push(*values)


def push_text(p) -> str:
    """A Push as the folder name writes it, T,FX,FY,DURATION."""
    return ",".join(f"{v:g}" for v in (p.time, p.fx, p.fy, p.duration))


def _preview_setting(args):
    from zmpwalk.systems.pattern.generators import DEFAULT_PREVIEW_S

    return ("preview", args.preview, DEFAULT_PREVIEW_S)


def _given(options, **fields):
    """``options`` with the fields given on the command line (not None)."""
    given = {name: value for name, value in fields.items() if value is not None}
    return dataclasses.replace(options, **given, quiet=False)


def _file_options(args, defaults):
    """``--options FILE`` over ``defaults``, or the defaults."""
    return load_options(args.options, defaults) if args.options else defaults


def _file_setting(args):
    return [("options", Path(args.options).stem, None)] if args.options else []


def _humanoid_fields(args) -> dict:
    """The HumanoidLoopOptions fields the humanoid's flags give (None where
    a flag is not given)."""
    return dict(
        robot=args.robot,
        stabilizer=False if args.no_stabilizer else None,
        zmp_control=False if args.no_zmp_control else None,
        attitude_control=False if args.no_attitude_control else None,
        com_offset=None if args.com_offset is None else list(args.com_offset),
        payload=args.payload,
        pushes=list(args.push) if args.push else None,
        sensor_noise=None if args.sensor_noise is None else args.sensor_noise == "on",
        seed=args.seed,
    )


def _robot_name(spec: str) -> str:
    """The name of a robot file (a built-in name or a path), for folder
    names."""
    from zmpwalk.models.robot_file import load_robot_file

    return load_robot_file(spec).name


def walk_options(args):
    """The walk's options (HumanoidWalkOptions or PlanarWalkOptions) and
    their defaults."""
    if args.robot == "planar10":
        from zmpwalk.diagrams.planar_walk import PlanarWalkOptions

        defaults = PlanarWalkOptions()
        options = _given(
            _file_options(args, defaults),
            planner=args.planner,
            servo=args.servo,
            nominal_inertia=args.nominal_inertia,
            payload=args.payload,
        )
        if args.knee_disturbance is not None:
            options = dataclasses.replace(
                options,
                knee_disturbance=dataclasses.replace(
                    options.knee_disturbance, torque=args.knee_disturbance
                ),
            )
        return options, defaults
    from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions

    defaults = HumanoidWalkOptions()
    options = _given(
        _file_options(args, defaults),
        generator=args.generator,
        **_humanoid_fields(args),
    )
    return options, defaults


def walk_scenario(args):
    robot = "planar10" if args.robot == "planar10" else "humanoid"
    scenario = load_scenario(args.scenario or DEFAULT_SCENARIOS[robot])
    if args.robot == "planar10":
        require_sagittal(scenario)
    else:
        require_feet_apart(scenario)
    return scenario


def _walk_folder(args, scenario) -> str:
    o, d = walk_options(args)
    if args.robot == "planar10":
        settings = [
            ("planner", o.planner, d.planner),
            ("servo", o.servo, d.servo),
            ("nominal-inertia", o.nominal_inertia, d.nominal_inertia),
            ("payload", o.payload, d.payload),
            (
                "knee-disturbance",
                o.knee_disturbance.torque,
                d.knee_disturbance.torque,
            ),
        ]
    else:
        settings = [(flag, value(o), value(d)) for flag, value in HUMANOID_FLAGS]
    robot = "planar10" if args.robot == "planar10" else _robot_name(args.robot)
    return results_folder_name(
        "walk", robot, scenario.name, settings=settings + _file_setting(args)
    )


def _flag(field: str) -> str:
    return "--" + field.replace("_", "-")


def balance_options(args):
    """The balance test's BalanceOptions, checked, and their defaults. Each
    test needs its figures (BALANCE_FIGURES) unless an options file gives
    them, and refuses the other tests' figures."""
    from zmpwalk.diagrams.humanoid_balance import (
        BalanceOptions,
        resolved_balance_options,
    )

    defaults = BalanceOptions()
    base = _file_options(args, defaults)
    if args.excite is None and not args.options:
        raise BadInput(
            "zmpwalk balance: the following arguments are required: --excite"
        )
    excite = args.excite or base.excite
    if excite in BALANCE_FIGURES:
        needed = BALANCE_FIGURES[excite]
        others = {f for fields in BALANCE_FIGURES.values() for f in fields}
        foreign = [
            _flag(f)
            for f in sorted(others - set(needed))
            if getattr(args, f) is not None
        ]
        if foreign:
            raise BadInput(
                f"zmpwalk balance: {', '.join(foreign)} does not apply to "
                f"--excite {excite}"
            )
        missing = [_flag(f) for f in needed if getattr(args, f) is None]
        required = excite != "zmp-step" and not args.options
        if missing and required:
            raise BadInput(
                f"zmpwalk balance --excite {excite}: the following arguments "
                "are required: " + ", ".join(missing)
            )
    options = _given(
        base,
        excite=args.excite,
        amplitude_deg=args.amplitude_deg,
        amplitude_m=args.amplitude_m,
        frequency_hz=args.frequency_hz,
        **_humanoid_fields(args),
    )
    resolved_balance_options(options)  # refused now, before a long run
    return options, defaults


def _balance_folder(args) -> str:
    from zmpwalk.diagrams.humanoid_balance import resolved_balance_options

    o, d = balance_options(args)
    # A loop's switch names the folder when it turns off a loop the test
    # runs by default (resolved_balance_options).
    ran = resolved_balance_options(o)
    usual = resolved_balance_options(dataclasses.replace(d, excite=o.excite))
    settings = (
        [("robot", _robot_name(o.robot), _robot_name(d.robot))]
        + [
            (f.replace("_", "-"), getattr(o, f), None)
            for f in BALANCE_FIGURES[o.excite]
        ]
        + [
            ("no-stabilizer", not o.stabilizer, not d.stabilizer),
            ("no-zmp-control", usual.zmp_control and not ran.zmp_control, False),
            (
                "no-attitude-control",
                usual.attitude_control and not ran.attitude_control,
                False,
            ),
            *((flag, value(o), value(d)) for flag, value in HUMANOID_MODEL_FLAGS),
        ]
    )
    return results_folder_name(
        "balance", o.excite, settings=settings + _file_setting(args)
    )


def default_folder(args) -> Path:
    """The folder a parsed command line writes to when ``--out`` is not given."""
    if args.command == "pattern":
        name = results_folder_name(
            "pattern",
            load_scenario(args.scenario).name,
            args.method,
            settings=[_preview_setting(args)],
        )
    elif args.command == "compare":
        name = results_folder_name(
            "compare",
            load_scenario(args.scenario).name,
            settings=[_preview_setting(args)],
        )
    elif args.command == "walk":
        name = _walk_folder(args, walk_scenario(args))
    elif args.command == "balance":
        name = _balance_folder(args)
    elif args.command == "robot":
        name = results_folder_name("robot", _robot_name(args.robot))
    else:
        name = results_folder_name("bench", settings=[("quick", args.quick, False)])
    return RESULTS_ROOT / name


def reject_options_of_the_other_robot(args):
    """Refuses the flags of the other robot than ``--robot``'s."""
    if args.robot == "planar10":
        given = [
            name for name in HUMANOID_ONLY if getattr(args, name) not in (None, False)
        ]
    else:
        given = [name for name in PLANAR_ONLY if getattr(args, name) is not None]
    if given:
        flags = ", ".join("--" + name.replace("_", "-") for name in given)
        raise BadInput(f"zmpwalk walk: {flags} does not apply to --robot {args.robot}")
