"""Inverse kinematics: task references in, joint references out.

Inside the library import from the exact module; this package re-exports the
public names for notebooks and user code.
"""

from zmpwalk import lazy_exports

# Each public name and the module that defines it, imported on first use
# (PEP 562): the humanoid's modules do not import the planar robot's IK.
_MODULES = {
    "PlanarIkOptions": "planar_ik",
    "PlanarIkSolution": "planar_ik",
    "PlanarIkSolver": "planar_ik",
    "PlanarIkTargets": "planar_ik",
    "solve_planar_ik": "planar_ik",
    "PlanarWaistIk": "planar_ik_batch",
    "PlanarIk": "planar_ik_system",
    "PrioritizedFactors": "prioritized_ik",
    "damped_level": "prioritized_ik",
    "prioritized_solve": "prioritized_ik",
    "HumanoidCentroidalIk": "whole_body_ik",
    "HumanoidPattern": "whole_body_ik",
}

__all__ = sorted(_MODULES)


__getattr__, __dir__ = lazy_exports(__name__, _MODULES)
