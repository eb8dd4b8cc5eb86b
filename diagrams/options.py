"""Run options as YAML.

Each job's options are a dataclass (``HumanoidWalkOptions``,
``BalanceOptions``, ``PlanarWalkOptions``) that ``pydrake.common.yaml`` reads
and writes; Drake's own config structs (``MultibodyPlantConfig``) nest in
them. A run writes the options it ran with as ``options.yaml`` beside its
results, and ``zmpwalk walk --options FILE`` reads such a file back.

Values are checked where they are read, before any run: an options class
(or one nested in it) may define ``check(fail)``, which calls
``fail(field, reason)`` for the first value it refuses; ``check_options``
runs them all (``yaml_file.check_values``) and raises an OptionsError
naming where the options came from and the field.
"""

from pathlib import Path

from pydrake.common.yaml import yaml_dump_typed

from zmpwalk.yaml_file import YamlFileError, check_values, load_typed, read_text

OPTIONS_FILE = "options.yaml"
# The scenario a walk runs when it is given none, by robot kind.
DEFAULT_SCENARIOS = {"humanoid": "kaynov-ten-steps", "planar10": "shibuya-table3-lpm"}


class OptionsError(YamlFileError):
    """Options that cannot be used; the message is one line for the user."""


def load_options(path: str | Path, defaults):
    """The options of the YAML file ``path``: ``defaults`` (an options
    dataclass, which also gives the schema) with the file's fields over it,
    their values checked (``check_options``). A field the schema lacks is an
    error.

    Raises:
        OptionsError: naming the file, the field and the reason, in one line.
    """
    text = read_text(path, OptionsError)
    options = load_typed(type(defaults), text, str(path), OptionsError, defaults)
    check_options(options, str(path))
    return options


def check_options(options, source: str, error=OptionsError) -> None:
    """Raises ``error`` (an OptionsError class) ``source: field 'F':
    reason`` for the first value that ``options`` refuses."""
    check_values(options, source, error)


def check_one_of(fail, name: str, value, allowed) -> None:
    """``fail``s ``name`` when ``value`` is not one of ``allowed``."""
    if value not in allowed:
        fail(name, f"'{value}' is not one of {', '.join(map(str, allowed))}")


def options_text(options) -> str:
    """The YAML text of an options dataclass (every field)."""
    return yaml_dump_typed(options)
