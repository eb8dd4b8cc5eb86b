"""Tests of the one logger for a job's signals (zmpwalk.diagrams.results.signal_log)."""

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from zmpwalk.diagrams.results.signal_log import FindLogs, LogSignals


def test_one_logger_holds_what_a_logger_per_signal_would():
    """Three signals of sizes 1, 3 and 2 logged every 5 ms in one logger:
    each signal's samples (times and rows) equal those of a VectorLogSink
    of its own, read all at once (FindLogs) or one by one (FindLog)."""
    times = np.linspace(0.0, 1.0, 11)
    rng = np.random.default_rng(0)
    builder = DiagramBuilder()
    ports = {
        name: builder.AddSystem(
            TrajectorySource(
                PiecewisePolynomial.FirstOrderHold(times, rng.random((size, 11)))
            )
        ).get_output_port()
        for name, size in (("a", 1), ("b", 3), ("c", 2))
    }
    logs = LogSignals(builder, ports, 0.005)
    own = {name: LogVectorOutput(port, builder, 0.005) for name, port in ports.items()}
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(1.0)
    root = simulator.get_context()
    found = FindLogs(logs, root)
    assert list(found) == ["a", "b", "c"]
    for name, logger in own.items():
        expected = logger.FindLog(root)
        for samples in (found[name], logs[name].FindLog(root)):
            np.testing.assert_array_equal(
                samples.sample_times(), expected.sample_times()
            )
            np.testing.assert_array_equal(samples.data(), expected.data())
            assert samples.num_samples() == expected.num_samples() == 201


def test_a_signal_of_time_alone_is_what_its_logged_source_gives():
    """A trajectory handed to LogSignals, evaluated at the log's times after
    the run, equals its TrajectorySource logged every 5 ms, bit for bit,
    and is listed after the logged ports."""
    times = np.linspace(0.0, 1.0, 11)
    trajectory = PiecewisePolynomial.FirstOrderHold(
        times, np.random.default_rng(1).random((2, 11))
    )
    builder = DiagramBuilder()
    state = builder.AddSystem(
        TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, times[None]))
    )
    logs = LogSignals(
        builder, {"s": state.get_output_port()}, 0.005, trajectories={"p": trajectory}
    )
    source = builder.AddSystem(TrajectorySource(trajectory))
    logger = LogVectorOutput(source.get_output_port(), builder, 0.005)
    simulator = Simulator(builder.Build())
    simulator.AdvanceTo(1.0)
    root = simulator.get_context()
    found = FindLogs(logs, root)
    assert list(found) == ["s", "p"]
    expected = logger.FindLog(root)
    for samples in (found["p"], logs["p"].FindLog(root)):
        np.testing.assert_array_equal(samples.sample_times(), expected.sample_times())
        np.testing.assert_array_equal(samples.data(), expected.data())
