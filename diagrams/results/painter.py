"""A job's figures: drawn when first read, or drawn by a second process.

A walk's figure costs about 0.7 s, more than the rest of its post-run work:
matplotlib's import (0.3 s), its first drawing, which loads the fonts and
fills matplotlib's caches (0.2 s), and the drawing and PNG proper (0.2 s).

- ``LazyFigures`` holds each figure as its recipe, a ``functools.partial``
  of a drawing function, and draws it when it is first read: a library
  user reads Figures, as from a dict.
- ``Painter`` is a second process, started when a command starts. It
  imports matplotlib and draws a first figure while the main process builds
  and simulates; then it draws the job's figures from their recipes while
  the main process writes the other files. On a machine of two cores, all
  but the figure's own drawing (0.2 s, less the other files' writing)
  leaves the command's critical path.
"""

import socket
import subprocess
import sys
from collections.abc import Mapping
from multiprocessing.connection import Connection

from zmpwalk.diagrams.results.folders import save_figure


class LazyFigures(Mapping):
    """name -> matplotlib Figure, each drawn when it is first read.

    Args:
        figures: name -> a Figure, or a recipe (a callable of no argument
            that returns one; a ``functools.partial`` of module-level
            functions and plain data, to be drawn by a Painter).
    """

    def __init__(self, figures: Mapping):
        self._recipes = {n: f for n, f in figures.items() if callable(f)}
        self._drawn = {n: f for n, f in figures.items() if not callable(f)}
        self._names = list(figures)

    def __getitem__(self, name):
        if name not in self._drawn:
            self._drawn[name] = self._recipes[name]()
        return self._drawn[name]

    def __iter__(self):
        return iter(self._names)

    def __len__(self):
        return len(self._names)

    def recipe(self, name):
        """The recipe of ``name``, or None once it is drawn."""
        return None if name in self._drawn else self._recipes[name]


class Painter:
    """A second process that draws and writes figures (module docstring).

    Use it as a context manager: leaving the block ends the process, even
    in the middle of its work."""

    def __init__(self):
        # A fresh interpreter, not multiprocessing's: a fork would copy a
        # process that may hold threads, and multiprocessing's spawn imports
        # the main module again, which runs a script that has no
        # ``if __name__ == "__main__"``.
        # Its own session: Ctrl-C at the terminal is the main process's, which
        # then ends this one (and a main process that dies leaves it an end
        # of file, on which it exits).
        ours, theirs = socket.socketpair()
        with theirs:
            self._process = subprocess.Popen(
                [sys.executable, "-m", __name__, str(theirs.fileno())],
                pass_fds=[theirs.fileno()],
                start_new_session=True,
            )
        self._pipe = Connection(ours.detach())
        self._pending = 0

    def __enter__(self):
        return self

    def __exit__(self, *exception):
        self.close()

    def close(self):
        self._pipe.close()
        self._process.terminate()
        self._process.wait()

    def save(self, recipe, path) -> None:
        """Draws ``recipe`` into the file ``path``, in the second process;
        ``wait`` waits for it."""
        self._pipe.send((recipe, str(path)))
        self._pending += 1

    def wait(self) -> None:
        """Waits for every figure sent to ``save``; raises the first error
        of their drawing (or RuntimeError if the process died)."""
        error = None
        while self._pending:
            try:
                reply = self._pipe.recv()
            except EOFError:
                raise RuntimeError("the figure process ended unexpectedly") from None
            self._pending -= 1
            error = error or reply
        if error is not None:
            raise error


def save_figures(figures: Mapping, folder, painter: Painter | None = None) -> None:
    """Writes each of ``figures`` (name -> Figure, or a LazyFigures) into
    ``folder`` under its name. The figures still to draw go to ``painter``
    if given, and this returns before they are written: ``painter.wait()``
    waits for them."""
    for name in figures:
        recipe = figures.recipe(name) if isinstance(figures, LazyFigures) else None
        if painter is not None and recipe is not None:
            painter.save(recipe, folder / name)
        else:
            save_figure(figures[name], folder / name)


def _serve(pipe: Connection) -> None:
    """The second process: warms matplotlib up, then draws and writes each
    (recipe, path) it receives, replying None or the error."""
    _warm_up()
    while True:
        try:
            recipe, path = pipe.recv()
        except EOFError:
            return
        try:
            save_figure(recipe(), path)
        except Exception as e:  # noqa: BLE001 (the parent raises it)
            _send_error(pipe, e)
        else:
            pipe.send(None)


def _send_error(pipe: Connection, error: Exception) -> None:
    """Sends ``error``, or its type and text if it does not pickle."""
    try:
        pipe.send(error)
    except Exception:  # noqa: BLE001
        pipe.send(RuntimeError(f"{type(error).__name__}: {error}"))


def _warm_up() -> None:
    """Imports the walks' figure modules and draws a small figure with text,
    a legend and a shaded band into memory: the fonts and matplotlib's
    caches are then ready for the job's figure."""
    import io

    from zmpwalk.diagrams.results import humanoid_plots, walk_plots  # noqa: F401

    figure, axes = walk_plots.stacked_axes(4, 3, 2)
    for ax in axes:
        ax.axvspan(0.2, 0.4, color=walk_plots.DOUBLE_SUPPORT_COLOR, label="band")
        ax.plot([0.0, 1.0], [0.0, 1.0], "k:", label="line")
        ax.fill_between([0.0, 1.0], 0.0, 0.5, alpha=0.2, label="area")
        ax.set_ylabel("y (m)")
        ax.grid(True, alpha=0.3)
        walk_plots.legend_outside(ax)
    axes[0].set_title("warm-up")
    axes[-1].set_xlabel("t (s)")
    save_figure(figure, io.BytesIO(), "png")


if __name__ == "__main__":
    _serve(Connection(int(sys.argv[1])))
