"""c. Scaling: the stepping's time against the simulated time (10, 20, 40 s) and against the
vehicle's size (layouts A ... ABABABA), with linear fits (issue 8: linear)."""

from __future__ import annotations

from bench.performance.common import (
    PRESET,
    build,
    chosen_methods,
    measured_line,
    method_label,
    not_measured,
    overrides_for,
    quick_note,
    step_statistics,
    target,
    timed_run,
)
from bench.report import fmt, table

NAME = "scaling"
TITLE = "c. Scaling"
#: R^2 of a linear fit from which the scaling counts as linear
LINEAR_R2 = 0.99
SIZES = ("carbodies", "bodies", "wheels")


def linear_fit(x: list[float], y: list[float]) -> dict:
    import numpy as np

    x_values, y_values = np.asarray(x, float), np.asarray(y, float)
    slope, intercept = np.polyfit(x_values, y_values, 1)
    residual = y_values - (slope * x_values + intercept)
    total = float(np.sum((y_values - y_values.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residual**2)) / total if total > 0 else float("nan")
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2}


def best_of(overrides: list[str], repeat: int) -> tuple[dict, list[dict], object, object]:
    """(fastest run's statistics, every run's, the last simulation, its results)."""
    walls = []
    for _ in range(repeat):
        _, simulation, _ = build(overrides)
        data = timed_run(simulation)
        walls.append(step_statistics(data))
    return min(walls, key=lambda r: r["wall_s"]), walls, simulation, data


def time_row(duration: float, method: str | None, options) -> tuple[dict, object]:
    best, walls, _, data = best_of(overrides_for("tram35", None, duration, method),
                                   options.scaling_repeat)
    row = {"duration_s": duration, "wall_s": best["wall_s"],
           "cpu_s": min(r["cpu_s"] for r in walls), "cpu_share": best["cpu_share"],
           "n_steps": best["n_steps"], "n_rhs": best["n_rhs"], "status": best["status"],
           "realtime_factor": best["realtime_factor"]}
    print(f"  tram35 {duration:5.1f} s simulated: {best['wall_s']:.2f} s wall "
          f"({best['realtime_factor']:.2f}x), {row['cpu_s']:.2f} s CPU "
          f"{best['status']}", flush=True)
    return row, data


def size_row(layout: str, method: str | None, options) -> tuple[dict, object]:
    best, walls, simulation, data = best_of(
        overrides_for("tram35", layout, options.size_duration, method), options.scaling_repeat)
    vehicle = simulation.vehicle
    row = {
        "layout": layout, "n_carbodies": len(layout), "n_bogies": layout.count("A"),
        "n_bodies": vehicle.n_bodies, "n_wheels": 2 * vehicle.n_axles,
        "n_state": simulation.n_state, "wall_s": best["wall_s"],
        "wall_per_simulated_s": best["wall_s"] / best["simulated_s"],
        "cpu_per_simulated_s": min(r["cpu_s"] for r in walls) / best["simulated_s"],
        "cpu_share": best["cpu_share"],
        "us_per_rhs": best["us_per_rhs"], "n_steps": best["n_steps"],
        "n_rhs": best["n_rhs"], "status": best["status"],
    }
    print(f"  {layout:<8} {len(layout)} carbodies {vehicle.n_bodies:3d} bodies "
          f"{2 * vehicle.n_axles:3d} wheels: {row['wall_per_simulated_s']:.4f} "
          f"wall s, {row['cpu_per_simulated_s']:.4f} CPU s per simulated s  "
          f"{best['status']}", flush=True)
    return row, data


def fits_of(time_rows: list[dict], size_rows: list[dict]) -> dict:
    fits = {}
    for clock in ("cpu", "wall"):
        fits[f"{clock}_vs_simulated_time"] = linear_fit(
            [r["duration_s"] for r in time_rows], [r[f"{clock}_s"] for r in time_rows])
        for size in SIZES:
            fits[f"{clock}_cost_vs_{size}"] = linear_fit(
                [r[f"n_{size}"] for r in size_rows],
                [r[f"{clock}_per_simulated_s"] for r in size_rows])
    # the cost of one right-hand side (the work per step is a fixed number of them plus the
    # Jacobian updates, whose count follows each vehicle's EDCS events and saturations)
    for size in SIZES:
        fits[f"rhs_cost_vs_{size}"] = linear_fit(
            [r[f"n_{size}"] for r in size_rows], [r["us_per_rhs"] for r in size_rows])
    return fits


def measure(options) -> dict:
    method = chosen_methods("default")[0]
    time_rows = [time_row(duration, method, options)[0] for duration in options.durations]
    size_rows = []
    for layout in options.layouts:
        row, data = size_row(layout, method, options)
        size_rows.append(row)
    fits = fits_of(time_rows, size_rows)
    for name, fit in fits.items():
        print(f"  fit {name}: slope {fit['slope']:.5g}, intercept {fit['intercept']:.4g}, "
              f"R² {fit['r2']:.5f}")
    return {"preset": PRESET, "method": method_label(method, data.attrs),
            "size_duration_s": options.size_duration, "repeat": options.scaling_repeat,
            "time_rows": time_rows, "size_rows": size_rows, "fits": fits}


def targets(section: dict | None) -> list[dict]:
    if not section:
        return [target("linear scaling in simulated time", f"R² >= {LINEAR_R2}", "–", None),
                target("linear scaling in vehicle size", f"R² >= {LINEAR_R2}", "–", None)]
    # the fits of the stepping's CPU time: linearity is the code's, not the machine load's
    fit_time = section["fits"]["cpu_vs_simulated_time"]
    fit_size = section["fits"]["cpu_cost_vs_carbodies"]
    durations = ", ".join(f"{r['duration_s']:g}" for r in section["time_rows"])
    sizes = ", ".join(str(r["n_carbodies"]) for r in section["size_rows"])
    note = quick_note(section)
    out = [target(f"linear scaling in simulated time ({durations} s)",
                  f"linear fit R² >= {LINEAR_R2}",
                  f"R² {fit_time['r2']:.4f}, slope {fit_time['slope']:.4f} CPU s per s",
                  fit_time["r2"] >= LINEAR_R2, note)]
    fit_rhs = section["fits"].get("rhs_cost_vs_carbodies")
    name = f"linear scaling in vehicle size ({sizes} carbodies)"
    if fit_rhs is None:  # results of a script before the fits per right-hand side
        out.append(target(name, f"linear fit R² >= {LINEAR_R2}",
                          f"R² {fit_size['r2']:.4f}, slope {fit_size['slope']:.4f} CPU s per s "
                          "per carbody", fit_size["r2"] >= LINEAR_R2, note))
        return out
    counts = ", ".join(f"{r['n_rhs']}" for r in section["size_rows"])
    out.append(target(
        name, f"linear fit R² >= {LINEAR_R2} of the cost per right-hand side",
        f"per RHS: R² {fit_rhs['r2']:.4f}, slope {fit_rhs['slope']:.3f} µs per carbody; "
        f"per simulated s: R² {fit_size['r2']:.4f} (RHS counts {counts}: the Jacobian "
        f"updates follow each vehicle's EDCS events)", fit_rhs["r2"] >= LINEAR_R2, note))
    return out


def document(section: dict | None) -> list[str]:
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    fits = section["fits"]
    lines = [heading, "", measured_line(section), "",
             f"tram35, `{PRESET}` preset, method {section['method']}, best of "
             f"{section['repeat']}. Time of the stepping against the simulated time; CPU time = "
             "wall time × the share of the core the stepping got (this thread's CPU time "
             "over wall time between progress reports); the linearity targets use it, so "
             "that other jobs on the machine do not bend the line:", ""]
    rows = [[fmt(r["duration_s"], 0), fmt(r["wall_s"], 3), fmt(r["cpu_s"], 3),
             fmt(r["cpu_share"]), fmt(r["realtime_factor"]), r["n_steps"], r["n_rhs"],
             r["status"]] for r in section["time_rows"]]
    lines += table(["simulated s", "wall s", "CPU s", "core share", "sim s / wall s", "steps",
                    "RHS", "status"], rows)
    lines += [fit_line("CPU", fits["cpu_vs_simulated_time"]),
              fit_line("wall", fits["wall_vs_simulated_time"]), "",
              f"Cost against vehicle size (tram35 data, `vehicle.layout`, "
              f"{section['size_duration_s']:g} s simulated):", ""]
    rows = [[r["layout"], r["n_carbodies"], r["n_bogies"], r["n_bodies"], r["n_wheels"],
             r["n_state"], fmt(r["wall_per_simulated_s"], 4), fmt(r["cpu_per_simulated_s"], 4),
             fmt(r["cpu_share"]), r["n_rhs"], fmt(r["us_per_rhs"], 1), r["status"]]
            for r in section["size_rows"]]
    lines += table(["layout", "carbodies", "bogies", "bodies", "wheels", "states",
                    "wall s per simulated s", "CPU s per simulated s", "core share", "RHS",
                    "µs/RHS (wall)", "status"], rows)
    rows = [[name.replace("_", " "), f"{fit['slope']:.5f}", f"{fit['intercept']:.4f}",
             f"{fit['r2']:.5f}"] for name, fit in fits.items() if "_cost_vs_" in name]
    lines += ["Linear fits against the vehicle size: of the cost per simulated second (cpu, "
              "wall) and of the cost of one right-hand side (rhs, µs). The number of "
              "right-hand sides per simulated second is not a fixed multiple of the steps: "
              "the Jacobian updates (24 right-hand sides each) follow each vehicle's EDCS "
              "switchings and torque-reference saturations, hence the RHS column.", ""]
    return lines + table(["fit", "slope", "intercept", "R²"], rows)


def fit_line(clock: str, fit: dict) -> str:
    return (f"Linear fit, {clock} time: {fit['slope']:.4f} s per simulated s + "
            f"{fit['intercept']:.3f} s, R² = {fit['r2']:.5f}.  ")
