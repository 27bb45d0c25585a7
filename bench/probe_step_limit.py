"""What sets the error-controlled steps on irregular tangent track (issue 19): one short run,
the irregularity's components optionally switched off, the accepted steps per simulated second
inside a window and the state (group, body, wheel) of the largest error ratio.

Run (from the repository root, with the project's environment):

    python bench/probe_step_limit.py --window 2.5,5 --duration 5 --set track.curve=null
    python bench/probe_step_limit.py --window 2.5,5 --duration 5 --set track.curve=null \\
        --keep vertical            # only the vertical component of the irregularity
    python bench/probe_step_limit.py ... --scale alignment=0.5

``--keep`` lists the components kept (alignment, vertical, cross_level, gauge; the others are
zeroed, the per-rail columns recomputed from the components); ``--scale NAME=F`` multiplies one.
The table is edited before the run (the right-hand side's spline table is made anew from it),
so no source changes and no recompilation. ``--json`` appends the row to a results file.
Counts are deterministic (machine-independent): they are the measure here.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

for _name in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"

import numpy as np  # noqa: E402

COMPONENT_NAMES = ("alignment", "vertical", "cross_level", "gauge")


def edit_irregularity(sim, keep: list[str] | None, scale: dict[str, float]) -> None:
    """Zero the components not in ``keep`` and scale others, in place (rails recomputed)."""
    from tramdyn.track.irregularity import Irregularity, rails_from_components

    table = sim.irregularity.table
    for column, name in enumerate(COMPONENT_NAMES):
        if keep is not None and name not in keep:
            table[:, column] = 0.0
        table[:, column] *= scale.get(name, 1.0)
    table[:, 4:8] = np.column_stack(rails_from_components(*(table[:, c] for c in range(4))))
    # the right-hand side reads the spline table (values and node slopes): anew from the edit
    sim.irregularity = Irregularity(sim.irregularity.s_start, sim.irregularity.step, table)
    sim._args = sim._arguments()


def resample_irregularity(sim, step: float) -> None:
    """The same ERRI sample (same lines and phases: the synthesis period does not depend on the
    step below ``min_period``) on a grid of ``step``."""
    from tramdyn.track.irregularity import Irregularity

    old = sim.irregularity
    if step != old.step:
        length = old.table.shape[0] * old.step
        sample = Irregularity.from_erri(old.level, length, seed=old.seed, band=old.band,
                                        step=step)
        sim.irregularity = Irregularity(old.s_start, step, sample.table, source=sample.source,
                                        level=old.level, seed=old.seed, band=old.band)
        sim._args = sim._arguments()


def smooth_tables(sim, quantities: list[int], passes: int = 1) -> None:
    """Filter the contact tables' ``quantities`` along the lateral axis with [1, 2, 1] / 4
    (which removes a node-to-node zigzag exactly), in place in the right-hand side's arrays,
    where the slot is present (clearance below 1 mm) at a node and both neighbours."""
    for table in (sim._args[15], sim._args[16]):
        values = table[5]  # (nu, ntilt, nyaw, slots, quantities)
        for _ in range(passes):
            present = values[..., 0] < 1e-3
            inner = present[1:-1] & present[:-2] & present[2:]
            for q in quantities:
                v = values[..., q]
                filtered = 0.25 * v[:-2] + 0.5 * v[1:-1] + 0.25 * v[2:]
                v[1:-1] = np.where(inner, filtered, v[1:-1])


def state_names(sim) -> dict[int, str]:
    """A name for every state index: group, and body/axle number or wheel."""
    from bench.bench_tolerance_groups import state_groups

    vehicle = sim.vehicle
    nb = vehicle.n_bodies
    names = {}
    for group, indices in state_groups(sim).items():
        for k in indices:
            if group == "spins":
                names[k] = f"spin {k - 12 * nb}"
            elif k < 12 * nb:
                names[k] = f"{group} [body {(k % (6 * nb)) // 6}]"
            else:
                names[k] = group
    return names


def main(argv: list[str] | None = None) -> dict:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--vehicle", default="tram35")
    p.add_argument("--preset", default="edcs")
    p.add_argument("--duration", type=float, default=5.0)
    p.add_argument("--window", default="2.5,5", help="t0,t1 [s] of the counts")
    p.add_argument("--set", action="append", default=[])
    p.add_argument("--keep", help="comma list of the irregularity components kept")
    p.add_argument("--scale", action="append", default=[], help="NAME=FACTOR (repeat)")
    p.add_argument("--irregularity-step", type=float, help="[m] resample the ERRI grid")
    p.add_argument("--save-states", type=Path, help="write the recorded states (npz) here")
    p.add_argument("--roll-steps", type=int, help="tilt nodes of the contact tables")
    p.add_argument("--roll-range", type=float, help="[rad] tilt range of the contact tables")
    p.add_argument("--smooth", help="comma list of table quantity indices filtered along u "
                   "(tramdyn.contact.geometry.Q_*), e.g. 1,2,3,4,5,6,7")
    p.add_argument("--smooth-passes", type=int, default=1)
    p.add_argument("--save-log", type=Path, help="write the step log (npy) here")
    p.add_argument("--label", default="")
    p.add_argument("--json", type=Path)
    p.add_argument("--save", type=Path, help="write the run's Dataset (NetCDF) here")
    options = p.parse_args(argv)

    from bench.bench_tolerance_groups import state_groups
    from bench.performance.common import build, overrides_for, timed_run
    from tramdyn.sim.adaptive import L_OUTCOME, L_STEP, L_STOP, L_TIME, L_WORST, N_LOG

    if options.roll_steps or options.roll_range:
        import tramdyn.sim.simulation as simulation_module

        grid_setup = simulation_module.GridSetup

        def patched_grid(**kwargs):
            if options.roll_steps:
                kwargs["roll_steps"] = options.roll_steps
            if options.roll_range:
                kwargs["roll_range"] = options.roll_range
            return grid_setup(**kwargs)

        simulation_module.GridSetup = patched_grid
    _, sim, _ = build([*overrides_for(options.vehicle, None, options.duration), *options.set],
                      options.preset)
    if options.irregularity_step:
        # (the grid points are no stops since the spline rails: the former --no-node-stops)
        resample_irregularity(sim, options.irregularity_step)
    if options.smooth:
        smooth_tables(sim, [int(q) for q in options.smooth.split(",")], options.smooth_passes)
    keep = options.keep.split(",") if options.keep else None
    scale = {k: float(v) for k, v in (item.split("=") for item in options.scale)}
    if keep is not None or scale:
        edit_irregularity(sim, keep, scale)
    sim.step_log = np.zeros((int(60000 * options.duration), N_LOG))
    captured = {}
    if options.save_states:
        import tramdyn.sim.results as results

        original = results.build_dataset

        def capture(sim_, time, states, *args, **kwargs):
            captured["time"], captured["states"] = np.array(time), np.array(states)
            return original(sim_, time, states, *args, **kwargs)

        results.build_dataset = capture
    data = timed_run(sim)
    if options.save_states:
        results.build_dataset = original
        np.savez(options.save_states, **captured, axle_body=sim.vehicle.axle_body,
                 n_bodies=sim.vehicle.n_bodies, rail_s_start=sim.irregularity.s_start,
                 rail_step=sim.irregularity.step, rail_table=sim.irregularity.table,
                 axle_x0=sim.vehicle.body_x0[sim.vehicle.axle_body])
    if options.save:
        data.to_netcdf(options.save)
    count = getattr(sim, "_step_log_count", [0])[0]  # fixed-step methods keep no log
    log = sim.step_log[:count]
    if options.save_log:
        np.save(options.save_log, log)
    t0, t1 = (float(v) for v in options.window.split(","))
    inside = (log[:, L_TIME] >= t0) & (log[:, L_TIME] < t1)
    accepted = log[inside & (log[:, L_OUTCOME] == 0.0)]
    rejected = log[inside & (log[:, L_OUTCOME] == 1.0)]
    free = accepted[accepted[:, L_STOP] == 0.0]
    width = t1 - t0
    owner = {}
    for name, indices in state_groups(sim).items():
        for k in indices:
            owner[k] = name
    names = state_names(sim)
    groups = collections.Counter(owner.get(int(k), "?") for k in free[:, L_WORST])
    states = collections.Counter(names.get(int(k), "?") for k in free[:, L_WORST])
    total = max(len(free), 1)
    row = {
        "label": options.label, "vehicle": options.vehicle, "preset": options.preset,
        "overrides": options.set, "keep": keep,
        "irregularity_step": sim.irregularity.step,
        "smooth": options.smooth, "smooth_passes": options.smooth_passes,
        "roll_steps": options.roll_steps, "roll_range": options.roll_range,
        "scale": scale, "window_s": [t0, t1],
        "status": str(data.attrs["status"]),
        "accepted_per_s": len(accepted) / width, "rejected_per_s": len(rejected) / width,
        "stops_per_s": float(np.sum(accepted[:, L_STOP] > 0.0)) / width,
        "mean_free_step_ms": 1e3 * float(free[:, L_STEP].mean()) if len(free) else float("nan"),
        "limiting_groups": {k: v / total for k, v in groups.most_common(5)},
        "limiting_states": {k: v / total for k, v in states.most_common(8)},
    }
    print(f"{options.label or '-'}: {row['accepted_per_s']:.0f} accepted/s, "
          f"{row['rejected_per_s']:.0f} rejected/s, {row['stops_per_s']:.0f} stops/s, mean free "
          f"step {row['mean_free_step_ms']:.3f} ms, status {row['status']}")
    print("  groups: " + ", ".join(f"{k} {100 * v:.0f} %" for k, v in
                                   row["limiting_groups"].items()))
    print("  states: " + ", ".join(f"{k} {100 * v:.0f} %" for k, v in
                                   row["limiting_states"].items()))
    if options.json:
        rows = json.loads(options.json.read_text()) if options.json.exists() else []
        rows.append(row)
        options.json.write_text(json.dumps(rows, indent=1))
    return row


if __name__ == "__main__":
    main()
