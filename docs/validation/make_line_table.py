"""tram35 on `line` with EDCS: the per-km table and the switchings per curve (docs/routes.md).

    for k in $(seq 1 10); do
        tramdyn run line --set track.irregularity.seed=$k --out DIR/line-edcs-seed$k.nc
    done
    python docs/validation/make_line_table.py DIR

Reads every ``DIR/line-edcs-seed*.nc`` (the `line` preset: tram35 full, `edcs`, ERRI low) and
prints, as Markdown:

- per bogie, the median over the seeds with the smallest and largest seed, per km of the route
  (``route_start_m``, ``route_end_m``): frictional energy, electrical energy at the motor
  terminals and copper losses (results ``frictional_energy``, ``electrical_energy``,
  ``copper_loss_energy``, summed over each bogie's four wheels), the EDCS switchings and the
  peak Y/Q;
- for the smallest seed, the switchings per curve and bogie, from the per-segment table of
  ``tramdyn report`` (:func:`tramdyn.analysis.report.segment_table`; an event is booked to the
  segment under the bogie's centre, a curve's clothoids counted with it).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import xarray as xr

VARIABLES = ("frictional_energy", "electrical_energy", "copper_loss_energy")


def bogie_sums(data: xr.Dataset, variable: str) -> dict[str, float]:
    from tramdyn.sim.results import bogie_energy

    return bogie_energy(data, variable)


def seed_of(path: Path) -> int:
    return int(re.search(r"seed(\d+)", path.name).group(1))


def cell(values: list[float], digits: int) -> str:
    values = np.asarray(values, dtype=float)
    return (f"{np.median(values):.{digits}f} ({values.min():.{digits}f}–"
            f"{values.max():.{digits}f})")


def main(folder: str) -> None:
    from tramdyn.analysis.report import segment_table

    paths = sorted(Path(folder).glob("line-edcs-seed*.nc"), key=seed_of)
    if not paths:
        raise SystemExit(f"error: no line-edcs-seed*.nc in {folder}")
    per: dict[tuple[str, str], list[float]] = {}
    statuses = []
    first = None
    for path in paths:
        with xr.open_dataset(path) as data:
            data = data.load()
        statuses.append(data.attrs["status"])
        length_km = (float(data.attrs["route_end_m"]) - float(data.attrs["route_start_m"])) / 1e3
        bogies = [str(b) for b in data["bogie"].values]
        for variable in VARIABLES:
            for bogie, value in bogie_sums(data, variable).items():
                per.setdefault((variable, bogie), []).append(value / 1e3 / length_km)
        for bogie in bogies:
            count = int((data["edcs_event_bogie"].values.astype(str) == bogie).sum())
            per.setdefault(("switchings", bogie), []).append(count)
        per.setdefault(("yq", "all"), []).append(float(data["derailment_quotient"].max()))
        if first is None:
            first = (seed_of(path), data)
    seeds = [seed_of(p) for p in paths]
    print(f"seeds {seeds}; status ok: {sum(s == 'ok' for s in statuses)} of {len(statuses)}; "
          f"route {length_km:.3f} km\n")
    print("| quantity | " + " | ".join(bogies) + " |")
    print("|---|" + "---|" * len(bogies))
    names = {"frictional_energy": "frictional energy [kJ/km]",
             "electrical_energy": "electrical energy at the terminals [kJ/km]",
             "copper_loss_energy": "copper losses [kJ/km]",
             "switchings": "EDCS switchings (off + on) on the line"}
    for key, label in names.items():
        digits = 0 if key == "switchings" else 1
        print(f"| {label} | " + " | ".join(cell(per[(key, b)], digits) for b in bogies) + " |")
    print(f"\npeak Y/Q (any wheel, 100 Hz samples): {cell(per[('yq', 'all')], 2)}\n")
    seed, data = first
    table = segment_table(data)
    rows = table.rows()
    switch_keys = [k for k in table.columns if k.startswith("edcs_switchings")]
    print(f"Switchings per curve, seed {seed} (columns {', '.join(switch_keys)}):\n")
    print("| segment | kind | s [m] | R [m] | " + " | ".join(bogies) + " |")
    print("|---|---|---|---|" + "---|" * len(bogies))
    for row in rows:
        counts = [row[f"edcs_switchings_{b}"] for b in bogies]
        if row["kind"] == "tangent" and not any(counts):
            continue
        radius = "–" if row["radius_m"] is None else f"{row['radius_m']:.0f}"
        print(f"| {row['segment']} | {row['kind']} | {row['s_start_m']:.0f}–{row['s_end_m']:.0f} "
              f"| {radius} | " + " | ".join(str(c) for c in counts) + " |")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out-line")
