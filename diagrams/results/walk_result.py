"""What a simulated walk (or balance test) returns, and how it is written.

Every walk job returns a ``WalkResult``; ``write_walk_result`` writes
``log.csv``, the figures, ``replay.html``, ``options.yaml`` and
``metrics.json`` into a staged folder that replaces the results folder whole
(see ``folders.py``).
"""

import dataclasses
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import Simulator, SimulatorStatus

from zmpwalk.diagrams.options import OPTIONS_FILE, options_text
from zmpwalk.diagrams.results.folders import (
    staged_folder,
    write_csv,
    write_json,
    write_text,
)
from zmpwalk.diagrams.results.painter import Painter, save_figures
from zmpwalk.diagrams.results.progress import ProgressLine


@dataclasses.dataclass
class WalkResult:
    """Args:
    columns: the log, one array per column, ``t`` first (SI units, rad).
    metrics: the numbers of ``metrics.json`` (``fell`` among them).
    figures: name -> matplotlib Figure, written as ``name`` (a dict, or a
        painter.LazyFigures, which draws each when it is first read).
    replay_html: Meshcat's self-contained replay, or None.
    options: the job's options dataclass as it ran, or None.
    """

    columns: dict
    metrics: dict
    figures: dict = dataclasses.field(default_factory=dict)
    replay_html: str | None = None
    options: object = None

    @property
    def fell(self) -> bool:
        return bool(self.metrics.get("fell", False))


def write_walk_result(out: Path, result: WalkResult, painter: Painter | None = None):
    """Writes the result into the folder ``out``, replacing it whole; its
    figures are drawn by ``painter`` if given, while the rest is written."""
    with staged_folder(out) as stage:
        save_figures(result.figures, stage, painter)
        try:
            write_csv(stage / "log.csv", result.columns)
            if result.replay_html is not None:
                write_text(stage / "replay.html", result.replay_html)
            if result.options is not None:
                write_text(stage / OPTIONS_FILE, options_text(result.options))
            write_json(stage / "metrics.json", result.metrics)
        except BaseException:
            if painter is not None:
                painter.close()  # before the staged folder is removed
            raise
        if painter is not None:
            painter.wait()


def com_and_velocity(plant, context):
    """The whole-body CoM position and velocity in the world (m, m/s)."""
    return (
        plant.CalcCenterOfMassPositionInWorld(context),
        plant.CalcCenterOfMassTranslationalVelocityInWorld(context),
    )


def run_with_progress(simulator: Simulator, end_time: float, label: str, quiet=False):
    """Advances to ``end_time`` in slices, showing the simulated time, the
    wall time and an ETA on one line (``progress.ProgressLine``); stops early
    when the diagram ends the simulation (a FallDetector does when the robot
    falls), or when the plant's solver fails (a robot thrown about: the
    caller counts it as a fall at the time returned). Returns (simulated
    time, wall s)."""
    progress = ProgressLine(label, quiet=quiet)
    slices = np.linspace(0.0, end_time, 21)[1:]
    try:
        for t in slices:
            try:
                status = simulator.AdvanceTo(t)
            except RuntimeError as e:
                now = simulator.get_context().get_time()
                progress.finish(f"the simulation failed at {now:.3f} s: {e}")
                return now, progress.elapsed
            now = simulator.get_context().get_time()
            progress.update(f"{now:6.2f} / {end_time:.2f} s simulated", now / end_time)
            if (
                status.reason()
                == SimulatorStatus.ReturnReason.kReachedTerminationCondition
            ):
                break
    except BaseException:
        now = simulator.get_context().get_time()
        progress.finish(f"stopped at {now:.2f} / {end_time:.2f} s simulated")
        raise
    now, wall = simulator.get_context().get_time(), progress.elapsed
    progress.finish(
        f"{now:.2f} / {end_time:.2f} s simulated in {wall:.1f} s"
        + (f" ({now / wall:.2f}x real time)" if wall > 0 else "")
    )
    return now, wall


def simulate_recorded(simulator, end_time, visualizer, meshcat, record, label, quiet):
    """Runs ``simulator`` to ``end_time`` (see run_with_progress), recording
    the Meshcat ``visualizer`` when ``record``. Returns (simulated time, wall
    s, the replay's self-contained HTML or None)."""
    record = record and visualizer is not None
    if record:
        visualizer.StartRecording(set_transforms_while_recording=False)
    simulated, wall = run_with_progress(simulator, end_time, label, quiet)
    if not record:
        return simulated, wall, None
    visualizer.StopRecording()
    visualizer.PublishRecording()
    return simulated, wall, meshcat.StaticHtml()
