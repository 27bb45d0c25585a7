"""Benchmark: the per-time-step contact kernel of one wheel (lookup + normal + creep forces).

Run: python bench/bench_wheel_contact.py [--calls N] [--json FILE]

Measures the cost of ``tramdyn.contact.wheel.wheel_contact`` per call inside an njit loop, with
lateral positions sweeping across tread and flange contact (so one, two and three patches are
met as in a run), for both creep laws. Compile time is reported apart (first call), warm time
per call is the best of several repetitions.
"""

from __future__ import annotations

import argparse
import platform
import sys
import time
from pathlib import Path

import numba
import numpy as np

from tramdyn.contact.creep_force import CREEP_LAW_FASTSIM, CREEP_LAW_SHE
from tramdyn.contact.geometry import ContactGeometry, GridSetup, TrackSetup, WheelsetSetup
from tramdyn.contact.hertz import combined_modulus
from tramdyn.contact.wheel import wheel_contact, work_arrays
from tramdyn.profiles.library import load_profile

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import RESULTS, machine_summary, write_json  # noqa: E402


@numba.njit(cache=True)
def _loop(n, args, u_values, h_values, law, candidates, patches, force, patch_out):
    u0, du, t0, dt, dyaw, values, height, d, r0, e_star = args
    total = 0.0
    for i in range(n):
        k = i % u_values.size
        total += wheel_contact(
            u0,
            du,
            t0,
            dt,
            dyaw,
            values,
            height,
            u_values[k],
            0.001,
            0.005,  # yaw relative to the rail (as the axle's below)
            h_values[k],
            0.0,
            1,
            d,
            r0,
            10.0,
            0.01,
            0.0,
            0.001,
            0.0,
            0.005,
            0.0,
            10.0 / r0 * (1 + 1e-3),
            0.0,
            0.0,
            e_star,
            82e9,
            0.28,
            0.3,
            law,
            0.0,
            0.2,
            300.0,
            candidates,
            patches,
            force,
            patch_out,
        )
    return total


def run(calls: int) -> dict:
    wheel = load_profile("s1002", "wheel")
    rail = load_profile("uic60", "rail")
    geometry = ContactGeometry.build(
        WheelsetSetup(wheel, 1.360, 0.46), TrackSetup(rail, 1.435, 0.014, 0.025), GridSetup()
    )
    table = geometry.left
    u0, du, t0, dt, dyaw, values, height = table.arrays()
    # lateral positions over ±8 mm around the centred position, heights 60 µm into contact
    u_centre = geometry.wheel_pose(0.0, 0.0, 0.0, "left")[0]
    u_values = u_centre + np.linspace(-0.008, 0.008, 1001)
    h_values = np.array([table.at(u, 0.001)[0] for u in u_values]) - 60e-6
    args = (
        u0,
        du,
        t0,
        dt,
        dyaw,
        values,
        height,
        geometry.taping_half_distance,
        0.46,
        combined_modulus(82e9, 0.28),
    )
    results = {}
    for name, law in (("she", CREEP_LAW_SHE), ("fastsim", CREEP_LAW_FASTSIM)):
        buffers = work_arrays()
        start = time.perf_counter()
        _loop(1, args, u_values, h_values, law, *buffers)
        first = time.perf_counter() - start
        n = calls if name == "she" else max(calls // 20, 1000)
        best = np.inf
        for _ in range(5):
            start = time.perf_counter()
            _loop(n, args, u_values, h_values, law, *buffers)
            best = min(best, time.perf_counter() - start)
        results[name] = {"calls": n, "ns_per_call": 1e9 * best / n, "first_call_s": first}
    return {
        "benchmark": "wheel_contact (lookup + multi-Hertz normal + creepages + creep forces)",
        "machine": machine_summary(),
        "python": platform.python_version(),
        "numba": numba.__version__,
        "table_build_s": geometry.build_time_s,
        "results": results,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--calls", type=int, default=2_000_000)
    parser.add_argument("--json", type=Path, default=RESULTS / "wheel_contact.json")
    args = parser.parse_args()
    report = run(args.calls)
    print(f"{'creep law':<10} {'calls':>10} {'ns/call':>10} {'first call [s]':>15}")
    for name, row in report["results"].items():
        print(
            f"{name:<10} {row['calls']:>10} {row['ns_per_call']:>10.1f} "
            f"{row['first_call_s']:>15.2f}"
        )
    print(f"table build (two wheels): {report['table_build_s']:.3f} s")
    write_json(args.json, report)


if __name__ == "__main__":
    main()
