"""The step adjustment of a humanoid walk, wired: the StepAdjuster over the
planned walk, the AdjustedJointPattern that turns its CoM and feet into
joint references, and their sensor inputs (``systems/planning/
step_adjuster.py``)."""

import numpy as np
from pydrake.systems.primitives import MatrixGain

from zmpwalk.diagrams.humanoid_options import standing_time
from zmpwalk.models.capture_limits import DeriveStepLimits
from zmpwalk.models.contact import GRAVITY
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.kinematics.adjusted_joints import AdjustedJointPattern
from zmpwalk.systems.planning.step_adjuster import StepAdjuster
from zmpwalk.systems.planning.step_limits import StepBounds
from zmpwalk.systems.sensors.dcm_estimator import ESTIMATE_FIELDS

# The share of the weight on a swing foot that makes it down early.
TOUCHDOWN_SHARE = 0.2
# m, the ankle's ZMP room is the sole less this on each side.
ANKLE_MARGIN = 0.02


def _selection(fields, picked) -> np.ndarray:
    """The matrix that picks ``picked`` out of a vector of ``fields``."""
    return np.eye(len(fields))[[fields.index(name) for name in picked]]


def AddStepAdjustment(builder, options, pattern, ik, figures, planned_state, period):
    """The StepAdjuster over the plan and the AdjustedJointPattern that turns
    its CoM and feet into joint references; returns both."""
    robot = ik.robot_file
    limits = DeriveStepLimits(robot, figures)
    params = options.step_adjustment_params
    separation = figures.foot_separation
    max_width = params.max_stance_width
    if max_width is None:
        max_width = separation + 0.4 * limits.max_step_length
    max_reach = params.max_reach
    if max_reach is None:
        max_reach = 0.35 * limits.max_step_length
    feet, margin = robot.feet, ANKLE_MARGIN
    bounds = StepBounds(
        max_length=limits.max_step_length,
        max_reach=max_reach,
        min_width=limits.min_stance_width,
        max_width=max_width,
        ankle_room=(feet.heel - margin, feet.toe - margin, 0.5 * feet.width - margin),
        stand_lateral=0.5 * (separation + feet.width) - margin,
    )
    plan = dict(
        zmp=pattern.com_pattern.zmp_ref,
        com=pattern.p_WCom(),
        com_v=pattern.com_pattern.com_v,
        feet=pattern.feet,
    )
    omega = np.sqrt(GRAVITY / pattern.com_height)
    adjuster = builder.AddNamedSystem(
        "step_adjuster",
        StepAdjuster(
            pattern.schedule,
            plan,
            omega,
            bounds,
            params,
            TOUCHDOWN_SHARE * figures.mass * GRAVITY,
            period=period,
            start_time=standing_time(options),
        ),
    )
    joints = builder.AddNamedSystem(
        "adjusted_joint_pattern", AdjustedJointPattern(ik, pattern.motion.q, period)
    )
    builder.Connect(planned_state, joints.get_planned_state_input_port())
    builder.Connect(adjuster.get_com_ref_output_port(), joints.get_com_ref_input_port())
    for side in SIDES:
        builder.Connect(
            adjuster.get_foot_output_port(side), joints.get_foot_input_port(side)
        )
    builder.Connect(
        adjuster.get_adjusting_output_port(), joints.get_adjusting_input_port()
    )
    return adjuster, joints


def ConnectStepAdjuster(builder, adjuster, loop):
    """Feeds ``adjuster`` the DCM estimate and the feet's F/T forces of the
    HumanoidLoop ``loop``."""
    dcm = builder.AddNamedSystem(
        "estimated_dcm", MatrixGain(_selection(ESTIMATE_FIELDS, ("dcm_x", "dcm_y")))
    )
    builder.Connect(loop.dcm_estimator.get_estimate_output_port(), dcm.get_input_port())
    builder.Connect(dcm.get_output_port(), adjuster.get_dcm_estimate_input_port())
    builder.Connect(
        loop.zmp.get_foot_normal_forces_output_port(),
        adjuster.get_foot_normal_forces_input_port(),
    )


def step_metrics(columns, pattern) -> dict:
    """Where the walk ended against its plan, and how far steps moved."""
    end = pattern.p_WCom()[-1, :2]
    out = {
        "final_com_error_m": float(
            np.hypot(columns["com_x"][-1] - end[0], columns["com_y"][-1] - end[1])
        )
    }
    if "step_landing_x" in columns:
        moved = np.hypot(columns["step_landing_x"], columns["step_landing_y"])
        out["max_step_adjustment_m"] = float(moved.max())
    return out
