"""A study's table (zmpwalk.diagrams.studies.study_table): rows from run outcomes,
their files, and the CSV and Parquet tables."""

import json

import pandas as pd

from zmpwalk.diagrams.studies.study_jobs import RunOutcome, RunSpec
from zmpwalk.diagrams.studies.study_table import (
    finished_row,
    flatten,
    make_row,
    write_run,
    write_table,
)

SPEC = RunSpec(
    "walk", "humanoid", "name: x\n", "seed: 3\npayload: 1.0\n", (("payload", 1.0),)
)


def test_flatten_names_nested_values_by_path():
    """Lists by index and mappings by name, as parameter paths are written."""
    assert flatten({"a": [1, 2], "b": {"c": [{"d": 3}]}, "e": None}, "", {}) == {
        "a[0]": 1,
        "a[1]": 2,
        "b.c[0].d": 3,
        "e": None,
    }


def test_row_holds_the_run_and_every_metric():
    """key, status, survived, the parameters, seed (from the options),
    version, time and worker, then the metrics flattened; a metric equal to
    a column before it is not repeated, a different one is prefixed."""
    metrics = {
        "fell": False,
        "steps_completed": 4,
        "steps_planned": 4,
        "com_offset_m": [0.02, 0.0],
        "seed": 3,
        "payload": 2.0,
    }
    outcome = RunOutcome(SPEC.key, "ok", metrics, {}, 1.25, "host:1")
    row = make_row(SPEC, outcome, "0.1.0")
    assert list(row)[:9] == [
        "key",
        "status",
        "survived",
        "payload",
        "seed",
        "zmpwalk_version",
        "run_time_s",
        "worker",
        "fell",
    ]
    assert (row["survived"], row["seed"], row["run_time_s"]) == (True, 3, 1.25)
    assert row["com_offset_m[0]"] == 0.02
    assert row["metrics.payload"] == 2.0 and "metrics.seed" not in row
    fell = make_row(SPEC, RunOutcome(SPEC.key, "fell", {"fell": True}, {}, 1.0, ""), "")
    assert fell["survived"] is False


def test_run_folder_and_tables(tmp_path):
    """A run's folder holds its files and run.json (the row, read back as
    written); table.csv and table.parquet hold the same rows."""
    outcome = RunOutcome(
        SPEC.key,
        "ok",
        {"fell": False},
        {"metrics.json": "{}\n", "walk.png": b"\x89PNG"},
        1.0,
        "",
    )
    row = make_row(SPEC, outcome, "0.1.0")
    write_run(tmp_path, SPEC, outcome, row)
    folder = tmp_path / "runs" / SPEC.key
    assert (folder / "walk.png").read_bytes() == b"\x89PNG"
    assert finished_row(tmp_path, SPEC.key) == json.loads(json.dumps(row))
    assert finished_row(tmp_path, "0" * 16) is None
    error = dict(row, key="e", status="error: RuntimeError: x", survived=False)
    error["mixed"] = "text"
    row["mixed"] = 1.0
    write_table(tmp_path, [row, error])
    csv = pd.read_csv(tmp_path / "table.csv")
    parquet = pd.read_parquet(tmp_path / "table.parquet")
    assert (
        list(csv["status"])
        == list(parquet["status"])
        == ["ok", "error: RuntimeError: x"]
    )
    assert list(parquet["mixed"]) == ["1.0", "text"]
    assert list(csv.columns) == list(parquet.columns)
