"""What the electric shaft costs: the table of docs/drive.md, "What the shaft costs".

    python docs/validation/make_shaft_cost.py [--seeds 1-10] [--jobs 2]

Runs the `edcs` preset (tram35, 36 km/h, tangent - 50 m of R 100 m - tangent, coasting, 15 s)
at tare and full load with the electronic differential (`edcs`), the shaft always on (`escs`)
and independent wheels without motors (`irw`), on irregularity seeds 1-10, and prints per
bogie the ensemble mean and 90 % bootstrap interval of the frictional energy and, with motors,
of the electrical energy at the terminals, the copper losses and the shaft work (results
variables ``frictional_energy``, ``electrical_energy``, ``copper_loss_energy``,
``motor_energy`` summed over each bogie's four wheels), and the work against the running
resistance over the same distance for scale. About 4 minutes on 2 cores.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

VARIABLES = ("frictional_energy", "electrical_energy", "copper_loss_energy", "motor_energy")
MODES = ("edcs", "escs", "irw")
LOADS = ("tare", "full")


def one_run(case: tuple[str, str, int]) -> dict:
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario
    from tramdyn.sim.results import bogie_energy

    load, mode, seed = case
    spec = load_scenario("edcs", [f"vehicle.load={load}", f"drive.mode={mode}",
                                  f"track.irregularity.seed={seed}"])
    sim = build_simulation(spec)
    data = sim.run()
    a, b, c = sim.vehicle.running_resistance
    speed = spec.speed
    distance = float(data["vehicle_position"][-1] - data["vehicle_position"][0])
    row = {"load": load, "mode": mode, "seed": seed, "status": data.attrs["status"],
           "resistance_work": (a + b * speed + c * speed**2) * distance}
    for variable in VARIABLES:
        if variable in data:
            row[variable] = bogie_energy(data, variable)
    return row


def seeds_from(text: str) -> list[int]:
    if "-" in text:
        first, last = (int(x) for x in text.split("-"))
        return list(range(first, last + 1))
    return [int(x) for x in text.split(",")]


def main() -> None:
    from tramdyn.analysis.ensemble import ensemble_mean

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--jobs", type=int, default=2)
    options = parser.parse_args()
    seeds = seeds_from(options.seeds)
    cases = [(load, mode, seed) for load in LOADS for mode in MODES for seed in seeds]
    with ProcessPoolExecutor(options.jobs) as pool:
        rows = list(pool.map(one_run, cases))
    failed = [r for r in rows if r["status"] != "ok"]
    for r in failed:
        print(f"failed: {r['load']} {r['mode']} seed {r['seed']}: {r['status']}")
    rows = [r for r in rows if r["status"] == "ok"]
    bogies = list(rows[0]["frictional_energy"])
    print(f"seeds {options.seeds}; ensemble mean [90 % bootstrap interval] in kJ per bogie\n")
    print("| load | mode | quantity | " + " | ".join(bogies) + " |")
    print("|---|---|---|" + "---|" * len(bogies))
    for load in LOADS:
        for mode in MODES:
            group = [r for r in rows if r["load"] == load and r["mode"] == mode]
            for variable in VARIABLES:
                if variable not in group[0]:
                    continue
                cells = []
                for bogie in bogies:
                    stat = ensemble_mean([1e-3 * r[variable][bogie] for r in group],
                                         [r["seed"] for r in group])
                    cells.append(f"{stat.value:.1f} [{stat.ci90[0]:.1f}–{stat.ci90[1]:.1f}]")
                print(f"| {load} | {mode} | {variable} | " + " | ".join(cells) + " |")
        work = [r["resistance_work"] for r in rows if r["load"] == load]
        print(f"| {load} | – | running-resistance work, whole tram | "
              f"{1e-3 * sum(work) / len(work):.1f} | | | |")


if __name__ == "__main__":
    main()
