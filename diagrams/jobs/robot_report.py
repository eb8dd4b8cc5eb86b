"""The design report of a humanoid from its robot file (``zmpwalk robot``):
what zmpwalk derives from its model, its step and capture limits, and a
picture of it in its walking posture with the sole rectangles and the CoM."""

import math

import numpy as np

from zmpwalk.diagrams.options import DEFAULT_SCENARIOS
from zmpwalk.models.capture_limits import (
    MIN_JERK_PEAK_RATE,
    STANCE_CLEARANCE,
    STEP_REACH_MARGIN,
    SWING_FOOT_SPEED,
    CaptureLimits,
    DeriveCaptureLimits,
)
from zmpwalk.models.humanoid import MakeKinematicHumanoid
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.robot_figures import DeriveRobotFigures, RobotFigures
from zmpwalk.models.robot_file import LEG_ROLES, SIDES, load_robot_file
from zmpwalk.systems.control.stabilizer import DesignDecoupledStabilizer
from zmpwalk.systems.control.stabilizer_params import StabilizerParams
from zmpwalk.systems.planning.scenario import load_scenario


def walk_period() -> float:
    """s, the control period of the humanoids' default walk: its
    scenario's ``dt`` (``options.DEFAULT_SCENARIOS``)."""
    return load_scenario(DEFAULT_SCENARIOS["humanoid"]).dt


def robot_report(figures: RobotFigures, params=None, *, period, limits=None) -> str:
    """The report's text: mass, CoM height, sole, pendulum figures, the ZMP
    loop's poles (designed with ``params``, StabilizerParams() if None, at
    the control ``period``, s), the frequency ratio and the joint map; with
    ``limits`` (CaptureLimits), the step limits and the ``capture limit``
    lines (``capture_limit_lines``)."""
    f = figures
    lines = [
        f"robot {f.name}",
        f"  mass                 {f.mass:.2f} kg",
        f"  CoM height           {f.com_height:.4f} m (walking posture, feet "
        f"{f.foot_separation:.2f} m apart)",
        f"  pelvis               {np.round(f.X_WPelvis.translation(), 4).tolist()} m",
        f"  sole                 heel {f.sole.heel:.3f}, toe {f.sole.toe:.3f}, "
        f"width {f.sole.width:.3f} m",
        "  F/T sensors carry    all but "
        + ", ".join(f"{f.mass_below_sensor[s]:.3f} kg ({s})" for s in SIDES),
        "  leg links            "
        + ", ".join(f"{v:.4f}" for v in f.link_lengths["right"] if v > 1e-9)
        + " m (hip to ankle)",
    ]
    dp = f.double_pendulum
    lines.append(
        f"  double pendulum      m1 {dp['m1']:.2f} kg at l1 {dp['l1']:.4f} m, "
        f"m2 {dp['m2']:.2f} kg at l2 {dp['l2']:.4f} m"
    )
    if f.pendulum is None:
        lines.append("  ankle compliance     none: no ZMP loop")
    else:
        design = DesignDecoupledStabilizer(
            params or StabilizerParams(), f, period=period
        )
        for plane, pendulum in f.pendulum.items():
            lines.append(
                f"  {plane:<5} pendulum       m {pendulum.mass:.2f} kg, l "
                f"{pendulum.length:.4f} m, K {pendulum.stiffness:g} N m/rad, "
                f"b {pendulum.damping:g} N m s/rad, foot {pendulum.foot_mass:.2f} kg"
            )
        poles = design.zmp_loop.closed_loop_poles
        lines += [
            "  ZMP loop poles       "
            + ", ".join(f"{p:.4f}" for p in np.sort_complex(poles)),
            f"  ZMP loop bandwidth   {design.zmp_bandwidth:.3f} rad/s",
            f"  attitude bandwidth   {design.attitude_bandwidth:.1f} rad/s "
            f"(ratio {design.loop_ratio:.2f})",
            f"  frequency ratio      {design.double_pendulum.ratio:.3f} (Drake), "
            f"{design.double_pendulum.eq9_ratio:.3f} (eq. 9)",
        ]
    lines.append(
        f"  other joints         {f.welded_joints} welded, {f.held_joints} PD-held"
    )
    lines.append("  joint map (role: name, axis sign, limits rad)")
    for side in SIDES:
        lower, upper = f.limits[side]
        for i, role in enumerate(LEG_ROLES):
            lines.append(
                f"    {side:<5} {role:<11} {f.joint_map[side][role]:<16} "
                f"{f.leg_signs[side][i]:+.0f}  [{lower[i]:.3f}, {upper[i]:.3f}]"
            )
    if limits is not None:
        lines += capture_limit_lines(limits, f.sole.width)
    return "\n".join(lines)


def _steps_name(steps) -> str:
    if steps == 0:
        return "standing"
    return "N-step" if math.isinf(steps) else f"{steps}-step"


def capture_limit_lines(limits: CaptureLimits, sole_width) -> list:
    """The step limits (robot file's or derived, and how) and one line per
    capture limit, each starting with ``capture limit``: the largest impulse
    (N s) and the DCM reach (m) of each direction and step count."""
    steps, T = limits.step_limits, limits.push_duration
    how = {
        "max_step_length": f"{STEP_REACH_MARGIN:g} of the straight legs' "
        f"{steps.straight_stride:.3f} m stride",
        "min_step_time": f"a minimum-jerk swing of {steps.max_step_length:.3f} m "
        f"peaking at {SWING_FOOT_SPEED:g} m/s, {MIN_JERK_PEAK_RATE:g} D / T",
        "min_stance_width": f"the sole's {sole_width:.3f} m width plus "
        f"{STANCE_CLEARANCE:.3f} m",
    }

    def source(field):
        return f"derived: {how[field]}" if field in steps.derived else "robot file"

    lines = [
        f"  max step length      {steps.max_step_length:.3f} m "
        f"({source('max_step_length')})",
        f"  min step time        {steps.min_step_time:.3f} s "
        f"({source('min_step_time')})",
        f"  min stance width     {steps.min_stance_width:.3f} m "
        f"({source('min_stance_width')})",
    ]
    xi0 = ", ".join(f"{round(v, 3) + 0.0:.3f}" for v in limits.xi0)  # no -0.000
    for limit in limits.limits:
        name = f"capture limit {_steps_name(limit.steps)} {limit.direction}"
        if limit.steps == 0:
            detail = (
                f"{T:g} s push, xi0 ({xi0}) m, edge {limit.reach:.3f} m from it, "
                f"omega {limits.omega:.3f} 1/s"
            )
        else:
            detail = (
                f"{T:g} s push, reach {limit.reach:.3f} m with steps of "
                f"{steps.max_step_length:.3f} m every {limits.step_time:.3f} s"
            )
        lines.append(f"{name:<32} {limit.impulse:5.1f} N s ({detail})")
    return lines


def robot_figure(robot, figures: RobotFigures):
    """Side and front views of ``robot`` in its walking posture: the
    skeleton (joint to joint), the soles and the CoM over the support."""
    import matplotlib.pyplot as plt

    robot = load_robot_file(robot)
    plant, handles = MakeKinematicHumanoid(robot)
    context = plant.CreateDefaultContext()
    SetHumanoidPosture(plant, context, handles, figures.q_legs, figures.X_WPelvis)
    segments = []
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        if joint.parent_body().index() == plant.world_body().index():
            continue
        p_parent = joint.parent_body().EvalPoseInWorld(context).translation()
        p_joint = joint.frame_on_child().CalcPoseInWorld(context).translation()
        p_child = joint.child_body().EvalPoseInWorld(context).translation()
        segments += [(p_parent, p_joint), (p_joint, p_child)]
    p_WCom = plant.CalcCenterOfMassPositionInWorld(context)
    figure, axes = plt.subplots(1, 2, figsize=(9, 6))
    for ax, (i, name) in zip(axes, ((0, "x (side view)"), (1, "y (front view)"))):
        for a, b in segments:
            ax.plot([a[i], b[i]], [a[2], b[2]], color="0.3", lw=1.5)
        for side in SIDES:
            corners = (
                handles.foot_frame[side]
                .CalcPoseInWorld(context)
                .multiply(figures.sole.corners_F().T)
            )
            ax.plot(corners[i, [0, 1, 2, 3, 0]], corners[2, [0, 1, 2, 3, 0]], "b-")
        ax.plot(p_WCom[i], p_WCom[2], "ro", label="CoM")
        ax.plot([p_WCom[i]] * 2, [0.0, p_WCom[2]], "r:")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlim(p_WCom[i] - 0.45, p_WCom[i] + 0.45)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{name} (m)")
        ax.set_ylabel("z (m)")
    axes[0].legend()
    figure.suptitle(
        f"{figures.name}: {figures.mass:.1f} kg, CoM {figures.com_height:.3f} m "
        "in its walking posture"
    )
    return figure


def design_report(robot):
    """(text, figure) of ``robot`` (RobotFile, built-in name or path), its
    stabilizer designed for the default walk (``walk_period``) and its
    capture limits for a 0.1 s push (``DeriveCaptureLimits``)."""
    robot = load_robot_file(robot)
    figures = DeriveRobotFigures(robot)
    limits = DeriveCaptureLimits(robot, figures=figures)
    text = robot_report(figures, period=walk_period(), limits=limits)
    return text, robot_figure(robot, figures)
