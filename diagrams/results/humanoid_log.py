"""The humanoid walk's log and metrics, from the recorded signals, and the
figures of the stabilizer's design as run.

The support polygon is the convex hull of the sole corners of the feet the
measured ZMP counts (F/T ground force above LOADED_FOOT_FORCE); its margin is
the signed distance of the measured ZMP to it.
"""

import numpy as np
from pydrake.math import RollPitchYaw

from zmpwalk.diagrams.humanoid_loop import true_zmp
from zmpwalk.diagrams.results.walk_metrics import (
    feet_distance,
    support_margin_metrics,
    zmp_tracking_metrics,
)
from zmpwalk.diagrams.results.walk_result import com_and_velocity
from zmpwalk.models.contact import LOADED_FOOT_FORCE, support_margins
from zmpwalk.models.humanoid_posture import SetHumanoidPosture
from zmpwalk.models.robot_file import LEG_ROLES, SIDES
from zmpwalk.systems.control.ankle_zmp_lqr import ZMP_LOOP_FIGURES, ZmpLoopFigures
from zmpwalk.systems.planning.contact_schedule import (
    PHASE_NAMES,
    STAND,
    ContactScheduleVector,
)
from zmpwalk.systems.planning.step_adjuster import DEVIATION_FIELDS
from zmpwalk.systems.sensors.dcm_estimator import ESTIMATE_FIELDS

# The leg joints' columns are named by side and role, whatever the robot's
# own joint names.
LEG_JOINT_NAMES = [f"{side}_{role}" for side in SIDES for role in LEG_ROLES]


def _kinematics(h, state):
    """CoM, its velocity, trunk roll/pitch and the sole corners of each row.
    The trunk's attitude is relative to its walking posture's (a robot may
    stand with its trunk pitched, e.g. JVRC-1's 7.4 deg waist pitch)."""
    plant, robot = h.plant, h.robot
    scratch = plant.CreateDefaultContext()
    SetHumanoidPosture(plant, scratch, robot, h.q0, h.X_WPelvis0)
    R_TrunkW0 = robot.trunk.EvalPoseInWorld(scratch).rotation().inverse()
    n = len(state)
    com, com_v, rpy = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 2))
    X_WS = {side: np.empty((n, 4, 4)) for side in SIDES}
    for k, x in enumerate(state):
        plant.SetPositionsAndVelocities(scratch, x)
        com[k], com_v[k] = com_and_velocity(plant, scratch)
        R_WTrunk = robot.trunk.EvalPoseInWorld(scratch).rotation()
        rpy[k] = RollPitchYaw(R_WTrunk @ R_TrunkW0).vector()[:2]
        for side in SIDES:
            X_WS[side][k] = robot.sole[side].EvalPoseInWorld(scratch).GetAsMatrix4()
    points = robot.sole_contact_points_S
    corners = {
        side: (points @ np.transpose(X[:, :3, :3], (0, 2, 1)))[..., :2]
        + X[:, None, :2, 3]
        for side, X in X_WS.items()
    }
    return com, com_v, rpy, corners


def columns_and_metrics(h, run, time_offset, window=None):
    """The log columns and the metrics of a humanoid run (HumanoidRun) of
    the diagram ``h``; the trunk peaks and the attitude estimate's error
    count from ``time_offset`` (s, the attitude loop's start) on. ``window``
    (t -> bool array) selects the walking samples (``walk_metrics``); the
    rest after ``time_offset`` is standing. Without one, the whole run after
    ``time_offset`` counts as standing (a balance test)."""
    logs = run.logs
    simulated, wall = run.simulated, run.wall
    t = logs["state"].sample_times()
    state = logs["state"].data().T
    com, com_v, rpy, corners = _kinematics(h, state)
    com_a = np.gradient(com_v[:, 0], t) if len(t) > 1 else np.zeros(len(t))
    zmp_ref = logs["zmp_ref"].data().T
    zmp = logs["zmp_measured"].data().T
    valid = logs["zmp_valid"].data()[0] > 0.5
    forces = logs["foot_normal_forces"].data().T
    zmp_true = true_zmp(h, logs)
    attitude = logs["attitude"].data().T
    if "schedule" in logs:
        codes = ContactScheduleVector(logs["schedule"].data()).phase.astype(int)
        phases = [PHASE_NAMES[c] for c in codes]
    else:
        phases = [PHASE_NAMES[STAND]] * len(t)
    com_ref = logs["com_ref"].data() if "com_ref" in logs else np.zeros((3, len(t)))
    # The sole corners of both feet, each row's loaded ones counting.
    xy = np.concatenate([corners[s] for s in SIDES], axis=1)
    loaded = np.repeat(forces > LOADED_FOOT_FORCE, len(xy[0]) // len(SIDES), axis=1)
    some = loaded.any(axis=1)
    support_box = np.full((len(t), 4), np.nan)  # min x, min y, max x, max y
    support_box[some, :2] = np.where(loaded[..., None], xy, np.inf)[some].min(axis=1)
    support_box[some, 2:] = np.where(loaded[..., None], xy, -np.inf)[some].max(axis=1)
    margin = np.full(len(t), np.nan)
    rows = some & valid
    margin[rows] = support_margins(zmp[rows], xy[rows], loaded[rows])
    columns = {
        "t": t,
        "com_x": com[:, 0],
        "com_y": com[:, 1],
        "com_z": com[:, 2],
        "com_vx": com_v[:, 0],
        "com_ax": com_a,
        "com_ref_x": com_ref[0],
        "com_ref_y": com_ref[1],
        "zmp_ref_x": zmp_ref[:, 0],
        "zmp_ref_y": zmp_ref[:, 1],
        "zmp_meas_x": zmp[:, 0],
        "zmp_meas_y": zmp[:, 1],
        "zmp_true_x": zmp_true[:, 0],
        "zmp_true_y": zmp_true[:, 1],
        "zmp_valid": valid.astype(float),
        "support_margin": margin,
        "support_min_x": support_box[:, 0],
        "support_max_x": support_box[:, 2],
        "support_min_y": support_box[:, 1],
        "support_max_y": support_box[:, 3],
        "force_right": forces[:, 0],
        "force_left": forces[:, 1],
        "trunk_roll": rpy[:, 0],
        "trunk_pitch": rpy[:, 1],
        "trunk_roll_est": attitude[:, 0],
        "trunk_pitch_est": attitude[:, 1],
    }
    if "correction" in logs:
        correction = logs["correction"].data()
        for i, name in enumerate(LEG_JOINT_NAMES):
            if "ankle" in name or "hip_roll" in name or "hip_pitch" in name:
                columns[f"delta_{name}"] = correction[i]
    columns.update(dcm_estimate_columns(h, logs, com, com_v))
    if "step_deviation" in logs:
        deviation = logs["step_deviation"].data()
        columns.update(
            {f"step_{name}": row for name, row in zip(DEVIATION_FIELDS, deviation)}
        )
    columns["phase"] = phases
    in_contact = ~np.isnan(margin)
    inside = margin[in_contact] >= 0.0
    after = t >= time_offset
    walking = window(t) if window is not None else np.zeros(len(t), dtype=bool)
    standing = after & ~walking
    metrics = {
        "fell": run.fall_time is not None,
        "fall_time": run.fall_time,
        "distance_traveled_m": feet_distance(h.plant, h.robot, state),
        "zmp_inside_support_fraction": float(inside.mean()) if inside.size else 0.0,
        **zmp_tracking_metrics(zmp, zmp_ref, valid, walking, "walking"),
        **support_margin_metrics(margin, walking),
        **zmp_tracking_metrics(zmp, zmp_ref, valid, standing, "standing"),
        **support_margin_metrics(margin, standing, "standing"),
        # None when the robot fell before the walk started (nothing after).
        "max_trunk_pitch_deg": float(np.rad2deg(np.max(np.abs(rpy[after, 1]))))
        if after.any()
        else None,
        "max_trunk_roll_deg": float(np.rad2deg(np.max(np.abs(rpy[after, 0]))))
        if after.any()
        else None,
        "rms_ft_vs_contact_zmp_m": float(
            np.sqrt(np.mean(np.sum((zmp[valid] - zmp_true[valid]) ** 2, axis=1)))
        )
        if valid.any()
        else None,
        "rms_attitude_estimate_error_deg": float(
            np.rad2deg(np.sqrt(np.mean((attitude[after] - rpy[after]) ** 2)))
        )
        if after.any()
        else None,
        "rms_ankle_correction_walking_deg": _rms_ankle_correction(logs, walking),
        **dcm_estimate_metrics(columns, walking, "walking"),
        **dcm_estimate_metrics(columns, standing, "standing"),
        "final_com_speed_mps": float(np.linalg.norm(com_v[-1, :2])),
        "simulated_time_s": float(simulated),
        "wall_time_s": float(wall),
        "realtime_factor": float(simulated / wall) if wall > 0 else None,
    }
    return columns, metrics


def dcm_estimate_columns(h, logs, com, com_v) -> dict:
    """The DCM estimator's log columns (``dcm_estimator.ESTIMATE_FIELDS``
    with ``_est``; the kinematic CoM as ``com_kin_x``, ``com_kin_y``) and the
    true DCM of the plant, ``dcm_x``, ``dcm_y``; none without an estimator."""
    if "dcm_estimate" not in logs:
        return {}
    data = logs["dcm_estimate"].data()
    names = {f"kinematic_com_{a}": f"com_kin_{a}" for a in "xy"}
    columns = {names.get(f, f"{f}_est"): data[i] for i, f in enumerate(ESTIMATE_FIELDS)}
    dcm = com[:, :2] + com_v[:, :2] / h.loop.dcm_estimator.omega
    columns["dcm_x"], columns["dcm_y"] = dcm[:, 0], dcm[:, 1]
    columns["com_vy"] = com_v[:, 1]
    return columns


def dcm_estimate_metrics(columns, rows, name) -> dict:
    """RMS (m, over ``rows``, a bool mask) of the horizontal distance of the
    estimated CoM, the kinematic CoM and the estimated DCM to the plant's
    true ones; None without an estimator or rows."""
    pairs = {  # key: (estimate, truth) columns, {} the axis
        "com": ("com_{}_est", "com_{}"),
        "kinematic_com": ("com_kin_{}", "com_{}"),
        "dcm": ("dcm_{}_est", "dcm_{}"),
    }
    out = {}
    for key, (estimate, truth) in pairs.items():
        value = None
        if "dcm_x_est" in columns and rows.any():
            ex, ey = (
                columns[estimate.format(a)][rows] - columns[truth.format(a)][rows]
                for a in "xy"
            )
            value = float(np.sqrt(np.mean(ex**2 + ey**2)))
        out[f"rms_{key}_estimate_error_{name}_m"] = value
    return out


def _rms_ankle_correction(logs, walking) -> float | None:
    """deg, the stabilizer's effort: the RMS of its ankle pitch and roll
    corrections, over the four ankle joints and the walking samples."""
    if "correction" not in logs or not walking.any():
        return None
    ankles = [i for i, name in enumerate(LEG_JOINT_NAMES) if "ankle" in name]
    correction = logs["correction"].data()[ankles][:, walking]
    return float(np.rad2deg(np.sqrt(np.mean(correction**2))))


def design_metrics(design, zmp_control: bool, step_frequency=None) -> dict:
    """The loops' design bandwidths (rad/s) of the StabilizerDesign
    ``design``, None without one (no stabilizer), and the ZMP loop's
    ``ZmpLoopFigures`` at ``step_frequency`` (rad/s, or None) on its linear
    model as run, None also when ``zmp_control`` is off (no ZMP loop runs)."""
    figures = dict.fromkeys(ZMP_LOOP_FIGURES)
    if design is not None and zmp_control:
        figures = ZmpLoopFigures(design.zmp_loop, step_frequency)
    return {
        "zmp_loop_bandwidth_rad_s": None if design is None else design.zmp_bandwidth,
        "attitude_loop_bandwidth_rad_s": None
        if design is None
        else design.attitude_bandwidth,
        **figures,
    }
