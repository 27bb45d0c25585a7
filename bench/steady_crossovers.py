"""Figure 5 crossovers of one vehicle data set: the steady-curve runs of
``tramdyn.analysis.reproduce`` (preset ``curve`` with the overrides of
``tramdyn.analysis.runs.steady_overrides``: lateral acceleration 0.5 m/s^2, 2 m approach, 8 s,
means over the last 2 s) for solid axles and IRW at radii 25-500 m, then ``crossover_radius``
of the front-outer lateral force and of B1's frictional power. The track is smooth, so one run
per radius and mode is the whole answer.

    PYTHONPATH=src python bench/steady_crossovers.py tram35 [--radii 25 50 ...] [--json out.json]

VEHICLE is a parameter set name or a YAML file (e.g. a copy of tram35.yaml with another
``suspension.primary.kx``). Prints one line per run and the two crossover radii [m]
(``None``: solid exceeds IRW at every radius of the sweep).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from tramdyn.analysis import reproduce as rp
from tramdyn.analysis.runs import steady_overrides
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.report import write_json  # noqa: E402

RADII = rp.STEADY_RADII


def run_overrides(mode: str, radius: float, vehicle: str) -> list[str]:
    """The reproduction's overrides of one Fig. 5 run, on ``vehicle``."""
    return [*steady_overrides(mode, radius), f"vehicle.name={vehicle}"]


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
                load_scenario("curve", run_overrides(mode, radius, args.vehicle))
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
        write_json(Path(args.json), result, indent=1)


if __name__ == "__main__":
    main()
