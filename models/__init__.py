"""The robots and their world: humanoids from their robot files (the
built-in HRP-2 class humanoid, JVRC-1, or any URDF/SDFormat description with
a robot file), Shibuya's sagittal 10-DOF biped (``planar10``), the pendulums
of Kaynov's analysis, and the contact facts they share (gravity, the ground,
the sole, the support polygon).

Robot-specific names that would be ambiguous here (``leg_ik``,
``standing_posture``, ``JOINT_NAMES``, ``ANKLE_HEIGHT``, ...) stay in their
modules, e.g. ``zmpwalk.models.planar10.leg_ik``.
"""

from zmpwalk.models.contact import (
    GRAVITY,
    GROUND_HEIGHT,
    LOADED_FOOT_FORCE,
    Sole,
    convex_hull,
    support_interval_margin,
    support_margin,
    support_margins,
)
from zmpwalk.models.humanoid import (
    AddHumanoid,
    ConnectAnkleBushingSetpoint,
    HumanoidHandles,
    HumanoidPlant,
    MakeHumanoidPlant,
    MakeKinematicHumanoid,
)
from zmpwalk.models.humanoid_posture import SetHumanoidPosture, walking_posture
from zmpwalk.models.leg_chain import LegChain
from zmpwalk.models.level_pelvis_com import LevelPelvisCom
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
from zmpwalk.models.robot_file import (
    RobotFile,
    RobotFileError,
    builtin_robots,
    load_robot_file,
)

__all__ = [
    "GRAVITY",
    "GROUND_HEIGHT",
    "LOADED_FOOT_FORCE",
    "AddHumanoid",
    "AddPlanar10",
    "ConnectAnkleBushingSetpoint",
    "HumanoidHandles",
    "HumanoidPlant",
    "MakeCompliantAnklePendulum",
    "MakeDoubleInvertedPendulum",
    "LegChain",
    "LevelPelvisCom",
    "MakeHumanoidPlant",
    "MakeKinematicHumanoid",
    "MakePlanar10Plant",
    "Planar10",
    "Planar10Contact",
    "Planar10Drive",
    "ReadDrive",
    "Planar10Posture",
    "RobotFile",
    "RobotFileError",
    "SetHumanoidPosture",
    "SetPlanar10Posture",
    "Sole",
    "ZmpFromReactionWrench",
    "ZmpFromReactionWrench_",
    "convex_hull",
    "builtin_robots",
    "load_robot_file",
    "walking_posture",
    "support_interval_margin",
    "support_margin",
    "support_margins",
]
