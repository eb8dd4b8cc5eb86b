"""zmpwalk: ZMP-based biped walking as Drake systems.

The entry points a notebook needs::

    import zmpwalk
    result = zmpwalk.simulate_planar_walk(zmpwalk.load_scenario("shibuya-table3-lpm"))
    print(result.metrics["zmp_inside_support_fraction"])

Options are dataclasses (``zmpwalk.PlanarWalkOptions(planner="lipm")``,
``HumanoidWalkOptions``, ``BalanceOptions``). The names are imported on first
use (``zmpwalk.diagrams``); the library's parts are in ``zmpwalk.systems``,
``zmpwalk.models`` and ``zmpwalk.diagrams``.
"""

import importlib
import sys


def lazy_exports(package: str, modules: dict):
    """A package's PEP 562 ``__getattr__`` and ``__dir__``: each public name
    of ``modules`` (name -> the package's module that defines it) is
    imported on first use, so importing one module of the package does not
    import them all."""

    def __getattr__(name):
        if name not in modules:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f"{package}.{modules[name]}"), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__():
        return sorted(set(vars(sys.modules[package])) | set(modules))

    return __getattr__, __dir__


_DIAGRAMS = (
    "BalanceOptions",
    "HumanoidWalkOptions",
    "MakeHumanoidBalanceDiagram",
    "MakeHumanoidWalkDiagram",
    "MakePlanarWalkDiagram",
    "PlanarWalkOptions",
    "WalkResult",
    "simulate_balance",
    "simulate_humanoid_walk",
    "simulate_planar_walk",
    "write_walk_result",
)

__all__ = ["__version__", "load_scenario", *_DIAGRAMS]


def __getattr__(name):
    # __version__ too: importlib.metadata alone takes 70 ms to import.
    if name == "__version__":
        import importlib.metadata

        return importlib.metadata.version("zmpwalk")
    if name == "load_scenario":
        from zmpwalk.systems.planning.scenario import load_scenario

        return load_scenario
    if name in _DIAGRAMS:
        from zmpwalk import diagrams

        return getattr(diagrams, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__))
