"""A 10 km route, its results streamed to disk: peak memory and cost per simulated second.

Run (from the repository root, with the project's environment):

    python bench/bench_route_memory.py                 # 10 km and 15 s runs, edcs; JSON, table
    python bench/bench_route_memory.py --mode irw      # the same in irw
    python bench/bench_route_memory.py --km 3 --mode irw --vehicle module-a   # smaller

The route is the `line` preset's 2.37 km of segments repeated (with its speed limits and stops
shifted along) and a final tangent up to the length asked for; tram35 full, `edcs` (the line
preset's mode; `--mode` for another), ERRI low seed 1, the preset's 100 Hz output. Results in
``bench/results/route_memory_<mode>.json``. Each run is a child process writing its results with
``Simulation.run(out=...)`` (what ``tramdyn run --out`` does); its peak resident memory is the
child's own ``ru_maxrss`` (``os.wait4``). The cost per simulated second is the time stepping's
(the file's ``wall_time_s``: compile or cache load and the static equilibrium excluded, the
streamed writing included), against a 15 s run of the same scenario, and along the long run in
stretches of 100 s simulated (from the progress reports: wall clock against simulated time),
so that a cost growing with the run's length would show.

The machine is shared (2 cores, other jobs): one run each, timings are indicative.
"""

from __future__ import annotations

import argparse
import copy
import datetime
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import RESULTS, ROOT, git_output, table, write_json  # noqa: E402

LINE = ROOT / "src" / "tramdyn" / "scenarios" / "presets" / "line.yaml"
#: simulated seconds per stretch of the cost-along-the-run table
STRETCH = 100.0


def route_scenario(km: float, vehicle: str, mode: str) -> dict:
    """The line preset repeated to ``km`` kilometres (limits and stops shifted with it)."""
    line = yaml.safe_load(LINE.read_text())
    from tramdyn.track.route import route_from_items

    length = route_from_items(line["track"]["route"]).end
    target = 1000.0 * km
    repeats = max(1, int(target // length))  # at least the line once
    scenario = copy.deepcopy(line)
    scenario["name"] = f"route-{km:g}km"
    scenario["description"] = f"line preset repeated {repeats} times to {km:g} km"
    scenario["vehicle"]["name"] = vehicle
    scenario["drive"]["mode"] = mode
    route, limits, stops = [], [], []
    profile = line["drive"]["speed_profile"]
    for k in range(repeats):
        route += copy.deepcopy(line["track"]["route"])
        limits += [[s + k * length, v] for s, v in profile["limits"]]
        stops += [[s + k * length, dwell] for s, dwell in profile["stops"]]
    if target - repeats * length > 1.0:
        route.append({"tangent": round(target - repeats * length, 3)})
    scenario["track"]["route"] = route
    scenario["drive"]["speed_profile"]["limits"] = limits
    scenario["drive"]["speed_profile"]["stops"] = stops
    # the preset's 290 s per 2.37 km with its stops, scaled, and a margin; the run ends at
    # the route's end
    scenario["duration"] = min(3600.0, 140.0 * km + 60.0)
    return scenario


def child(scenario_path: str, out: str, duration: str, log_path: str) -> None:
    """In the child process: run the scenario streaming to ``out``, log the progress."""
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    overrides = [] if duration == "full" else [f"duration={duration}"]
    simulation = build_simulation(load_scenario(scenario_path, overrides))
    log: list[tuple[float, float]] = []

    def progress(t: float, total: float) -> None:  # noqa: ARG001
        log.append((time.perf_counter(), t))

    data = simulation.run(progress, out=out)
    data.close()
    from tramdyn.drive.speed_profile import RECORDED
    from tramdyn.sim.rhs import N_DIAG

    # what one record takes in the run's buffers (time, state, diagnostics, authority, driver)
    record_bytes = 8 * (1 + simulation.n_state + 2 * simulation.vehicle.n_axles * N_DIAG
                        + len(simulation.vehicle.bogie_names) + len(RECORDED))
    Path(log_path).write_text(json.dumps({"log": log, "record_bytes": record_bytes}))


def run_child(scenario_path: Path, out: Path, duration: str, log_path: Path) -> dict:
    command = [sys.executable, __file__, "--child", str(scenario_path), str(out), duration,
               str(log_path)]
    start = time.perf_counter()
    process = subprocess.Popen(command, cwd=ROOT, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    err = process.stderr.read()
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        raise SystemExit(f"child failed ({code}): {err[-2000:]}")
    import xarray as xr

    with xr.open_dataset(out) as data:
        attrs = dict(data.attrs)
        simulated = float(data["time"].values[-1])
        distance = float(data["vehicle_position"].values[-1] - data["vehicle_position"].values[0])
        n_time = data.sizes["time"]
        n_events = data.sizes.get("event", 0)
    attrs.pop("config", None)
    logged = json.loads(log_path.read_text())
    log = logged["log"]
    return {
        "duration": duration,
        "max_rss_MB": usage.ru_maxrss / 1024.0,  # Linux: kilobytes
        "process_wall_s": wall,
        "stepping_wall_s": float(attrs["wall_time_s"]),
        "simulated_s": simulated,
        "distance_m": distance,
        "records": n_time,
        "file_MB": out.stat().st_size / 1e6,
        "status": attrs["status"],
        "edcs_events": n_events,
        "edcs_events_lost": (None if "edcs_events_lost" not in attrs
                             else int(attrs["edcs_events_lost"])),
        "n_steps": int(attrs["n_steps"]),
        "time_step_s": float(attrs["time_step_s"]),
        "simulated_per_wall": simulated / float(attrs["wall_time_s"]),
        "us_per_step": 1e6 * float(attrs["wall_time_s"]) / int(attrs["n_steps"]),
        "stretches": stretches(log),
        # the record arrays an in-memory run of the same length would hold (the Dataset it
        # builds from them comes on top)
        "in_memory_records_MB": n_time * logged["record_bytes"] / 1e6,
    }


def stretches(log: list) -> list[dict]:
    """Simulated seconds per wall second in successive stretches of STRETCH simulated s."""
    rows = []
    if not log:
        return rows
    start_wall, start_t = log[0]
    for wall, t in log[1:]:
        if t - start_t >= STRETCH:
            rows.append({"from_s": start_t, "to_s": t,
                         "simulated_per_wall": (t - start_t) / (wall - start_wall)})
            start_wall, start_t = wall, t
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--km", type=float, default=10.0)
    parser.add_argument("--vehicle", default="tram35")
    parser.add_argument("--mode", default="edcs")
    parser.add_argument("--short", type=float, default=15.0, help="the short run [s]")
    parser.add_argument("--child", nargs=4, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(*args.child)
        return
    scenario = route_scenario(args.km, args.vehicle, args.mode)
    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        path = folder / f"{scenario['name']}.yaml"
        path.write_text(yaml.safe_dump(scenario, sort_keys=False))
        # compile or load the kernels, build the tables: the short run's child does it first
        # (the numba and geometry caches are on disk), so neither run measured compiles
        run_child(path, folder / "warm.nc", "1", folder / "warm.json")
        load_start = os.getloadavg()[0]
        started = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
        short = run_child(path, folder / "short.nc", f"{args.short:g}", folder / "short.json")
        long = run_child(path, folder / "long.nc", "full", folder / "long.json")
        load_end = os.getloadavg()[0]
    commit = git_output("rev-parse", "--short", "HEAD")
    result = {
        "measured": started, "commit": commit, "load_average": [load_start, load_end],
        "command": "python bench/bench_route_memory.py " + " ".join(sys.argv[1:]),
        "km": args.km, "vehicle": args.vehicle, "mode": args.mode,
        "route_segments": len(scenario["track"]["route"]),
        "stops": len(scenario["drive"]["speed_profile"]["stops"]),
        "short": short, "long": long,
    }
    write_json(RESULTS / f"route_memory_{args.mode}.json", result)
    print(markdown(result))


#: the columns of the table of runs
HEADER = ["run", "simulated s", "distance m", "status", "peak RSS MB", "file MB",
          "stepping wall s", "simulated s per wall s", "µs per step",
          "records in memory without streaming, MB"]


def run_row(name: str, r: dict) -> list[str]:
    return [name, f"{r['simulated_s']:.1f}", f"{r['distance_m']:.0f}", r["status"],
            f"{r['max_rss_MB']:.0f}", f"{r['file_MB']:.1f}", f"{r['stepping_wall_s']:.1f}",
            f"{r['simulated_per_wall']:.2f}", f"{r['us_per_step']:.0f}",
            f"{r['in_memory_records_MB']:.0f}"]


def markdown(result: dict) -> str:
    """The measurement line, the table of the two runs, the EDCS events and the cost along
    the long run (docs/routes.md shows it)."""
    lines = [
        f"_Measured {result['measured']}, commit {result['commit']}, load average "
        f"{result['load_average'][0]:.2f} at start, {result['load_average'][1]:.2f} at end "
        f"(shared 2-core machine, one run each); `{result['command']}`; "
        f"{result['vehicle']}, `{result.get('mode', 'irw')}`._",
        "",
    ]
    rows = [run_row(name, result[name]) for name in ("short", "long")]
    lines += table(HEADER, rows)[:-1]  # without the table's blank line: the next part adds it
    if result.get("mode") == "edcs":
        lines += ["", "EDCS events: " + ", ".join(
            f"{name} {result[name]['edcs_events']} (lost {result[name]['edcs_events_lost']})"
            for name in ("short", "long"))]
    rows = result["long"]["stretches"]
    if rows:
        lines += ["", "Along the long run (simulated s per wall s in stretches of "
                  f"{STRETCH:g} s simulated): "
                  + ", ".join(f"{r['simulated_per_wall']:.2f}" for r in rows)]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
