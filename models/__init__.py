"""The robots and their world: the HRP-2 class humanoid, Shibuya's sagittal
10-DOF biped (``planar10``), the pendulums of Kaynov's analysis, and the
contact facts they share (gravity, the ground, the sole, the support polygon).

Robot-specific names that would be ambiguous here (``leg_ik``,
``standing_posture``, ``JOINT_NAMES``, ``ANKLE_HEIGHT``, ...) stay in their
modules, e.g. ``zmpwalk.models.planar10.leg_ik`` and
``zmpwalk.models.humanoid_posture.leg_ik``.
"""

from zmpwalk.models.contact import (
    GRAVITY,
    GROUND_HEIGHT,
    LOADED_FOOT_FORCE,
    Sole,
    convex_hull,
    support_interval_margin,
    support_margin,
)
from zmpwalk.models.humanoid import (
    AddHumanoid,
    ConnectAnkleBushingSetpoint,
    HumanoidHandles,
    HumanoidPlant,
    MakeHumanoidPlant,
)
from zmpwalk.models.humanoid_params import HumanoidParams
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, half_sitting_posture
from zmpwalk.models.pendulums import (
    MakeCompliantAnklePendulum,
    MakeDoubleInvertedPendulum,
    ZmpFromReactionWrench,
    ZmpFromReactionWrench_,
)
from zmpwalk.models.planar10 import (
    AddPlanar10,
    MakePlanar10Plant,
    Planar10,
    Planar10Posture,
    SetPlanar10Posture,
)
from zmpwalk.models.planar10_actuators import Planar10Drive, ReadDrive
from zmpwalk.models.planar10_contact import Planar10Contact

__all__ = [
    "GRAVITY",
    "GROUND_HEIGHT",
    "LOADED_FOOT_FORCE",
    "AddHumanoid",
    "AddPlanar10",
    "ConnectAnkleBushingSetpoint",
    "HumanoidHandles",
    "HumanoidParams",
    "HumanoidPlant",
    "MakeCompliantAnklePendulum",
    "MakeDoubleInvertedPendulum",
    "MakeHumanoidPlant",
    "MakePlanar10Plant",
    "Planar10",
    "Planar10Contact",
    "Planar10Drive",
    "ReadDrive",
    "Planar10Posture",
    "SetHumanoidPosture",
    "SetPlanar10Posture",
    "Sole",
    "ZmpFromReactionWrench",
    "ZmpFromReactionWrench_",
    "convex_hull",
    "half_sitting_posture",
    "support_interval_margin",
    "support_margin",
]
