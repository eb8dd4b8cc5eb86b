"""The CoM pattern generators under one calling convention.

Each method maps a scenario's sampled reference ZMP to a ``ComPattern``;
``generate_pattern`` times the generator alone (no I/O, no start-up).
"""

import dataclasses
import time

import numpy as np

from zmpwalk.systems.pattern.com_pattern import ComPattern, zmp_error
from zmpwalk.systems.pattern.convolution import convolution_offline, convolution_online
from zmpwalk.systems.planning.scenario import Scenario
from zmpwalk.systems.planning.zmp_reference import ZmpReference

METHODS = (
    "convolution-offline",
    "convolution-online",
    "convolution-exact",
    "convolution-online-tail",
    "preview",
    "preview-integral",
    "drake-zmp",
)
DEFAULT_PREVIEW_S = 1.6  # Kim and Kajita: N = 320 at T = 5 ms.
DEFAULT_GENERATOR = "convolution-exact"  # the humanoid walk's


@dataclasses.dataclass
class PatternRun:
    """A generated pattern with its timing and ZMP error (Kim's measure)."""

    method: str
    pattern: ComPattern
    generation_time_s: float
    zmp_error_m: np.ndarray

    def metrics(self) -> dict:
        return {
            "method": self.method,
            "samples": int(len(self.pattern.t)),
            "mean_zmp_error_m": float(self.zmp_error_m.mean()),
            "max_zmp_error_m": float(self.zmp_error_m.max()),
            "rms_zmp_error_m": float(np.sqrt(np.mean(self.zmp_error_m**2))),
            "generation_time_s": self.generation_time_s,
        }


def sampled_generator(
    method: str,
    dt: float,
    com_height: float,
    gravity: float,
    preview_s: float = DEFAULT_PREVIEW_S,
):
    """The generator of ``method`` as a function of a sampled ZMP sequence:
    ``generate(t, u)`` maps times t_k = k dt (s) and reference samples u (M, 2)
    (m) to a ComPattern. All the methods are linear in u, which is what the
    multibody correction (``multibody_correction``) relies on."""
    z, g = com_height, gravity
    n = int(round(preview_s / dt))
    if method == "convolution-offline":
        return lambda t, u: convolution_offline(t, u, z, g, kind="kim")
    if method == "convolution-exact":
        return lambda t, u: convolution_offline(t, u, z, g, kind="exact")
    if method == "convolution-online":
        return lambda t, u: convolution_online(t, u, z, g, n, kind="kim")
    if method == "convolution-online-tail":
        return lambda t, u: convolution_online(t, u, z, g, n, kind="exact", tail=True)
    if method in ("preview", "preview-integral"):
        from zmpwalk.systems.pattern.preview import preview_pattern

        # Kim's baseline is Kajita's law with the integral gain dropped.
        full = method == "preview-integral"
        return lambda t, u: preview_pattern(
            u, dt, z, g, preview_s, integral=True, integral_gain=full
        )
    if method == "drake-zmp":
        from zmpwalk.systems.pattern.drake_zmp import (
            drake_zmp_pattern,
            piecewise_linear,
        )

        return lambda t, u: drake_zmp_pattern(piecewise_linear(t, u), t, z, g)
    raise ValueError(f"unknown method '{method}' (choose from {', '.join(METHODS)})")


def reference_of(scenario: Scenario) -> ZmpReference:
    """The scenario's ZMP reference; an LPM scenario without a double-support
    time takes the one its LPM pendulum gives (Shibuya eq. 12)."""
    double_support = None
    if scenario.double_support is None and scenario.lpm is not None:
        # Only here: the LPM planner imports scipy.integrate and
        # scipy.optimize (a second), which no other walk needs.
        from zmpwalk.systems.pattern.lpm_plan import scenario_double_support_time

        double_support = scenario_double_support_time(scenario)
    return ZmpReference.FromScenario(scenario, double_support=double_support)


def generate_pattern(
    scenario: Scenario,
    method: str,
    preview_s: float = DEFAULT_PREVIEW_S,
    reference: ZmpReference | None = None,
    repeats: int = 3,
) -> PatternRun:
    """Runs ``method`` on ``scenario``; the time is the best of ``repeats``."""
    if reference is None:
        reference = reference_of(scenario)
    generate = sampled_generator(
        method, scenario.dt, scenario.com_height, scenario.gravity, preview_s
    )
    t = reference.sample_times(scenario.dt)
    u = reference.Evaluate(t)
    best = np.inf
    for _ in range(max(1, repeats)):
        start = time.perf_counter()
        pattern = generate(t, u)
        best = min(best, time.perf_counter() - start)
    error = zmp_error(pattern, scenario.com_height, scenario.gravity)
    return PatternRun(method, pattern, best, error)
