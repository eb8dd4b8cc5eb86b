"""Run options as YAML.

Each job's options are a dataclass (``HumanoidWalkOptions``,
``BalanceOptions``, ``PlanarWalkOptions``) that ``pydrake.common.yaml`` reads
and writes; Drake's own config structs (``MultibodyPlantConfig``) nest in
them. A run writes the options it ran with as ``options.yaml`` beside its
results, and ``zmpwalk walk --options FILE`` reads such a file back.
"""

import dataclasses
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed

OPTIONS_FILE = "options.yaml"
# The scenario a walk runs when it is given none, by robot kind.
DEFAULT_SCENARIOS = {"humanoid": "kaynov-ten-steps", "planar10": "shibuya-table3-lpm"}


class OptionsError(ValueError):
    """Options that cannot be used; the message is one line for the user."""


def load_options(path: str | Path, defaults):
    """The options of the YAML file ``path``: ``defaults`` (an options
    dataclass, which also gives the schema) with the file's fields over it.
    A field the schema lacks is an error.

    Raises:
        OptionsError: naming the file, the field (when a value is bad) and
            the reason, in one line.
    """
    try:
        return yaml_load_typed(
            schema=type(defaults), filename=str(path), defaults=defaults
        )
    except OSError as e:
        raise OptionsError(f"{path}: cannot read: {e.strerror}") from None
    except (RuntimeError, ValueError, TypeError, yaml.YAMLError) as e:
        reason = " ".join(str(e).split())
        field = _bad_field(path, defaults)
        where = f"field '{field}': " if field else ""
        raise OptionsError(f"{path}: {where}{reason}") from None


def _bad_field(path, defaults, data=None, prefix=""):
    """The dotted name of the first field of the options file ``path`` whose
    value ``yaml_load_typed`` refuses (its errors name no field), or None."""
    if data is None:
        try:
            data = yaml.safe_load(Path(path).read_text())
        except (OSError, yaml.YAMLError):
            return None
    if not isinstance(data, dict):
        return None
    for key, value in data.items():
        try:
            yaml_load_typed(
                schema=type(defaults),
                data=yaml.safe_dump({key: value}),
                defaults=defaults,
            )
        except (RuntimeError, ValueError, TypeError):
            inner = getattr(defaults, str(key), None)
            if dataclasses.is_dataclass(inner) and isinstance(value, dict):
                found = _bad_field(path, inner, value, f"{prefix}{key}.")
                if found:
                    return found
            return f"{prefix}{key}"
    return None


def options_text(options) -> str:
    """The YAML text of an options dataclass (every field)."""
    return yaml_dump_typed(options)
