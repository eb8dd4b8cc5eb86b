"""Results folders (zmpwalk.diagrams.results.folders): the default names, the staged
write that replaces a folder whole, and the number format of the tables."""

import csv
import io
import json

import numpy as np
import pytest

from zmpwalk.diagrams.results import folders as results
from zmpwalk.diagrams.results.folders import (
    ResultsFolderError,
    csv_text,
    results_folder_name,
    significant,
    staged_folder,
)
from zmpwalk.diagrams.results.walk_result import WalkResult, write_walk_result


def test_folder_name_lists_what_differs_from_the_defaults():
    """Subjects always; a setting only when it differs from its default: a
    switch by its flag, a value as flag-value (floats in shortest form, a
    sequence joined by commas); a default of None always differs."""
    assert results_folder_name("walk", "humanoid", "kaynov-ten-steps") == (
        "walk-humanoid-kaynov-ten-steps"
    )
    settings = [
        ("no-stabilizer", True, False),
        ("no-zmp-control", False, False),
        ("com-offset", (0.03, 0.0), (0.02, 0.0)),
        ("payload", 0.0, 0.0),
        ("seed", 3, 0),
        ("amplitude-deg", 5.0, None),
    ]
    assert results_folder_name("walk", "humanoid", "k", settings=settings) == (
        "walk-humanoid-k-no-stabilizer-com-offset-0.03,0-seed-3-amplitude-deg-5"
    )


def test_folder_name_is_one_path_component():
    """A scenario name with a slash or a space cannot make a nested or
    awkward folder: such characters become underscores."""
    assert results_folder_name("pattern", "../my walk", "preview") == (
        "pattern-.._my_walk-preview"
    )


def _result(**figures):
    return WalkResult(
        columns={"t": [0.0, 0.005], "x": [1.0, 2.0]},
        metrics={"fell": False, "run": figures.pop("run", 1)},
        figures=figures,
        replay_html="<html></html>",
    )


class _Figure:
    """Stands for a matplotlib figure: savefig writes a few bytes, or
    raises ``error`` after writing half a file."""

    def __init__(self, text, error=None):
        self.text, self.error = text, error

    def savefig(self, path, dpi, format):
        with open(path, "w") as f:
            f.write(self.text[: len(self.text) // 2] if self.error else self.text)
        if self.error:
            raise self.error


@pytest.mark.parametrize("error", [RuntimeError("disk full"), KeyboardInterrupt()])
def test_interrupted_write_keeps_the_old_folder_whole(tmp_path, error):
    """An exception (or Ctrl-C) in the middle of writing a run leaves the
    previous run's folder exactly as it was, complete, and no temporary
    folder beside it."""
    out = tmp_path / "walk-humanoid-x"
    write_walk_result(out, _result(**{"walk.png": _Figure("old figure")}))
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    assert set(before) == {"log.csv", "walk.png", "replay.html", "metrics.json"}

    new = _result(run=2, **{"walk.png": _Figure("new figure", error=error)})
    with pytest.raises(type(error)):
        write_walk_result(out, new)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir()] == [out.name]


def test_a_new_run_replaces_the_whole_folder(tmp_path):
    """A completed run replaces the old folder: a file of the old run that
    the new one does not write is gone (no mix of two runs), and no
    temporary folder remains."""
    out = tmp_path / "run"
    write_walk_result(out, _result(**{"walk.png": _Figure("old")}))
    write_walk_result(out, _result(run=2))
    assert sorted(p.name for p in out.iterdir()) == [
        "log.csv",
        "metrics.json",
        "replay.html",
    ]
    assert json.loads((out / "metrics.json").read_text())["run"] == 2
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def test_a_folder_of_other_files_is_never_replaced(tmp_path):
    """--out pointed at a folder holding anything but zmpwalk's result files
    is refused before writing, and the folder is left alone."""
    out = tmp_path / "notes"
    out.mkdir()
    (out / "metrics.json").write_text("{}")
    (out / "thesis.tex").write_text("mine")
    with pytest.raises(ResultsFolderError, match="thesis.tex"):
        write_walk_result(out, _result())
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json", "thesis.tex"]
    assert [p.name for p in tmp_path.iterdir()] == ["notes"]


def test_a_job_file_must_be_a_known_result_file(tmp_path):
    """A job writing a file not in RESULT_FILES fails at once (a folder with
    it could not be replaced later), and its folder is not written."""
    with pytest.raises(RuntimeError, match="RESULT_FILES"):
        with staged_folder(tmp_path / "run") as stage:
            (stage / "surprise.txt").write_text("x")
    assert list(tmp_path.iterdir()) == []
    assert "metrics.json" in results.RESULT_FILES


@pytest.mark.parametrize(
    "value, text",
    [
        (1.7123e-10, "1.712e-10"),
        (0.0208553, "0.02086"),
        (80.485935, "80.49"),
        (1231.231, "1231"),
        (0.0, "0"),
    ],
)
def test_significant_shows_small_values(value, text):
    """Four significant digits, so 1.7e-10 mm does not print as 0.000000."""
    assert significant(value) == text


def test_csv_text_is_what_csv_writer_writes():
    """csv_text writes byte for byte what csv.writer writes for the same
    rows: floats (repr, shortest round trip), ints, bools, strings that need
    quoting (a comma, a quote), None and empty strings."""
    rng = np.random.default_rng(2)
    n = 50
    columns = {
        "t": 0.005 * np.arange(n),
        "x": rng.normal(size=n) * 10.0 ** rng.integers(-12, 12, n),
        "count": np.arange(n),
        "valid": rng.uniform(size=n) > 0.5,
        "phase": rng.choice(["double", "single, right", 'a "quoted" one', ""], n),
        "note": np.array([None if k % 3 else "ok" for k in range(n)], dtype=object),
    }
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(list(columns))
    writer.writerows(zip(*(np.asarray(c).tolist() for c in columns.values())))
    assert csv_text(columns) == buffer.getvalue()
