"""Cold and warm start of ``tramdyn run PRESET``: where the time before the first step goes.

Run from the repository root, with the project's environment:

    python bench/bench_cold_start.py [--preset edcs] [--repeat 3] [--fresh all|numba]
                                     [--set KEY=VALUE] [--json bench/results/cold_start.json]
                                     [--tree OTHER_TREE]

Each repetition starts from empty caches in temporary folders (``--fresh all``: a new
``XDG_CACHE_HOME``, so numba's cache and the contact-geometry tables are both built, as for a new
user; ``--fresh numba``: a new ``NUMBA_CACHE_DIR`` only) and runs the CLI twice, each in a fresh
Python process: the cold run, then the warm run that loads everything from those caches. It
prints, with the median over the repetitions:

- the process's wall time and the time from the launch of the process to its first time step
  (imports, scenario, tables, compile or cache load, equilibrium);
- the compile time of every numba function (CPU time between its ``numba:compile`` events:
  inclusive of the functions compiled as its callees, and exclusive of them), with the number
  of type signatures compiled, for the cold run;
- numba's cache loads (hits) and misses of the warm run.

Wall times on a shared machine vary by tens of per cent (the process's CPU time, also printed,
less so); compare trees in interleaved runs.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CHILD = r"""
import json, os, sys, time
launch = float(os.environ["COLD_START_LAUNCH"])
marks = {"interpreter": time.time() - launch}
from numba.core import event

events = []
class Recorder(event.Listener):
    def on_start(self, ev):
        events.append((time.process_time(), True, ev.data))
    def on_end(self, ev):
        events.append((time.process_time(), False, ev.data))
event.register("numba:compile", Recorder())

import tramdyn.sim.simulation as simulation
marks["import_engine"] = time.time() - launch
calls = []
def timed(original):
    def stepper(*args):
        calls.append((time.time() - launch, time.process_time()))
        result = original(*args)
        calls.append((time.time() - launch, time.process_time()))
        return result
    return stepper
# the time-stepping kernels the Simulation calls (fixed-step; error-controlled where it exists,
# imported by the Simulation when it runs): the first call is the compile probe, the second
# the first step
import importlib
for module_name, kernel_name in (("tramdyn.sim.simulation", "run_chunk"),
                                 ("tramdyn.sim.adaptive", "run_adaptive")):
    try:
        module = importlib.import_module(module_name)
    except ImportError:
        continue
    if hasattr(module, kernel_name):
        setattr(module, kernel_name, timed(getattr(module, kernel_name)))

from tramdyn.cli import main
sys.argv = ["tramdyn", "run", *sys.argv[1:]]
try:
    main()
except SystemExit as exit:
    if exit.code not in (0, None):
        raise
marks["end"] = time.time() - launch
# calls: [probe start, probe end, first chunk start, ...]
marks["compile_probe"] = calls[1][0] - calls[0][0]
marks["compile_probe_cpu"] = calls[1][1] - calls[0][1]
marks["first_step"] = calls[2][0]
marks["first_step_cpu"] = calls[2][1]
marks["process_cpu"] = time.process_time()

def name(dispatcher):
    function = dispatcher.py_func
    return f"{function.__module__}.{function.__qualname__}"

stack, table = [], {}
for stamp, start, data in events:
    if start:
        stack.append([stamp, data, 0.0])
        continue
    begin, data, children = stack.pop()
    inclusive = stamp - begin
    if stack:
        stack[-1][2] += inclusive
    row = table.setdefault(name(data["dispatcher"]), {"inclusive": 0.0, "exclusive": 0.0,
                                                      "signatures": 0})
    row["inclusive"] += inclusive
    row["exclusive"] += inclusive - children
    row["signatures"] += 1
# top level compiles only (what a user waits for)
cache = {}
import gc, numba
for obj in gc.get_objects():
    if isinstance(obj, numba.core.registry.CPUDispatcher) and obj.overloads:
        stats = obj.stats
        cache[name(obj)] = {"hits": sum(stats.cache_hits.values()),
                            "misses": sum(stats.cache_misses.values())}
print("COLD_START_JSON " + json.dumps({"marks": marks, "compile": table, "cache": cache}))
"""


def run_once(tree: Path, env: dict, arguments: list[str]) -> dict:
    env = dict(env, PYTHONPATH=str(tree / "src"), COLD_START_LAUNCH=repr(time.time()))
    start = time.time()
    env["COLD_START_LAUNCH"] = repr(start)
    output = subprocess.run(
        [sys.executable, "-c", CHILD, *arguments], env=env, cwd=tree, capture_output=True,
        text=True,
    )
    wall = time.time() - start
    if output.returncode != 0:
        sys.exit(f"run failed:\n{output.stdout}\n{output.stderr}")
    line = next(x for x in output.stdout.splitlines() if x.startswith("COLD_START_JSON "))
    result = json.loads(line.split(" ", 1)[1])
    result["marks"]["process"] = wall
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--preset", default="edcs")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--fresh", choices=("all", "numba"), default="all")
    parser.add_argument("--set", action="append", default=[], help="scenario override KEY=VALUE")
    parser.add_argument("--json", type=Path, default=None, help="write the medians here")
    parser.add_argument("--top", type=int, default=25, help="rows of the compile table")
    parser.add_argument("--tree", type=Path, default=Path.cwd(),
                        help="source tree to measure (its src/ goes on PYTHONPATH)")
    options = parser.parse_args()
    tree = options.tree.resolve()
    runs: dict[str, list[dict]] = {"cold": [], "warm": []}
    for _ in range(options.repeat):
        with tempfile.TemporaryDirectory(prefix="tramdyn-cold-") as folder:
            env = dict(os.environ, NUMBA_NUM_THREADS="1")
            env.pop("NUMBA_CACHE_DIR", None)
            if options.fresh == "all":
                env["XDG_CACHE_HOME"] = folder
            else:
                env["NUMBA_CACHE_DIR"] = folder
            out = Path(folder) / "run.nc"
            arguments = [options.preset, "--out", str(out), "--overwrite", "--no-progress"]
            for item in options.set:
                arguments += ["--set", item]
            for kind in ("cold", "warm"):
                runs[kind].append(run_once(tree, env, arguments))
                marks = runs[kind][-1]["marks"]
                print(f"{kind}: process {marks['process']:.2f} s, first step at "
                      f"{marks['first_step']:.2f} s", flush=True)
    summary: dict = {"preset": options.preset, "fresh": options.fresh,
                     "repeat": options.repeat, "set": options.set}
    for kind, results in runs.items():
        keys = results[0]["marks"]
        summary[kind] = {k: statistics.median(r["marks"][k] for r in results) for k in keys}
    names = set().union(*(r["compile"] for r in runs["cold"]))
    table = {}
    for function in names:
        rows = [r["compile"].get(function, {"inclusive": 0.0, "exclusive": 0.0, "signatures": 0})
                for r in runs["cold"]]
        table[function] = {k: statistics.median(row[k] for row in rows)
                           for k in ("inclusive", "exclusive", "signatures")}
    summary["compile"] = table
    summary["warm_cache"] = runs["warm"][-1]["cache"]
    print()
    for kind in ("cold", "warm"):
        m = summary[kind]
        print(f"{kind} (median of {options.repeat}): process {m['process']:.2f} s; first step at "
              f"{m['first_step']:.2f} s (interpreter {m['interpreter']:.2f}, engine imported "
              f"{m['import_engine']:.2f}, compile probe {m['compile_probe']:.2f}); CPU time: "
              f"process {m['process_cpu']:.2f} s, to the first step {m['first_step_cpu']:.2f} s, "
              f"compile probe {m['compile_probe_cpu']:.2f} s")
    total = sum(row["exclusive"] for row in table.values())
    print(f"\ncold compile (CPU time of numba:compile events), exclusive sum {total:.1f} s "
          f"(inclusive = with the callees it compiled):")
    print(f"{'function':70s} {'excl s':>7s} {'incl s':>7s} {'sigs':>5s}")
    ordered = sorted(table.items(), key=lambda item: -item[1]["exclusive"])
    for function, row in ordered[: options.top]:
        print(f"{function:70s} {row['exclusive']:7.2f} {row['inclusive']:7.2f} "
              f"{row['signatures']:5.0f}")
    rest = ordered[options.top:]
    if rest:
        print(f"{'(' + str(len(rest)) + ' more)':70s} "
              f"{sum(r['exclusive'] for _, r in rest):7.2f}")
    misses = {k: v for k, v in summary["warm_cache"].items() if v["misses"]}
    hits = sum(v["hits"] for v in summary["warm_cache"].values())
    print(f"\nwarm run: {hits} cache loads, misses: {misses or 'none'}")
    if options.json is not None:
        options.json.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
