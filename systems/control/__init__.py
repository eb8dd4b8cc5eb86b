"""Control: Kaynov's decoupled stabilizer and its design, the joint servo
(Shibuya's PD + disturbance observer), the joint inertia it must cover and
its stability.

Inside the library import from the exact module; this package re-exports the
public names for notebooks and user code.
"""

from zmpwalk.systems.control.ankle_zmp_lqr import (
    ZMP_LOOP_FIGURES,
    AnkleZmpLoopDesign,
    DesignAnkleZmpLoop,
    MakeAnkleZmpController,
    ZmpLoopFigures,
    ZmpLoopSensitivity,
    ZmpReferenceStep,
    zmp_step_figures,
)
from zmpwalk.systems.control.compliant_ankle import (
    CompliantAnkleModel,
    KaynovPrintedModel,
    LinearizeCompliantAnkle,
)
from zmpwalk.systems.control.joint_inertia import (
    HeldFootInertia,
    JointInertiaRange,
    NominalJointInertia,
    WalkJointInertiaRange,
)
from zmpwalk.systems.control.joint_servo import (
    DEFAULT_SERVO,
    SERVO_KINDS,
    TABLE_II_CUTOFF,
    TABLE_II_KP,
    TABLE_II_KV,
    TABLE_II_TIME_STEP,
    ActuatorGainsFor,
    AddJointServo,
    JointControl,
    PdDobServo,
    pd_dob_matrices,
)
from zmpwalk.systems.control.servo_stability import (
    pd_dob_loop_matrix,
    pd_dob_routh_bound,
    pd_dob_stable_band,
    pd_loop_matrix,
    spectral_radius,
)
from zmpwalk.systems.control.stabilizer import (
    DecoupledStabilizer,
    DesignDecoupledStabilizer,
    StabilizerDesign,
)
from zmpwalk.systems.control.stabilizer_joints import (
    FOOT_SHARES,
    StabilizerJointCorrections,
)
from zmpwalk.systems.control.stabilizer_params import (
    STANDING_ATTITUDE_BANDWIDTH,
    StabilizerParams,
    resolved_stabilizer_params,
)
from zmpwalk.systems.control.time_scale import (
    DoublePendulumFrequencyRatio,
    DoublePendulumLinearModel,
    FrequencyRatio,
    LinearizeDoubleInvertedPendulum,
)
from zmpwalk.systems.control.varying_inertia_servo import (
    MassMatrixDiagonal,
    VaryingInertiaServo,
)

__all__ = [
    "ZMP_LOOP_FIGURES",
    "AnkleZmpLoopDesign",
    "DesignAnkleZmpLoop",
    "MakeAnkleZmpController",
    "ZmpLoopFigures",
    "ZmpLoopSensitivity",
    "ZmpReferenceStep",
    "zmp_step_figures",
    "FOOT_SHARES",
    "STANDING_ATTITUDE_BANDWIDTH",
    "StabilizerJointCorrections",
    "DEFAULT_SERVO",
    "SERVO_KINDS",
    "TABLE_II_CUTOFF",
    "TABLE_II_KP",
    "TABLE_II_KV",
    "TABLE_II_TIME_STEP",
    "ActuatorGainsFor",
    "AddJointServo",
    "CompliantAnkleModel",
    "DecoupledStabilizer",
    "DesignDecoupledStabilizer",
    "DoublePendulumFrequencyRatio",
    "DoublePendulumLinearModel",
    "FrequencyRatio",
    "JointControl",
    "HeldFootInertia",
    "JointInertiaRange",
    "MassMatrixDiagonal",
    "PdDobServo",
    "VaryingInertiaServo",
    "WalkJointInertiaRange",
    "KaynovPrintedModel",
    "LinearizeCompliantAnkle",
    "LinearizeDoubleInvertedPendulum",
    "NominalJointInertia",
    "StabilizerDesign",
    "StabilizerParams",
    "pd_dob_loop_matrix",
    "pd_dob_matrices",
    "pd_dob_routh_bound",
    "pd_dob_stable_band",
    "pd_loop_matrix",
    "resolved_stabilizer_params",
    "spectral_radius",
]
