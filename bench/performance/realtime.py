"""a. Real-time factor: simulated s per wall s of the time stepping, ``edcs`` 15 s, warm, one
core, on tram35, module-a and tram35 with layout A (issue 19's targets: 30x and 150x)."""

from __future__ import annotations

import statistics

from bench.performance.common import (
    PRESET,
    RUN_METRICS,
    build,
    chosen_methods,
    default_label,
    measured_line,
    method_label,
    not_measured,
    overrides_for,
    quick_note,
    run_metrics,
    step_statistics,
    target,
    timed_run,
    warm_up,
)
from bench.report import fmt, table

NAME = "realtime"
TITLE = "a. Real-time factor"
CASES = (("tram35", None), ("module-a", None), ("tram35", "A"))
#: issue 19: the median real-time factor of each vehicle on the edcs case
TARGETS = (("tram35", 30.0), ("module-a", 150.0))


def measure(options) -> dict:
    methods = chosen_methods(options.methods)
    warm_up(methods)
    rows = []
    for vehicle, layout in CASES:
        for method in methods:
            rows.append(measure_case(vehicle, layout, method, options))
            print_row(rows[-1])
    return {"preset": PRESET, "duration_s": options.duration, "repeat": options.repeat,
            "default_method": default_label(rows), "rows": rows}


def measure_case(vehicle: str, layout: str | None, method: str | None, options) -> dict:
    """``options.repeat`` runs of one case; the metrics kept for the accuracy section."""
    runs = []
    for _ in range(options.repeat):
        _, simulation, build_s = build(overrides_for(vehicle, layout, options.duration, method))
        data = timed_run(simulation)
        stats = step_statistics(data)
        stats["build_s"] = build_s
        runs.append(stats)
        RUN_METRICS[(vehicle, layout, method_label(method, data.attrs), options.duration)] = (
            run_metrics(data))
    return case_row(vehicle, layout, method_label(method, data.attrs), runs, simulation,
                    data.attrs)


def case_row(vehicle: str, layout: str | None, method: str, runs: list[dict], simulation,
             attrs) -> dict:
    """The section's row of one case from its runs' statistics (the last run's counters)."""
    factors = [r["realtime_factor"] for r in runs]
    cpu_factors = [r["realtime_factor_cpu"] for r in runs]
    walls = [r["wall_s"] for r in runs]
    last = runs[-1]
    return {
        "vehicle": vehicle,
        "layout": layout,
        "method": method,
        "integrator": last["integrator"],
        "status": last["status"],
        "simulated_s": last["simulated_s"],
        "n_bodies": simulation.vehicle.n_bodies,
        "n_wheels": 2 * simulation.vehicle.n_axles,
        "n_state": simulation.n_state,
        "realtime_factor_best": max(factors),
        "realtime_factor_median": statistics.median(factors),
        "realtime_factor_cpu_best": max(cpu_factors),
        "realtime_factor_cpu_median": statistics.median(cpu_factors),
        "cpu_share_min": min(r["cpu_share"] for r in runs),
        "wall_s_best": min(walls),
        "wall_s_median": statistics.median(walls),
        "n_steps": last["n_steps"],
        "n_rejected": last["counters"].get("n_rejected", 0),
        "min_step_ms": 1e3 * float(attrs.get("min_step_s", last["time_step_ms"] / 1e3)),
        "max_step_ms": 1e3 * float(attrs.get("max_step_s", last["time_step_ms"] / 1e3)),
        "n_rhs": last["n_rhs"],
        "n_rhs_estimated": last["n_rhs_estimated"],
        "n_jacobians": last["n_jacobians"],
        "time_step_ms": last["time_step_ms"],
        "us_per_rhs_best": 1e6 * min(walls) / max(last["n_rhs"], 1),
        "us_per_step_best": 1e6 * min(walls) / max(last["n_steps"], 1),
        "compile_or_cache_load_s_first": runs[0]["compile_or_cache_load_s"],
        "equilibrium_s_median": statistics.median(r["equilibrium_s"] for r in runs),
        "build_s_median": statistics.median(r["build_s"] for r in runs),
        "counters": last["counters"],
        "runs": [{k: r[k] for k in ("wall_s", "realtime_factor", "cpu_share",
                                    "compile_or_cache_load_s", "equilibrium_s",
                                    "build_s")} for r in runs],
    }


def print_row(row: dict) -> None:
    print(f"  {row['vehicle']:<8} {row['layout'] or '-':<8} {row['method']:<5} "
          f"{row['realtime_factor_best']:7.2f}x best {row['realtime_factor_median']:7.2f}x"
          f" median (CPU time: {row['realtime_factor_cpu_median']:.2f}x, core share "
          f"{row['cpu_share_min']:.2f})  {row['us_per_step_best']:6.1f} µs/step "
          f"{row['us_per_rhs_best']:5.1f} µs/RHS  steps {row['n_steps']} "
          f"RHS {row['n_rhs']} Jac {row['n_jacobians']}"
          f"  load {row['compile_or_cache_load_s_first']:.2f} s equilibrium "
          f"{row['equilibrium_s_median']:.2f} s  {row['status']}", flush=True)


def targets(section: dict | None) -> list[dict]:
    out = []
    for vehicle, limit in TARGETS:
        row = None
        if section:
            method = section.get("default_method")
            row = next((r for r in section["rows"] if r["vehicle"] == vehicle
                        and r["layout"] is None and r["method"] == method), None)
        label = "full tram (tram35)" if vehicle == "tram35" else "single module (module-a)"
        if not row:
            out.append(target(f"{label}, edcs 15 s, warm, one core", f">= {limit:g}x real time",
                              "–", None))
            continue
        shared = (f"core shared (share {row['cpu_share_min']:.2f}): "
                  f"{row['realtime_factor_cpu_median']:.2f}x on CPU time"
                  if row.get("cpu_share_min", 1.0) < 0.95 else "")
        out.append(target(
            f"{label}, edcs {section['duration_s']:g} s, warm, one core",
            f">= {limit:g}x real time (median)",
            f"{row['realtime_factor_median']:.2f}x median, {row['realtime_factor_best']:.2f}x"
            f" best ({row['method']})",
            row["realtime_factor_median"] >= limit and row["status"] == "ok",
            "; ".join(filter(None, [quick_note(section), shared]))))
    return out


INTRODUCTION = (
    "cache. µs per RHS = stepping wall time over the number of right-hand sides (the "
    "whole step's work, so an upper bound of one RHS); RHS counts marked * are "
    "4 per RK4 step (the engine did not count them). Load = compile or cache load of "
    "the first of the runs in the process (later cases reuse what is loaded). Core "
    "share = CPU time of the stepping over its wall time (below 1: another job had "
    "the core part of the time); sim s / CPU s is what a core of its own would give. "
    "The targets use the wall-clock median. Steps: accepted steps; the smallest "
    "includes steps shortened to end on a discontinuity or an EDCS sample; mean "
    "step = simulated time over accepted steps.")
HEADER = ["vehicle", "method", "sim s / wall s best", "median", "sim s / CPU s median",
          "core share (min)", "wall s (median)", "steps (accepted)", "rejected", "RHS",
          "Jacobians", "mean step ms", "smallest / largest step ms", "µs/step", "µs/RHS",
          "load s", "equilibrium s", "build s", "status"]


def document(section: dict | None) -> list[str]:
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    lines = [heading, "", measured_line(section), "",
             f"`{PRESET}` preset ({section['duration_s']:g} s simulated, 36 km/h, ERRI high, "
             f"EDCS drives), {section['repeat']} run(s) each after a warm-up that fills numba's "
             + INTRODUCTION, ""]
    return lines + table(HEADER, [table_row(r) for r in section["rows"]])


def table_row(r: dict) -> list:
    return [
        r["vehicle"] + (f" layout {r['layout']}" if r["layout"] else ""), r["method"],
        fmt(r["realtime_factor_best"]), fmt(r["realtime_factor_median"]),
        fmt(r["realtime_factor_cpu_median"]), fmt(r["cpu_share_min"]),
        fmt(r["wall_s_median"], 3), r["n_steps"], r.get("n_rejected", "–"),
        f"{r['n_rhs']}{'*' if r['n_rhs_estimated'] else ''}", fmt(r["n_jacobians"]),
        fmt(r["time_step_ms"], 4), step_range(r), fmt(r["us_per_step_best"], 1),
        fmt(r["us_per_rhs_best"], 1),
        fmt(r["compile_or_cache_load_s_first"]), fmt(r["equilibrium_s_median"]),
        fmt(r["build_s_median"]), r["status"]]


def step_range(row: dict) -> str:
    if "min_step_ms" not in row:
        return "–"
    return f"{row['min_step_ms']:.2g} / {row['max_step_ms']:.3g}"
