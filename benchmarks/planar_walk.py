"""Benchmark of planar10's joint servos: Shibuya's walks with each servo, a
torque step on the stance knee, a trunk payload, printed as markdown tables.

    python benchmarks/planar_walk.py

The servos (``joint_servo.SERVO_KINDS``): ``pd-dob`` Shibuya's PD +
disturbance observer at Table II (the default), ``pd-no-dob`` the same PD
with the observer off, ``pd`` Drake's implicit PD with Table II's numbers
as torque gains and the sag feed-forward. Joint errors are each leg joint's
angle less the planned (IK) angle.

The knee disturbance (``planar_disturbance``, 5 N m from the middle of the
second single support on): its joint error is the walk's
``stance_knee_error_rad`` (the stance knee's mean error from 0.1 s after
the step to the end of that single support) less the same walk's without
the disturbance.
"""

import multiprocessing

from pydrake.common.yaml import yaml_load_typed

from zmpwalk.diagrams.options import options_text
from zmpwalk.diagrams.planar_disturbance import KneeDisturbance
from zmpwalk.diagrams.planar_walk import PlanarWalkOptions, simulate_planar_walk
from zmpwalk.systems.planning.scenario import load_scenario

SCENARIOS = {
    "shibuya-table3-lpm": "lpm",
    "shibuya-table3-lipm": "lipm",
    "shibuya-table4-stop": "lpm",
}
SERVOS = ("pd-dob", "pd-no-dob", "pd")
KNEE_TORQUE = 5.0  # N m, the torque step on the stance knee
PAYLOAD = 2.0  # kg on the trunk


def _walk(job):
    scenario, text = job
    options = yaml_load_typed(schema=PlanarWalkOptions, data=text)
    return simulate_planar_walk(load_scenario(scenario), options).metrics


def _job(scenario, **fields):
    options = PlanarWalkOptions(planner=SCENARIOS[scenario], record=False, **fields)
    return scenario, options_text(options)


def _mm(value) -> str:
    return "-" if value is None else f"{value * 1e3:.1f}"


def _mrad(value) -> str:
    return "-" if value is None else f"{value * 1e3:.2f}"


def main():
    jobs = {
        (scenario, servo, "walk"): _job(scenario, servo=servo)
        for scenario in SCENARIOS
        for servo in SERVOS
    }
    lpm = "shibuya-table3-lpm"
    jobs[(lpm, "pd-dob", "mass-matrix")] = _job(
        lpm, servo="pd-dob", nominal_inertia="mass-matrix"
    )
    for servo in SERVOS:
        jobs[(lpm, servo, "knee")] = _job(
            lpm, servo=servo, knee_disturbance=KneeDisturbance(KNEE_TORQUE)
        )
        jobs[(lpm, servo, "payload")] = _job(lpm, servo=servo, payload=PAYLOAD)
    with multiprocessing.Pool(2) as pool:
        results = dict(zip(jobs, pool.map(_walk, jobs.values())))

    print("## planar10's servos on Shibuya's walks\n")
    print(
        "| scenario | servo | fell | steps | RMS ZMP error (mm) | min margin (mm) "
        "| p05 margin (mm) | RMS joint error (mrad) | max joint error (mrad) "
        "| final CoG speed (mm/s) | realtime |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    rows = [k for k in jobs if k[2] in ("walk", "mass-matrix", "payload")]
    for key in rows:
        scenario, servo, kind = key
        m = results[key]
        label = {
            "walk": servo,
            "mass-matrix": f"{servo}, J_n = M_jj(q)",
            "payload": f"{servo}, +{PAYLOAD:g} kg trunk",
        }[kind]
        print(
            f"| {scenario} | {label} | {m['fell']} "
            f"| {m['steps_completed']}/{m['steps_planned']} "
            f"| {_mm(m['rms_zmp_error_walking_m'])} "
            f"| {_mm(m['min_support_margin_m'])} | {_mm(m['p05_support_margin_m'])} "
            f"| {_mrad(m['rms_joint_error_rad'])} "
            f"| {_mrad(m['max_joint_error_rad'])} "
            f"| {m['final_com_speed_mps'] * 1e3:.4f} "
            f"| {m['realtime_factor']:.2f}x |"
        )

    base = results[(lpm, "pd-dob", "knee")]
    low, high = base["stance_knee_window_s"]
    print(
        f"\n## {KNEE_TORQUE:g} N m step on the stance knee "
        f"({base['stance_knee']}), {lpm}\n\n"
        f"Mean stance knee error less the undisturbed walk's, {low:.3f} to "
        f"{high:.3f} s.\n"
    )
    print("| servo | fell | knee error (mrad) | ratio to pd-no-dob | ratio to pd |")
    print("|---|---|---|---|---|")
    shift = {
        servo: results[(lpm, servo, "knee")]["stance_knee_error_rad"]
        - results[(lpm, servo, "walk")]["stance_knee_error_rad"]
        for servo in SERVOS
    }
    for servo, value in shift.items():
        print(
            f"| {servo} | {results[(lpm, servo, 'knee')]['fell']} "
            f"| {value * 1e3:.4f} | {value / shift['pd-no-dob']:.4f} "
            f"| {value / shift['pd']:.4f} |"
        )


if __name__ == "__main__":
    main()
