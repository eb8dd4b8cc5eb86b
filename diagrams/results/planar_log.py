"""The planar10 walk's log and metrics, from the recorded signals.

The measured ZMP is the ankle F/T welds' (``ft_zmp``); the contact results'
ZMP is the ground truth beside it (``zmp_true_x``). The support polygon is
the x interval of the sole corners of the feet the measured ZMP counts
(F/T ground normal force above LOADED_FOOT_FORCE); its margin is the signed
``support_interval_margin`` of the measured ZMP. Tracking and margins are
split into the walking window (first lift-off to last touchdown) and the
standing parts (``walk_metrics``).
"""

from functools import partial

import numpy as np

from zmpwalk.diagrams.planar_disturbance import stance_knee_error
from zmpwalk.diagrams.results.painter import LazyFigures
from zmpwalk.diagrams.results.walk_metrics import (
    accel_jumps,
    feet_distance,
    rms,
    support_margin_metrics,
    zmp_tracking_metrics,
)
from zmpwalk.diagrams.results.walk_plots import planar_walk_figure
from zmpwalk.diagrams.results.walk_result import WalkResult, com_and_velocity
from zmpwalk.models.contact import LOADED_FOOT_FORCE, support_interval_margin
from zmpwalk.models.planar10 import JOINT_NAMES, SOLE_CORNERS_F
from zmpwalk.models.robot_file import SIDES
from zmpwalk.systems.pattern.walking_pattern import walking_window
from zmpwalk.systems.planning.contact_schedule import (
    PHASE_NAMES,
    SINGLE,
    ContactScheduleVector,
)
from zmpwalk.systems.sensors.contact_zmp import (
    BasePositionAtStepStart,
    ZmpFromPlanarBaseContactForces,
)


def planar_feet(robot):
    """The foot bodies in the order of the F/T ZMP's foot_normal_forces
    (``ft_zmp``: right, left), which the contact ZMP's follow too."""
    return [robot.sole[side] for side in SIDES]


def planar_true_zmp(h, logs):
    """The ground-truth ZMP x (n,), m, and where it is valid (n,) at each row
    of the logs (name -> SignalSamples) of the walk ``h``:
    ``contact_zmp.ZmpFromPlanarBaseContactForces`` of the contact forces on
    the planar base, at the trunk's origin where the step that computed them
    started (``contact_zmp.BasePositionAtStepStart``)."""
    plant, robot = h.plant, h.robot
    instance, joint = robot.model_instance, robot.floating_joint

    def rows(count, select):
        indices = select(instance, np.arange(count, dtype=float)).astype(int)
        return list(indices)

    q_rows = rows(plant.num_positions(), plant.GetPositionsFromArray)
    v_rows = rows(plant.num_velocities(), plant.GetVelocitiesFromArray)
    q_start, v_start = (
        q_rows.index(joint.position_start()),
        v_rows.index(joint.velocity_start()),
    )
    state = logs["state"].data()
    forces = logs["contact_forces"].data()[v_start : v_start + 3].T
    p_WMo = BasePositionAtStepStart(  # [x, z]
        plant,
        state[q_start : q_start + 2].T,
        state[len(q_rows) + v_start :][:2].T,
    )
    zmp, valid = ZmpFromPlanarBaseContactForces(forces, p_WMo)
    return zmp[:, 0], valid


def support_interval(context, feet, loaded):
    """[x_min, x_max] (m) of the sole corners of the ``loaded`` feet, NaN if
    none is: the sagittal support polygon."""
    x = [
        foot.EvalPoseInWorld(context).multiply(SOLE_CORNERS_F.T)[0]
        for foot, on in zip(feet, loaded)
        if on
    ]
    if not x:
        return np.nan, np.nan
    return min(c.min() for c in x), max(c.max() for c in x)


def _kinematics(plant, feet, state, loaded):
    """The whole-body CoM, its velocity and the support interval per row."""
    scratch = plant.CreateDefaultContext()
    n = len(state)
    com, com_v, support = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 2))
    for k, x in enumerate(state):
        plant.SetPositionsAndVelocities(scratch, x)
        com[k], com_v[k] = com_and_velocity(plant, scratch)
        support[k] = support_interval(scratch, feet, loaded[k])
    return com, com_v, support


def joint_errors(h, t, state) -> np.ndarray:
    """(len(t), 6) rad, each leg joint's angle less the planned motion's (the
    IK's, without the implicit PD's sag offset), linear between samples."""
    legs = [joint.position_start() for joint in h.robot.leg_joints]
    planned = h.pattern.motion.q[:, legs]
    return np.column_stack(
        [
            state[:, i] - np.interp(t, h.pattern.t, planned[:, j])
            for j, i in enumerate(legs)
        ]
    )


def planar_walk_result(scenario, h, logs, fall_time, simulated, times, replay):
    """The WalkResult of a planar10 walk of ``scenario`` on the diagram ``h``
    (PlanarWalkHandles): ``logs`` name -> SignalSamples, when the robot fell
    (s, or None), the simulated time (s), ``times`` (wall, CPU) seconds the
    simulation took (the CPU time of this process, which other loads on the
    machine change less) and the replay's HTML or None."""
    t = logs["state"].sample_times()
    state = logs["state"].data().T
    plant, robot = h.plant, h.robot
    forces = logs["foot_normal_forces"].data().T  # [right, left], N
    loaded = forces > LOADED_FOOT_FORCE
    com, com_v, support = _kinematics(plant, planar_feet(robot), state, loaded)
    com_a = np.gradient(com_v[:, 0], t) if len(t) > 1 else np.zeros(len(t))
    phase_codes = ContactScheduleVector(logs["schedule"].data()).phase.astype(int)
    base = robot.floating_joint.position_start()
    zmp_ref = logs["zmp_ref"].data()[0]
    zmp = logs["zmp_measured"].data()[0]
    valid = logs["zmp_valid"].data()[0] > 0.5
    zmp_true, true_valid = planar_true_zmp(h, logs)
    margin = np.where(
        valid, support_interval_margin(zmp, support[:, 0], support[:, 1]), np.nan
    )
    errors = joint_errors(h, t, state)
    columns = {
        "t": t,
        "com_x": com[:, 0],
        "com_z": com[:, 2],
        "com_vx": com_v[:, 0],
        "com_ax": com_a,
        # The planned CoG (the plan's pendulum; the waist follows its
        # multibody correction).
        "com_ref_x": logs["com_ref"].data()[0],
        "com_ref_vx": logs["com_v_ref"].data()[0],
        "com_ref_ax": logs["com_a_ref"].data()[0],
        "zmp_ref_x": zmp_ref,
        "zmp_multibody_planned_x": logs["zmp_multibody_planned"].data()[0],
        "zmp_meas_x": zmp,
        "zmp_true_x": zmp_true,
        "in_contact": valid.astype(float),
        "support_min_x": support[:, 0],
        "support_max_x": support[:, 1],
        "support_margin": margin,
        "force_right": forces[:, 0],
        "force_left": forces[:, 1],
        "trunk_pitch": state[:, base + 2],
        **{
            f"torque_{name}": torque
            for name, torque in zip(JOINT_NAMES, logs["joint_torque"].data())
        },
        **{f"joint_error_{name}": error for name, error in zip(JOINT_NAMES, errors.T)},
        "phase": [PHASE_NAMES[c] for c in phase_codes],
    }
    fell = fall_time is not None
    end_time = float(t[-1]) if len(t) else 0.0
    singles = [p for p in h.plan.schedule.phases if p.kind == SINGLE]
    walking = walking_window(h.plan.schedule, t)
    standing = ~walking
    inside = margin[valid] >= 0.0
    both = valid & true_valid
    switches = h.plan.switch_times[h.plan.switch_times < end_time]
    jumps = accel_jumps(t, com_a, switches)
    planner = h.options.planner
    metrics = {
        "scenario": scenario.name,
        "robot": "planar10",
        "planner": planner,
        "servo": h.options.servo,
        "nominal_inertia": None
        if h.options.servo == "pd"
        else h.options.nominal_inertia,
        "nominal_inertia_kgm2": None
        if h.nominal_inertia is None
        else [float(J) for J in h.nominal_inertia],
        "payload_kg": float(h.options.payload),
        "knee_disturbance_nm": float(h.options.knee_disturbance.torque),
        "knee_disturbance_start_s": h.knee_window.start,
        "stance_knee": h.knee_window.joint,
        "stance_knee_window_s": [h.knee_window.low, h.knee_window.high],
        "stance_knee_error_rad": stance_knee_error(t, errors, h.knee_window),
        "fell": fell,
        "fall_time": fall_time,
        "steps_planned": len(singles),
        "steps_completed": sum(p.t_end <= end_time + 1e-9 for p in singles),
        "distance_traveled_m": feet_distance(plant, robot, state),
        "zmp_inside_support_fraction": float(inside.mean()) if inside.size else 0.0,
        **zmp_tracking_metrics(zmp, zmp_ref, valid, walking, "walking"),
        **support_margin_metrics(margin, walking),
        **zmp_tracking_metrics(zmp, zmp_ref, valid, standing, "standing"),
        **support_margin_metrics(margin, standing, "standing"),
        "rms_ft_vs_contact_zmp_m": rms(zmp[both] - zmp_true[both]),
        "max_com_accel_jump_at_switch_planned": h.plan.max_accel_jump,
        "max_com_accel_jump_at_switch_simulated": float(jumps.max())
        if jumps.size
        else None,
        "multibody_zmp_rms_error_planned_m": h.pattern.rms_error,
        "multibody_zmp_rms_error_uncorrected_m": h.pattern.uncorrected_rms_error,
        "final_com_speed_mps": float(abs(com_v[-1, 0])),
        "peak_joint_torque_nm": float(np.abs(logs["joint_torque"].data()).max()),
        "rms_joint_error_rad": rms(errors),
        "max_joint_error_rad": float(np.abs(errors).max()) if errors.size else None,
        "simulated_s": simulated,
        "realtime_factor": simulated / times[0],
        "cpu_realtime_factor": simulated / times[1],
    }
    figure = partial(
        planar_walk_figure, scenario, planner, columns, h.plan.schedule, fall_time
    )
    return WalkResult(
        columns, metrics, LazyFigures({"walk.png": figure}), replay, h.options
    )
