"""The one loader of zmpwalk's YAML files: scenarios, run options, robot
files and studies.

Each kind is a dataclass read with Drake's ``yaml_load_typed``
(``load_typed``); a class, or one nested in it, may check its values with a
``check(self, fail)`` method that calls ``fail(field, reason)`` for the
first value it refuses (``check_values``, run by each kind's loader right
after the typed load). Every refusal is one line, ``SOURCE: field 'F':
REASON``, raised as the kind's error class (a ``YamlFileError``), which the
command line prints with exit status 2.
"""

import dataclasses
import typing
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load, yaml_load_typed


class YamlFileError(ValueError):
    """A YAML file (or text) that cannot be used; the message is one line
    naming the source, the field and the reason."""

    @classmethod
    def at(cls, source, field, reason):
        where = f"{source}: field '{field}': " if field else f"{source}: "
        return cls(where + one_line(reason))


def one_line(reason) -> str:
    return " ".join(str(reason).split())


def read_text(path, error=YamlFileError) -> str:
    """The text of ``path``, or ``error`` naming it and why it can't be read."""
    try:
        return Path(path).read_text()
    except OSError as e:
        raise error.at(path, None, f"cannot read: {e.strerror}") from None


def load_typed(schema, text: str, source, error=YamlFileError, defaults=None):
    """``text`` read into the dataclass ``schema`` over ``defaults`` (by
    default ``schema()``), its values not yet checked (``check_values``).

    Raises:
        error: for text that is not a YAML mapping, or naming the deepest
            field that the schema refuses (an unknown field, a value of the
            wrong type).
    """
    defaults = schema() if defaults is None else defaults
    try:
        raw = yaml_load(data=text) or {}
    except Exception as e:  # Drake's YAML parser raises RuntimeError.
        raise error.at(source, None, f"not valid YAML: {one_line(e)}") from None
    if not isinstance(raw, dict):
        raise error.at(source, None, "expected a mapping of fields at the top level")
    try:
        return yaml_load_typed(schema=schema, data=text, defaults=defaults)
    except Exception as e:  # Drake's typed loader raises RuntimeError.
        field, reason = refused_field(schema, raw, defaults) or (None, e)
        raise error.at(source, field, reason) from None


def refused_field(schema, raw: dict, defaults, prefix: str = ""):
    """(dotted field, reason) of the deepest field of the YAML data ``raw``
    that ``schema`` (a dataclass, over ``defaults``) refuses, or None."""
    fields = {f.name: f for f in _fields(schema)}
    for key, value in raw.items():
        where = f"{prefix}{key}"
        if key not in fields:
            return where, "unknown field"
        try:
            yaml_load_typed(
                schema=schema, data=yaml_dump({key: value}), defaults=defaults
            )
        except Exception as e:
            inner = _dataclass_of(fields[key].type)
            if inner is not None and isinstance(value, dict):
                found = refused_field(
                    inner, value, getattr(defaults, key, None) or inner(), where + "."
                )
                if found:
                    return found
            if typing.get_origin(fields[key].type) is dict and isinstance(value, dict):
                for name, item in value.items():  # name the refused entry
                    if len(value) == 1:
                        return f"{where}.{name}", one_line(e)
                    found = refused_field(schema, {key: {name: item}}, defaults, prefix)
                    if found:
                        return found
            return where, one_line(e)
    return None


def check_values(obj, source, error=YamlFileError, prefix: str = "") -> None:
    """Runs the ``check(fail)`` of ``obj`` and of every dataclass nested in
    it (in lists too); the first refusal raises ``error`` naming ``source``
    and the dotted field."""

    def fail(field, reason):
        raise error.at(source, f"{prefix}{field}", reason)

    if not dataclasses.is_dataclass(obj):
        return
    if hasattr(obj, "check"):
        obj.check(fail)
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if isinstance(value, list):
            for i, item in enumerate(value):
                check_values(item, source, error, f"{prefix}{f.name}[{i}].")
        else:
            check_values(value, source, error, f"{prefix}{f.name}.")


def _fields(schema):
    if dataclasses.is_dataclass(schema):
        return dataclasses.fields(schema)
    return getattr(schema, "__fields__", ())  # a Drake config struct


def _dataclass_of(annotation):
    for t in (annotation, *typing.get_args(annotation)):
        if dataclasses.is_dataclass(t) or hasattr(t, "__fields__"):
            return t
    return None
