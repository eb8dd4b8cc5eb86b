"""Running a study on Dask.

``run_study`` connects to a Dask cluster: by default a ``LocalCluster`` of
process workers, one thread each, as many as the machine has cores (its
dashboard's address is printed); with ``scheduler`` an existing one started
with ``dask scheduler`` and ``dask worker`` (each worker needs this zmpwalk
installed). Each run is one task (``study_jobs.run_task``), keyed by its
RunSpec; a margin search submits the next round of its point when the last
one's verdicts are in (``study_margin.Bisection``), all points at once.

Nothing finished is lost: the client writes each run's folder as its
outcome arrives (``study_table``), and a run whose folder is complete is not
submitted again, so the same command after an interrupt, or with a worker
killed, computes only what is missing. Dask reschedules the task of a worker
that died on another (a LocalCluster's nanny starts a new worker).
"""

import dataclasses
import logging
import os
import sys
import time
from pathlib import Path

from zmpwalk.diagrams.studies.margin import Bisection
from zmpwalk.diagrams.studies.points import StudyPoints
from zmpwalk.diagrams.studies.study_file import Study, StudyError, study_yaml
from zmpwalk.diagrams.studies.study_jobs import RunOutcome, run_task
from zmpwalk.diagrams.studies.study_table import (
    MARGINS_CSV,
    RUNS,
    finished_row,
    make_row,
    replace_whole,
    table_frame,
    write_run,
    write_table,
)
from zmpwalk.yaml_file import one_line

STUDY_COPY = "study.yaml"  # the study as run (study_yaml); marks a study folder
TABLE_INTERVAL = 2.0  # s between rewrites of the table while runs finish
CONNECT_TIMEOUT = 5.0  # s to reach a scheduler
STUDY_FILES = frozenset({STUDY_COPY, RUNS, "table.csv", "table.parquet"}) | {
    MARGINS_CSV,
    "margins.parquet",
    "survival.png",
    "margins.png",
    "distributions.png",
}


@dataclasses.dataclass
class StudyResult:
    """Args:
    out: the study folder.
    table: DataFrame, one row per run (study_table), in the order of the
        points (a margin search's runs in the order it made them).
    margins: DataFrame, one row per margin search (its point, ``margin``,
        ``bounded``, the final bracket, ``runs``), or None.
    figures: file name -> matplotlib Figure (study_plots).
    computed, reused: runs computed now, and found finished.
    """

    out: Path
    table: object
    margins: object
    figures: dict
    computed: int
    reused: int


def check_study_folder(out: Path) -> None:
    """Refuses a folder that holds anything but a study's files."""
    if not out.exists():
        return
    if not out.is_dir():
        raise StudyError(f"{out}: exists and is not a folder")
    foreign = sorted(p.name for p in out.iterdir() if p.name not in STUDY_FILES)
    if foreign and not (out / STUDY_COPY).exists():
        raise StudyError(
            f"{out}: holds files that are not a study's ({', '.join(foreign[:3])}); "
            "give --out a new folder"
        )


def connect(scheduler: str | None, workers: int | None, quiet: bool = False):
    """A dask.distributed Client: of the scheduler at ``scheduler``, or of a
    new LocalCluster of ``workers`` processes (cores if None). Returns
    (client, cluster or None)."""
    from distributed import Client, LocalCluster

    if workers is not None and workers < 1:
        raise StudyError(f"--workers: must be at least 1, got {workers}")
    if scheduler:
        try:
            return Client(scheduler, timeout=CONNECT_TIMEOUT), None
        except (OSError, TimeoutError, ValueError) as e:
            message = one_line(e)
            raise StudyError(
                f"--scheduler {scheduler}: cannot reach the scheduler: {message}"
            ) from None
    cluster = LocalCluster(
        n_workers=workers or os.cpu_count(),
        threads_per_worker=1,
        processes=True,
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    if not quiet:
        print(f"Dask dashboard: {client.dashboard_link}", file=sys.stderr)
    return client, cluster


class _Driver:
    """Submits the runs, gathers their outcomes, writes rows and tables."""

    def __init__(self, study, points, out, client, progress):
        import zmpwalk

        self.study, self.points, self.out, self.client = study, points, out, client
        self.version = zmpwalk.__version__
        self.rows, self.order, self.futures = {}, {}, {}
        self.waiting = {}  # key -> callbacks(row)
        self.computed = self.reused = 0
        self.last_write = 0.0
        self.bar = progress
        self.threads = None  # worker -> threads, read once per refresh

    def submit(self, spec, order, callback=None) -> None:
        key = spec.key
        self.order.setdefault(key, order)
        if callback is not None:
            self.waiting.setdefault(key, []).append(callback)
        if key in self.rows:
            return self._deliver(key)
        row = finished_row(self.out, key)
        if row is not None:
            self.reused += 1
            return self._accept(key, row)
        if key not in self.futures:
            future = self.client.submit(run_task, spec, key=f"zmpwalk-run-{key}")
            self.futures[key] = (future, spec)

    def _accept(self, key, row) -> None:
        self.rows[key] = row
        self.bar.ran(row)
        self._deliver(key)

    def _deliver(self, key) -> None:
        for callback in self.waiting.pop(key, []):
            callback(self.rows[key])

    def _outcome(self, future, spec) -> RunOutcome:
        try:
            return future.result()
        except Exception as e:  # a task whose workers all died (KilledWorker)
            message = one_line(e)[:300]
            status = f"error: {type(e).__name__}: {message}"
            return RunOutcome(spec.key, status, {}, {}, 0.0, "")

    def gather(self) -> None:
        from distributed import wait

        while self.futures:
            futures = [f for f, _ in self.futures.values()]
            try:
                done, _ = wait(futures, timeout=1.0, return_when="FIRST_COMPLETED")
            except TimeoutError:  # none finished: refresh the running count
                done = ()
            for key, (future, spec) in list(self.futures.items()):
                if future not in done:
                    continue
                del self.futures[key]
                outcome = self._outcome(future, spec)
                row = make_row(spec, outcome, self.version)
                write_run(self.out, spec, outcome, row)
                self.computed += 1
                self._accept(key, finished_row(self.out, key))
            self.bar.running(self._running())
            if time.monotonic() - self.last_write > TABLE_INTERVAL:
                self.write()

    def _running(self) -> int:
        try:
            processing = self.client.processing()
        except Exception:  # the scheduler is busy or gone: show nothing new
            return 0
        ours = {f.key for f, _ in self.futures.values()}
        threads = self.threads or self.client.nthreads()
        return sum(
            min(sum(k in ours for k in keys), threads.get(worker, 1))
            for worker, keys in processing.items()
        )

    def table(self):
        keys = sorted(self.rows, key=lambda k: self.order[k])
        return table_frame([self.rows[k] for k in keys])

    def write(self) -> None:
        keys = sorted(self.rows, key=lambda k: self.order[k])
        if keys:
            write_table(self.out, [self.rows[k] for k in keys])
        self.last_write = time.monotonic()


def _run_points(driver, points) -> None:
    for i, point in enumerate(points.points):
        driver.submit(points.spec(point), (i,))
    driver.gather()


def _run_margins(driver, points) -> list:
    margin = driver.study.margin
    searches = []
    for point in points.points:
        search = Bisection(margin.low, margin.high, margin.tolerance, margin.probes)
        searches.append((point, search))
        driver.bar.expect(search.max_runs)

    def advance(i, point, search):
        for value in search.next_values():
            spec = points.spec(point, **{margin.parameter: value})
            n = len(driver.order)

            def verdict(row, value=value):
                search.record(value, row["survived"])
                if search.done:
                    driver.bar.expect(search.runs - search.max_runs)
                advance(i, point, search)

            driver.submit(spec, (i, n), verdict)

    for i, (point, search) in enumerate(searches):
        advance(i, point, search)
    driver.gather()
    return searches


def _margin_rows(points, searches) -> list[dict]:
    margin = points.study.margin
    rows = []
    for point, search in searches:
        m = search.result
        rows.append(
            {
                **points.values(point),
                **({"case": point["case"]} if "case" in point else {}),
                "parameter": margin.parameter,
                "margin": m.value,
                "bounded": m.bounded,
                "low": m.low,
                "high": m.high,
                "runs": search.runs,
            }
        )
    return rows


def run_study(
    study: Study,
    out,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    client=None,
    quiet: bool = False,
) -> StudyResult:
    """Runs ``study`` into the folder ``out`` (see the module docstring);
    ``client`` is a dask.distributed Client to use instead of connecting.

    Raises:
        StudyError: for a bad study, folder, worker count or scheduler.
    """
    from zmpwalk.diagrams.results.progress import StudyProgress
    from zmpwalk.diagrams.studies.study_plots import save_study_plots

    points = StudyPoints(study)
    out = Path(os.path.abspath(out))
    check_study_folder(out)
    own_client, cluster = client is None, None
    if own_client:
        client, cluster = connect(scheduler, workers, quiet)
    out.mkdir(parents=True, exist_ok=True)
    replace_whole(out / STUDY_COPY, lambda p: p.write_text(study_yaml(study)))
    total = 0 if study.margin else len(points.points)
    progress = StudyProgress(study.name, total, quiet)
    driver = _Driver(study, points, out, client, progress)
    searches = None
    try:
        if study.margin is None:
            _run_points(driver, points)
        else:
            searches = _run_margins(driver, points)
    finally:
        driver.write()
        progress.close()
        if own_client:
            client.close()
        if cluster is not None:
            cluster.close()
    table = driver.table()
    margins = None
    if searches is not None:
        margins = table_frame(_margin_rows(points, searches))
        write_table(out, _margin_rows(points, searches), "margins")
    figures = save_study_plots(out, study, points, table, margins)
    return StudyResult(out, table, margins, figures, driver.computed, driver.reused)
