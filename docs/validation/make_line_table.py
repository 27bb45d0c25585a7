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
  segment under the bogie's centre, a curve's clothoids counted with it);
- the switchings per curve group and bogie over all seeds, judged as the EDCS envelope judges
  them (:func:`tramdyn.sweep.metrics.edcs_switching_by_curve`: a group is a curve, clothoids
  included, as the bogie's trailing axle sees it; curves less than 3.5 s apart are one group):
  runs passing, 'off' after the trailing axle's entry and 'on' after its exit;
- when ``DIR/line-escs-seed*.nc`` exist too (the same seeds with ``--set drive.mode=escs``: the
  shaft always on), what the shaft costs and saves on the line: per bogie, frictional and
  electrical energy and copper losses of `escs` and `edcs` per km, and the differences.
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


def per_km(paths: list[Path]) -> dict[tuple[str, str], list[float]]:
    """Per (variable, bogie): the value per km of the route of every run, in seed order."""
    per: dict[tuple[str, str], list[float]] = {}
    for path in paths:
        with xr.open_dataset(path) as data:
            length_km = (float(data.attrs["route_end_m"])
                         - float(data.attrs["route_start_m"])) / 1e3
            for variable in VARIABLES:
                for bogie, value in bogie_sums(data, variable).items():
                    per.setdefault((variable, bogie), []).append(value / 1e3 / length_km)
    return per


def curve_table(paths: list[Path]) -> None:
    """The switchings per curve group and bogie over the seeds (the envelope's judgement)."""
    from tramdyn.sweep.metrics import edcs_switching_by_curve

    groups: dict[tuple[int, str], list[dict]] = {}
    tangent = 0
    for path in paths:
        with xr.open_dataset(path) as data:
            rows, outside = edcs_switching_by_curve(data.load())
        tangent += sum(outside.values())
        for row in rows:
            groups.setdefault((row["group"], row["bogie"]), []).append(row)
    bogies = sorted({b for _, b in groups})
    indices = sorted({g for g, _ in groups})

    def times(values: list[float]) -> str:
        values = [v for v in values if np.isfinite(v)]
        if not values:
            return "–"
        return f"{np.median(values):.2f} ({min(values):.2f}–{max(values):.2f})"

    print(f"\nSwitchings per curve group, {len(paths)} seeds; events on tangent track: {tangent}. "
          "Per bogie: runs passing the envelope's reading (strict: one off/on pair per group), "
          "events per run, 'off' after the trailing axle's entry and 'on' after its exit [s], "
          "median (smallest–largest seed):\n")
    print("| group | R [m] | curves | " + " | ".join(bogies) + " |")
    print("|---|---|---|" + "---|" * len(bogies))
    for index in indices:
        first = groups[(index, bogies[0])][0]
        cells = []
        for bogie in bogies:
            rows = groups[(index, bogie)]
            strict = sum(r["strict"] for r in rows)
            events = sorted({len(r["events"]) for r in rows})
            cells.append(f"{strict}/{len(rows)}, {'/'.join(map(str, events))} ev., off "
                         f"{times([r['off_after_entry'] for r in rows])}, on "
                         f"{times([r['on_after_exit'] for r in rows])}")
        print(f"| {index + 1} | {first['radius']:.0f} | {first['curves']} | "
              + " | ".join(cells) + " |")


def shaft_cost_table(edcs_paths: list[Path], escs_paths: list[Path]) -> None:
    """What the shaft costs (electrical energy) and saves (frictional energy) on the line."""
    edcs, escs = per_km(edcs_paths), per_km(escs_paths)
    bogies = sorted({b for _, b in edcs})
    print(f"\nShaft always on (`escs`, {len(escs_paths)} seeds) against `edcs` "
          f"({len(edcs_paths)} seeds), kJ/km, median (smallest–largest seed); the difference "
          "escs − edcs per seed:\n")
    print("| quantity | mode | " + " | ".join(bogies) + " |")
    print("|---|---|" + "---|" * len(bogies))
    labels = {"frictional_energy": "frictional energy",
              "electrical_energy": "electrical energy at the terminals",
              "copper_loss_energy": "copper losses"}
    for variable, label in labels.items():
        for mode, per in (("escs", escs), ("edcs", edcs)):
            print(f"| {label} | {mode} | "
                  + " | ".join(cell(per[(variable, b)], 1) for b in bogies) + " |")
        differences = [cell(np.subtract(escs[(variable, b)], edcs[(variable, b)]), 1)
                       for b in bogies]
        print(f"| {label} | escs − edcs | " + " | ".join(differences) + " |")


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
    curve_table(paths)
    escs_paths = sorted(Path(folder).glob("line-escs-seed*.nc"), key=seed_of)
    if escs_paths:
        if [seed_of(p) for p in escs_paths] != seeds:
            raise SystemExit(f"error: escs seeds {[seed_of(p) for p in escs_paths]} are not "
                             f"the edcs seeds {seeds}")
        shaft_cost_table(paths, escs_paths)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out-line")
