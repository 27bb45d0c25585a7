"""Per-call cost of the drive kernels, measured inside numba loops.

    python bench/bench_drive.py [--quick] [--json PATH]

Times (ns per call, best of several repeats) for the reference tram (16 wheels, 8 axles,
4 bogies) with the packaged drive set:
  * drive_derivatives (PMSM + DCS of 16 wheels),
  * escs_references (8 axles),
  * drive_system_derivatives (both: what one RHS evaluation costs),
  * edcs_update (4 bogies, at the engine step 1/3 ms, the shafts switching off and on).
Inputs change from call to call so that nothing is hoisted out of the loops. The first call of
each loop (numba compilation or cache load) is timed apart. Prints a table; ``--json`` also
writes the numbers to a file.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numba
import numpy as np
from numba import njit

from tramdyn.drive.dcs import DriveLayout, drive_derivatives, steady_drive_state
from tramdyn.drive.edcs import EdcsBuffers, edcs_update
from tramdyn.drive.escs import drive_system_derivatives, escs_references
from tramdyn.drive.parameters import load_drive

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import write_json  # noqa: E402

N_WHEELS, N_AXLES, N_BOGIES = 16, 8, 4
STEP = 1.0 / 3000.0


@njit
def loop_drive(n, speed, reference, state, d_state, torque, params):
    total = 0.0
    for i in range(n):
        speed[i % speed.size] += 1e-9
        drive_derivatives(0.0, speed, reference, state, d_state, torque, params)
        total += d_state[1] + torque[3]
    return total


@njit
def loop_escs(n, speed, authority, axles, state, d_state, reference, params):
    total = 0.0
    for i in range(n):
        speed[i % speed.size] += 1e-9
        escs_references(0.0, speed, 100.0, authority, axles, state, d_state, reference,
                        reference, params)
        total += reference[0] + d_state[-1]
    return total


@njit
def loop_system(n, speed, authority, axles, state, d_state, reference, torque, drive_params,
                escs_params):
    total = 0.0
    for i in range(n):
        speed[i % speed.size] += 1e-9
        drive_system_derivatives(0.0, speed, 100.0, authority, axles, state, d_state,
                                 reference, reference, torque, drive_params, escs_params)
        total += torque[0] + d_state[-1]
    return total


@njit
def loop_edcs(n, dt, reference, speed, trailing, params, state, ring, event_time, event_bogie,
              event_kind, event_count, axle_bogie, axle_authority):
    total = 0.0
    for i in range(n):
        t = (i + 1) * dt
        # 8 s cycles: 3 s of curve (torque difference above the threshold, IRW speeds), then
        # tangent: every bogie switches off and on again once per cycle
        in_curve = (t % 8.0) < 3.0
        for b in range(trailing.shape[0]):
            reference[trailing[b, 1]] = 4400.0 * axle_authority[2 * b] if in_curve else 100.0
            speed[trailing[b, 0]] = 30.0 + (0.45 * (1.0 - axle_authority[2 * b])
                                            if in_curve else 1e-3 * (i % 3))
        edcs_update(t, dt, reference, speed, trailing, params, state, ring, event_time,
                    event_bogie, event_kind, event_count, axle_bogie, axle_authority)
        total += axle_authority[0]
    return total


def best_ns(fn, args, n, repeats):
    start = time.perf_counter()
    fn(1, *args)
    first = time.perf_counter() - start
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn(n, *args)
        best = min(best, time.perf_counter() - start)
    return best / n * 1e9, first


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls and repeats")
    parser.add_argument("--json", help="also write the results to this JSON file")
    options = parser.parse_args()
    n, repeats = (20_000, 3) if options.quick else (200_000, 5)

    drive = load_drive()
    drive_params, escs_params = drive.drive_array(), drive.escs_array()
    layout = DriveLayout(N_WHEELS, N_AXLES)
    rng = np.random.default_rng(0)
    speed = 30.0 + rng.normal(0.0, 0.01, N_WHEELS)
    reference = rng.uniform(-2000.0, 2000.0, N_WHEELS)
    state = layout.zeros()
    steady_drive_state(state, speed, reference, drive_params)
    d_state = layout.zeros()
    torque = np.zeros(N_WHEELS)
    axles = np.array([[2 * a, 2 * a + 1] for a in range(N_AXLES)], dtype=np.int64)
    authority = np.ones(N_AXLES)

    results = {}
    results["drive_derivatives (16 wheels)"] = best_ns(
        loop_drive, (speed, reference, state, d_state, torque, drive_params), n, repeats)
    results["escs_references (8 axles)"] = best_ns(
        loop_escs, (speed, authority, axles, state, d_state, reference, escs_params), n,
        repeats)
    results["drive_system_derivatives (16 wheels, 8 axles)"] = best_ns(
        loop_system, (speed, authority, axles, state, d_state, reference, torque, drive_params,
                      escs_params), n, repeats)

    buffers = EdcsBuffers.allocate(drive.edcs_array(STEP), N_BOGIES, max_events=1 << 16)
    trailing = np.array([[4 * b + 2, 4 * b + 3] for b in range(N_BOGIES)], dtype=np.int64)
    axle_bogie = np.repeat(np.arange(N_BOGIES, dtype=np.int64), 2)
    axle_authority = np.ones(N_AXLES)
    edcs_reference = np.zeros(N_WHEELS)
    edcs_speed = np.full(N_WHEELS, 30.0)
    results["edcs_update (4 bogies)"] = best_ns(
        loop_edcs, (STEP, edcs_reference, edcs_speed, trailing, buffers.params, buffers.state,
                    buffers.ring, buffers.event_time, buffers.event_bogie, buffers.event_kind,
                    buffers.event_count, axle_bogie, axle_authority), n, repeats)
    events = int(buffers.event_count[0])

    print(f"{'kernel':50s} {'ns/call':>10s} {'first call [s]':>15s}")
    for name, (ns, first) in results.items():
        print(f"{name:50s} {ns:10.1f} {first:15.3f}")
    print(f"(edcs loop: {events} switching events recorded over all repeats)")
    if options.json:
        payload = {
            "machine": platform.platform(), "python": platform.python_version(),
            "numba": numba.__version__, "cpu_count": os.cpu_count(), "calls": n,
            "repeats": repeats,
            "ns_per_call": {name: round(ns, 1) for name, (ns, _) in results.items()},
        }
        write_json(options.json, payload)


if __name__ == "__main__":
    main()
