"""Throughput of ``tramdyn sweep``: a 16-case study of the single-module vehicle on 2 workers
against the same 16 cases run one after another in one process.

Every measurement starts a fresh Python process (what a user waits for: imports, numba, for the
sweep also the LocalCluster), in three states of the numba cache:

* ``cold``: ``NUMBA_CACHE_DIR`` an empty temporary folder, so the engine is compiled (once in
  the sequential process; for the sweep once in the client while the workers start, or, with
  ``warm=False``, by both workers at once);
* ``cached``: a temporary cache folder filled beforehand by another process, so every process
  loads the compiled kernels;
* ``loaded``: inside the same processes, a second pass with everything loaded (the sweep on a
  running cluster whose workers have each run a case).

``served``: a fresh ``tramdyn sweep --scheduler`` process against a cluster already running on
this machine (``dask scheduler`` and ``dask worker --nworkers 2 --nthreads 1 --preload
tramdyn.sweep.preload``, started and loaded before the clock starts), as a user who keeps a
cluster up for many studies has it; compared with the cached sequential process.

In the cached state it also times the cases as a command-line user runs them without the sweep:
one ``tramdyn run`` process per case, one after another, each writing its NetCDF file
(``cli_one_after_another``); every such process pays the imports and the kernel loading again.
``--skip-cold`` leaves the cold state out (for longer cases, where it only adds compile time).

The ratio sweep / sequential is the figure of issue 9 (target: at most 0.6). Every process runs
a copy of ``src/tramdyn`` taken at the start (``PYTHONPATH``), so that edits to the tree during
the run (numba checks source timestamps) cannot turn a filled cache cold halfway. Results go to
bench/results/sweep.json. Run:

    /work/.venv/bin/python bench/bench_sweep.py [--duration 8] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import RESULTS, ROOT, git_state, machine_summary, write_json  # noqa: E402

STUDY = """
name: bench-16
base: edcs
set: {{vehicle.name: module-a, duration: {duration}}}
grid:
  track.curve.radius: [50, 75, 100, 150]
  vehicle.load: [tare, full]
seeds: [1, 2]
metrics: [frictional_energy, edcs_off_delay, edcs_on_delay, edcs_switch_count]
"""

# the cases one after another as a user's loop would: run, metrics, NetCDF file
SEQUENTIAL = """
import json, sys, time
from pathlib import Path
start = time.perf_counter()
from tramdyn.sweep.run import run_case
from tramdyn.sweep.study import load_study
study = load_study(sys.argv[1])
out = Path(sys.argv[2])
out.mkdir()

statuses, case_seconds, case_cpu_seconds = [], [], []

def one_pass(tag):
    for case in study.expand():
        result = run_case(study.base, case.set_args(), study.metrics)
        (out / f"{case.case_id}-{tag}.nc").write_bytes(result["netcdf_bytes"])
        statuses.append(result["status"])
        case_seconds.append(result["wall_time_s"])
        case_cpu_seconds.append(result["cpu_time_s"])

one_pass("first")
first = time.perf_counter() - start
start = time.perf_counter()
one_pass("loaded")
print(json.dumps({"seconds": first, "loaded_seconds": time.perf_counter() - start,
                  "statuses": statuses, "case_seconds": case_seconds,
                  "case_cpu_seconds": case_cpu_seconds}))
"""

SWEEP = """
import json, sys, time
start = time.perf_counter()
from tramdyn.sweep.run import read_results, run_study
from tramdyn.sweep.study import load_study
study = load_study(sys.argv[1])
workers, warm = int(sys.argv[3]), {"auto": None, "1": True, "0": False}[sys.argv[4]]
summary = run_study(study, sys.argv[2], workers=workers, progress=False, warm=warm)
first = time.perf_counter() - start
rows = read_results(sys.argv[2])
result = {"seconds": first, "statuses": [r["status"] for r in rows],
          "case_seconds": [r["wall_time_s"] for r in rows],
          "case_cpu_seconds": [r["cpu_time_s"] for r in rows], "computed": summary.computed,
          "start_s": summary.start_time_s, "warm_up_s": summary.warm_up_time_s}
if sys.argv[5] == "1":  # loaded: a running cluster whose workers have each run a case
    from distributed import Client
    from tramdyn.sweep.run import local_cluster, run_case
    with local_cluster(workers, 1) as cluster, Client(cluster) as client:
        case = study.expand()[0]
        for address in client.scheduler_info()["workers"]:
            client.submit(run_case, study.base, case.set_args(), study.metrics,
                          workers=[address], pure=False).result()
        start = time.perf_counter()
        again = run_study(study, sys.argv[2] + "-loaded", client=client, progress=False)
        result["loaded_seconds"] = time.perf_counter() - start
        result["loaded_computed"] = again.computed
        loaded_rows = read_results(sys.argv[2] + "-loaded")
        result["loaded_case_seconds"] = [r["wall_time_s"] for r in loaded_rows]
        result["loaded_case_cpu_seconds"] = [r["cpu_time_s"] for r in loaded_rows]
print(json.dumps(result))
"""

# half of the cases in one plain process (loaded first), started with its twin at one signal:
# the best two processes can do on this machine right now, without Dask
HALF = """
import json, os, sys, time
from pathlib import Path
from tramdyn.sweep.run import run_case
from tramdyn.sweep.study import load_study
study = load_study(sys.argv[1])
index, folder = int(sys.argv[2]), Path(sys.argv[3])
cases = study.expand()[index::2]
run_case(study.base, cases[0].set_args(), study.metrics)  # imports and kernels loaded
(folder / f"ready{index}").write_text("")
while not (folder / "go").exists():
    time.sleep(0.002)
start, cpu = time.perf_counter(), time.process_time()
statuses = [run_case(study.base, case.set_args(), study.metrics)["status"] for case in cases]
print(json.dumps({"seconds": time.perf_counter() - start, "cpu_seconds": time.process_time() - cpu,
                  "statuses": statuses}))
"""

# one `tramdyn run` per case, one after another (the command line without the sweep)
CLI_LOOP = """
import json, subprocess, sys, time
from tramdyn.sweep.study import load_study
study = load_study(sys.argv[1])
cases = study.expand()
start = time.perf_counter()
codes = []
for index, case in enumerate(cases):
    command = [sys.executable, "-c", "import sys; from tramdyn.cli import main; sys.exit(main())",
               "run", study.base, "--no-progress", "--out", f"{sys.argv[2]}-{index}.nc"]
    for argument in case.set_args():
        command += ["--set", argument]
    codes.append(subprocess.run(command, capture_output=True).returncode)
print(json.dumps({"seconds": time.perf_counter() - start,
                  "statuses": ["ok" if code == 0 else f"exit {code}" for code in codes]}))
"""

PRIME = """
import sys
from tramdyn.sweep.run import warm_up
from tramdyn.sweep.study import load_study
print(warm_up(load_study(sys.argv[1])))
"""


# a fixed amount of pure-Python work, to see how much of 2 cores the machine offers right now
SPIN = """
import time
start = time.perf_counter()
total = 0
for i in range(12_000_000):
    total += i % 7
print(time.perf_counter() - start)
"""


def parallel_capacity() -> float:
    """Speed-up of two processes over one on the same fixed work, now (2 on an idle 2-core
    machine, about 1 when another process keeps one core busy)."""

    def spin(count: int) -> float:
        start = time.perf_counter()
        processes = [subprocess.Popen([sys.executable, "-c", SPIN], stdout=subprocess.DEVNULL)
                     for _ in range(count)]
        for process in processes:
            process.wait()
        return time.perf_counter() - start

    one = spin(1)
    return 2.0 * one / spin(2)


def _load() -> list[float]:
    path = Path("/proc/loadavg")
    return [float(v) for v in path.read_text().split()[:3]] if path.exists() else []


def _env(cache: Path, source: Path) -> dict:
    return dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(source))


def _run(code: str, cache: Path, source: Path, *args: str) -> dict:
    env = _env(cache, source)
    load = _load()
    start = time.perf_counter()
    output = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code), *args],
        check=True, capture_output=True, text=True, env=env,
    ).stdout
    result = json.loads(output.strip().splitlines()[-1])
    result["process_seconds"] = time.perf_counter() - start
    result["load_before"] = load
    return result


def served(cache: Path, source: Path, study: Path, base: Path, workers: int) -> dict:
    """A fresh `tramdyn sweep --scheduler` process against a running, preloaded local cluster."""
    env = _env(cache, source)
    scheduler_file = base / "scheduler.json"
    bin_dir = Path(sys.executable).parent
    scheduler = subprocess.Popen(
        [str(bin_dir / "dask"), "scheduler", "--scheduler-file", str(scheduler_file),
         "--no-dashboard", "--host", "127.0.0.1"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    worker = None
    try:
        while not scheduler_file.exists():
            time.sleep(0.05)
        time.sleep(0.2)  # the file is written whole before the scheduler listens; be safe
        address = json.loads(scheduler_file.read_text())["address"]
        worker = subprocess.Popen(
            [str(bin_dir / "dask"), "worker", address, "--nworkers", str(workers), "--nthreads",
             "1", "--no-dashboard", "--preload", "tramdyn.sweep.preload"],
            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        )
        wait = (
            "import sys; from distributed import Client; "
            f"Client(sys.argv[1], timeout='60s').wait_for_workers({workers}, timeout=300)"
        )
        subprocess.run([sys.executable, "-c", wait, address], env=env, check=True)
        start = time.perf_counter()
        process = subprocess.run(
            [sys.executable, "-c", "import sys; from tramdyn.cli import main; sys.exit(main())",
             "sweep", str(study), "--out", str(base / "served"), "--scheduler", address,
             "--no-progress"],
            env=env, capture_output=True, text=True,
        )
        seconds = time.perf_counter() - start
    finally:
        for server in (worker, scheduler):
            if server is not None:
                server.terminate()
                server.wait(timeout=60)
    import pyarrow.parquet as pq

    rows = pq.read_table(base / "served" / "results.parquet").to_pylist()
    return {"seconds": seconds, "exit_code": process.returncode,
            "statuses": [row["status"] for row in rows],
            "case_seconds": [row["wall_time_s"] for row in rows]}


def two_plain_processes(study: Path, base: Path, shared: Path, source: Path) -> dict:
    """The cases split over two plain processes (no Dask), loaded first and started at once."""
    signals = base / "signals"
    signals.mkdir()
    pair = [subprocess.Popen([sys.executable, "-c", textwrap.dedent(HALF), str(study), str(i),
                              str(signals)], stdout=subprocess.PIPE, text=True,
                             env=_env(shared, source)) for i in (0, 1)]
    while not all((signals / f"ready{i}").exists() for i in (0, 1)):
        time.sleep(0.01)
    (signals / "go").write_text("")
    halves = [json.loads(process.communicate()[0].strip().splitlines()[-1])
              for process in pair]
    return {"halves": halves, "statuses": [s for h in halves for s in h["statuses"]]}


def measure(args) -> dict[str, dict]:
    """Every run of the benchmark, each in fresh processes on a copy of the package."""
    workers = str(args.workers)
    runs: dict[str, dict] = {}
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as folder:
        base = Path(folder)
        source = base / "src"
        shutil.copytree(ROOT / "src" / "tramdyn", source / "tramdyn",
                        ignore=shutil.ignore_patterns("__pycache__"))
        study = base / "study.yaml"
        study.write_text(STUDY.format(duration=args.duration), encoding="utf-8")

        def cache(name: str) -> Path:
            path = base / f"numba-{name}"
            path.mkdir()
            return path

        def sequential(cache_folder: Path, out: str) -> dict:
            return _run(SEQUENTIAL, cache_folder, source, str(study), str(base / out))

        def sweep(cache_folder: Path, out: str, warm: str, loaded: bool = False) -> dict:
            return _run(SWEEP, cache_folder, source, str(study), str(base / out), workers, warm,
                        "1" if loaded else "0")

        # cold: each measurement with its own empty cache folder; the sweep as run_study
        # decides (cache cold: warm-up in the client) and with the warm-up switched off
        if not args.skip_cold:
            runs["sequential_cold"] = sequential(cache("seq"), "s1")
            runs["sweep_cold"] = sweep(cache("sweep"), "o1", "auto")
            runs["sweep_cold_no_warm_up"] = sweep(cache("sweep-nw"), "o2", "0")
        # cached: one folder, filled first by a separate process; the sweep as run_study decides
        # (no warm-up) and with a forced client warm-up
        shared = cache("shared")
        subprocess.run(
            [sys.executable, "-c", textwrap.dedent(PRIME), str(study)], check=True,
            capture_output=True, env=_env(shared, source),
        )
        runs["sequential_cached"] = sequential(shared, "s2")
        runs["sweep_cached"] = sweep(shared, "o3", "auto", loaded=True)
        runs["sweep_cached_warm_up"] = sweep(shared, "o4", "1")
        runs["cli_one_after_another"] = _run(CLI_LOOP, shared, source, str(study),
                                             str(base / "cli"))
        runs["sweep_served"] = served(shared, source, study, base, args.workers)
        runs["two_plain_processes_loaded"] = two_plain_processes(study, base, shared, source)
    return runs


def check_runs(runs: dict[str, dict]) -> None:
    for name, run in runs.items():
        assert set(run["statuses"]) == {"ok"}, (name, run["statuses"])
        assert len(run["statuses"]) == (32 if name.startswith("sequential") else 16), name


def ratio(sweep: float, sequential: float) -> float:
    return sweep / sequential


def state_figures(runs: dict[str, dict], skip_cold: bool) -> dict:
    """Wall times of the sweep and of the cases one after another, per state of the cache."""
    cold = {} if skip_cold else {
        "cold": {
            "sequential_s": runs["sequential_cold"]["seconds"],
            "sweep_s": runs["sweep_cold"]["seconds"],
            "sweep_no_warm_up_s": runs["sweep_cold_no_warm_up"]["seconds"],
        },
    }
    figures = {
        **cold,
        "cached": {
            "sequential_s": runs["sequential_cached"]["seconds"],
            "sweep_s": runs["sweep_cached"]["seconds"],
            "sweep_forced_warm_up_s": runs["sweep_cached_warm_up"]["seconds"],
        },
        "loaded": {
            "sequential_s": runs["sequential_cached"]["loaded_seconds"],
            "sweep_s": runs["sweep_cached"]["loaded_seconds"],
            "two_plain_processes_s": max(
                h["seconds"] for h in runs["two_plain_processes_loaded"]["halves"]),
        },
    }
    figures["served"] = {
        "sequential_s": runs["sequential_cached"]["seconds"],
        "sweep_s": runs["sweep_served"]["seconds"],
    }
    figures["cached"]["cli_one_after_another_s"] = runs["cli_one_after_another"]["seconds"]
    return figures


def add_ratios(figures: dict) -> None:
    figures["cached"]["ratio_to_cli_one_after_another"] = ratio(
        figures["cached"]["sweep_s"], figures["cached"]["cli_one_after_another_s"])
    figures["loaded"]["ratio_two_plain_processes"] = ratio(
        figures["loaded"]["two_plain_processes_s"], figures["loaded"]["sequential_s"])
    for values in figures.values():
        values["ratio"] = ratio(values["sweep_s"], values["sequential_s"])
        for other in ("no_warm_up", "forced_warm_up"):
            if f"sweep_{other}_s" in values:
                values[f"ratio_{other}"] = ratio(values[f"sweep_{other}_s"],
                                                 values["sequential_s"])


def add_case_work(figures: dict, runs: dict[str, dict]) -> None:
    """The work inside the cases (on the workers, or the 16 cases of the first pass) and what
    each side spends outside it: imports, numba, cluster start and stop, table and files (the
    first cold case holds the compilation: no such figure for cold)."""
    figures["cached"]["sequential_case_work_s"] = sum(
        runs["sequential_cached"]["case_seconds"][:16])
    figures["loaded"]["sequential_case_work_s"] = sum(
        runs["sequential_cached"]["case_seconds"][16:])
    figures["cached"]["sweep_case_work_s"] = sum(runs["sweep_cached"]["case_seconds"])
    figures["loaded"]["sweep_case_work_s"] = sum(runs["sweep_cached"]["loaded_case_seconds"])
    # CPU time over wall time inside the cases: 1 when each process had a core to itself
    figures["loaded"]["sequential_cpu_share"] = sum(
        runs["sequential_cached"]["case_cpu_seconds"][16:]) / figures["loaded"][
        "sequential_case_work_s"]
    figures["loaded"]["sweep_cpu_share"] = sum(
        runs["sweep_cached"]["loaded_case_cpu_seconds"]) / figures["loaded"]["sweep_case_work_s"]
    for state in [name for name in ("cold", "cached") if name in figures]:
        figures[state]["sweep_start_s"] = runs[f"sweep_{state}"]["start_s"]
        figures[state]["sweep_warm_up_s"] = runs[f"sweep_{state}"]["warm_up_s"]


def figures_of(runs: dict[str, dict], skip_cold: bool) -> dict:
    figures = state_figures(runs, skip_cold)
    add_ratios(figures)
    add_case_work(figures, runs)
    return figures


def state_line(state: str, values: dict) -> str:
    line = (f"  {state:7s}: one after another {values['sequential_s']:.1f} s, sweep "
            f"{values['sweep_s']:.1f} s, ratio {values['ratio']:.2f}")
    for other, label in (("no_warm_up", "without"), ("forced_warm_up", "with")):
        if f"sweep_{other}_s" in values:
            line += (f" ({label} the client warm-up {values[f'sweep_{other}_s']:.1f} s, "
                     f"{values[f'ratio_{other}']:.2f})")
    if "cli_one_after_another_s" in values:
        line += (f" (one `tramdyn run` per case: {values['cli_one_after_another_s']:.1f} s, "
                 f"sweep / that {values['ratio_to_cli_one_after_another']:.2f})")
    if "two_plain_processes_s" in values:
        line += (f" (two plain processes, 8 cases each, no Dask: "
                 f"{values['two_plain_processes_s']:.1f} s, "
                 f"{values['ratio_two_plain_processes']:.2f})")
    return line


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=8.0, help="simulated time per case [s]")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path, default=RESULTS / "sweep.json")
    parser.add_argument("--skip-cold", action="store_true", help="leave out the cold state")
    args = parser.parse_args()
    # edits to the package not yet committed (the copy measured holds them), at the start
    state = git_state(ROOT, "src/tramdyn")
    capacity_before = parallel_capacity()
    runs = measure(args)
    capacity_after = parallel_capacity()
    check_runs(runs)
    figures = figures_of(runs, args.skip_cold)
    report = {
        "date": time.strftime("%Y-%m-%d %H:%M"),
        "commit": state["commit"],
        "uncommitted_package_files": sorted(state["modified_sources"]),
        "machine": machine_summary(),
        "python": platform.python_version(),
        "study": {"cases": 16, "vehicle": "module-a", "base": "edcs",
                  "simulated_s_per_case": args.duration, "workers": args.workers},
        "target_ratio": 0.6,
        "parallel_capacity_before_after": [capacity_before, capacity_after],
        "figures": figures,
        "runs": runs,
    }
    write_json(args.json, report)
    print(f"16 cases of module-a, edcs preset, {args.duration:g} s simulated each, "
          f"{args.workers} workers; {machine_summary()}")
    for name, values in figures.items():
        print(state_line(name, values))
    print(f"  target <= 0.6; two processes ran {capacity_before:.2f} and {capacity_after:.2f} "
          "times as fast as one, before and after (2.0: both cores free); written "
          f"{args.json}")


if __name__ == "__main__":
    main()
