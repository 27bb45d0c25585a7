"""b. Accuracy against a tight reference: frictional energy per bogie, peak |lateral force| of
the leading bogie's wheels and peak Y/Q of the engine's integrators against rk4 at 1/24 ms
(issue 19), the reference cached while the engine's source is unchanged."""

from __future__ import annotations

import hashlib

from bench.performance.common import (
    PRESET,
    ROOT,
    RUN_METRICS,
    build,
    chosen_methods,
    default_label,
    measured_line,
    method_label,
    not_measured,
    overrides_for,
    quick_note,
    relative_errors,
    run_metrics,
    solver_methods,
    step_statistics,
    target,
    timed_run,
)
from bench.report import fmt, now, pct, read_json, table, write_json

NAME = "accuracy"
TITLE = "b. Accuracy against a tight reference"
#: the tight reference: rk4 at 1/24 ms (issue 19; 8x finer than rk4's default 1/3 ms)
REFERENCE_STEP = 1.0 / 24000.0
#: its own check: the same at 1/12 ms (their difference bounds the reference's step error)
REFERENCE_CHECK_STEP = 1.0 / 12000.0
#: (vehicle, layout, preset, extra overrides, label): issue 19's cases
CASES = (
    ("tram35", None, PRESET, (), "tram35"),
    ("module-a", None, PRESET, (), "module-a"),
    *(("tram35", None, "tangent", ("drive.mode=irw", f"track.irregularity.seed={seed}"),
       f"tangent IRW seed {seed}") for seed in (1, 2, 3)),
)
#: the tangent preset's own duration
TANGENT_DURATION = 10.0


def engine_digest() -> str:
    """Digest of the engine's source (everything but the CLI, sweeps and reports) and of the
    parameter sets and presets: a cached reference is reused only while it is unchanged.

    Not :func:`tramdyn.engine_digest` (the numba cache's key): that one leaves out the
    scenarios and the YAML files, which change a reference run too.
    """
    root = ROOT / "src" / "tramdyn"
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        relative = path.relative_to(root).as_posix()
        if relative.split("/")[0] in ("cli", "sweep", "analysis"):
            continue
        digest.update(relative.encode())
        digest.update(path.read_bytes())
    for path in sorted((root / "params").glob("*.yaml")) + sorted(
            (root / "scenarios" / "presets").glob("*.yaml")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def reference_name(vehicle: str, layout: str | None, duration: float, preset: str,
                   extra: tuple) -> str:
    name = f"{vehicle}-{layout or 'own'}-{duration:g}s"
    if preset != PRESET or extra:
        name = "-".join([preset, *extra, name]).replace("=", "_")
    return name


def reference_metrics(vehicle: str, layout: str | None, duration: float, options,
                      preset: str = PRESET, extra: tuple = ()) -> dict:
    """The tight reference of a case (and its half-as-tight check), from the cache if valid."""
    name = reference_name(vehicle, layout, duration, preset, extra)
    cache = read_json(options.reference_cache)
    digest = engine_digest()
    entry = cache.get(name)
    if entry is not None and not options.refresh_reference:
        if entry["engine_digest"] == digest or options.reuse_reference:
            return {**entry, "reused": True, "stale": entry["engine_digest"] != digest}
    _, known = solver_methods()
    method = "rk4" if "rk4" in known else None
    results = {}
    for label, step in (("reference", REFERENCE_STEP), ("check", REFERENCE_CHECK_STEP)):
        print(f"  computing the {label} of {name}: rk4 at {1e3 * step:.5f} ms ...", flush=True)
        overrides = [*overrides_for(vehicle, layout, duration, method, step), *extra]
        _, simulation, _ = build(overrides, preset)
        data = timed_run(simulation)
        results[label] = {"overrides": overrides, "metrics": run_metrics(data),
                          "stats": step_statistics(data)}
    entry = {
        "engine_digest": digest,
        "computed_at": now(),
        "preset": preset,
        "method": "rk4",
        "time_step_s": REFERENCE_STEP,
        "check_time_step_s": REFERENCE_CHECK_STEP,
        **results,
        "check_vs_reference": relative_errors(results["check"]["metrics"],
                                              results["reference"]["metrics"]),
    }
    cache[name] = entry
    write_json(options.reference_cache, cache)
    return {**entry, "reused": False, "stale": False}


def measure(options) -> dict:
    methods = chosen_methods(options.methods)
    rows = []
    for vehicle, layout, preset, extra, label_case in CASES:
        duration = options.duration if preset == PRESET else min(options.duration,
                                                                  TANGENT_DURATION)
        reference = reference_metrics(vehicle, layout, duration, options, preset, extra)
        for method in methods:
            rows.append(measure_case(vehicle, layout, preset, extra, label_case, duration,
                                     method, reference))
            print_row(rows[-1])
    return {"preset": PRESET, "duration_s": options.duration, "rows": rows,
            "default_method": default_label(rows), "reference_method": "rk4",
            "reference_time_step_s": REFERENCE_STEP,
            "reference_check_time_step_s": REFERENCE_CHECK_STEP}


def measure_case(vehicle, layout, preset, extra, label_case, duration, method,
                 reference) -> dict:
    """One integrator on one case (the real-time section's run of it if there was one)."""
    key = (vehicle, layout, method or "rk4", duration)
    metrics = RUN_METRICS.get(key) if preset == PRESET else None
    stats = None
    if metrics is None:
        _, simulation, _ = build([*overrides_for(vehicle, layout, duration, method), *extra],
                                 preset)
        data = timed_run(simulation)
        metrics = run_metrics(data)
        stats = step_statistics(data)
        label = method_label(method, data.attrs)
    else:
        label = key[2]
    return {
        "vehicle": vehicle, "layout": layout, "case": label_case, "preset": preset,
        "overrides": list(extra), "duration_s": duration, "method": label,
        "time_step_ms": metrics["time_step_ms"], "metrics": metrics,
        "errors": relative_errors(metrics, reference["reference"]["metrics"]),
        "counters": (stats or {}).get("counters"),
        "reference": {k: reference[k] for k in ("computed_at", "engine_digest", "reused",
                                                "stale", "time_step_s")},
        "reference_metrics": reference["reference"]["metrics"],
        "reference_check": reference["check_vs_reference"],
    }


def print_row(row: dict) -> None:
    errors, check = row["errors"], row["reference_check"]
    print(f"  {row['case']:<18} {row['method']:<17} energy max |err| "
          f"{100 * errors['frictional_energy_max_abs']:.3f} % (B1 "
          f"{100 * errors['frictional_energy']['B1']:+.3f} %)  peak |Fy| max |err| "
          f"{100 * errors['peak_lateral_force_max_abs']:.3f} %  peak Y/Q err "
          f"{100 * errors['peak_yq']:+.3f} %  (reference "
          f"{'cached' if row['reference']['reused'] else 'computed'}; its check at 1/12 ms: "
          f"{100 * check['frictional_energy_max_abs']:.4f} %)", flush=True)


def targets(section: dict | None) -> list[dict]:
    rows = []
    if section:
        method = section.get("default_method")
        rows = [r for r in section["rows"] if r["method"] == method]
    if not rows:
        return [target("frictional energy per bogie against the tight reference",
                       "within 0.2 %", "–", None)]
    edcs = [r for r in rows if r.get("preset", PRESET) == PRESET]
    tangent = [r for r in rows if r.get("preset") == "tangent"]
    stale = any(r["reference"]["stale"] for r in rows)
    note = "reference stale (engine changed since)" if stale else quick_note(section)
    worst = max(r["errors"]["frictional_energy_max_abs"] for r in edcs)
    peak = max(r["errors"]["peak_lateral_force_max_abs"] for r in edcs)
    out = [
        target("frictional energy per bogie against rk4 at 1/24 ms, edcs",
               "within 0.2 % (every bogie, tram35 and module-a)",
               f"{100 * worst:.3f} % worst ({method})", worst <= 0.002 and not stale, note),
        target("B1's single-wheel peak lateral forces against rk4 at 1/24 ms, edcs",
               "within 3 % (tram35 and module-a)", f"{100 * peak:.2f} % worst ({method})",
               peak <= 0.03 and not stale, note)]
    if tangent:
        b1 = max(abs(r["errors"]["frictional_energy"]["B1"]) for r in tangent)
        every = max(r["errors"]["frictional_energy_max_abs"] for r in tangent)
        out.append(target(
            "IRW tangent frictional energy (B1, the reproduction's number) against rk4 at "
            "1/24 ms", "within 2 % on seeds 1-3",
            f"B1 {100 * b1:.2f} % worst ({method}); every bogie {100 * every:.2f} %",
            b1 <= 0.02 and not stale, note))
    return out


def document(section: dict | None) -> list[str]:
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    check_ms = 1e3 * section.get("reference_check_time_step_s",
                                 2 * section["reference_time_step_s"])
    lines = [heading, "", measured_line(section), "",
             f"The `{PRESET}` case ({section['duration_s']:g} s; tram35 and module-a) and the "
             "`tangent` case with IRWs (10 s, `drive.mode=irw`, irregularity seeds 1-3) with "
             "the engine's integrators against the same case with rk4 at "
             f"{1e3 * section['reference_time_step_s']:.4f} ms (computed once and cached in "
             "`bench/results/performance_reference.json` while the engine's source is "
             "unchanged). Relative errors (test − reference) / reference. Peaks from the "
             "recorded samples (200 Hz, the same instants in both runs). The reference's own "
             "step error is bounded by the last columns: the same rk4 at "
             f"{check_ms:.4f} ms against it.", ""]
    lines += table(["case", "method", "frictional energy per bogie", "total energy",
                    "peak abs(lateral force), leading bogie", "peak Y/Q", "mean step ms",
                    "steps accepted / rejected", "reference check: energy",
                    "reference check: peak force"], [error_row(r) for r in section["rows"]])
    first = section["rows"][0]["method"]
    lines += ["Reference values:", ""]
    lines += table(["case", "frictional energy per bogie [kJ]",
                    "peak abs(lateral force) [kN]", "peak Y/Q", "reference computed"],
                   [reference_row(r) for r in section["rows"] if r["method"] == first])
    return lines


def error_row(r: dict) -> list:
    e, c = r["errors"], r["reference_check"]
    counters = r.get("counters") or {}
    steps = (f"{counters['n_accepted']} / {counters.get('n_rejected', 0)}"
             if "n_accepted" in counters else "–")
    return [r.get("case", r["vehicle"]), r["method"],
            ", ".join(f"{b} {pct(x)}" for b, x in e["frictional_energy"].items()),
            pct(e["frictional_energy_total"]),
            ", ".join(f"{w} {pct(x)}" for w, x in e["peak_lateral_force"].items()),
            pct(e["peak_yq"]), fmt(r["time_step_ms"], 4), steps,
            f"{100 * c['frictional_energy_max_abs']:.4f} %",
            f"{100 * c['peak_lateral_force_max_abs']:.4f} %"]


def reference_row(r: dict) -> list:
    ref = r["reference_metrics"]
    return [r.get("case", r["vehicle"]),
            ", ".join(f"{b} {1e-3 * x:.4f}" for b, x in ref["frictional_energy_J"].items()),
            ", ".join(f"{w} {1e-3 * x:.2f}" for w, x in ref["peak_lateral_force_N"].items()),
            f"{ref['peak_yq']:.3f} ({ref['peak_yq_wheel']}, {ref['peak_yq_time_s']:.2f} s)",
            "stale" if r["reference"]["stale"] else r["reference"]["computed_at"]]
