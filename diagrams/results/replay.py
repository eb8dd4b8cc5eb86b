"""Meshcat for the walks: the private recorder of ``replay.html``, and the
live viewer of ``--meshcat``.

Drake 1.51 has no Meshcat without a server (``MeshcatParams`` holds host,
port, web_url_pattern, initial_properties, show_stats_plot and
realtime_rate_period, none of which turns the server off), so the recorder
listens on a free localhost port that no one is told of: its start-up log
line ("Meshcat listening for connections at ...") is held back.
"""

import contextlib
import logging
import sys

from pydrake.geometry import Meshcat, MeshcatParams


@contextlib.contextmanager
def _drake_log_level(level: int):
    """Raises the level of Drake's Python logger (where pydrake sends the
    C++ log) within the block."""
    logger = logging.getLogger("drake")
    old = logger.level
    logger.setLevel(max(level, logger.getEffectiveLevel()))
    try:
        yield
    finally:
        logger.setLevel(old)


def replay_recorder() -> Meshcat:
    """A Meshcat on a free localhost port, only to record the replay; made
    without Drake's log line announcing its URL."""
    with _drake_log_level(logging.WARNING):
        return Meshcat(MeshcatParams(host="localhost", port=0))


def start_live_meshcat(stream=None) -> Meshcat:
    """The ``--meshcat`` viewer, on Drake's usual port (7000 or the next
    free one); prints its URL to ``stream`` (standard output if None)."""
    with _drake_log_level(logging.WARNING):
        meshcat = Meshcat(MeshcatParams())
    print(f"Meshcat: open {meshcat.web_url()} in a browser", file=stream, flush=True)
    return meshcat


def serve_until_enter(meshcat: Meshcat, stdin=None, stream=None) -> None:
    """Keeps ``meshcat`` serving until the user presses Enter or Ctrl-C.
    Returns at once when ``stdin`` (standard input if None) is not a
    terminal: no one is there to press it (tests, pipes, CI)."""
    stdin = stdin or sys.stdin
    if not stdin.isatty():
        return
    print(
        f"Meshcat still serving at {meshcat.web_url()}; press Enter or Ctrl-C to quit",
        file=stream,
        flush=True,
    )
    with contextlib.suppress(KeyboardInterrupt, EOFError):
        stdin.readline()
