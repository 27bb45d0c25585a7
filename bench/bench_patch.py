"""Per-call cost of the per-patch contact kernels, measured inside numba loops.

    python bench/bench_patch.py [--quick]

Times (ns per call, best of several repeats) for:
  * patch_creep_forces with SHE and with FASTSIM (21 x 21),
  * hertz_from_penetration + kalker_coefficients (the normal problem of one patch),
  * patch_creepages (kinematics of one patch),
  * one wheel with three patches: normal + creepages + SHE for each.
Inputs vary slightly from call to call so that nothing is hoisted out of the loops. The first call
of each loop (numba compilation, or loading the cache) is timed apart. Prints a table and writes
bench/results/patch.json.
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

from tramdyn.contact.creep_force import CREEP_LAW_FASTSIM, CREEP_LAW_SHE, patch_creep_forces
from tramdyn.contact.creepage import SIDE_LEFT, patch_creepages
from tramdyn.contact.hertz import combined_modulus, hertz_from_penetration
from tramdyn.contact.kalker import kalker_coefficients

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import RESULTS, write_json  # noqa: E402

G, NU, MU, SPEED = 82e9, 0.28, 0.3, 10.0
E_STAR = combined_modulus(G, NU)
A_CURV, B_CURV = 1.0 / (2 * 0.46), 1.0 / (2 * 0.3)  # wheel 0.46 m on a 300 mm crown


@njit
def loop_creep(law: int, n: int) -> float:
    total = 0.0
    for i in range(n):
        d = 1e-9 * (i % 7)
        fx, fy, mz, p = patch_creep_forces(
            law, 28.5e3, 4.7e-3 + d, 3.6e-3, 1.5e-3 + d, -8e-4, 0.3, MU, G, NU, SPEED
        )
        total += fx + fy + mz + p
    return total


@njit
def loop_normal(n: int) -> float:
    total = 0.0
    for i in range(n):
        delta = 5e-5 + 1e-9 * (i % 7)
        force, a, b = hertz_from_penetration(A_CURV, B_CURV + 1e-6 * (i % 3), delta, E_STAR)
        c11, c22, c23, c33 = kalker_coefficients(a, b, NU)
        total += force + c11 + c22 + c23 + c33
    return total


@njit
def loop_creepage(n: int) -> float:
    total = 0.0
    for i in range(n):
        d = 1e-6 * (i % 7)
        # contact point 0.75 m lateral, no longitudinal lead (the wheel's vertical plane)
        xi, eta, phi = patch_creepages(
            SPEED, 0.01, 0.0, 1e-3, 0.0, 2e-3 + d, 0.05, SPEED / 0.46, 0.0, 0.75, 0.46, 0.0,
            0.0, 0.025, SIDE_LEFT,
        )  # fmt: skip
        total += xi + eta + phi
    return total


@njit
def loop_wheel_three_patches(n: int) -> float:
    """Normal problem, creepages and SHE for three patches (tread, flange root, flange)."""
    total = 0.0
    for i in range(n):
        d = 1e-9 * (i % 7)
        for k in range(3):
            gamma = 0.025 + 0.5 * k
            force, a, b = hertz_from_penetration(A_CURV, B_CURV * (1 + k), 4e-5 + d, E_STAR)
            xi, eta, phi = patch_creepages(
                SPEED, 0.01, 0.0, 1e-3, 0.0, 2e-3, 0.05, SPEED / 0.46, 0.0, 0.75,
                0.46 + 0.01 * k, 0.0, 0.0, gamma, SIDE_LEFT,
            )  # fmt: skip
            fx, fy, mz, p = patch_creep_forces(
                CREEP_LAW_SHE, force, a, b, xi, eta, phi, MU, G, NU, SPEED
            )
            total += fx + fy + mz + p
    return total


def _time(func, args_first, args_run, n_calls, repeats):
    start = time.perf_counter()
    func(*args_first)
    first = time.perf_counter() - start
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        func(*args_run)
        best = min(best, time.perf_counter() - start)
    return first, best / n_calls * 1e9


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls (smoke run)")
    parser.add_argument("--out", type=Path, default=RESULTS / "patch.json")
    args = parser.parse_args()
    scale = 0.01 if args.quick else 1.0
    n_cheap = int(2_000_000 * scale) or 1
    n_fastsim = int(50_000 * scale) or 1
    cases = [
        ("patch_creep_forces SHE", loop_creep, (CREEP_LAW_SHE,), n_cheap),
        ("patch_creep_forces FASTSIM 21x21", loop_creep, (CREEP_LAW_FASTSIM,), n_fastsim),
        ("hertz_from_penetration + kalker_coefficients", loop_normal, (), n_cheap),
        ("patch_creepages", loop_creepage, (), n_cheap),
        (
            "one wheel, 3 patches: normal + creepages + SHE",
            loop_wheel_three_patches,
            (),
            n_cheap // 3,
        ),
    ]
    rows = []
    for name, func, extra, n_calls in cases:
        first, ns = _time(func, (*extra, 1), (*extra, n_calls), n_calls, repeats=5)
        rows.append({"kernel": name, "ns_per_call": ns, "first_call_s": first, "calls": n_calls})
    width = max(len(r["kernel"]) for r in rows)
    print(f"{'kernel':<{width}}  {'ns/call':>10}  {'first call [s]':>14}  calls")
    for r in rows:
        print(
            f"{r['kernel']:<{width}}  {r['ns_per_call']:10.1f}  {r['first_call_s']:14.3f}"
            f"  {r['calls']}"
        )
    result = {
        "benchmark": "bench/bench_patch.py",
        "quick": args.quick,
        "numba": numba.__version__,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor(),
        "cpu_count": os.cpu_count(),
        "results": rows,
    }
    write_json(args.out, result)
    print(f"written {args.out}")


if __name__ == "__main__":
    main()
