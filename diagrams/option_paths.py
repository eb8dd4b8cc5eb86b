"""Paths into a job's options, as study files and ``--set`` name them.

A path (``payload``, ``com_offset[0]``, ``stabilizer_params.zmp_weight``,
``pushes[0].fx``, ``plant.time_step``) names a scalar of the options as
their YAML writes them; after ``scenario.`` it names a field of the walk's
scenario (``scenario.stride``, ``scenario.lpm.alpha``). A list element must
exist (give ``pushes`` one push to set its fields). A value is set in the
options' YAML and read back with Drake's typed loader, which checks its
type.
"""

import dataclasses
import re

import yaml
from pydrake.common.yaml import yaml_dump, yaml_load, yaml_load_typed

from zmpwalk.diagrams.options import OptionsError, check_options, options_text
from zmpwalk.yaml_file import one_line

_PATH = re.compile(r"^[A-Za-z_]\w*(\[\d+\])*(\.[A-Za-z_]\w*(\[\d+\])*)*$")
SCENARIO_PREFIX = "scenario."


def parse_path(path: str) -> list | None:
    """``pushes[0].fx`` -> ["pushes", 0, "fx"]; None if malformed."""
    if not _PATH.match(path):
        return None
    return [
        int(p[1:-1]) if p[0] == "[" else p for p in re.findall(r"\w+|\[\d+\]", path)
    ]


def field_names(obj) -> list[str] | None:
    """The fields of a dataclass or a Drake config struct, else None."""
    if dataclasses.is_dataclass(obj):
        return [f.name for f in dataclasses.fields(obj)]
    if hasattr(type(obj), "__fields__"):  # a Drake config struct
        return [f.name for f in type(obj).__fields__]
    return None


def path_problem(obj, parts) -> str | None:
    """Why ``parts`` is no scalar of the typed ``obj``, or None."""
    for part in parts:
        if isinstance(part, int):
            if not isinstance(obj, list) or part >= len(obj):
                return f"has no element {part} (give the job's options one)"
            obj = obj[part]
            continue
        fields = field_names(obj)
        if fields is None or part not in fields:
            return "unknown parameter"
        obj = getattr(obj, part)
    scalar = obj is None or field_names(obj) is None
    if not scalar or isinstance(obj, (list, dict)):
        return "is not a number, a switch or a name (name one of its fields)"
    return None


def set_in_yaml(raw, parts, value) -> None:
    """Sets ``parts`` of the YAML data ``raw`` (dicts and lists) to ``value``."""
    for part in parts[:-1]:
        if isinstance(raw, dict) and raw.get(part) is None:
            raw[part] = {}
        raw = raw[part]
    raw[parts[-1]] = value


def parse_setting(text: str) -> tuple[str, object]:
    """``PATH=VALUE`` -> (PATH, VALUE read as YAML).

    Raises:
        OptionsError: naming the setting, when it has no ``=``, a malformed
            path or a value that is not YAML.
    """
    path, equals, value = text.partition("=")
    path = path.strip()
    if not equals or parse_path(path) is None:
        raise OptionsError(f"--set {text}: expected PATH=VALUE, e.g. payload=5")
    try:
        return path, yaml.safe_load(value)
    except yaml.YAMLError as e:
        reason = one_line(e)
        raise OptionsError(f"--set {text}: the value is not YAML: {reason}") from None


def with_setting(options, path: str, value, source: str):
    """``options`` (an options dataclass) with ``path`` set to ``value``,
    type- and value-checked.

    Raises:
        OptionsError: ``source: 'PATH': reason`` for a path the options lack
            or a value they refuse.
    """
    parts = parse_path(path)
    reason = "not a parameter path" if parts is None else path_problem(options, parts)
    if reason:
        raise OptionsError(f"{source}: '{path}': {reason}")
    raw = yaml_load(data=options_text(options))
    set_in_yaml(raw, parts, value)
    try:
        typed = yaml_load_typed(schema=type(options), data=yaml_dump(raw))
    except (RuntimeError, ValueError) as e:  # Drake's typed loader
        reason = one_line(e)
        raise OptionsError(f"{source}: '{path}': {reason}") from None
    check_options(typed, source)
    return typed
