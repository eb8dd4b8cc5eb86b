"""Tests of the package's entry points (the repo-root ``__init__.py``,
``import zmpwalk``)."""

import importlib
import importlib.metadata
import subprocess
import sys

import pytest

import zmpwalk
from zmpwalk.diagrams.humanoid_walk import simulate_humanoid_walk
from zmpwalk.diagrams.results.walk_result import WalkResult
from zmpwalk.systems.planning.scenario import load_scenario


def test_entry_points_are_the_library_objects():
    """Every name of zmpwalk.__all__ resolves, to the object of the module
    that defines it; __version__ is the installed distribution's."""
    diagrams = importlib.import_module("zmpwalk.diagrams")
    for name in zmpwalk.__all__:
        if name == "__version__":
            continue
        module = (
            "zmpwalk.systems.planning.scenario"
            if name == "load_scenario"
            else f"zmpwalk.diagrams.{diagrams._MODULES[name]}"
        )
        defined = getattr(importlib.import_module(module), name)
        assert getattr(zmpwalk, name) is defined, name
        assert defined.__module__ == module, name
    assert zmpwalk.load_scenario is load_scenario
    assert zmpwalk.simulate_humanoid_walk is simulate_humanoid_walk
    assert zmpwalk.WalkResult is WalkResult
    assert zmpwalk.__version__ == importlib.metadata.version("zmpwalk")
    assert set(zmpwalk.__all__) <= set(dir(zmpwalk))


def test_import_is_lazy():
    """``import zmpwalk`` loads none of the diagrams (nor Drake): they are
    imported when a name is first used."""
    code = (
        "import sys, zmpwalk; "
        "print(any(m.startswith(('pydrake', 'zmpwalk.diagrams.')) "
        "for m in sys.modules))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "False"


def test_packages_export_each_name_from_its_module():
    """The packages that import their names on first use (``lazy_exports``)
    resolve every name of ``__all__`` to the defining module's object, list
    them in ``dir``, and refuse other names."""
    for package in ("diagrams", "systems.pattern", "systems.kinematics"):
        module = importlib.import_module(f"zmpwalk.{package}")
        for name in module.__all__:
            value = getattr(module, name)
            defining = importlib.import_module(
                f"zmpwalk.{package}.{module._MODULES[name]}"
            )
            assert value is getattr(defining, name), name
        assert set(module.__all__) <= set(dir(module))
        with pytest.raises(AttributeError, match="no_such_name"):
            module.no_such_name  # noqa: B018


def test_the_humanoid_walk_does_not_import_the_planar_robots_planners():
    """A humanoid walk's modules (and the command line) leave out the planar
    robot's IK and Shibuya's planner (their error classes are imported when
    an error reaches the command line)."""
    code = (
        "import sys, zmpwalk.diagrams.cli.main, zmpwalk.diagrams.humanoid_walk; "
        "print(sorted(m for m in sys.modules if 'planar_ik' in m or 'lpm' in m))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert result.stdout.strip() == "[]"
