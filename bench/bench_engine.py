"""Benchmark: simulated seconds per wall second of the whole engine (vehicle, contact, integrator).

Run: python bench/bench_engine.py [--duration 10] [--json bench/results/engine.json]

The per-preset table of session 1; the issue-8 benchmark (targets, accuracy, scaling, baseline,
start-up, memory) is bench/bench_performance.py.

For the `curve` and `tangent` presets on the full tram (tram35) and on one module A
(module-a), with solid axles and IRW: wall time of the time stepping (compile time and the
static-equilibrium set-up reported apart), steps, the cost per step and per right-hand side.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import RESULTS, machine_summary, write_json  # noqa: E402


def measure(preset: str, vehicle: str, mode: str, duration: float) -> dict:
    scenario = load_scenario(
        preset, [f"vehicle.name={vehicle}", f"drive.mode={mode}", f"duration={duration}"]
    )
    start = time.perf_counter()
    simulation = build_simulation(scenario)
    build = time.perf_counter() - start
    data = simulation.run()
    wall = data.attrs["wall_time_s"]
    steps = data.attrs["n_steps"]
    return {
        "preset": preset,
        "vehicle": vehicle,
        "mode": mode,
        "simulated_s": duration,
        "wall_s": wall,
        "realtime_factor": duration / wall,
        "steps": steps,
        "time_step_ms": 1e3 * data.attrs["time_step_s"],
        "us_per_step": 1e6 * wall / steps,
        "us_per_rhs": 1e6 * wall / (data.attrs.get("n_rhs") or 4 * steps),
        "integrator": data.attrs["integrator"],
        "compile_or_cache_load_s": data.attrs["compile_time_s"],
        "equilibrium_s": data.attrs["setup_time_s"],
        "build_s": build,
        "status": data.attrs["status"],
        "frictional_energy_B1_J": float(
            data["frictional_energy"]
            .sel(wheel=[w for w in data["wheel"].values if str(w).startswith("B1")])
            .sum()
        ),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--json", type=Path, default=RESULTS / "engine.json")
    args = parser.parse_args()
    rows = []
    cases = [
        (v, p, m)
        for v in ("module-a", "tram35")
        for p in ("curve", "tangent")
        for m in ("solid", "irw")
    ]
    # the drives' cost: the same edcs case with and without them
    cases += [(v, "edcs", m) for v in ("module-a", "tram35") for m in ("irw", "edcs")]
    for vehicle, preset, mode in cases:
        r = measure(preset, vehicle, mode, args.duration)
        rows.append(r)
        print(
            f"{vehicle:<9} {preset:<8} {mode:<6} {r['realtime_factor']:7.2f}x real time "
            f"({r['wall_s']:.2f} s wall, {r['us_per_step']:.1f} µs/step, "
            f"{r['us_per_rhs']:.1f} µs/rhs, dt {r['time_step_ms']:.3f} ms; compile "
            f"{r['compile_or_cache_load_s']:.1f} s, equilibrium {r['equilibrium_s']:.1f} s)"
            f" {r['status']}",
            flush=True,
        )
    report = {"machine": machine_summary(), "python": platform.python_version(), "runs": rows}
    write_json(args.json, report)


if __name__ == "__main__":
    main()
