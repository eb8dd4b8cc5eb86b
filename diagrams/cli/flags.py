"""What the ``zmpwalk`` command line's flags mean: each job's options, and
the results folder a run names (the parser is ``main.py``, the flags'
definitions ``help.py``, what each command runs ``commands.py``).

Each flag that sets an option has that option's path as its ``dest``
(``payload``, ``stabilizer``, ``knee_disturbance.torque``) and belongs to
the robot kinds it applies to (``option_flag``), so one table gives the
parser, the options, the check that a flag applies to ``--robot``, and the
folder's name. A run's options are built in this order, each over the last
(``job_options``):

    defaults < --options FILE < flags < --set PATH=VALUE (left to right)

each layer checked as it is applied (``diagrams.options.check_options``),
so a bad value exits before any run, naming its file, flag or setting.

A run's default folder is ``results/`` + ``results_folder_name`` of what it
ran and of each option that differs from its default; options from a file
add ``options-STEM``, and each ``--set`` of an option no flag names adds
``PATH-VALUE``.
"""

import argparse
import dataclasses
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load

from zmpwalk.diagrams.option_paths import (
    SCENARIO_PREFIX,
    parse_path,
    parse_setting,
    set_in_yaml,
    with_setting,
)
from zmpwalk.diagrams.options import (
    DEFAULT_SCENARIOS,
    OptionsError,
    check_options,
    load_options,
)
from zmpwalk.diagrams.results.folders import RESULTS_ROOT, results_folder_name
from zmpwalk.systems.planning.scenario import (
    ScenarioError,
    load_scenario,
    parse_scenario,
    require_feet_apart,
    require_sagittal,
    resolve_scenario_path,
)
from zmpwalk.yaml_file import read_text

HUMANOID, PLANAR = "humanoid", "planar10"  # the walk's robot kinds
# The balance flags of each test's figures, always in the folder's name; the
# sinusoids' are required, the ZMP step's has a default.
BALANCE_FIGURES = {
    "ankle": ("amplitude_deg", "frequency_hz"),
    "hip": ("amplitude_deg", "frequency_hz"),
    "zmp-step": ("amplitude_m",),
    "none": (),
}
_FIGURES = sorted({f for fields in BALANCE_FIGURES.values() for f in fields})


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


def com_offset(text: str) -> list:
    try:
        dx, dy = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected DX,DY in metres, got '{text}'"
        ) from None
    if not all(abs(v) < 1.0 for v in (dx, dy)):
        raise argparse.ArgumentTypeError(f"offsets must be finite and < 1 m: '{text}'")
    return [dx, dy]


def on_off(text: str) -> bool:
    if text not in ("on", "off"):
        raise argparse.ArgumentTypeError(
            f"invalid choice: '{text}' (choose from 'on', 'off')"
        )
    return text == "on"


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


def setting(text: str):
    """A ``--set PATH=VALUE``: (path, value read as YAML, the text)."""
    try:
        return (*parse_setting(text), text)
    except OptionsError as e:
        raise argparse.ArgumentTypeError(
            str(e).removeprefix(f"--set {text}: ")
        ) from None


def push_text(p) -> str:
    """A Push as the folder name writes it, T,FX,FY,DURATION."""
    fx, fy = p.force_xy()
    return ",".join(f"{v:g}" for v in (p.time, fx, fy, p.duration))


# How a folder's name writes an option's value, where not as it is.
_FOLDER_TEXT = {
    "com_offset": tuple,
    "pushes": lambda pushes: "+".join(push_text(p) for p in pushes),
    "sensor_noise": lambda on: "on" if on else "off",
    "step_adjustment": lambda on: "on" if on else "off",
}


def option_flag(parser, group, kinds, *names, **kwargs):
    """Adds to ``group`` (an argument group of ``parser``, or the parser) a
    flag that sets the option ``kwargs["dest"]`` (a path) of the robot
    ``kinds`` it applies to, and records it for ``option_flags``."""
    action = group.add_argument(*names, default=None, **kwargs)
    action.kinds = frozenset(kinds)
    flags = parser.get_default("option_flags") or []
    parser.set_defaults(option_flags=[*flags, action])
    return action


def option_flags(args, kind: str) -> list:
    """The option flags of ``kind``, in the order of the command line."""
    return [a for a in args.option_flags if kind in a.kinds]


def robot_kind(args) -> str:
    return PLANAR if getattr(args, "robot", None) == PLANAR else HUMANOID


def _get(obj, parts):
    for part in parts:
        obj = obj[part] if isinstance(part, int) else getattr(obj, part)
    return obj


def _replaced(obj, parts, value):
    """``obj`` (nested dataclasses) with ``parts`` set to ``value``."""
    if not parts:
        return value
    head, rest = parts[0], parts[1:]
    return dataclasses.replace(
        obj, **{head: _replaced(getattr(obj, head), rest, value)}
    )


def _flags_over(args, options, kind):
    """``options`` with the flags of ``kind`` given on the command line."""
    for action in option_flags(args, kind):
        value = getattr(args, action.dest)
        if value is not None:
            value = list(value) if isinstance(value, (list, tuple)) else value
            options = _replaced(options, parse_path(action.dest), value)
    return dataclasses.replace(options, quiet=False)


def _reject_other_kinds(args, kind):
    """Refuses the flags given that do not apply to ``kind``."""
    given = [
        a.option_strings[0]
        for a in args.option_flags
        if kind not in a.kinds and getattr(args, a.dest) is not None
    ]
    if given:
        raise BadInput(
            f"zmpwalk {args.command}: {', '.join(given)} does not apply to "
            f"--robot {args.robot}"
        )


def _option_settings(args):
    return [s for s in args.set or () if not s[0].startswith(SCENARIO_PREFIX)]


def job_options(args, defaults, kind):
    """The job's options: ``defaults`` < ``--options FILE`` < the flags <
    each ``--set`` (of an option; the scenario's are ``walk_scenario``'s)."""
    _reject_other_kinds(args, kind)
    options = load_options(args.options, defaults) if args.options else defaults
    options = _flags_over(args, options, kind)
    check_options(options, f"zmpwalk {args.command}")
    for path, value, text in _option_settings(args):
        options = with_setting(options, path, value, f"--set {text}")
    return options


def walk_options(args):
    """The walk's options (HumanoidWalkOptions or PlanarWalkOptions) and
    their defaults."""
    if robot_kind(args) == PLANAR:
        from zmpwalk.diagrams.planar_walk import PlanarWalkOptions

        defaults = PlanarWalkOptions()
    else:
        from zmpwalk.diagrams.humanoid_walk import HumanoidWalkOptions

        defaults = HumanoidWalkOptions(robot=args.robot)
    return job_options(args, defaults, robot_kind(args)), defaults


def walk_scenario(args):
    """The walk's scenario (the robot's default if none is given) with the
    ``--set scenario.FIELD=VALUE`` settings, checked for the robot."""
    name = args.scenario or DEFAULT_SCENARIOS[robot_kind(args)]
    settings = [s for s in args.set or () if s[0].startswith(SCENARIO_PREFIX)]
    file = resolve_scenario_path(name)
    text = read_text(file, ScenarioError)
    scenario = parse_scenario(text, str(file))  # the file itself is checked first
    if settings:
        raw = yaml_load(data=text)
        for path, value, _ in settings:
            set_in_yaml(raw, parse_path(path)[1:], value)
        texts = " ".join(f"--set {text}" for _, _, text in settings)
        scenario = parse_scenario(yaml_dump(raw), f"{name} with {texts}")
    if robot_kind(args) == PLANAR:
        require_sagittal(scenario)
    else:
        require_feet_apart(scenario)
    return scenario


def _flag_settings(args, options, defaults, kind):
    """(flag, value, default) of each option flag of ``kind``, as the
    folder's name writes them: a switch off-flag by whether it is off."""
    settings = []
    for action in option_flags(args, kind):
        parts = parse_path(action.dest)
        value, default = _get(options, parts), _get(defaults, parts)
        if action.const is False:  # --no-X: named when X is off
            value, default = value is False, default is False
        else:
            text = _FOLDER_TEXT.get(action.dest, lambda v: v)
            value, default = text(value), text(default)
        settings.append((action.option_strings[0][2:], value, default))
    return settings


def _file_and_set_settings(args, options, defaults, scenario=None):
    """``options-STEM`` for an options file, then each ``--set`` that no
    flag names, as ``PATH-VALUE`` when it changes the value."""
    settings = [("options", Path(args.options).stem, None)] if args.options else []
    flagged = {a.dest for a in args.option_flags}
    for path, _, _ in args.set or ():
        if path in flagged:
            continue
        if path.startswith(SCENARIO_PREFIX):
            value = _get(scenario, parse_path(path)[1:]) if scenario else None
            settings.append((path, value, None))
        else:
            parts = parse_path(path)
            settings.append((path, _get(options, parts), _get(defaults, parts)))
    return settings


def _robot_name(spec: str) -> str:
    """The name of a robot file (a built-in name or a path), for folder
    names."""
    from zmpwalk.models.robot_file import load_robot_file

    return load_robot_file(spec).name


def _walk_folder(args, scenario) -> str:
    o, d = walk_options(args)
    kind = robot_kind(args)
    robot = PLANAR if kind == PLANAR else _robot_name(o.robot)
    settings = _flag_settings(args, o, d, kind)
    settings += _file_and_set_settings(args, o, d, scenario)
    return results_folder_name("walk", robot, scenario.name, settings=settings)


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
    if args.excite is None and not args.options:
        raise BadInput(
            "zmpwalk balance: the following arguments are required: --excite"
        )
    options = job_options(args, defaults, HUMANOID)
    needed = BALANCE_FIGURES[options.excite]
    foreign = [
        _flag(f) for f in _FIGURES if f not in needed and getattr(args, f) is not None
    ]
    if foreign:
        raise BadInput(
            f"zmpwalk balance: {', '.join(foreign)} does not apply to "
            f"--excite {options.excite}"
        )
    set_paths = {path for path, _, _ in args.set or ()}
    missing = [
        _flag(f) for f in needed if getattr(args, f) is None and f not in set_paths
    ]
    if missing and options.excite != "zmp-step" and not args.options:
        raise BadInput(
            f"zmpwalk balance --excite {options.excite}: the following arguments "
            "are required: " + ", ".join(missing)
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
    off = {
        "no-stabilizer": not o.stabilizer,
        "no-zmp-control": usual.zmp_control and not ran.zmp_control,
        "no-attitude-control": usual.attitude_control and not ran.attitude_control,
    }
    settings = [("robot", _robot_name(o.robot), _robot_name(d.robot))]
    settings += [(_flag(f)[2:], getattr(o, f), None) for f in BALANCE_FIGURES[o.excite]]
    named = {"robot", "excite", *(_flag(f)[2:] for f in _FIGURES)}
    for flag, value, default in _flag_settings(args, o, d, HUMANOID):
        if flag in off:
            settings.append((flag, off[flag], False))
        elif flag not in named:
            settings.append((flag, value, default))
    settings += _file_and_set_settings(args, o, d)
    return results_folder_name("balance", o.excite, settings=settings)


def default_folder(args) -> Path:
    """The folder a parsed command line writes to when ``--out`` is not given."""
    if args.command in ("pattern", "compare"):
        from zmpwalk.systems.pattern.generators import DEFAULT_PREVIEW_S

        subjects = [load_scenario(args.scenario).name]
        subjects += [args.method] if args.command == "pattern" else []
        settings = [("preview", args.preview, DEFAULT_PREVIEW_S)]
        name = results_folder_name(args.command, *subjects, settings=settings)
    elif args.command == "walk":
        name = _walk_folder(args, walk_scenario(args))
    elif args.command == "balance":
        name = _balance_folder(args)
    elif args.command == "robot":
        name = results_folder_name("robot", _robot_name(args.robot))
    else:
        name = results_folder_name("bench", settings=[("quick", args.quick, False)])
    return RESULTS_ROOT / name
