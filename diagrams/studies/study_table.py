"""A study's table: one row per run, written as it goes.

Each run's results folder ``runs/KEY/`` holds its metrics.json, options.yaml
and a walk's scenario.yaml (``zmpwalk walk scenario.yaml --options
options.yaml`` replays it), log.csv and ``run.json``, the row;
it is written whole (``results.staged_folder``) when the run's outcome
arrives, so a folder with a run.json is a finished run, which a resumed
study does not run again. ``table.csv`` and ``table.parquet`` are rewritten
from the rows (each file replaced whole) as runs finish.

A row: ``key``, ``status`` (``ok``, ``fell``, ``error: ...``), ``survived``,
the parameters (by path), ``seed``, ``zmpwalk_version``, ``run_time_s``
(the task's wall time), ``worker``, then every metric of metrics.json,
flattened (``com_offset_m[0]``, ``zmp_x_range_m[1]``); a metric named like
an earlier column is dropped when equal to it, else prefixed ``metrics.``.
"""

import json
import os
from pathlib import Path

from zmpwalk.diagrams.results.folders import staged_folder, write_json, write_text
from zmpwalk.diagrams.studies.study_jobs import RunOutcome, RunSpec, survived

RUNS = "runs"
RUN_FILE = "run.json"
TABLE_CSV = "table.csv"
TABLE_PARQUET = "table.parquet"
MARGINS_CSV = "margins.csv"


def flatten(value, prefix: str, out: dict) -> dict:
    """Scalars of nested lists and dicts as ``prefix[i]`` / ``prefix.name``."""
    if isinstance(value, dict):
        for k, v in value.items():
            flatten(v, f"{prefix}.{k}" if prefix else k, out)
    elif isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            flatten(v, f"{prefix}[{i}]", out)
    else:
        out[prefix] = value
    return out


def make_row(spec: RunSpec, outcome: RunOutcome, version: str) -> dict:
    """The table row of a run."""
    from pydrake.common.yaml import yaml_load

    parameters = dict(spec.parameters)
    options = yaml_load(data=spec.options_text)
    row = {
        "key": spec.key,
        "status": outcome.status,
        "survived": survived(outcome.status, outcome.metrics, spec.final_tolerance),
        **parameters,
        "seed": options.get("seed"),
        "zmpwalk_version": version,
        "run_time_s": outcome.run_time_s,
        "worker": outcome.worker,
    }
    for name, value in flatten(outcome.metrics, "", {}).items():
        if name in row:
            if row[name] == value:
                continue
            name = f"metrics.{name}"
        row[name] = value
    return row


def run_folder(out: Path, key: str) -> Path:
    return Path(out) / RUNS / key


def write_run(out: Path, spec: RunSpec, outcome: RunOutcome, row: dict) -> None:
    """Writes the run's folder whole: its files and run.json."""
    with staged_folder(run_folder(out, spec.key)) as stage:
        for name, content in outcome.files.items():
            if isinstance(content, bytes):
                (stage / name).write_bytes(content)
            else:
                write_text(stage / name, content)
        write_json(stage / RUN_FILE, row)


def finished_row(out: Path, key: str) -> dict | None:
    """The row of a finished run of ``key`` in ``out``, or None."""
    path = run_folder(out, key) / RUN_FILE
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def replace_whole(path: Path, write) -> None:
    """Writes ``path`` through ``write(temporary)`` and a rename, so a reader
    sees the old file or the new one, never a part."""
    temporary = path.with_name(f".{path.name}.partial")
    write(temporary)
    os.replace(temporary, path)


def table_frame(rows: list[dict]):
    """The rows as a pandas DataFrame (columns in order of appearance)."""
    import pandas as pd

    columns = list(dict.fromkeys(name for row in rows for name in row))
    return pd.DataFrame(rows, columns=columns)


def write_table(out: Path, rows: list[dict], name: str = "table") -> None:
    """``NAME.csv`` and ``NAME.parquet`` of the rows, each replaced whole."""
    import pyarrow

    frame = table_frame(rows)
    out = Path(out)
    replace_whole(out / f"{name}.csv", lambda p: frame.to_csv(p, index=False))
    for column in frame.columns:  # mixed types (a parameter's values) as text
        if frame[column].dtype == object:
            try:
                pyarrow.array(frame[column])
            except (pyarrow.ArrowInvalid, pyarrow.ArrowTypeError):
                frame[column] = frame[column].map(
                    lambda v: None if v is None else str(v)
                )
    replace_whole(out / f"{name}.parquet", lambda p: frame.to_parquet(p, index=False))
