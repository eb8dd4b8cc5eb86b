"""Progress of the long commands, on one line of the terminal.

On a terminal the line is rewritten in place (``\\r``) and ends with a
newline, or is wiped, when the work is done; into a file or a pipe, where a
``\\r`` would pile up, it prints a plain line at each quarter of the work.
"""

import sys
import time


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 9.95:
        return f"{seconds:.1f} s"
    if seconds < 59.5:
        return f"{seconds:.0f} s"
    minutes, seconds = divmod(round(seconds), 60)
    return f"{minutes} min {seconds:02d} s"


class ProgressLine:
    """One progress line for a piece of work whose done fraction is known.

    Args:
        label: what is running, at the start of the line.
        stream: where to write; standard output if None.
        quiet: write nothing.
    """

    def __init__(self, label: str, stream=None, quiet: bool = False):
        self.label = label
        self.stream = stream or sys.stdout
        self.quiet = quiet
        self.start = time.perf_counter()
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._width = 0
        self._next_quarter = 0.25

    @property
    def elapsed(self) -> float:
        """Wall-clock seconds since the line was made."""
        return time.perf_counter() - self.start

    def update(self, text: str, fraction: float) -> None:
        """Shows ``label: text, E elapsed, ETA R`` with R extrapolated from
        the ``fraction`` (0 to 1) of the work done so far."""
        if self.quiet:
            return
        elapsed = self.elapsed
        line = f"{self.label}: {text}, {_duration(elapsed)} elapsed"
        if 0.0 < fraction < 1.0:
            line += f", ETA {_duration(elapsed * (1.0 - fraction) / fraction)}"
        if self._tty:
            self._write("\r" + line.ljust(self._width))
            self._width = len(line)
        elif self._next_quarter - 1e-9 <= fraction < 1.0:
            self._write(line + "\n")
            while self._next_quarter - 1e-9 <= fraction:
                self._next_quarter += 0.25

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()

    def finish(self, text: str | None = None) -> None:
        """Ends the line: replaces it with ``label: text`` and a newline, or
        wipes it when ``text`` is None."""
        if self.quiet:
            return
        if self._tty:
            self._write("\r" + " " * self._width + "\r")
        if text is not None:
            self._write(f"{self.label}: {text}\n")
        self._width = 0


def run_steps(steps, stream=None, quiet: bool = False):
    """Runs ``steps``, (description, function) pairs, printing one line per
    step, ``[i/n] description ... 3 s`` (the time on the same line once the
    step ends). Returns the functions' results in order."""
    stream = stream or sys.stdout
    results = []
    for i, (description, function) in enumerate(steps, start=1):
        if not quiet:
            stream.write(f"[{i}/{len(steps)}] {description} ... ")
            stream.flush()
        start = time.perf_counter()
        results.append(function())
        if not quiet:
            stream.write(f"{_duration(time.perf_counter() - start)}\n")
            stream.flush()
    return results


class StudyProgress:
    """The progress bar of a study (tqdm): runs done of the total, with the
    falls, the errors, the runs running now and an ETA.

    Args:
        name: the study's name, at the start of the bar.
        total: the runs expected (a margin search adds its most with
            ``expect`` and takes back what it did not need).
        quiet: show nothing.
    """

    def __init__(self, name: str, total: int, quiet: bool = False):
        from tqdm.auto import tqdm

        self.fell = self.errors = self.busy = 0
        self._bar = tqdm(
            total=total, desc=name, unit="run", disable=quiet, dynamic_ncols=True
        )

    def expect(self, runs: int) -> None:
        self._bar.total += runs
        self._bar.refresh()

    def ran(self, row: dict) -> None:
        """A run finished (or was found finished) with this table row."""
        status = row["status"]
        self.fell += status == "fell"
        self.errors += status.startswith("error")
        self._bar.update(1)
        self._show()

    def running(self, count: int) -> None:
        if count != self.busy:
            self.busy = count
            self._show()

    def _show(self) -> None:
        self._bar.set_postfix_str(
            f"fell {self.fell}, errors {self.errors}, running {self.busy}"
        )

    def close(self) -> None:
        self._bar.close()
