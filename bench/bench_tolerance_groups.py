"""Tolerance candidates of the error-controlled default against rk4 at 1/24 ms (issue 19): step
and right-hand-side counts, which state group sets the steps, and the accuracy numbers.

Run (from the repository root, with the project's environment):

    python bench/bench_tolerance_groups.py --label default
    python bench/bench_tolerance_groups.py --label roll5e-4 \\
        --set solver.atol.axle_roll_velocities=5e-4 --cases t1,t2,t3
    python bench/bench_tolerance_groups.py --label rms --controller norm=1
    python bench/bench_tolerance_groups.py --summary

Cases: ``tram35`` and ``module-a`` (``edcs``, 15 s), ``t1`` ... ``t20`` (``tangent``, IRWs, 10 s,
irregularity seed N). Each candidate is the default with the ``--set`` overrides. The references
are those of the accuracy section (``bench/bench_performance.py --accuracy``): seeds 1-3 and the
``edcs`` cases from its cache, further seeds from ``bench/results/tolerance_groups_reference.json``
(computed when missing). A reference computed on other engine source is used all the same and
marked stale: rk4 does not read the tolerances (its runs are bit-identical across them).

Counts are machine-independent, so they are the speed measure here (the machine is shared).
The limiting group of a step is the state group of the largest error ratio of the accepted
steps that were not shortened to a stop (the step log of :mod:`tramdyn.sim.adaptive`).
Results: ``bench/results/tolerance_groups.json`` (one entry per label and case).
"""

from __future__ import annotations

import argparse
import collections
import math
import os
import statistics
import sys
import types
from pathlib import Path

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

for _name in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"

from bench.report import RESULTS as RESULTS_DIR  # noqa: E402
from bench.report import now, read_json, write_json  # noqa: E402

RESULTS = RESULTS_DIR / "tolerance_groups.json"
EXTRA_REFERENCES = RESULTS_DIR / "tolerance_groups_reference.json"
DOFS = ("x", "y", "z", "roll", "pitch", "yaw")
KINDS = ("carbody", "bogie", "axle")
#: cases whose references the accuracy section keeps
ACCURACY_SECTION_CASES = ("tram35", "module-a", "t1", "t2", "t3")


def case(short: str) -> tuple:
    """(vehicle, preset, extra overrides, duration) of a case name."""
    from bench.performance.common import PRESET

    if short in ("tram35", "module-a"):
        return short, PRESET, (), 15.0
    seed = int(short[1:])
    return "tram35", "tangent", ("drive.mode=irw", f"track.irregularity.seed={seed}"), 10.0


def state_groups(sim) -> dict[str, list[int]]:
    """Name of every state's group (kind, coordinate, position or velocity) -> indices."""
    vehicle = sim.vehicle
    nb = vehicle.n_bodies
    groups = collections.defaultdict(list)
    for body in range(nb):
        kind = KINDS[int(vehicle.body_kind[body])]
        for dof, name in enumerate(DOFS):
            groups[f"{kind} {name} position"].append(6 * body + dof)
            groups[f"{kind} {name} velocity"].append(6 * nb + 6 * body + dof)
    groups["spins"] = list(range(12 * nb, sim.index_s))
    groups["vehicle position"] = [sim.index_s]
    groups["vehicle speed"] = [sim.index_speed]
    groups["drive"] = list(range(sim.index_drive, sim.index_electrical))
    return groups


def limiting_groups(sim) -> dict[str, float]:
    """Share of the free accepted steps whose largest error ratio is in each group."""
    from tramdyn.sim.adaptive import L_OUTCOME, L_STOP, L_WORST

    log = sim.step_log[: sim._step_log_count[0]]
    free = log[(log[:, L_OUTCOME] == 0.0) & (log[:, L_STOP] == 0.0)]
    owner = {}
    for name, indices in state_groups(sim).items():
        for k in indices:
            owner[k] = name
    counts = collections.Counter(owner.get(int(k), "?") for k in free[:, L_WORST])
    total = max(sum(counts.values()), 1)
    return {name: n / total for name, n in counts.most_common() if n / total >= 0.001}


def measure(short: str, overrides: list[str], controller: dict | None = None,
            reference_cache: Path | None = None) -> dict:
    import numpy as np

    from bench.performance.accuracy import reference_metrics
    from bench.performance.common import (
        REFERENCE_CACHE,
        build,
        overrides_for,
        relative_errors,
        run_metrics,
        timed_run,
    )
    from tramdyn.sim.adaptive import CONTROLLER, L_OUTCOME, L_STEP, N_LOG

    vehicle, preset, extra, duration = case(short)
    cache = REFERENCE_CACHE if short in ACCURACY_SECTION_CASES else EXTRA_REFERENCES
    if reference_cache is not None:  # a model variant: its own references
        cache = reference_cache
    options = types.SimpleNamespace(refresh_reference=False, reuse_reference=True,
                                    reference_cache=cache)
    reference = reference_metrics(vehicle, None, duration, options, preset, extra)
    _, sim, _ = build([*overrides_for(vehicle, None, duration, None), *extra, *overrides], preset)
    saved = dict(CONTROLLER)
    CONTROLLER.update(controller or {})  # copied into the run's settings array
    sim.step_log = np.zeros((int(60000 * duration), N_LOG))
    try:
        data = timed_run(sim)
    finally:
        CONTROLLER.clear()
        CONTROLLER.update(saved)
    metrics = run_metrics(data)
    errors = relative_errors(metrics, reference["reference"]["metrics"])
    attrs = data.attrs
    simulated = float(data["time"].values[-1])
    log = sim.step_log[: sim._step_log_count[0]]
    accepted = log[log[:, L_OUTCOME] == 0.0]
    return {
        "overrides": overrides, "controller": controller or {}, "status": str(attrs["status"]),
        "simulated_s": simulated,
        "n_accepted": int(attrs["n_accepted"]), "n_rejected": int(attrs["n_rejected"]),
        "n_rhs": int(attrs["n_rhs"]), "n_jacobians": int(attrs["n_jacobians"]),
        "n_factorizations": int(attrs["n_factorizations"]),
        "rhs_per_s": int(attrs["n_rhs"]) / simulated,
        "mean_step_ms": 1e3 * float(attrs["time_step_s"]),
        "share_at_max_step": float(np.mean(accepted[:, L_STEP]
                                           >= sim.solver.max_step * (1.0 - 1e-9))),
        "step_log_full": bool(sim._step_log_count[0] >= sim.step_log.shape[0]),
        "limiting_groups": limiting_groups(sim),
        "frictional_energy_error": errors["frictional_energy"],
        "frictional_energy_max_abs": errors["frictional_energy_max_abs"],
        "peak_lateral_force_error": errors["peak_lateral_force"],
        "peak_lateral_force_max_abs": errors["peak_lateral_force_max_abs"],
        "reference_stale": bool(reference.get("stale")), "measured_at": now(),
    }


def summary(results: dict) -> None:
    """One line per label: the edcs cases, the tangent seeds (worst, spread, mean of the
    per-bogie errors), against the label ``default`` where there is one."""
    base = results.get("default", {})
    for label, cases in results.items():
        line = [label]
        for short in ("tram35", "module-a"):
            if short in cases:
                row = cases[short]
                ratio = (base[short]["rhs_per_s"] / row["rhs_per_s"]) if short in base else 1.0
                line.append(f"{short}: {row['rhs_per_s']:.0f} RHS/s ({ratio:.2f}x), "
                            f"{row['n_accepted']}/{row['n_rejected']}, energy "
                            f"{100 * row['frictional_energy_max_abs']:.3f} %, peak "
                            f"{100 * row['peak_lateral_force_max_abs']:.2f} %")
        seeds = sorted((k for k in cases if k[0] == "t" and k[1:].isdigit()),
                       key=lambda k: int(k[1:]))
        if seeds:
            errors = [e for k in seeds for e in cases[k]["frictional_energy_error"].values()]
            rhs = statistics.mean(cases[k]["rhs_per_s"] for k in seeds)
            sd = statistics.stdev(errors) if len(errors) > 1 else float("nan")
            half = 1.96 * sd / math.sqrt(len(errors))
            line.append(f"tangent seeds {seeds[0][1:]}-{seeds[-1][1:]} ({len(seeds)}): {rhs:.0f} "
                        f"RHS/s, energy worst {100 * max(map(abs, errors)):.2f} %, sd "
                        f"{100 * sd:.2f} %, mean {100 * statistics.mean(errors):+.3f} ± "
                        f"{100 * half:.3f} %")
        print(" | ".join(line))


def main(argv: list[str] | None = None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--label", help="name of the candidate in the JSON")
    p.add_argument("--set", action="append", default=[], help="scenario override (repeat)")
    p.add_argument("--controller", action="append", default=[],
                   help="KEY=VALUE of tramdyn.sim.adaptive.CONTROLLER for this candidate (repeat)")
    p.add_argument("--cases", default="tram35,module-a," + ",".join(f"t{k}" for k in range(1, 11)))
    p.add_argument("--json", type=Path, default=RESULTS)
    p.add_argument("--reference-cache", type=Path,
                   help="references of every case from (and computed into) this file instead")
    p.add_argument("--summary", action="store_true", help="print the JSON's table, run nothing")
    options = p.parse_args(argv)
    results = read_json(options.json)
    if not options.summary:
        if not options.label:
            p.error("--label is needed to run")
        controller = {k: float(v) for k, v in (item.split("=") for item in options.controller)}
        for short in options.cases.split(","):
            row = measure(short, options.set, controller, options.reference_cache)
            results.setdefault(options.label, {})[short] = row
            write_json(options.json, results)
            print(f"{options.label:<16} {short:<9} {row['rhs_per_s']:7.0f} RHS/s, "
                  f"{row['n_accepted']}/{row['n_rejected']} steps, energy "
                  f"{100 * row['frictional_energy_max_abs']:.3f} %, peak "
                  f"{100 * row['peak_lateral_force_max_abs']:.2f} %, {row['status']}; limiting "
                  + ", ".join(f"{k} {100 * v:.0f} %"
                              for k, v in list(row["limiting_groups"].items())[:3]), flush=True)
    summary(results)


if __name__ == "__main__":
    main()
