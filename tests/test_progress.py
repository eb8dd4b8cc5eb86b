"""The progress line of the long commands (zmpwalk.diagrams.results.progress) and of
the walks (walk_result.run_with_progress). Time is a fake clock here: no
assertion depends on how fast the machine is."""

import io

import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus
from pydrake.systems.primitives import ConstantVectorSource

from zmpwalk.diagrams.results import progress
from zmpwalk.diagrams.results.progress import ProgressLine, run_steps
from zmpwalk.diagrams.results.walk_result import run_with_progress


class _Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.fixture
def clock(monkeypatch):
    """A fake perf_counter: advance it with clock.now = ..."""

    class Clock:
        now = 100.0

    monkeypatch.setattr(progress.time, "perf_counter", lambda: Clock.now)
    return Clock


def test_eta_extrapolates_the_elapsed_time(clock):
    """A quarter done in 10 s leaves 30 s: the line shows the elapsed time and
    ETA = elapsed (1 - f) / f; on a terminal it is rewritten in place and the
    finished line ends with a newline, no stale characters left."""
    stream = _Terminal()
    line = ProgressLine("walk", stream=stream)
    clock.now += 10.0
    line.update("3.93 / 15.70 s simulated", 0.25)
    assert stream.getvalue() == (
        "\rwalk: 3.93 / 15.70 s simulated, 10 s elapsed, ETA 30 s"
    )
    clock.now += 110.0
    line.update("7.85 / 15.70 s simulated", 0.5)
    assert stream.getvalue().endswith("2 min 00 s elapsed, ETA 2 min 00 s")
    line.finish("done")
    text = stream.getvalue()
    assert text.endswith("\rwalk: done\n")
    wiped = text.split("\r")[-2]
    assert wiped.strip() == "" and len(wiped) >= len("walk: 7.85 / 15.70 s simulated")


def test_into_a_file_it_prints_whole_lines_at_each_quarter(clock):
    """Without a terminal no carriage return piles up: one plain line per
    quarter of the work (floating-point fractions included), then the end."""
    stream = io.StringIO()
    line = ProgressLine("walk", stream=stream)
    for i in range(1, 21):
        clock.now += 1.0
        line.update(f"step {i}", i * 0.05)  # 0.75 is 15 * 0.05 = 0.7500000000000001
    line.finish("done")
    lines = stream.getvalue().splitlines()
    assert "\r" not in stream.getvalue()
    assert [ln.split(",")[0] for ln in lines] == [
        "walk: step 5",
        "walk: step 10",
        "walk: step 15",
        "walk: done",
    ]


def test_quiet_writes_nothing():
    """quiet=True: no output at all."""
    stream = _Terminal()
    line = ProgressLine("walk", stream=stream, quiet=True)
    line.update("x", 0.5)
    line.finish("done")
    assert stream.getvalue() == ""


def test_run_steps_prints_one_line_per_step(clock):
    """Each step's line names it as it starts and gets its time when it ends;
    the results come back in order."""
    stream = io.StringIO()

    def slow(value, seconds):
        def run():
            clock.now += seconds
            return value

        return run

    values = run_steps([("first", slow(1, 2.0)), ("second", slow(2, 75.0))], stream)
    assert values == [1, 2]
    assert stream.getvalue() == "[1/2] first ... 2.0 s\n[2/2] second ... 1 min 15 s\n"


def test_run_with_progress_ends_its_line_and_stops_at_termination(clock, capsys):
    """The walk's progress: the simulated time reaches the end, the wall time
    returned is the clock's time over the run (here 4 s of it per simulated
    s), the line ends with a newline and the real-time factor; a monitor's
    termination stops the run early."""
    simulator = Simulator(ConstantVectorSource([0.0]))
    start = clock.now

    def tick(context):
        clock.now = start + 4.0 * context.get_time()
        return EventStatus.Succeeded()

    simulator.set_monitor(tick)
    simulated, wall = run_with_progress(simulator, 2.0, "test")
    assert simulated == pytest.approx(2.0, abs=1e-12)
    assert wall == pytest.approx(8.0, abs=1e-9)
    out = capsys.readouterr().out
    assert out.endswith("test: 2.00 / 2.00 s simulated in 8.0 s (0.25x real time)\n")

    simulator = Simulator(ConstantVectorSource([0.0]))
    simulator.set_monitor(
        lambda context: (
            EventStatus.ReachedTermination(None, "stop")
            if context.get_time() >= 0.5
            else EventStatus.Succeeded()
        )
    )
    simulated, _ = run_with_progress(simulator, 2.0, "test", quiet=True)
    assert simulated < 2.0
    assert capsys.readouterr().out == ""


def test_study_progress_counts_runs_falls_errors_and_running(capsys):
    """The study's bar: the total grows with a margin search's most runs and
    shrinks by what it did not need; three finished runs (ok, fell, error)
    are 3 done, 1 fell, 1 error; the running count shows on the bar (in
    stderr), and quiet shows nothing."""
    bar = progress.StudyProgress("s", 3)
    bar.expect(4)
    bar.expect(-2)
    for status in ("ok", "fell", "error: RuntimeError: x"):
        bar.ran({"status": status})
    bar.running(2)
    assert (bar._bar.n, bar._bar.total, bar.fell, bar.errors) == (3, 5, 1, 1)
    bar.close()
    err = capsys.readouterr().err
    assert "3/5" in err and "fell 1, errors 1, running 2" in err
    quiet = progress.StudyProgress("s", 1, quiet=True)
    quiet.ran({"status": "ok"})
    quiet.close()
    assert capsys.readouterr().err == ""
