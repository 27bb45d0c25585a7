"""Figure 5 crossovers of one vehicle data set: the steady-curve runs of
``tramdyn.analysis.reproduce`` (preset ``curve`` with the overrides of ``_steady_runs``: lateral
acceleration 0.5 m/s^2, 2 m approach, 8 s, means over the last 2 s) for solid axles and IRW at
radii 25-500 m, then ``crossover_radius`` of the front-outer lateral force and of B1's
frictional power. The track is smooth, so one run per radius and mode is the whole answer.

    PYTHONPATH=src python bench/steady_crossovers.py tram35 [--radii 25 50 ...] [--json out.json]

VEHICLE is a parameter set name or a YAML file (e.g. a copy of tram35.yaml with another
``suspension.primary.kx``). Prints one line per run and the two crossover radii [m]
(``None``: solid exceeds IRW at every radius of the sweep).
"""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from tramdyn.analysis import reproduce as rp
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario

RADII = (25.0, 50.0, 75.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0)


def steady_overrides(mode: str, radius: float, vehicle: str) -> list[str]:
    """The overrides of ``tramdyn.analysis.runs._steady_runs`` for one run, on ``vehicle``."""
    speed = math.sqrt(rp.STEADY_ACCELERATION * radius)
    length = max(200.0, speed * rp.STEADY_DURATION + 60.0)
    return [
        f"drive.mode={mode}",
        f"track.curve.radius={radius}",
        f"track.curve.length={length}",
        f"track.approach={rp.STEADY_APPROACH}",
        f"speed={speed!r}",
        f"duration={rp.STEADY_DURATION}",
        f"vehicle.name={vehicle}",
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("vehicle")
    parser.add_argument("--radii", type=float, nargs="+", default=list(RADII))
    parser.add_argument("--json", default=None, help="write the results to this file")
    args = parser.parse_args()
    result: dict = {"vehicle": args.vehicle, "radii": args.radii}
    for mode in rp.MODES:
        rows = []
        for radius in args.radii:
            data = build_simulation(
                load_scenario("curve", steady_overrides(mode, radius, args.vehicle))
            ).run()
            force, power = rp.steady_state(data)
            rows.append((force, power))
            print(f"{mode:5s} R {radius:5.0f} m  front-outer force {force:8.0f} N  "
                  f"B1 frictional power {power:7.1f} W  ({data.attrs['status']})", flush=True)
        result[mode] = rows
    force = {m: np.abs([r[0] for r in result[m]]) for m in rp.MODES}
    power = {m: [r[1] for r in result[m]] for m in rp.MODES}
    result["force_crossover_radius_m"] = rp.crossover_radius(args.radii, force["solid"],
                                                             force["irw"])
    result["power_crossover_radius_m"] = rp.crossover_radius(args.radii, power["solid"],
                                                             power["irw"])
    print(f"force crossover {result['force_crossover_radius_m']} m, "
          f"power crossover {result['power_crossover_radius_m']} m")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(result, handle, indent=1)


if __name__ == "__main__":
    main()
