"""Worker processes that die mid-case: Dask runs the case again elsewhere, the study goes on.

A real ``LocalCluster`` (2 worker processes with nannies). The worker function is
:func:`tramdyn.sweep.run.run_case` wrapped so that the test knows *when* a worker holds a case:
the wrapper of the chosen case writes its process id to a file and then waits, the test kills
that process with SIGKILL, and the rerun (the claim file exists by then) goes straight into
the real ``run_case``. Timing therefore does not depend on how fast the engine is.
"""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

import pytest

from tramdyn.sweep.run import local_cluster, read_results, run_study, warm_up
from tramdyn.sweep.study import load_study

pytestmark = pytest.mark.slow  # a cluster start plus worker restarts: ~10-25 s

ALLOWED_FAILURES = 1  # a case may kill one worker and be rerun; a second death fails it

STUDY = """
base: curve
set: {vehicle.name: module-a, duration: 0.3}
grid:
  speed: [4.0, 5.0, 6.0, 7.0]
cases:
  - {speed: 8.0}
metrics: [frictional_energy]
"""


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    import dask
    from distributed import Client

    warm_up(_study(tmp_path_factory.mktemp("warm")))  # the workers then load, not compile
    with dask.config.set({"distributed.scheduler.allowed-failures": ALLOWED_FAILURES}):
        dask_cluster = local_cluster(2, 1)
    with dask_cluster, Client(dask_cluster) as client:
        yield dask_cluster, client


def _study(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(STUDY, encoding="utf-8")
    return load_study(path)


def _case_with_speed(study, speed):
    return next(c for c in study.expand() if c.overrides["speed"] == speed)


def _holding_runner(victim_arg: str, folder: str):
    """run_case, except that the first run of the case with ``victim_arg`` writes its pid to
    ``folder/pid`` and waits there (to be killed)."""

    def runner(base, set_args, metric_names):
        import os
        import time
        from pathlib import Path

        from tramdyn.sweep.run import run_case

        if victim_arg in set_args:
            try:
                claim = os.open(Path(folder) / "claim", os.O_CREAT | os.O_EXCL | os.O_WRONLY)
            except FileExistsError:
                pass  # the rerun after the kill
            else:
                os.close(claim)
                pid_file = Path(folder) / f"pid.{os.getpid()}"
                pid_file.write_text(str(os.getpid()), encoding="utf-8")
                pid_file.rename(Path(folder) / "pid")  # whole, never half written
                time.sleep(300.0)  # killed long before; if not, the test sees who ran it
        return run_case(base, set_args, metric_names)

    return runner


def _killing_runner(poison_arg: str, folder: str):
    """run_case, except that the case with ``poison_arg`` kills its own worker every time."""

    def runner(base, set_args, metric_names):
        import os
        import signal
        from pathlib import Path

        from tramdyn.sweep.run import run_case

        if poison_arg in set_args:
            with open(Path(folder) / "attempts", "a", encoding="utf-8") as log:
                log.write(f"{os.getpid()}\n")
            os.kill(os.getpid(), signal.SIGKILL)
        return run_case(base, set_args, metric_names)

    return runner


def _worker_pids(client) -> set[int]:
    return set(client.run(os.getpid).values())


def test_a_worker_killed_while_it_runs_a_case_is_replaced_and_the_case_rerun(tmp_path, cluster):
    _, client = cluster
    study = _study(tmp_path)
    cases = study.expand()
    victim = _case_with_speed(study, 6.0)
    folder = tmp_path / "signals"
    folder.mkdir()
    pids_before = _worker_pids(client)
    assert len(pids_before) == 2
    killed: list[int] = []

    def kill_when_held():
        pid_file = folder / "pid"
        deadline = time.monotonic() + 1800.0  # only bounds a broken test (no-JIT runs are slow)
        while not pid_file.exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        if pid_file.exists():
            pid = int(pid_file.read_text(encoding="utf-8"))
            killed.append(pid)
            os.kill(pid, signal.SIGKILL)

    killer = threading.Thread(target=kill_when_held, daemon=True)
    killer.start()
    out = tmp_path / "out"
    summary = run_study(
        study, out, scheduler=client.scheduler.address, progress=False,
        runner=_holding_runner("speed=6.0", str(folder)),
    )
    killer.join(timeout=5.0)

    # the case really was held by a worker of this cluster, and that worker was killed
    assert len(killed) == 1 and killed[0] in pids_before
    with pytest.raises(ProcessLookupError):
        os.kill(killed[0], 0)
    # every case ends ok, once each, with its file; the victim ran again on another process
    assert (summary.computed, summary.failed) == (len(cases), 0)
    rows = read_results(out)
    assert sorted(r["case_id"] for r in rows) == sorted(c.case_id for c in cases)
    assert {r["status"] for r in rows} == {"ok"}
    for row in rows:
        assert (out / row["netcdf"]).is_file()
        assert row["frictional_energy_B1"] > 0.0
    victim_row = next(r for r in rows if r["case_id"] == victim.case_id)
    assert int(victim_row["worker"].rsplit(":", 1)[1]) != killed[0]
    # the nanny has started a new worker in place of the killed one
    deadline = time.monotonic() + 30.0
    while len(client.scheduler_info()["workers"]) < 2 and time.monotonic() < deadline:
        time.sleep(0.1)
    pids_after = _worker_pids(client)
    assert len(pids_after) == 2 and killed[0] not in pids_after

    # resume: everything is done, nothing runs again
    again = run_study(study, out, scheduler=client.scheduler.address, progress=False)
    assert (again.computed, again.skipped) == (0, len(cases))


def test_a_case_that_kills_every_worker_is_recorded_failed_and_the_others_finish(
    tmp_path, cluster
):
    _, client = cluster
    study = _study(tmp_path)
    cases = study.expand()
    poison = _case_with_speed(study, 8.0)
    folder = tmp_path / "signals"
    folder.mkdir()
    out = tmp_path / "out"
    summary = run_study(
        study, out, scheduler=client.scheduler.address, progress=False,
        runner=_killing_runner("speed=8.0", str(folder)),
    )
    attempts = Path(folder / "attempts").read_text(encoding="utf-8").split()
    # Dask ran it on allowed-failures + 1 different worker processes, then gave up
    assert len(attempts) == len(set(attempts)) == ALLOWED_FAILURES + 1
    assert (summary.computed, summary.failed) == (len(cases), 1)
    rows = {r["case_id"]: r for r in read_results(out)}
    assert set(rows) == {c.case_id for c in cases}
    assert rows[poison.case_id]["status"] == "failed"
    assert rows[poison.case_id]["error"].startswith("KilledWorker: the worker process died")
    assert rows[poison.case_id]["netcdf"] is None
    for case_id, row in rows.items():
        if case_id != poison.case_id:
            assert row["status"] == "ok"
            assert (out / row["netcdf"]).is_file()
