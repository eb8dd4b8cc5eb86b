"""The jobs: the walks of planar10 and the humanoid and the humanoid's
balance tests as Drake diagrams, their options and results, and the
``zmpwalk`` command line.

The names below are imported on first use (a module ``__getattr__``): the
builders pull in Drake's multibody and the pattern generators, about 2 s,
which ``zmpwalk --help`` and ``import zmpwalk`` need not wait for.
"""

from zmpwalk import lazy_exports

_MODULES = {
    "BalanceOptions": "humanoid_balance",
    "HumanoidLoopOptions": "humanoid_options",
    "HumanoidWalkOptions": "humanoid_walk",
    "MakeHumanoidBalanceDiagram": "humanoid_balance",
    "MakeHumanoidWalkDiagram": "humanoid_walk",
    "MakePlanarWalkDiagram": "planar_walk",
    "OptionsError": "options",
    "PlanarWalkOptions": "planar_walk",
    "WalkResult": "results.walk_result",
    "load_options": "options",
    "simulate_balance": "humanoid_balance",
    "simulate_humanoid_walk": "humanoid_walk",
    "simulate_planar_walk": "planar_walk",
    "write_walk_result": "results.walk_result",
}

__all__ = sorted(_MODULES)


__getattr__, __dir__ = lazy_exports(__name__, _MODULES)
