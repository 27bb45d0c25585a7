"""EDCS smooth against step switching on curves with transitions (issue 18, item 5).

    tramdyn sweep docs/studies/edcs-envelope.yaml --out out-envelope
    python docs/validation/make_smooth_vs_step.py out-envelope

Reads the envelope study's cases with transitions (R 50, 100, 200 m, 10 m clothoids, tare and
full, coasting, seeds 1-5, criterion ``paper``; each in ``drive.edcs.switching`` ``step`` and
``smooth``) and prints, per case and bogie, the frictional energy (results
``frictional_energy`` summed over the bogie's wheels) and the peak |lateral force| of the
bogie's wheels (largest 100 Hz sample), as the mean over the seeds in step mode, the mean in
smooth mode and the paired difference smooth - step (mean, smallest and largest seed; the two
modes of one seed ran on the same track).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import xarray as xr


def bogie_numbers(path: Path) -> dict[str, tuple[float, float]]:
    """Bogie -> (frictional energy [J], peak |lateral force| [N]) of one run file."""
    from tramdyn.sim.results import bogie_energy

    with xr.open_dataset(path) as data:
        energy = bogie_energy(data)
        out = {}
        for bogie in energy:
            wheels = [str(w) for w in data["wheel"].values if str(w).startswith(bogie)]
            peak = float(np.nanmax(np.abs(data["lateral_force"].sel(wheel=wheels).values)))
            out[bogie] = (energy[bogie], peak)
    return out


def main(folder: str) -> None:
    from tramdyn.sweep.run import read_results

    out_dir = Path(folder)
    rows = [r for r in read_results(out_dir)
            if (r.get("track.curve.transition") or 0) > 0 and r.get("status") == "ok"
            and r.get("drive.edcs.criterion") == "paper"]
    cases: dict[tuple, dict[str, dict[int, dict]]] = {}
    for row in rows:
        key = (row["track.curve.radius"], row["vehicle.load"])
        numbers = bogie_numbers(out_dir / row["netcdf"])
        cases.setdefault(key, {}).setdefault(row["drive.edcs.switching"], {})[
            row["track.irregularity.seed"]] = numbers
    print("| R [m] | load | bogie | energy step [kJ] | smooth − step [kJ] (seeds) | "
          "peak Fy step [kN] | smooth − step [kN] (seeds) |")
    print("|---|---|---|---|---|---|---|")
    for (radius, load), modes in sorted(cases.items()):
        seeds = sorted(set(modes.get("step", {})) & set(modes.get("smooth", {})))
        bogies = list(modes["step"][seeds[0]])
        for bogie in bogies:
            step = np.array([modes["step"][s][bogie] for s in seeds])
            smooth = np.array([modes["smooth"][s][bogie] for s in seeds])
            diff = smooth - step
            print(f"| {radius:.0f} | {load} | {bogie} | {step[:, 0].mean() / 1e3:.2f} | "
                  f"{diff[:, 0].mean() / 1e3:+.2f} ({diff[:, 0].min() / 1e3:+.2f} … "
                  f"{diff[:, 0].max() / 1e3:+.2f}) | {step[:, 1].mean() / 1e3:.1f} | "
                  f"{diff[:, 1].mean() / 1e3:+.2f} ({diff[:, 1].min() / 1e3:+.2f} … "
                  f"{diff[:, 1].max() / 1e3:+.2f}) |")
    print(f"\nseeds per case and mode: {len(seeds)}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out-envelope")
