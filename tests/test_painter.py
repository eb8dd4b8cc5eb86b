"""Figures drawn when first read, or in a second process
(zmpwalk.diagrams.results.painter): the same file either way, the second process's
errors raised in the first, and the results folder still written whole."""

from functools import partial

import numpy as np
import pytest
from matplotlib.figure import Figure

from zmpwalk.diagrams.results import walk_result
from zmpwalk.diagrams.results.humanoid_plots import walk_figure
from zmpwalk.diagrams.results.painter import LazyFigures, Painter, save_figures
from zmpwalk.diagrams.results.walk_result import WalkResult, write_walk_result
from zmpwalk.systems.planning.scenario import load_scenario
from zmpwalk.systems.planning.zmp_reference import ZmpReference


def _recipe():
    """A walk figure's recipe on a synthetic log (plain data, so that it
    pickles)."""
    t = np.arange(0.0, 3.0, 0.005)
    columns = {"t": t, "zmp_valid": np.ones(len(t))}
    for i, axis in enumerate("xy"):
        for name in ("zmp_ref", "zmp_meas", "com"):
            columns[f"{name}_{axis}"] = 0.01 * np.sin(t + i)
        columns[f"support_min_{axis}"] = np.full(len(t), -0.1)
        columns[f"support_max_{axis}"] = np.full(len(t), 0.1)
    for name in ("roll", "pitch"):
        columns[f"trunk_{name}"] = columns[f"trunk_{name}_est"] = 1e-3 * np.cos(t)
    schedule = ZmpReference.FromScenario(load_scenario("kaynov-ten-steps")).schedule
    return partial(walk_figure, columns, schedule, "synthetic", None, 1.0)


def test_lazy_figures_draw_each_once_when_read():
    """A recipe is drawn at its first read and kept; a Figure given as is
    stays; the names keep their order."""
    calls = []

    def draw():
        calls.append(1)
        return Figure()

    given = Figure()
    figures = LazyFigures({"a.png": draw, "b.png": given})
    assert list(figures) == ["a.png", "b.png"] and calls == []
    assert figures.recipe("a.png") is draw and figures.recipe("b.png") is None
    first = figures["a.png"]
    assert figures["a.png"] is first and calls == [1]
    assert figures["b.png"] is given and figures.recipe("a.png") is None


def test_the_painter_writes_the_same_file_as_this_process(tmp_path):
    """A figure drawn by the Painter's process is byte for byte the one
    drawn here."""
    recipe = _recipe()
    save_figures(LazyFigures({"here.png": recipe}), tmp_path)
    with Painter() as painter:
        save_figures(LazyFigures({"there.png": recipe}), tmp_path, painter)
        painter.wait()
    here, there = (tmp_path / n for n in ("here.png", "there.png"))
    assert here.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert there.read_bytes() == here.read_bytes()


def test_an_error_in_the_painter_is_raised_here_and_no_folder_is_left(tmp_path):
    """A recipe that fails in the second process raises its error in this
    one; the results folder is then not written (and nothing half-written
    is left beside it)."""
    out = tmp_path / "walk"
    result = WalkResult(
        columns={"t": [0.0]},
        metrics={"fell": False},
        figures=LazyFigures({"walk.png": partial(int, "not a figure")}),
    )
    with Painter() as painter, pytest.raises(ValueError, match="not a figure"):
        write_walk_result(out, result, painter)
    assert list(tmp_path.iterdir()) == []


def test_an_error_here_stops_the_painter_and_leaves_no_folder(tmp_path, monkeypatch):
    """An error in this process while the painter draws (here, the log's
    file) stops the painter before the staged folder is removed: no results
    folder and no staged folder are left, and the error is this one."""

    def fail(path, columns):
        raise OSError("disk full")

    monkeypatch.setattr(walk_result, "write_csv", fail)
    result = WalkResult(
        columns={"t": [0.0]},
        metrics={"fell": False},
        figures=LazyFigures({"walk.png": _recipe()}),
    )
    with Painter() as painter, pytest.raises(OSError, match="disk full"):
        walk_result.write_walk_result(tmp_path / "walk", result, painter)
    assert list(tmp_path.iterdir()) == []
