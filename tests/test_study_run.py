"""Studies on Dask (zmpwalk.diagrams.studies.study_run): each run one task, rows as
they finish, a failing run a row, a margin search that agrees with its own
runs, a worker killed mid-study, a study interrupted and resumed, and the
same table from a scheduler and a worker started on their own.

The job is a short balance test (a 1 cm ZMP step held 0.5 s), about 7 s a
run alone; a local cluster of two workers is shared by the tests."""

import os
import signal
import socket
import subprocess
import sys
import threading
import time

import pandas as pd
import pytest

from zmpwalk.diagrams.studies.points import StudyPoints
from zmpwalk.diagrams.studies.study_file import parse_study
from zmpwalk.diagrams.studies.study_run import run_study
from zmpwalk.diagrams.studies.study_table import RUN_FILE, RUNS

# Every test here runs Dask clusters (the shared one or its own).
pytestmark = pytest.mark.slow

FAST_JOB = """
job:
  command: balance
  log: false
  options:
    excite: zmp-step
    amplitude_m: 0.01
    cycles: 0.5
    frequency_hz: 1.0
    settle_time: 0.2
    level_time: 0.2
    ramp_time: 0.1
"""
SEEDS = FAST_JOB + "parameters: {grid: {seed: [0, 1, 2]}}\n"
# Columns that differ between two runs of the same point: wall times and the
# worker that ran it.
RUN_COLUMNS = ["run_time_s", "worker", "wall_time_s", "realtime_factor"]
WAIT_S = 240.0  # s, the most a step of a test waits for its runs
CLI = [sys.executable, "-m", "zmpwalk.diagrams.cli.main", "study"]


@pytest.fixture(scope="module")
def client():
    """A local cluster of two process workers, one thread each."""
    from distributed import Client, LocalCluster

    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    client = Client(cluster)
    yield client
    client.close()
    cluster.close()


@pytest.fixture(scope="module")
def local_table(client, tmp_path_factory):
    """SEEDS run on the local cluster."""
    out = tmp_path_factory.mktemp("local")
    return run_study(parse_study(SEEDS, "seeds.yaml"), out, client=client, quiet=True)


def _finished(out) -> dict:
    """key -> bytes and mtime of each finished run's run.json in ``out``."""
    runs = out / RUNS
    if not runs.exists():
        return {}
    return {
        p.parent.name: (p.read_bytes(), p.stat().st_mtime_ns)
        for p in runs.glob(f"*/{RUN_FILE}")
    }


def _same_rows(a, b):
    """The tables, rows by key, without the columns of the run itself."""
    keep = [c for c in a.columns if c not in RUN_COLUMNS]
    a = a[keep].sort_values("key").reset_index(drop=True)
    b = b[keep].sort_values("key").reset_index(drop=True)
    pd.testing.assert_frame_equal(a, b, check_exact=True)


def test_one_row_per_point_written_as_files(local_table, tmp_path):
    """Three seeds are three rows keyed like their RunSpecs, all ok and
    surviving; table.csv and table.parquet hold the same rows and each run
    its folder with metrics.json and the options that replay it; a second
    run of the study reuses every run."""
    result = local_table
    points = StudyPoints(parse_study(SEEDS, "seeds.yaml"))
    keys = [points.spec(p).key for p in points.points]
    table = result.table
    assert list(table["key"]) == keys
    assert list(table["seed"]) == [0, 1, 2]
    assert list(table["status"]) == ["ok"] * 3 and table["survived"].all()
    assert (result.computed, result.reused) == (3, 0)
    csv = pd.read_csv(result.out / "table.csv")
    parquet = pd.read_parquet(result.out / "table.parquet")
    assert list(csv["key"]) == list(parquet["key"]) == keys
    for key in keys:
        folder = result.out / RUNS / key
        assert {"metrics.json", "options.yaml", RUN_FILE} <= {
            p.name for p in folder.iterdir()
        }
    # Distinct noise seeds give distinct measurements (the seed reaches the run).
    assert table["rms_zmp_error_standing_m"].nunique() == 3


def test_rerun_reuses_every_finished_run(local_table, client):
    """The same study into the same folder computes nothing and gives the
    same table."""
    again = run_study(
        parse_study(SEEDS, "seeds.yaml"), local_table.out, client=client, quiet=True
    )
    assert (again.computed, again.reused) == (0, 3)
    pd.testing.assert_frame_equal(again.table, local_table.table)


def test_failing_run_is_a_row(client, tmp_path):
    """A run whose job raises (a plant step the 5 ms control period is no
    multiple of, refused when the diagram is built) is a row with its error
    status, beside the run that succeeds; the study completes."""
    text = FAST_JOB + (
        "parameters:\n  cases:\n    good: {}\n    bad: {plant.time_step: 0.002}\n"
    )
    result = run_study(parse_study(text, "s.yaml"), tmp_path, client=client, quiet=True)
    status = dict(zip(result.table["case"], result.table["status"]))
    assert status["good"] == "ok"
    assert status["bad"].startswith("error: OptionsError: plant time_step 0.002")
    assert not result.table.set_index("case").loc["bad", "survived"]


def test_margin_search_agrees_with_its_runs(client, tmp_path):
    """Standing with the trunk CoM pushed forward: the margin the search
    reports is the largest offset among its runs that survived, the
    bracket's high end the smallest that fell, and no run lies between."""
    text = FAST_JOB + (
        "margin: {parameter: 'com_offset[0]', low: 0.0, high: 0.3, "
        "tolerance: 0.04, probes: 2}\n"
    )
    result = run_study(parse_study(text, "m.yaml"), tmp_path, client=client, quiet=True)
    table, (margin,) = result.table, result.margins.to_dict("records")
    x = table["com_offset[0]"]
    survived = x[table["survived"]]
    fell = x[~table["survived"]]
    assert margin["bounded"]
    assert margin["margin"] == survived.max() == margin["low"]
    assert margin["high"] == fell.min()
    assert margin["high"] - margin["low"] <= 0.04 + 1e-12
    assert not ((x > margin["low"]) & (x < margin["high"])).any()
    assert margin["runs"] == len(table)
    written = pd.read_csv(tmp_path / "margins.csv").to_dict("records")
    assert written == [margin]


def test_killed_worker_is_replaced_and_every_run_appears_once(tmp_path):
    """SIGKILL to the worker process running a task: its nanny starts a new
    worker, Dask runs the task again elsewhere, and the table has each of
    the four runs exactly once, all ok, the killed one from another
    process."""
    from distributed import Client, LocalCluster

    text = FAST_JOB + "parameters: {grid: {seed: [0, 1, 2, 3]}}\n"
    cluster = LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    )
    client = Client(cluster)
    killed = {}

    def kill_a_busy_worker():
        deadline = time.monotonic() + WAIT_S
        while time.monotonic() < deadline and not killed:
            for address, keys in client.processing().items():
                ours = [k for k in keys if str(k).startswith("zmpwalk-run-")]
                if ours:
                    time.sleep(1.0)  # into the run
                    pid = client.run(os.getpid, workers=[address])[address]
                    os.kill(pid, signal.SIGKILL)
                    killed.update(pid=pid, key=ours[0].removeprefix("zmpwalk-run-"))
                    return
            time.sleep(0.2)

    killer = threading.Thread(target=kill_a_busy_worker)
    killer.start()
    try:
        result = run_study(parse_study(text, "k.yaml"), tmp_path, client=client)
        killer.join()
        workers = len(client.scheduler_info()["workers"])
    finally:
        client.close()
        cluster.close()
    table = result.table
    assert killed, "a worker was killed while running a task"
    assert sorted(table["seed"]) == [0, 1, 2, 3]
    assert table["key"].is_unique and len(table) == 4
    assert list(table["status"]) == ["ok"] * 4
    row = table.set_index("key").loc[killed["key"]]
    assert not row["worker"].endswith(f":{killed['pid']}")
    assert workers == 2  # the nanny replaced it


def test_interrupted_study_resumes_without_rerunning(tmp_path):
    """Ctrl-C (SIGINT to the command's process group) after the first run
    finished: exit 130, the finished runs stay; the same command again
    computes only the missing runs, leaving the finished runs' files as they
    were, and the table has each run once."""
    study = tmp_path / "seeds.yaml"
    study.write_text(SEEDS)
    out = tmp_path / "out"
    command = CLI + [str(study), "--workers", "1", "--out", str(out)]
    # SIGINT as a terminal's Ctrl-C sends it, with its default action (a
    # shell's background job inherits it ignored).
    process = subprocess.Popen(
        command,
        start_new_session=True,
        stdout=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.monotonic() + WAIT_S
    while not _finished(out) and time.monotonic() < deadline:
        time.sleep(0.2)
    os.killpg(process.pid, signal.SIGINT)
    assert process.wait(timeout=60) == 130
    before = _finished(out)
    assert 1 <= len(before) < 3, "interrupted between the first and the last run"
    rerun = subprocess.run(command, capture_output=True, text=True, timeout=WAIT_S)
    assert rerun.returncode == 0, rerun.stderr
    missing = 3 - len(before)
    assert f"({missing} computed now, {len(before)} found finished)" in rerun.stdout
    after = _finished(out)
    assert {k: after[k] for k in before} == before
    table = pd.read_csv(out / "table.csv")
    assert sorted(table["seed"]) == [0, 1, 2] and table["key"].is_unique


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_scheduler_mode_gives_the_local_table(local_table, tmp_path):
    """A scheduler and a worker started on their own (``dask scheduler``,
    ``dask worker``) run the same study through ``--scheduler``: the same
    rows as the local cluster's, but for the wall times and workers."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    dask = os.path.join(os.path.dirname(sys.executable), "dask")
    scheduler = subprocess.Popen(
        [
            dask,
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--no-dashboard",
        ],
        stderr=subprocess.DEVNULL,
    )
    worker = subprocess.Popen(
        [
            dask,
            "worker",
            address,
            "--nthreads",
            "1",
            "--no-dashboard",
        ],
        stderr=subprocess.DEVNULL,
    )
    try:
        study = tmp_path / "seeds.yaml"
        study.write_text(SEEDS)
        out = tmp_path / "out"
        command = CLI + [str(study), "--scheduler", address, "--out", str(out)]
        deadline = time.monotonic() + 60.0
        while True:  # until the scheduler listens
            try:
                socket.create_connection(("127.0.0.1", port), 1).close()
                break
            except OSError:
                assert time.monotonic() < deadline, "the scheduler did not start"
                time.sleep(0.2)
        done = subprocess.run(command, capture_output=True, text=True, timeout=WAIT_S)
        assert done.returncode == 0, done.stderr
    finally:
        worker.terminate()
        scheduler.terminate()
        worker.wait(timeout=30)
        scheduler.wait(timeout=30)
    _same_rows(
        pd.read_csv(out / "table.csv"), pd.read_csv(local_table.out / "table.csv")
    )
