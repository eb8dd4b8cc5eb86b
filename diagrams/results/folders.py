"""Results folders: their default names, and writing them whole.

A job's files are written into a hidden temporary sibling of the results
folder, which is renamed into place once every file is there: an interrupted
run leaves the previous folder as it was, never a mix of two runs. An old
folder is replaced only if it holds zmpwalk's result files and nothing else,
so ``--out`` pointed at a folder of one's own cannot delete it.
"""

import contextlib
import csv
import io
import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

# Every file name a job writes; a folder holding only these is a results
# folder that a new run of the same name may replace.
# Where a run writes when it is given no --out: results/ + its folder name.
RESULTS_ROOT = Path("results")
RESULT_FILES = frozenset(
    {
        "log.csv",
        "metrics.json",
        "walk.png",
        "balance.png",
        "replay.html",
        "options.yaml",
        "pattern.csv",
        "pattern.png",
        "compare.csv",
        "compare.png",
        "bench.json",
        "report.txt",
        "robot.png",
        "bench.md",
        "run.json",
        "scenario.yaml",
    }
)
_SAFE_CHARACTERS = frozenset(
    "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789.,+-_"
)


class ResultsFolderError(ValueError):
    """A results folder that cannot be written; one line for the user."""


def results_folder_name(command: str, *subjects: str, settings=()) -> str:
    """The default folder name of a run: ``command-subject-...`` followed by
    each setting that differs from its default.

    Args:
        command: the subcommand (``walk``, ``pattern``...).
        subjects: what it runs on, always named (robot, scenario, method).
        settings: (flag, value, default) triples, in the order of the
            command line. A switch (value True, default False) adds ``flag``;
            any other value that differs adds ``flag-value`` (a sequence as
            ``a,b``, a float in its shortest form). A default of None
            (a required option) always differs.
    """
    parts = [command, *subjects]
    for flag, value, default in settings:
        if value == default:
            continue
        parts.append(flag if value is True else f"{flag}-{_setting_text(value)}")
    name = "-".join(str(p) for p in parts)
    return "".join(c if c in _SAFE_CHARACTERS else "_" for c in name)


def _setting_text(value) -> str:
    if isinstance(value, (tuple, list)):
        return ",".join(_setting_text(v) for v in value)
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


def check_replaceable(out: Path) -> None:
    """Raises ResultsFolderError unless ``out`` is absent or a results
    folder (only RESULT_FILES in it)."""
    out = Path(out)
    if not out.exists():
        return
    if not out.is_dir():
        raise ResultsFolderError(f"{out}: exists and is not a folder")
    foreign = sorted(
        p.name for p in out.iterdir() if p.name not in RESULT_FILES or p.is_dir()
    )
    if foreign:
        shown = ", ".join(foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise ResultsFolderError(
            f"{out}: holds files that are not zmpwalk results ({shown}); "
            "give --out a new folder"
        )


@contextlib.contextmanager
def staged_folder(out: Path):
    """Yields a new empty temporary folder beside ``out``; when the block
    ends without an exception, renames it to ``out`` (replacing an old
    results folder there); on an exception, removes it and leaves ``out``
    as it was."""
    out = Path(os.path.abspath(out))  # "." or "a/.." have a name and a parent.
    check_replaceable(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging-", dir=out.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(stage, 0o777 & ~umask)  # mkdtemp makes 0700; give the usual mode.
    try:
        yield stage
        unknown = sorted(p.name for p in stage.iterdir() if p.name not in RESULT_FILES)
        if unknown:  # A job's new file must be listed, or its folder is kept.
            raise RuntimeError(f"results.RESULT_FILES lacks {unknown}")
        _move_into_place(stage, out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


def _move_into_place(stage: Path, out: Path) -> None:
    if not out.exists():
        os.rename(stage, out)
        return
    check_replaceable(out)
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
    os.rename(out, old / out.name)
    try:
        os.rename(stage, out)
    except BaseException:
        os.rename(old / out.name, out)
        old.rmdir()
        raise
    shutil.rmtree(old)


def write_text(path: Path, text: str) -> None:
    Path(path).write_text(text)


def write_json(path: Path, data: dict) -> None:
    write_text(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def write_csv(path: Path, columns: dict[str, np.ndarray]) -> None:
    """One column per entry; numbers with full precision, strings as they are."""
    write_text(path, csv_text(columns))


def csv_text(columns: dict[str, np.ndarray]) -> str:
    """The text ``write_csv`` writes, as ``csv.writer`` writes it: a header
    of the names, then one line per row, numbers in their shortest
    round-trip form (repr), strings quoted where they need it, None empty."""
    names = list(columns)
    values = [np.asarray(columns[n]) for n in names]
    # One %-format per line, and each distinct string quoted once: the float
    # reprs are the cost, not csv.writer's checks of every value.
    line = ",".join("%s" if v.dtype.kind in "OSU" else "%r" for v in values) + "\n"
    cells = [_csv_cells(v) if v.dtype.kind in "OSU" else v.tolist() for v in values]
    return _csv_line(names) + "".join(line % row for row in zip(*cells))


def _csv_line(row) -> str:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="\n").writerow(row)
    return buffer.getvalue()


def _csv_cells(column: np.ndarray) -> list[str]:
    """The cells of a column of strings (or None), as csv.writer writes them."""
    # Alone on a line, None and "" would be quoted (a line of one empty
    # field); among other fields they are written as nothing.
    text = {
        v: "" if v is None or v == "" else _csv_line([v])[:-1]
        for v in set(column.tolist())
    }
    return [text[v] for v in column.tolist()]


def write_table_csv(path: Path, rows: list[dict]) -> None:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text(path, buffer.getvalue())


def save_figure(figure, path, format=None) -> None:
    """Writes ``figure`` at 120 dpi into the file ``path`` (a path, its
    format from its suffix, or a binary file object and its ``format``)."""
    if format is None:
        format = Path(path).suffix.lstrip(".")
    figure.savefig(path, dpi=120, format=format)


def significant(value: float, digits: int = 4) -> str:
    """``value`` to ``digits`` significant digits, in exponent form when it
    is very small or large: 1.7e-10, 0.02086, 1231 (tables and messages,
    where a fixed number of decimals would print 1.7e-10 as 0.000000)."""
    return f"{value:.{digits}g}"
