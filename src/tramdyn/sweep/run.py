"""Run a study on Dask and keep its results table and per-case NetCDF files.

Layout of the output folder ``DIR``::

    DIR/study.json        fingerprint and definition of the study (detects a changed study)
    DIR/results.parquet   one row per finished case (ok or failed)
    DIR/runs/<id>.nc      the results of each case that produced data

Workers compute the case, its metrics and its NetCDF file (as bytes); the client writes those
bytes and the table, so a remote cluster needs no shared file system. The table is rewritten
whole from the accumulated rows after every finished case (temporary file + ``os.replace``):
at any moment ``results.parquet`` is a complete table of every case finished so far.

A worker process that dies (killed, out of memory, a crash in compiled code) takes its case
with it; the scheduler runs that case again on another worker, up to Dask's
``distributed.scheduler.allowed-failures`` times (default 3), and then reports ``KilledWorker``:
the case is recorded as failed and the study goes on. The local cluster sends each worker one
case at a time (``worker-saturation`` 1.0), so a dying worker never holds a queued, innocent
case that would count as having killed it.
"""

from __future__ import annotations

import json
import math
import os
import socket
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tramdyn import numba_cache_is_cold  # noqa: F401 - part of this module's interface
from tramdyn.errors import ComputationError, InputError
from tramdyn.io import atomic_path, write_text_atomic
from tramdyn.sweep.study import Case, Study

TABLE_NAME = "results.parquet"
#: field metadata key marking a column written as JSON text (mixed types, :func:`write_results`)
JSON_MARK = b"tramdyn_encoding"
STUDY_FILE = "study.json"
RUNS_DIR = "runs"
#: columns every row has, before the override and metric columns
BASE_COLUMNS = (
    "case_id", "status", "error", "wall_time_s", "cpu_time_s", "sim_wall_time_s", "worker",
    "netcdf", "metrics",
)
#: a task that raises is run again this often (run_case returns failures as rows, so this only
#: catches errors outside it, e.g. unpickling); a dying worker is covered by allowed-failures
TASK_RETRIES = 2
#: simulated time of the warm-up run [s]: a few steps are enough to compile every kernel
WARM_UP_DURATION = 0.05
#: how long to wait for the local cluster's workers to come up [s]
WORKER_START_TIMEOUT = 300.0
#: scheduler settings of the local cluster (see the module docstring)
LOCAL_SCHEDULER_CONFIG = {"distributed.scheduler.worker-saturation": 1.0}


def run_case(base: str, set_args: list[str], metric_names: list[str]) -> dict[str, Any]:
    """Build and run one case (on a worker); never raises for a failing case.

    Returns ``status`` ('ok' or 'failed'), ``error`` (message, '' when ok), ``wall_time_s``
    (the whole task on the worker [s]), ``cpu_time_s`` (CPU time of the worker process over
    the task [s]; well below the wall time when the cores are shared with other processes),
    ``sim_wall_time_s`` (the integration alone [s]),
    ``metrics`` (dict), ``worker`` (``host:pid`` of the process that ran it) and
    ``netcdf_bytes`` (the results file as written by :func:`tramdyn.sim.results.write_dataset`,
    None when the case failed before running). The file is encoded here, on the worker, so that
    the client only copies bytes to disk.
    """
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario
    from tramdyn.sweep.metrics import compute_metrics

    start = time.perf_counter()
    cpu_start = time.process_time()
    result: dict[str, Any] = {
        "status": "failed", "error": "", "metrics": {}, "netcdf_bytes": None,
        "sim_wall_time_s": math.nan, "worker": f"{socket.gethostname()}:{os.getpid()}",
    }
    try:
        spec = load_scenario(base, set_args)
        data = build_simulation(spec).run()
        result["netcdf_bytes"] = _netcdf_bytes(data)
        result["sim_wall_time_s"] = float(data.attrs.get("wall_time_s", math.nan))
        status = str(data.attrs.get("status", "ok"))
        if status == "ok":
            result["metrics"] = compute_metrics(data, metric_names)
            result["status"] = "ok"
        else:
            result["error"] = status
    except Exception as exc:  # a failing case is a row of the table, not the end of the study
        result["error"] = _one_line(exc)
        if not isinstance(exc, ValueError):
            result["traceback"] = traceback.format_exc(limit=5)
    result["wall_time_s"] = time.perf_counter() - start
    result["cpu_time_s"] = time.process_time() - cpu_start
    return result


def _netcdf_bytes(data) -> bytes:
    import contextlib
    import tempfile

    from tramdyn.sim.results import write_dataset

    # Inside a Dask task xarray guards every variable it writes with a distributed.Lock, one
    # round trip to the scheduler each (about 60 ms per case of 24 variables, twice the whole
    # netCDF4 encoding). The data are in memory and the file is this task's own: a local lock
    # is enough.
    local_locks = contextlib.nullcontext()
    with contextlib.suppress(ImportError):
        import dask

        local_locks = dask.config.set(scheduler="synchronous")
    with tempfile.TemporaryDirectory(prefix="tramdyn-case-") as folder, local_locks:
        path = Path(folder) / "case.nc"
        write_dataset(data, path)
        return path.read_bytes()


def _one_line(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {' '.join(str(exc).split())}"


def _task_error(exc: BaseException) -> str:
    """The error column of a task that did not return: KilledWorker said plainly."""
    from distributed import KilledWorker

    if isinstance(exc, KilledWorker):
        return (
            f"KilledWorker: the worker process died each of the {exc.allowed_failures + 1} "
            f"times it ran this case (last {exc.last_worker.address}; Dask "
            "distributed.scheduler.allowed-failures = "
            f"{exc.allowed_failures}); see the worker logs"
        )
    return _one_line(exc)


def warm_up(study: Study) -> float:
    """Compile the engine in this process, or load it from the numba cache, by running the
    first case of ``study`` that validates for :data:`WARM_UP_DURATION`; returns the seconds
    spent. Processes started afterwards on this machine then load the compiled kernels from the
    cache instead of each compiling them. A case that fails here is left to its worker to
    record; this never raises for a bad case.
    """
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    start = time.perf_counter()
    for case in study.expand()[:5]:
        try:
            spec = load_scenario(
                case.base or study.base, case.set_args() + [f"duration={WARM_UP_DURATION}"]
            )
        except Exception:  # noqa: BLE001 - a bad case: try the next one
            continue
        try:
            build_simulation(spec).run()
        except Exception:  # noqa: BLE001 - its worker will report it
            pass
        break
    return time.perf_counter() - start


def local_cluster(workers: int = 2, threads_per_worker: int = 1, **options: Any):
    """A ``distributed.LocalCluster`` of ``workers`` processes (with nannies, which restart a
    worker that dies) set up as :func:`run_study` uses it; ``options`` go to LocalCluster."""
    import dask
    from distributed import LocalCluster

    settings = {
        "n_workers": workers,
        "threads_per_worker": threads_per_worker,
        "processes": True,
        "dashboard_address": None,
        "silence_logs": 40,  # logging.ERROR: the progress bar is the user's view
    }
    settings.update(options)
    with dask.config.set(LOCAL_SCHEDULER_CONFIG):  # read when the scheduler starts
        return LocalCluster(**settings)


@dataclass
class SweepSummary:
    """What a call of :func:`run_study` did."""

    out_dir: Path
    total: int
    computed: int = 0
    skipped: int = 0
    failed: int = 0
    #: failed rows in the table after the call (this call's and earlier ones kept)
    failed_in_table: int = 0
    wall_time_s: float = 0.0
    #: of which: starting the local cluster until its workers were up (with the warm-up) [s]
    start_time_s: float = 0.0
    #: of which: the warm-up in this process (0 when none) [s]
    warm_up_time_s: float = 0.0
    computed_ids: list[str] = field(default_factory=list)

    @property
    def table(self) -> Path:
        return self.out_dir / TABLE_NAME


def read_results(out_dir: str | Path) -> list[dict[str, Any]]:
    """The rows of ``DIR/results.parquet`` as dicts (empty when there is no table yet)."""
    import pyarrow.parquet as pq

    path = Path(out_dir) / TABLE_NAME
    if not path.is_file():
        return []
    table = pq.read_table(path)
    rows = table.to_pylist()
    # columns of mixed types were written as JSON text (write_results): decode them, so that a
    # resumed study writes the values themselves again and not their text encoded once more
    encoded = [f.name for f in table.schema if (f.metadata or {}).get(JSON_MARK) == b"json"]
    for row in rows:
        for name in encoded:
            if row.get(name) is not None:
                row[name] = json.loads(row[name])
    return rows


def write_results(out_dir: str | Path, rows: list[dict[str, Any]]) -> None:
    """Write the whole table atomically (temporary file in DIR, then rename)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    columns: list[str] = []
    for row in rows:
        columns.extend(k for k in row if k not in columns)
    arrays = {}
    fields = []
    for name in columns:
        values = [row.get(name) for row in rows]
        try:
            arrays[name] = pa.array(values)
            fields.append(pa.field(name, arrays[name].type))
        except (pa.ArrowInvalid, pa.ArrowTypeError):  # mixed types: keep them readable as text
            arrays[name] = pa.array([None if v is None else json.dumps(v) for v in values])
            fields.append(pa.field(name, pa.string(), metadata={JSON_MARK: b"json"}))
    table = (pa.table(list(arrays.values()), schema=pa.schema(fields)) if arrays
             else pa.table({c: pa.array([]) for c in BASE_COLUMNS}))
    with atomic_path(Path(out_dir) / TABLE_NAME) as tmp:
        pq.write_table(table, tmp)


def _check_fingerprint(study: Study, out_dir: Path, force: bool) -> None:
    path = out_dir / STUDY_FILE
    fingerprint = study.fingerprint()
    if path.is_file() and not force:
        try:
            stored = json.loads(path.read_text(encoding="utf-8")).get("fingerprint")
        except (OSError, ValueError):
            stored = None
        if stored != fingerprint:
            raise InputError(
                "--out",
                str(out_dir),
                "a new folder or one holding the same study (this one holds a different "
                "study definition; add --force to run the changed study into it)",
            )
    record = {"name": study.name, "fingerprint": fingerprint, "definition": study.definition()}
    write_text_atomic(path, json.dumps(record, indent=2, sort_keys=True, default=str) + "\n")


def _scalar(value: Any) -> Any:
    """Override values as table cells: scalars as they are, lists and mappings as JSON."""
    if value is None or isinstance(value, bool | int | float | str):
        return value
    return json.dumps(value, sort_keys=True)


def _row(case: Case, override_keys: list[str], metric_names: list[str], result: dict) -> dict:
    row: dict[str, Any] = {
        "case_id": case.case_id,
        "status": result["status"],
        "error": result.get("error", ""),
        "wall_time_s": float(result.get("wall_time_s", math.nan)),
        "cpu_time_s": float(result.get("cpu_time_s", math.nan)),
        "sim_wall_time_s": float(result.get("sim_wall_time_s", math.nan)),
        "worker": result.get("worker"),
        "netcdf": result.get("netcdf"),
        "metrics": ",".join(metric_names),
    }
    for key in override_keys:
        row[key] = _scalar(case.overrides.get(key))
    row.update({name: float(value) for name, value in result.get("metrics", {}).items()})
    return row


def _is_done(row: dict, metric_names: list[str], retry_failed: bool) -> bool:
    if row.get("status") == "failed":
        return not retry_failed
    have = set((row.get("metrics") or "").split(","))
    return row.get("status") == "ok" and set(metric_names) <= have


def _open_client(study: Study, summary: SweepSummary, start: float, client: Any,
                 scheduler: str | None, workers: int, threads_per_worker: int,
                 warm: bool | None):
    """(client, local cluster or None) for :func:`run_study`: the caller's ``client`` (left
    open), one of the ``scheduler``, or a local cluster of ``workers`` processes (this process
    warmed up meanwhile, :func:`run_study`; its start time into ``summary``)."""
    from distributed import Client

    if client is not None:
        return client, None  # the caller's client, left open
    if scheduler is not None:
        try:
            return Client(scheduler, timeout="10s"), None
        except (OSError, TimeoutError) as exc:
            raise InputError(
                "--scheduler", scheduler, f"a reachable Dask scheduler ({exc})"
            ) from None
    cluster = local_cluster(0, threads_per_worker)  # the scheduler alone starts at once
    try:
        cluster.scale(workers)  # the workers start in the background ...
        client = Client(cluster)
        if numba_cache_is_cold() if warm is None else warm:
            # ... while this process compiles or loads the engine
            summary.warm_up_time_s = warm_up(study)
        client.wait_for_workers(workers, timeout=WORKER_START_TIMEOUT)
        summary.start_time_s = time.perf_counter() - start
    except BaseException as exc:
        if client is not None:
            client.close()
        cluster.close()
        if isinstance(exc, TimeoutError):
            raise ComputationError(
                f"the local cluster did not start {workers} workers in "
                f"{WORKER_START_TIMEOUT:g} s"
            ) from None
        raise
    return client, cluster


def _task_result(future: Any, value: Any, case: Any, out: Path) -> dict[str, Any]:
    """The result of a finished task, as :func:`run_case` gives it (a task that raised, or
    whose workers kept dying, as a failed one); a run's NetCDF bytes are written to
    ``out/runs`` and replaced by the file's relative path."""
    if future.status == "error":  # the task raised, or its workers kept dying
        result = {"status": "failed", "error": _task_error(future.exception()), "metrics": {}}
    elif future.status != "finished" or not isinstance(value, dict):
        result = {"status": "failed", "error": f"task {future.status}", "metrics": {}}
    else:
        result = value
    encoded = result.pop("netcdf_bytes", None)
    if encoded is not None:
        relative = f"{RUNS_DIR}/{case.case_id}.nc"
        with atomic_path(out / relative) as tmp:
            tmp.write_bytes(encoded)
        result["netcdf"] = relative
    return result


def run_study(
    study: Study,
    out_dir: str | Path,
    scheduler: str | None = None,
    workers: int = 2,
    threads_per_worker: int = 1,
    retry_failed: bool = False,
    force: bool = False,
    progress: bool = True,
    on_row: Callable[[dict[str, Any]], None] | None = None,
    client: Any = None,
    runner: Callable[[str, list[str], list[str]], dict[str, Any]] = run_case,
    warm: bool | None = None,
) -> SweepSummary:
    """Run the cases of ``study`` not yet done in ``out_dir`` on Dask; see the module docstring.

    ``scheduler`` is a Dask scheduler address (``tcp://host:port``); without it a
    ``LocalCluster`` of ``workers`` processes with ``threads_per_worker`` threads runs the cases.
    ``client`` is an open ``distributed.Client`` to use instead (left open afterwards).
    ``on_row`` is called with each new row after it is written (used by the tests to interrupt).
    ``runner`` is the function the workers call per case, with the arguments and result of
    :func:`run_case` (the default); the tests wrap it to hold or kill a worker mid-case.
    ``warm``: with the local cluster, :func:`warm_up` this process while the workers start, so
    that they load the engine from the numba cache rather than all compiling it at once (one
    compilation on one core instead of one per worker competing for the cores). ``None``: only
    when :func:`numba_cache_is_cold` (on a filled cache it would only add this process's
    loading time). Never for a given scheduler or client, whose workers may be elsewhere.
    """
    if workers < 1:
        raise InputError("--workers", workers, "at least 1")
    if threads_per_worker < 1:
        raise InputError("--threads-per-worker", threads_per_worker, "at least 1")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise InputError("--out", str(out), "a folder (it is a file)")
    out.mkdir(parents=True, exist_ok=True)
    _check_fingerprint(study, out, force)

    cases = study.expand()
    wanted = {c.case_id for c in cases}
    # rows of cases the (possibly changed) study no longer has are dropped
    rows = {r["case_id"]: r for r in read_results(out) if r.get("case_id") in wanted}
    todo = [c for c in cases if not (c.case_id in rows and _is_done(rows[c.case_id], study.metrics,
                                                                       retry_failed))]
    summary = SweepSummary(out_dir=out, total=len(cases), skipped=len(cases) - len(todo))
    override_keys: list[str] = []
    for case in cases:
        override_keys.extend(k for k in case.overrides if k not in override_keys)
    start = time.perf_counter()
    if not todo:
        write_results(out, [rows[c.case_id] for c in cases if c.case_id in rows])
        summary.failed_in_table = sum(r.get("status") == "failed" for r in rows.values())
        return summary

    from distributed import as_completed

    own_client = client is None
    client, cluster = _open_client(study, summary, start, client, scheduler, workers,
                                   threads_per_worker, warm)
    by_key = {}
    try:
        # one batch, so that the scheduler sees the whole group at once and queues it, handing
        # cases out as workers become free (unique keys: a rerun is a new task)
        prefix = f"tramdyn-case-{study.fingerprint()[:8]}"
        stamp = time.time_ns()
        futures = client.map(
            runner,
            [case.base or study.base for case in todo],
            [case.set_args() for case in todo],
            [list(study.metrics)] * len(todo),
            key=[f"{prefix}-{case.case_id}-{stamp}" for case in todo],
            retries=TASK_RETRIES,
            pure=False,
        )
        by_key = {future.key: (future, case) for future, case in zip(futures, todo, strict=True)}
        bar, task = _progress(progress, len(todo), study.name)
        try:
            # results are fetched as each task finishes (with_results), so a worker that dies
            # later cannot take a finished result with it; the loop is this client's (another
            # client may be the process's default, e.g. in the tests)
            completed = as_completed(
                futures, loop=client.loop, with_results=True, raise_errors=False
            )
            for future, value in completed:
                case = by_key[future.key][1]
                result = _task_result(future, value, case, out)
                future.release()
                row = _row(case, override_keys, list(study.metrics), result)
                rows[case.case_id] = row
                write_results(out, [rows[c.case_id] for c in cases if c.case_id in rows])
                summary.computed += 1
                summary.computed_ids.append(case.case_id)
                summary.failed += row["status"] == "failed"
                if bar is not None:
                    bar.update(task, advance=1, failed=summary.failed)
                if on_row is not None:
                    on_row(row)
        finally:
            if bar is not None:
                bar.stop()
    finally:
        for future, _ in by_key.values():
            future.cancel()
        if own_client:
            client.close()
        if cluster is not None:
            cluster.close()
    summary.wall_time_s = time.perf_counter() - start
    summary.failed_in_table = sum(r.get("status") == "failed" for r in rows.values())
    return summary


def _progress(enabled: bool, total: int, name: str):
    if not enabled:
        return None, None
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    bar = Progress(
        TextColumn(name),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.fields[failed]} failed"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        transient=False,
    )
    bar.start()
    return bar, bar.add_task("cases", total=total, failed=0)
