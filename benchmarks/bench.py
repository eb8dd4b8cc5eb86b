"""``zmpwalk bench``: the speed figures quoted in the README.

1. Offline and exact generators: samples per second per axis at growing
   sizes (linear scaling shows as a flat rate).
2. A 2000-step walk: their generation time against ZmpPlanner.Plan on the
   same reference.
3. The online ConvolutionGenerator inside a Simulator: microseconds per tick,
   net of the reference source and logger it runs with.
4. The walks (``bench_walks``): the humanoid's default walk and planar10's
   shibuya-table3-lpm walk against their plants alone replaying the same
   joint references, where the humanoid walk's time goes (each sensor
   group's cost over the plant alone), and a humanoid walk's process
   overhead.
5. The sagittal walk of planar10 on shibuya-table3-lpm: realtime factor
   with Shibuya's PD + DOB (the default) and with Drake's implicit PD, and
   with the Meshcat recording of the replay; per wall and per CPU second
   (the process's, which the other loads on the machine change less).
"""

import time
from pathlib import Path

import numpy as np

# Loaded, the generators filter with scipy.signal at every size (a process
# that has not loaded it filters short inputs in Python): the throughput
# below is of that filter.
import scipy.signal  # noqa: F401
from pydrake.planning import ZmpPlanner
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from zmpwalk.diagrams.results.folders import (
    significant,
    staged_folder,
    write_json,
    write_text,
)
from zmpwalk.diagrams.results.progress import run_steps
from zmpwalk.systems.pattern.convolution import (
    ConvolutionGenerator,
    convolution_offline,
)
from zmpwalk.systems.pattern.generators import generate_pattern
from zmpwalk.systems.planning.scenario import load_scenario, parse_scenario
from zmpwalk.systems.planning.zmp_reference import ZmpReference, ZmpReferenceSource

LONG_WALK = """
name: bench-2000-steps
com_height: 0.814
dt: 0.005
single_support: 0.72
double_support: 0.08
initial_stand: 1.0
final_stand: 2.0
foot_separation: 0.2
first_swing: right
stride: 0.3
steps: 2000
"""


def _best_time(f, repeats=5) -> float:
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - start)
    return best


def throughput(sizes) -> list[dict]:
    rng = np.random.default_rng(0)
    rows = []
    for m in sizes:
        t = 0.005 * np.arange(m)
        u = np.cumsum(rng.normal(0.0, 1e-3, (m, 2)), axis=0)
        for kind in ("kim", "exact"):
            seconds = _best_time(
                lambda t=t, u=u, kind=kind: convolution_offline(t, u, 0.814, kind=kind)
            )
            rows.append(
                {
                    "generator": f"convolution-{'offline' if kind == 'kim' else kind}",
                    "samples": m,
                    "time_s": seconds,
                    "msamples_per_s_per_axis": m / seconds / 1e6,
                }
            )
    return rows


def long_walk() -> list[dict]:
    scenario = parse_scenario(LONG_WALK, source="bench")
    reference = ZmpReference.FromScenario(scenario)
    trajectory = reference.ToPiecewisePolynomial()
    x0 = np.zeros(4)
    plan_s = _best_time(
        lambda: ZmpPlanner().Plan(
            trajectory,
            x0,
            scenario.com_height,
            scenario.gravity,
            np.eye(2),
            1e-6 * np.eye(2),
        ),
        repeats=3,
    )
    samples = len(reference.sample_times(scenario.dt))
    rows = [{"generator": "ZmpPlanner.Plan", "samples": samples, "time_s": plan_s}]
    for method in ("convolution-offline", "convolution-exact"):
        run = generate_pattern(scenario, method, reference=reference, repeats=5)
        rows.append(
            {
                "generator": method,
                "samples": len(run.pattern.t),
                "time_s": run.generation_time_s,
            }
        )
    return rows


def online_tick(preview_samples=320) -> dict:
    scenario = load_scenario("kim-three-steps")
    reference = ZmpReference.FromScenario(scenario)

    def per_tick(with_generator: bool) -> float:
        builder = DiagramBuilder()
        source = builder.AddNamedSystem(
            "zmp_reference", ZmpReferenceSource(reference, scenario.dt, preview_samples)
        )
        if with_generator:
            generator = builder.AddNamedSystem(
                "convolution",
                ConvolutionGenerator(
                    scenario.dt,
                    scenario.com_height,
                    preview_samples,
                    reference.Evaluate(0.0),
                    scenario.gravity,
                ),
            )
            builder.Connect(
                source.get_zmp_preview_output_port(),
                generator.get_zmp_preview_input_port(),
            )
            probe = generator.get_com_output_port()
        else:
            probe = source.get_zmp_preview_output_port()
        # A periodic read of the output each tick, as a downstream system does.
        LogVectorOutput(probe, builder, publish_period=scenario.dt)
        simulator = Simulator(builder.Build())
        simulator.Initialize()
        ticks = int(round(reference.duration / scenario.dt))
        start = time.perf_counter()
        simulator.AdvanceTo(reference.duration)
        return (time.perf_counter() - start) / ticks

    total = min(per_tick(True) for _ in range(3))
    baseline = min(per_tick(False) for _ in range(3))
    return {
        "diagram_us_per_tick": total * 1e6,
        "source_and_logger_us_per_tick": baseline * 1e6,
        "generator_us_per_tick": (total - baseline) * 1e6,
    }


def planar_servos() -> list[dict]:
    from zmpwalk.diagrams.planar_walk import PlanarWalkOptions, simulate_planar_walk

    scenario = load_scenario("shibuya-table3-lpm")
    rows = []
    for servo, record in (("pd-dob", False), ("pd", False), ("pd-dob", True)):
        options = PlanarWalkOptions(
            planner="lpm", servo=servo, record=record, quiet=True
        )
        m = simulate_planar_walk(scenario, options).metrics
        rows.append(
            {
                "walk": f"{scenario.name}, lpm, servo {servo}, "
                f"replay {'on' if record else 'off'}",
                "simulated_s": m["simulated_s"],
                "realtime_factor": m["realtime_factor"],
                "cpu_realtime_factor": m["cpu_realtime_factor"],
            }
        )
    return rows


def run_bench(out: Path, quick: bool = False, quiet: bool = False) -> str:
    """Runs the benchmarks, one progress line each unless ``quiet``; writes
    bench.json and bench.md into the folder ``out`` (replacing it whole) and
    returns the tables (markdown, four significant digits)."""
    from zmpwalk.benchmarks import bench_walks

    sizes = (
        [10_000, 100_000, 1_000_000]
        if quick
        else [10_000, 100_000, 1_000_000, 10_000_000]
    )
    steps = {
        "throughput": (
            f"generator throughput, {sizes[0]:,} to {sizes[-1]:,} samples",
            lambda: throughput(sizes),
        ),
        "long_walk": ("a 2000-step walk, against ZmpPlanner.Plan", long_walk),
        "online_tick": ("the online ConvolutionGenerator per tick", online_tick),
        "humanoid_walk": (
            "the humanoid's default walk, its plant alone, and its costs",
            lambda: bench_walks.humanoid_walk_timings(),
        ),
        "planar_walk": (
            "planar10's walk, and its plant alone",
            lambda: bench_walks.planar_walk_against_plant(),
        ),
        "walk_overhead": (
            "a humanoid walk's start-up and post-run work",
            lambda: bench_walks.walk_overhead(),
        ),
        "planar_servos": (
            "the planar10 walk: PD + DOB and the implicit PD, replay off and on",
            planar_servos,
        ),
    }
    values = run_steps(list(steps.values()), quiet=quiet)
    results = dict(zip(steps, values))
    table = _tables(results)
    with staged_folder(out) as stage:
        write_json(stage / "bench.json", results)
        write_text(stage / "bench.md", table + "\n")
    return table


def _tables(results: dict) -> str:
    g = significant
    lines = [
        "| generator | samples | time | Msamples/s per axis |",
        "|---|---:|---:|---:|",
    ]
    for r in results["throughput"]:
        lines.append(
            f"| {r['generator']} | {r['samples']:,} | {g(r['time_s'] * 1e3)} ms | "
            f"{g(r['msamples_per_s_per_axis'])} |"
        )
    lines += ["", "| 2000-step walk | samples | time |", "|---|---:|---:|"]
    for r in results["long_walk"]:
        lines.append(
            f"| {r['generator']} | {r['samples']:,} | {g(r['time_s'] * 1e3)} ms |"
        )
    tick = results["online_tick"]
    lines += [
        "",
        "| online ConvolutionGenerator (N = 320) in a Simulator | µs per tick |",
        "|---|---:|",
        f"| diagram: source + generator + logger | {g(tick['diagram_us_per_tick'])} |",
        f"| source + logger alone | {g(tick['source_and_logger_us_per_tick'])} |",
        f"| generator (difference) | {g(tick['generator_us_per_tick'])} |",
        "",
        "| planar10 walk (1 ms plant, 5 ms control) | simulated | realtime factor "
        "| per CPU second |",
        "|---|---:|---:|---:|",
    ]
    for r in results["planar_servos"]:
        lines.append(
            f"| {r['walk']} | {g(r['simulated_s'])} s | {g(r['realtime_factor'])}x "
            f"| {g(r['cpu_realtime_factor'])}x |"
        )
    lines += _walk_tables(results)
    return "\n".join(lines)


def _walk_tables(results: dict) -> list[str]:
    g = significant
    lines = [
        "",
        "| walk (5 ms control) | plant step | simulated | realtime factor, wall "
        "| realtime factor, CPU | plant alone, wall | plant alone, CPU "
        "| walk / plant alone, wall | walk / plant alone, CPU |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r, name in (
        (
            results["humanoid_walk"]["against"],
            "humanoid, kaynov-ten-steps (default walk)",
        ),
        (results["planar_walk"], "planar10, shibuya-table3-lpm, lpm"),
    ):
        lines.append(
            f"| {name} | {g(r['plant_time_step_s'] * 1e3)} ms "
            f"| {g(r['simulated_s'])} s "
            f"| {g(r['walk_realtime_factor'])}x | {g(r['walk_realtime_factor_cpu'])}x "
            f"| {g(r['replay_realtime_factor'])}x "
            f"| {g(r['replay_realtime_factor_cpu'])}x "
            f"| {g(r['walk_over_replay'])} | {g(r['walk_over_replay_cpu'])} |"
        )
    c = results["humanoid_walk"]["costs"]

    def added(value):  # a group's cost; below the runs' scatter it can be < 0
        return ("+" if value >= 0 else "-") + g(abs(value))

    lines += [
        "",
        "| humanoid default walk, CPU per simulated second | ms |",
        "|---|---:|",
        f"| the plant alone, replaying the walk's references | {g(c['plant_alone'])} |",
        f"| + ankle F/T sensors and their ZMP | {added(c['ft_zmp'])} |",
        f"| + IMU: gyroscope, accelerometer, noise, attitude filter "
        f"| {added(c['imu'])} |",
        f"| + fall detector | {added(c['fall_detector'])} |",
        f"| the walk (all of these, the stabilizer, the sources, the logs) "
        f"| {g(c['walk'])} |",
    ]
    o = results["walk_overhead"]
    lines += [
        "",
        "| `zmpwalk walk` (humanoid), besides the simulation | wall |",
        "|---|---:|",
        f"| in all (a fresh process less its simulation) | {g(o['total_s'])} s |",
        f"| imports | {g(o['imports_s'])} s |",
        f"| diagram build (the pattern planned) | {g(o['build_s'])} s |",
        f"| diagram build and metrics | {g(o['build_and_metrics_s'])} s |",
        f"| files (log.csv, walk.png, replay.html, options.yaml, metrics.json), "
        f"the figure drawn in this process | {g(o['files_s'])} s |",
        f"| the same, the figure drawn by the painter process "
        f"(`zmpwalk walk`'s way) | {g(o['files_painted_s'])} s |",
    ]
    return lines
