"""Inverse kinematics: task references in, joint references out.

Inside the library import from the exact module; this package re-exports the
public names for notebooks and user code.
"""

from zmpwalk.systems.kinematics.planar_ik import (
    PlanarIkOptions,
    PlanarIkSolution,
    PlanarIkSolver,
    PlanarIkTargets,
    solve_planar_ik,
)
from zmpwalk.systems.kinematics.planar_ik_batch import PlanarWaistIk
from zmpwalk.systems.kinematics.planar_ik_system import PlanarIk
from zmpwalk.systems.kinematics.prioritized_ik import (
    PrioritizedFactors,
    damped_level,
    prioritized_solve,
)
from zmpwalk.systems.kinematics.whole_body_ik import (
    HumanoidCentroidalIk,
    HumanoidPattern,
)

__all__ = [
    "HumanoidCentroidalIk",
    "HumanoidPattern",
    "PlanarIk",
    "PlanarIkOptions",
    "PlanarIkSolution",
    "PlanarIkSolver",
    "PlanarIkTargets",
    "PlanarWaistIk",
    "PrioritizedFactors",
    "damped_level",
    "prioritized_solve",
    "solve_planar_ik",
]
