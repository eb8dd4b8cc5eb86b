"""One logger for all the signals a job records.

A walk records a dozen signals at the control period. Each of Drake's
``VectorLogSink``s is a system the simulator visits at every plant step (its
next event, the notifications its input subscribes to), so a dozen of them
cost about a tenth of the humanoid walk's time. ``LogSignals`` stacks the
signals in one ``Multiplexer`` ("<name>_signals") into one logger
("<name>") and hands back each signal's rows; ``FindLogs`` reads them after
the run. A signal that is a function of time alone (a planned trajectory) is
not logged at all: it is evaluated at the log's sample times after the run,
the same numbers its ``TrajectorySource`` would have given the logger,
without a visit per step (3 % of planar10's walk for its six plan signals).
"""

import dataclasses

import numpy as np
from pydrake.systems.primitives import LogVectorOutput, Multiplexer


@dataclasses.dataclass(frozen=True)
class SignalSamples:
    """The samples of one signal, as Drake's VectorLog shows them."""

    times: np.ndarray
    rows: np.ndarray

    def sample_times(self) -> np.ndarray:
        """s, (n,)."""
        return self.times

    def data(self) -> np.ndarray:
        """(size, n), one column per sample."""
        return self.rows

    def num_samples(self) -> int:
        return len(self.times)


@dataclasses.dataclass(frozen=True)
class LoggedSignal:
    """Where one signal is in a LogSignals logger: its rows."""

    logger: object
    rows: slice

    def FindLog(self, context) -> SignalSamples:
        """The signal's samples in the root ``context``'s log."""
        log = self.logger.FindLog(context)
        return self.samples(log.sample_times(), log.data())

    def samples(self, times, data) -> SignalSamples:
        """The signal's samples in its logger's ``times`` and ``data``."""
        return SignalSamples(times, data[self.rows])


@dataclasses.dataclass(frozen=True)
class PlannedSignal:
    """A signal of time alone, evaluated at a logger's sample times."""

    logger: object
    trajectory: object

    def FindLog(self, context) -> SignalSamples:
        """The trajectory at the sample times of the root ``context``'s log."""
        return self.samples(self.logger.FindLog(context).sample_times())

    def samples(self, times, data=None) -> SignalSamples:
        """The trajectory at its logger's ``times`` (its ``data`` unused)."""
        return SignalSamples(times, self.trajectory.vector_values(times))


def LogSignals(
    builder, ports: dict, period: float, name="log", trajectories=None
) -> dict:
    """Logs the output ports ``ports`` (signal name -> vector port), one
    sample per ``period`` s, in one logger named ``name``, and the
    ``trajectories`` (signal name -> a pydrake Trajectory of time alone) at
    its sample times after the run. Returns signal name -> LoggedSignal or
    PlannedSignal."""
    sizes = [port.size() for port in ports.values()]
    signals = builder.AddNamedSystem(f"{name}_signals", Multiplexer(sizes))
    for i, port in enumerate(ports.values()):
        builder.Connect(port, signals.get_input_port(i))
    logger = LogVectorOutput(signals.get_output_port(), builder, period)
    logger.set_name(name)
    ends = np.cumsum(sizes)
    logs = {
        signal: LoggedSignal(logger, slice(int(end - size), int(end)))
        for signal, size, end in zip(ports, sizes, ends)
    }
    for signal, trajectory in (trajectories or {}).items():
        logs[signal] = PlannedSignal(logger, trajectory)
    return logs


def FindLogs(logs: dict, context) -> dict:
    """Signal name -> SignalSamples of the LoggedSignals and PlannedSignals
    ``logs`` in the root ``context``, each logger read once."""
    read = {}
    samples = {}
    for signal, logged in logs.items():
        key = id(logged.logger)
        if key not in read:
            log = logged.logger.FindLog(context)
            read[key] = (log.sample_times(), log.data())
        samples[signal] = logged.samples(*read[key])
    return samples
