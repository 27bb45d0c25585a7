"""d. Baseline: tramdyn's numba right-hand side driven by ``scipy.integrate.solve_ivp`` (RK45,
LSODA, BDF) over a short window from the static equilibrium, EDCS switching frozen, against
tramdyn's own integrators on the same window (issue 8: the ratio)."""

from __future__ import annotations

import time
import warnings

from bench.performance.common import (
    PRESET,
    build,
    chosen_methods,
    measured_line,
    method_label,
    not_measured,
    overrides_for,
    step_statistics,
    target,
    timed_run,
)
from bench.report import fmt, pct, table

NAME = "ivp"
TITLE = "d. Baseline: scipy `solve_ivp` on the same right-hand side"


class WallCap(Exception):
    """Raised from inside the RHS when a solve_ivp run passes its wall-time cap."""


def absolute_tolerances(simulation):
    """atol per state, by what the state is (see the table in docs/performance.md)."""
    import numpy as np

    from tramdyn.drive.dcs import AXLE_STATES, I_D, I_Q, WHEEL_STATES, Z_D, Z_Q
    from tramdyn.drive.escs import ESCS_FILTER, ESCS_INTEGRAL

    nb = simulation.vehicle.n_bodies
    atol = np.empty(simulation.n_state)
    for b in range(nb):
        atol[6 * b : 6 * b + 3] = 1e-8  # x, y, z [m]: 0.01 µm, well under contact deflections
        atol[6 * b + 3 : 6 * b + 6] = 1e-8  # roll, pitch, yaw [rad]
        atol[6 * nb + 6 * b : 6 * nb + 6 * b + 6] = 1e-6  # velocities [m/s, rad/s]
    atol[12 * nb : simulation.index_s] = 1e-6  # wheel spins [rad/s] (creepage 2e-8 at 10 m/s)
    atol[simulation.index_s] = 1e-6  # vehicle position [m]
    atol[simulation.index_speed] = 1e-6  # speed [m/s]
    atol[simulation.index_energy : simulation.index_drive] = 1e-3  # frictional energy [J]
    layout = simulation.drive_layout
    start = simulation.index_drive
    for w in range(layout.n_wheels):
        o = start + WHEEL_STATES * w
        atol[o + I_D] = atol[o + I_Q] = 1e-3  # currents [A]
        atol[o + Z_D] = atol[o + Z_Q] = 1e-7  # PI integral parts [pu voltage]
    for a in range(layout.n_axles):
        o = start + layout.axle_start + AXLE_STATES * a
        atol[o + ESCS_INTEGRAL] = 1e-4  # [N m]
        atol[o + ESCS_FILTER] = 1e-7  # filtered speed difference [rad/s]
    atol[simulation.index_electrical :] = 1e-3  # the motors' energies [J] (rhs.E_*)
    return atol


def python_rhs(simulation):
    """The numba RHS as solve_ivp calls it, ``fun(t, y) -> dy/dt``, and the dict it counts in:
    calls ``n``, calls with a bad status, the furthest ``t`` asked for; past ``deadline``
    (``time.perf_counter``) it raises :class:`WallCap`."""
    import numpy as np

    from tramdyn.sim.rhs import N_DIAG, rhs

    # the simulation's own arrays: the EDCS switching lives in tramdyn's step loop, so here the
    # shaft authority stays as it is at t = 0 (on), i.e. the EDCS is frozen
    args = simulation.rhs_arguments
    dstate = np.zeros(simulation.n_state)
    diagnostics = np.zeros((2 * simulation.vehicle.n_axles, N_DIAG))
    calls = {"n": 0, "bad_status": 0, "deadline": float("inf"), "t": 0.0}

    def fun(t, y):
        calls["n"] += 1
        calls["t"] = max(calls["t"], t)
        if rhs(t, np.ascontiguousarray(y), dstate, *args, diagnostics) != 0:
            calls["bad_status"] += 1
        if time.perf_counter() > calls["deadline"]:
            raise WallCap
        return dstate.copy()

    return fun, calls


def call_cost_us(fun, y0, calls: int = 2000) -> float:
    """µs per call at ``y0`` (after 50 calls of warm-up): what solve_ivp pays per RHS."""
    for _ in range(50):
        fun(0.0, y0)
    start = time.perf_counter()
    for _ in range(calls):
        fun(0.0, y0)
    return 1e6 * (time.perf_counter() - start) / calls


def energy_per_bogie(simulation, final_state) -> dict:
    """Frictional energy per bogie [J] from the energy states of ``final_state``."""
    n_wheels = 2 * simulation.vehicle.n_axles
    wheels = [str(w) for w in simulation.vehicle.wheel_names]
    energy = final_state[simulation.index_energy : simulation.index_energy + n_wheels]
    return {b: float(sum(e for w, e in zip(wheels, energy, strict=True) if w.startswith(b + "A")))
            for b in (str(b) for b in simulation.vehicle.bogie_names)}


def solve(python: tuple, simulation, y0, atol, method: str, options) -> dict:
    """One solve_ivp run of ``python`` (:func:`python_rhs`) over the window, stopped after
    ``options.ivp_cap`` wall seconds."""
    import numpy as np
    from scipy.integrate import solve_ivp

    fun, calls = python
    window = options.ivp_window
    calls.update(n=0, bad_status=0, t=0.0)
    calls["deadline"] = time.perf_counter() + options.ivp_cap
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        try:
            solution = solve_ivp(fun, (0.0, window), y0, method=method, rtol=options.ivp_rtol,
                                 atol=atol)
            finished, message = bool(solution.success), str(solution.message)
        except WallCap:
            solution, finished = None, False
            message = (f"did not finish in {options.ivp_cap:g} s (reached t = {calls['t']:.4f} "
                       f"s of {window:g} s)")
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            # e.g. BDF: its numerical Jacobian grows the perturbation of states nothing
            # depends on (the energies) until it overflows, and the LU of inf/NaN fails
            solution, finished = None, False
            message = (f"failed at t = {calls['t']:.4f} s: {type(exc).__name__}: "
                       f"{' '.join(str(exc).split())[:120]}")
    wall = time.perf_counter() - start
    calls["deadline"] = float("inf")
    row = {"method": method, "finished": finished, "message": message, "wall_s": wall,
           "nfev": calls["n"], "rhs_bad_status": calls["bad_status"],
           "t_reached_s": window if finished else calls["t"],
           "warnings": sorted({f"{w.category.__name__}: {w.message}" for w in seen})[:5]}
    if solution is not None:
        row.update(njev=int(solution.njev), nlu=int(solution.nlu),
                   n_steps=int(solution.t.size - 1))
        if finished:
            row["frictional_energy_J"] = energy_per_bogie(simulation, solution.y[:, -1])
    row["wall_per_simulated_s"] = wall / row["t_reached_s"] if row["t_reached_s"] else None
    return row


def own_run(vehicle: str, method: str | None, simulation, y0, window: float) -> dict:
    """tramdyn's integrator on the same window and the same frozen shaft: mode escs is the
    edcs drive with the shaft always on (the authority edcs starts with)."""
    import numpy as np

    from tramdyn.sim.results import bogie_energy

    _, frozen, _ = build(overrides_for(vehicle, None, window, method, mode="escs"))
    same_rhs = bool(frozen.n_state == simulation.n_state and np.array_equal(
        frozen.axle_authority, simulation.axle_authority) and np.array_equal(
        frozen.evaluate(y0)[0], simulation.evaluate(y0)[0]))
    data = timed_run(frozen, initial_state=y0)
    stats = step_statistics(data)
    return {"method": method_label(method, data.attrs), "wall_s": stats["wall_s"],
            "wall_per_simulated_s": stats["wall_s"] / window,
            "n_steps": stats["n_steps"], "n_rhs": stats["n_rhs"],
            "n_jacobians": stats["n_jacobians"], "status": stats["status"],
            "frictional_energy_J": bogie_energy(data), "same_rhs_as_edcs_t0": same_rhs}


def compare(rows: list[dict], reference: dict) -> None:
    """The ratio of costs per simulated second (an unfinished run: on the part done) and the
    energy difference of each solve_ivp run to tramdyn's first integrator."""
    for row in rows:
        if row["wall_per_simulated_s"] is not None:
            row["ratio_to_tramdyn"] = (row["wall_per_simulated_s"]
                                       / reference["wall_per_simulated_s"])
        if "frictional_energy_J" in row:
            row["energy_rel_diff_to_tramdyn"] = {
                b: (e - reference["frictional_energy_J"][b]) / reference["frictional_energy_J"][b]
                for b, e in row["frictional_energy_J"].items()}


def measure_case(vehicle: str, options) -> dict:
    window = options.ivp_window
    _, simulation, _ = build(overrides_for(vehicle, None, window))
    start = time.perf_counter()
    y0 = simulation.equilibrium()
    equilibrium_s = time.perf_counter() - start
    python = python_rhs(simulation)
    python_call_us = call_cost_us(python[0], y0)
    print(f"  {vehicle:<8} one RHS through Python: {python_call_us:.1f} µs "
          f"({simulation.n_state} states)", flush=True)
    atol = absolute_tolerances(simulation)
    rows = []
    for method in options.ivp_methods:
        rows.append(solve(python, simulation, y0, atol, method, options))
        r = rows[-1]
        print(f"  {vehicle:<8} solve_ivp {method:<6} {'ok ' if r['finished'] else 'NOT'} "
              f"{r['wall_s']:7.2f} s wall, {r['nfev']} RHS, {r['message']}", flush=True)
    own = []
    for method in chosen_methods(options.methods):
        own.append(own_run(vehicle, method, simulation, y0, window))
        r = own[-1]
        print(f"  {vehicle:<8} tramdyn {r['method']:<5} {r['wall_s']:.3f} s wall, "
              f"{r['n_rhs']} RHS, {r['status']} (same RHS: {r['same_rhs_as_edcs_t0']})",
              flush=True)
    compare(rows, own[0])
    return {"vehicle": vehicle, "window_s": window, "equilibrium_s": equilibrium_s,
            "n_state": simulation.n_state, "python_rhs_call_us": python_call_us,
            "solve_ivp": rows, "tramdyn": own}


def measure(options) -> dict:
    cases = [measure_case(vehicle, options) for vehicle in options.ivp_vehicles]
    return {"preset": PRESET, "window_s": options.ivp_window, "rtol": options.ivp_rtol,
            "cap_s": options.ivp_cap, "cases": cases}


def targets(section: dict | None) -> list[dict]:
    shown = []
    if section:
        shown = [(c["vehicle"], r["method"], r["ratio_to_tramdyn"], r["finished"])
                 for c in section["cases"] for r in c["solve_ivp"]
                 if r.get("ratio_to_tramdyn") is not None]
    if not shown:
        return [target("ratio to scipy solve_ivp", "shown", "–", None)]
    text = ", ".join(f"{v} {m} {x:.0f}x{'' if done else ' (partial)'}"
                     for v, m, x, done in shown)
    return [target("ratio to scipy solve_ivp on the same RHS (cost per simulated s)",
                   "shown; tramdyn faster than every solve_ivp method (ratio > 1)", text,
                   all(x > 1.0 for _, _, x, _ in shown))]


def document(section: dict | None) -> list[str]:
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    lines = [
        heading, "", measured_line(section), "",
        "The numba right-hand side `tramdyn.sim.rhs.rhs` with the simulation's own arguments "
        "(`Simulation.rhs_arguments`), called from Python by `scipy.integrate.solve_ivp`, over "
        f"the first {section['window_s']:g} s of the `{PRESET}` case from the static equilibrium. "
        "The EDCS switching runs in tramdyn's step loop, not in the RHS: here the shaft "
        "authority stays as at t = 0 (on). tramdyn's own integrators run the same window "
        "with `drive.mode=escs` (the same drive with the shaft always on; the script checks "
        "that both give the same RHS at the initial state) from the same initial state. "
        f"rtol = {section['rtol']:g}; atol per state: 1e-8 m / rad for positions and angles, "
        "1e-6 m/s / rad/s for velocities and wheel spins, 1e-6 for the vehicle position and "
        "speed, 1e-3 J for the frictional energies, 1e-3 A for motor currents, 1e-7 for the PI "
        "integral parts (pu voltage) and the ESCS filter (rad/s), 1e-4 N m for the ESCS "
        f"integral. Each solve_ivp run is stopped after {section['cap_s']:g} s of wall time. "
        "Ratio = solve_ivp wall time per simulated second over tramdyn's (first tramdyn row); "
        "for an unfinished run it is computed on the part done.", ""]
    rows = [row for case in section["cases"] for row in case_rows(case)]
    lines += table(["vehicle", "integrator", "finished", "wall s", "wall s per simulated s",
                    "RHS", "Jacobians", "ratio", "frictional energy vs tramdyn"], rows)
    lines += ["One RHS call through Python (what solve_ivp pays per evaluation, including "
              "numba's argument unboxing): " + ", ".join(
                  f"{c['vehicle']} {c['python_rhs_call_us']:.1f} µs ({c['n_state']} states)"
                  for c in section["cases"]) + ".", ""]
    return lines


def case_rows(case: dict) -> list[list]:
    rows = []
    for r in case["solve_ivp"]:
        energy = r.get("energy_rel_diff_to_tramdyn")
        rows.append([
            case["vehicle"], f"solve_ivp {r['method']}",
            "yes" if r["finished"] else r["message"], fmt(r["wall_s"]),
            fmt(r["wall_per_simulated_s"]), r["nfev"], fmt(r.get("njev")),
            fmt(r.get("ratio_to_tramdyn"), 1),
            ", ".join(f"{b} {pct(x)}" for b, x in energy.items()) if energy else "–"])
    first = case["tramdyn"][0]
    for r in case["tramdyn"]:
        rows.append([case["vehicle"], f"tramdyn {r['method']}", r["status"],
                     fmt(r["wall_s"], 3), fmt(r["wall_per_simulated_s"], 3), r["n_rhs"],
                     fmt(r["n_jacobians"]), "1" if r is first else
                     fmt(r["wall_per_simulated_s"] / first["wall_per_simulated_s"], 2),
                     "(reference)" if r is first else "–"])
    return rows
