"""Where the error-controlled stepping's time goes, and what shortens its steps (issue 19).

Run (from the repository root, with the project's environment):

    python bench/profile_adaptive.py [--vehicle tram35] [--duration 15] [--set KEY=VALUE]

One run of the ``edcs`` preset with the step log on, then:

- counts per simulated second (attempted, accepted, rejected steps, RHS, Jacobians,
  factorisations, solves), the RHS split by what asked for them;
- the steps by what ended them (free, the end or an EDCS sample, a position discontinuity of
  the layout or the irregularity, a time discontinuity), redos for an EDCS sample;
- the cost of one call of each kernel (RHS, Jacobian, factorisation, solve), timed in a
  compiled loop on the run's final state, times its count: the rest of the stepping's CPU time
  is the controller, the stops, the EDCS and the records.

Counts are deterministic; the per-call times are noisy on a shared machine (best of 5 loops).
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

for _name in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"

import numba  # noqa: E402
import numpy as np  # noqa: E402

from tramdyn.sim.integrate import compute_jacobian, factor_blocks, solve_blocks  # noqa: E402
from tramdyn.sim.rhs import rhs  # noqa: E402


@numba.njit
def _loop_rhs(n, t, state, out, args, diag):
    for _ in range(n):
        rhs(t, state, out, *args, diag)


@numba.njit
def _loop_jacobian(n, t, state, f0, args, blocks, counters, diag):
    for _ in range(n):
        compute_jacobian(t, state, f0, args, blocks, counters, diag)


@numba.njit
def _loop_factor(n, gamma_h, blocks, counters):
    for _ in range(n):
        factor_blocks(gamma_h, blocks, counters)


@numba.njit
def _loop_solve(n, blocks, vector):
    for _ in range(n):
        solve_blocks(blocks, vector)


def per_call(loop, n, *args) -> float:
    """Best of 5 of the time per call [s] (the first call compiles)."""
    loop(1, *args)
    best = np.inf
    for _ in range(5):
        start = time.thread_time()
        loop(n, *args)
        best = min(best, (time.thread_time() - start) / n)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--vehicle", default="tram35")
    parser.add_argument("--duration", type=float, default=15.0)
    parser.add_argument("--preset", default="edcs")
    parser.add_argument("--set", action="append", default=[])
    options = parser.parse_args()

    from bench.bench_tolerance_groups import state_groups
    from bench.performance.common import build, overrides_for, timed_run
    from tramdyn.sim.adaptive import (
        L_JACOBIAN,
        L_NORM,
        L_OUTCOME,
        L_STEP,
        L_STOP,
        L_WORST,
        N_LOG,
    )
    from tramdyn.sim.integrate import N_COUNTERS, allocate_blocks
    from tramdyn.sim.rhs import N_DIAG

    _, sim, _ = build([*overrides_for(options.vehicle, None, options.duration), *options.set],
                      options.preset)
    sim.step_log = np.zeros((int(60000 * options.duration), N_LOG))
    data = timed_run(sim)
    attrs = data.attrs
    T = float(data["time"].values[-1])
    cpu = float(attrs["wall_time_s"]) * float(attrs["bench_cpu_share"])
    log = sim.step_log[: sim._step_log_count[0]]
    print(f"{options.vehicle} {options.preset} {T:g} s: status {attrs['status']}, driver "
          f"{'on' if sim.drive.speed_profile is not None else 'off'}, wall "
          f"{attrs['wall_time_s']:.2f} s, core share {attrs['bench_cpu_share']:.2f}, "
          f"CPU {cpu:.2f} s ({T / cpu:.2f}x real time on CPU time); log full: "
          f"{sim._step_log_count[0] >= sim.step_log.shape[0]}")
    n = {k: int(attrs[k]) for k in ("n_accepted", "n_rejected", "n_rhs", "n_jacobians",
                                    "n_factorizations", "n_landings", "n_edcs_redos")}
    attempts = len(log)
    n_solves = 3 * attempts  # two stages and the error filter
    print("per simulated second: " + ", ".join(f"{k[2:]} {v / T:.0f}" for k, v in n.items())
          + f", attempts {attempts / T:.0f}, solves {n_solves / T:.0f}")
    width = sim.jacobian_blocks().shape[1]
    rhs_jacobian = n["n_jacobians"] * (width + 1)
    rhs_steps = attempts + n["n_accepted"]  # the second stage and the end point
    records = data.sizes["time"]
    rest = n["n_rhs"] - rhs_jacobian - rhs_steps - records
    print(f"RHS per simulated second: steps {rhs_steps / T:.0f} (stage 2 of each attempt + end "
          f"point), Jacobians {rhs_jacobian / T:.0f} ({width + 1} each), dense output records "
          f"{records / T:.0f}, other (starts, stops jumped, EDCS/driver changes) {rest / T:.0f}")

    outcome = log[:, L_OUTCOME]
    accepted = log[outcome == 0.0]
    kinds = {0: "free", 1: "end / EDCS or driver sample", 2: "position discontinuity",
             3: "time discontinuity"}
    counts = collections.Counter(accepted[:, L_STOP].astype(int))
    parts = []
    for k, v in sorted(counts.items()):
        mean = 1e3 * accepted[accepted[:, L_STOP] == k, L_STEP].mean()
        parts.append(f"{kinds[k]} {v} ({100 * v / len(accepted):.1f} %, mean {mean:.3f} ms)")
    print("accepted steps by what ended them: " + ", ".join(parts))
    print(f"rejected {np.sum(outcome == 1.0)}, redone for an EDCS sample {np.sum(outcome == 2.0)}"
          f"; matrices: new Jacobian {np.sum(log[:, L_JACOBIAN] == 1.0)}, re-factorised "
          f"{np.sum(log[:, L_JACOBIAN] == 2.0)}")
    free = accepted[accepted[:, L_STOP] == 0.0]
    q = np.percentile(free[:, L_STEP], [5, 25, 50, 75, 95]) * 1e3
    print("free accepted steps [ms], percentiles 5/25/50/75/95: "
          + " / ".join(f"{v:.3f}" for v in q) + f"; norm median {np.median(free[:, L_NORM]):.3f}")
    owner = {}
    for name, indices in state_groups(sim).items():
        for k in indices:
            owner[k] = name
    for label, rows in (("free accepted", free), ("rejected", log[outcome == 1.0])):
        c = collections.Counter(owner.get(int(k), "?") for k in rows[:, L_WORST])
        total = max(sum(c.values()), 1)
        print(f"limiting group, {label}: " + ", ".join(
            f"{k} {100 * v / total:.1f} %" for k, v in c.most_common(6)))
    stops = sim.discontinuities()[0]
    print(f"position stops: {stops.size} over the layout, "
          f"{np.sum((stops > 0) & (stops < sim.speed * T))} in the run's {sim.speed * T:.0f} m")

    # -- cost per call ----------------------------------------------------------------------
    state = np.asarray(sim.equilibrium())  # on the tangent, at speed: a typical RHS
    f0, diag0 = np.zeros(state.size), np.zeros((2 * sim.vehicle.n_axles, N_DIAG))
    args = sim._args
    rhs(T, state, f0, *args, diag0)
    blocks = allocate_blocks(
        sim.jacobian_blocks(), state.size, 2 * sim.vehicle.n_axles, sim.index_speed, 0.0,
        6 * sim.vehicle.n_bodies + 6 * np.arange(sim.vehicle.n_bodies), gauss_jordan=True,
    )
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    out, diag = np.zeros(state.size), np.zeros_like(diag0)
    t_rhs = per_call(_loop_rhs, 2000, T, state, out, args, diag)
    t_jac = per_call(_loop_jacobian, 50, T, state, f0, args, blocks, counters, diag0)
    t_fac = per_call(_loop_factor, 2000, 0.29 * 1.7e-4, blocks, counters)
    vector = f0.copy()
    t_sol = per_call(_loop_solve, 20000, blocks, vector)
    parts = {
        "RHS (steps, records, other)": (n["n_rhs"] - rhs_jacobian) * t_rhs,
        "Jacobians (their RHS included)": n["n_jacobians"] * t_jac,
        "factorisations": n["n_factorizations"] * t_fac,
        "solves": n_solves * t_sol,
    }
    print(f"per call: RHS {1e6 * t_rhs:.2f} µs, Jacobian {1e6 * t_jac:.1f} µs, factorisation "
          f"{1e6 * t_fac:.2f} µs, solve {1e6 * t_sol:.2f} µs")
    known = sum(parts.values())
    parts["rest (controller, stops, EDCS, records, norm)"] = cpu - known
    for name, value in parts.items():
        print(f"  {name:<48} {value:7.3f} s  {100 * value / cpu:5.1f} %  "
              f"({1e6 * value / max(n['n_accepted'], 1):.2f} µs per accepted step)")


if __name__ == "__main__":
    main()
