"""Conclusion studies: how much of the paper's conclusions survives the parameters it does not give.

A study with ``conclusions: paper`` names factor points (``grid``, ``linked``, ``cases`` as any
study) and, per point, runs what the reproduction runs to decide the paper's conclusions, with
the point's overrides on top of each run's own (``tramdyn.analysis.reproduce``):

- **C1** IRW dissipate more than solid axles on tangent track: the ``tangent-*`` runs over the
  study's ``seeds``; holds when the ratio of the ensemble means E_IRW / E_solid of B1 exceeds 1
  (its bootstrap 90 % interval is reported beside it).
- **C2** the solid axles' steady front-outer lateral force exceeds the IRW's below a radius: the
  Fig. 5 sweep (``steady-*``, smooth track); holds when solid exceeds IRW at the sweep's
  smallest radius; the crossover radius is reported (``None``: solid exceeds at every radius of
  the sweep, i.e. beyond its largest).
- **C3** their frictional power exceeds the IRW's below a *smaller* radius: holds when solid
  exceeds IRW at the smallest radius and the power crossover lies within the sweep and below the
  force crossover (a force crossover beyond the sweep counts as larger than any); fails when
  solid does not exceed at the smallest radius or the power crossover lies above the force
  crossover (beyond the sweep with the force crossover inside it included); undecided (None)
  when both crossovers lie beyond the sweep, since their order is then not known.
- **C4** the EDCS dissipates about as little as IRW in the curve case and less than solid
  axles: the ``edcs-full-*`` runs over the seeds; holds when E_EDCS / E_IRW ≤ 1.05 and
  E_solid / E_EDCS > 1 (ratios of the ensemble means).

``tramdyn sweep`` runs the cases on Dask like any study and then writes ``conclusions.csv``,
``conclusions.md`` and ``conclusions.png`` into the output folder (:func:`write_conclusions`).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Any

from tramdyn.io import write_text_atomic

#: the reproduction's figures whose runs decide C1-C4 (tangent, Fig. 5, the full-load EDCS case)
CONCLUSION_FIGURES = ("fig2", "fig5", "fig11")
#: metrics every case of a conclusions study records
CONCLUSION_METRICS = ("frictional_energy", "steady_state")
#: C4's limit on E_EDCS / E_IRW (the issue's "about as little as IRW")
EDCS_IRW_LIMIT = 1.05
CONCLUSIONS = {
    "C1": "IRW dissipate more than solid axles on tangent track (ensemble)",
    "C2": "solid axles' front-outer lateral force exceeds IRW's below a radius",
    "C3": "solid axles' frictional power exceeds IRW's below a smaller radius",
    "C4": "EDCS dissipates about as little as IRW (<= 5 % more) and less than solid axles",
}


def _parse(item: str) -> tuple[str, Any]:
    from tramdyn.scenarios.schema import _split_override

    return _split_override(item)


def point_id(point: dict[str, Any]) -> str:
    from tramdyn.sweep.cases import case_hash

    return case_hash("conclusions-point", point)


def expand_conclusions(study) -> list:
    """Every case of a conclusions study: each factor point crossed with the reproduction's runs
    of :data:`CONCLUSION_FIGURES` (ensembles over ``study.seeds``, default 1..10)."""
    from tramdyn.analysis import ensemble
    from tramdyn.analysis import reproduce as rp
    from tramdyn.sweep.cases import Case, case_hash

    seeds = ensemble.parse_seeds(study.seeds or ensemble.DEFAULT_SEEDS, "study seeds")
    cases = []
    for point in study.points():
        overrides_point = dict(study.set)
        overrides_point.update(point)
        extra = Case("", overrides_point).set_args()
        pid = point_id(overrides_point)
        for run in rp.runs_for(list(CONCLUSION_FIGURES), seeds, extra):
            overrides = dict(_parse(item) for item in run.overrides)
            overrides.update(overrides_point)  # the point's values win, as extra_overrides do
            case_id = case_hash(run.preset, overrides)
            cases.append(Case(case_id, overrides, base=run.preset, point=pid, run=run.name))
    return cases


def evaluate(study, rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One record per factor point: its overrides, C1-C4 (True / False / None when runs are
    missing or failed) and the numbers that decide them."""
    from tramdyn.analysis import ensemble
    from tramdyn.analysis import reproduce as rp

    seeds = list(ensemble.parse_seeds(study.seeds or ensemble.DEFAULT_SEEDS, "study seeds"))
    by_id = {row["case_id"]: row for row in rows if row.get("status") == "ok"}
    points: dict[str, dict[str, Any]] = {}
    for case in study.expand():
        entry = points.setdefault(
            case.point,
            {"overrides": {k: v for k, v in case.overrides.items() if k in _factor_keys(study)},
             "values": {}},
        )
        entry["values"][case.run] = by_id.get(case.case_id)
    records = []
    for pid, entry in points.items():
        values = entry["values"]

        def metric(run: str, name: str, values=values) -> float:
            return _metric(values, run, name)

        def ensemble_of(run: str, name: str, values=values) -> list[float]:
            return [_metric(values, f"{run}-seed{s}", name) for s in seeds]

        record: dict[str, Any] = {"point": pid, **entry["overrides"]}
        energy = "frictional_energy_B1"
        # C1
        tangent = ensemble.ensemble_ratio(
            ensemble_of("tangent-irw", energy), ensemble_of("tangent-solid", energy), seeds
        )
        complete = tangent is not None and not tangent.missing
        record["tangent_energy_ratio"] = tangent.value if complete else None
        record["tangent_energy_ratio_ci90"] = list(tangent.ci90) if complete else None
        record["C1"] = (tangent.value > 1.0) if complete else None
        # C2, C3
        radii = list(rp.STEADY_RADII)
        steady = {
            (mode, quantity): [metric(rp.steady_run_name(mode, r), quantity) for r in radii]
            for mode in rp.MODES
            for quantity in ("steady_front_outer_lateral_force", "steady_frictional_power_B1")
        }
        if all(math.isfinite(v) for series in steady.values() for v in series):
            force = [abs(v) for v in steady[("solid", "steady_front_outer_lateral_force")]], [
                abs(v) for v in steady[("irw", "steady_front_outer_lateral_force")]
            ]
            power = (
                steady[("solid", "steady_frictional_power_B1")],
                steady[("irw", "steady_frictional_power_B1")],
            )
            force_x = rp.crossover_radius(radii, *force)
            power_x = rp.crossover_radius(radii, *power)
            record["force_crossover_radius_m"] = _radius(force_x)
            record["power_crossover_radius_m"] = _radius(power_x)
            record["C2"] = force[0][0] > force[1][0]
            force_limit = math.inf if force_x is None else force_x
            if power[0][0] > power[1][0] and power_x is None and force_x is None:
                record["C3"] = None  # both beyond the sweep: their order is not known
            else:
                record["C3"] = (
                    power[0][0] > power[1][0]
                    and power_x is not None
                    and math.isfinite(power_x)
                    and power_x < force_limit
                )
        else:
            record.update(force_crossover_radius_m=None, power_crossover_radius_m=None,
                          C2=None, C3=None)
        # C4
        edcs = {m: ensemble_of(f"edcs-full-{m}", energy) for m in ("edcs", "solid", "irw")}
        to_irw = ensemble.ensemble_ratio(edcs["edcs"], edcs["irw"], seeds)
        solid_to = ensemble.ensemble_ratio(edcs["solid"], edcs["edcs"], seeds)
        if to_irw is not None and solid_to is not None and not (to_irw.missing or solid_to.missing):
            record["edcs_to_irw_ratio"] = to_irw.value
            record["solid_to_edcs_ratio"] = solid_to.value
            record["C4"] = to_irw.value <= EDCS_IRW_LIMIT and solid_to.value > 1.0
        else:
            record.update(edcs_to_irw_ratio=None, solid_to_edcs_ratio=None, C4=None)
        records.append(record)
    return records


def _metric(values: dict[str, Any], run: str, name: str) -> float:
    """Metric ``name`` of the point's run ``run`` (NaN when the run is missing or failed)."""
    row = values.get(run)
    value = row.get(name) if row else None
    return float(value) if value is not None else math.nan


def _radius(value: float | None) -> float | str | None:
    """A crossover for the table: a number, ``'> sweep'`` (None: beyond the largest radius) or
    None (NaN: solid does not exceed IRW at the smallest radius)."""
    if value is None:
        return "> sweep"
    return float(value) if math.isfinite(value) else None


def _factor_keys(study) -> set[str]:
    keys = set(study.grid)
    for mappings in study.linked.values():
        for mapping in mappings:
            keys.update(mapping)
    for case in study.cases:
        keys.update(case)
    return keys


def shares(records: list[dict[str, Any]]) -> dict[str, tuple[int, int]]:
    """Conclusion -> (points where it holds, points decided)."""
    out = {}
    for name in CONCLUSIONS:
        decided = [r[name] for r in records if r.get(name) is not None]
        out[name] = (sum(bool(v) for v in decided), len(decided))
    return out


def conclusions_markdown(study, records: list[dict[str, Any]]) -> str:
    factor_keys = sorted(_factor_keys(study))
    lines = [f"# Conclusions study `{study.name}`", ""]
    if study.description:
        lines += [" ".join(study.description.split()), ""]
    seeds = study.seeds or "1..10"
    lines += [f"Irregularity seeds of the ensembles (C1, C4): {seeds}.", ""]
    lines += ["| conclusion | holds at | share |", "|---|---|---|"]
    for name, (held, decided) in shares(records).items():
        share = f"{100.0 * held / decided:.0f} %" if decided else "-"
        lines.append(f"| {name}: {CONCLUSIONS[name]} | {held} of {decided} points | {share} |")
    lines += ["", "Per point:", ""]
    columns = [*factor_keys, "tangent_energy_ratio", "C1", "force_crossover_radius_m", "C2",
               "power_crossover_radius_m", "C3", "edcs_to_irw_ratio", "solid_to_edcs_ratio", "C4"]
    lines.append("| " + " | ".join(c.replace("vehicle.overrides.", "") for c in columns) + " |")
    lines.append("|" + "---|" * len(columns))
    for record in records:
        lines.append("| " + " | ".join(_cell(record.get(c)) for c in columns) + " |")
    return "\n".join(lines) + "\n"


def _cell(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "**no**"
    if isinstance(value, float):
        # 4 digits: the gauges 1.435 / 1.445 m must stay apart
        return f"{value:.4g}" if abs(value) < 100 else f"{value:.0f}"
    return str(value)


def plot_conclusions(study, records: list[dict[str, Any]], path: str | Path) -> None:
    """Points × conclusions (held / failed / undecided) beside the two crossover radii."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from tramdyn.analysis.runs import STEADY_RADII

    names = list(CONCLUSIONS)
    grid = np.array(
        [[np.nan if r.get(n) is None else float(bool(r[n])) for n in names] for r in records]
    )
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(13, 0.32 * len(records) + 2.0), sharey=True,
        gridspec_kw={"width_ratios": [1, 2]},
    )
    # undecided (NaN) cells grey
    colours = matplotlib.colormaps["RdYlGn"].with_extremes(bad="0.8")
    left.imshow(np.ma.masked_invalid(grid), cmap=colours, vmin=0, vmax=1, aspect="auto")
    left.set_xticks(range(len(names)), names)
    labels = [_point_label(study, r) for r in records]
    left.set_yticks(range(len(records)), labels, fontsize=7)
    left.set_title("holds (green) / fails (red) / undecided (grey)", fontsize=9)
    largest = max(STEADY_RADII)
    for key, marker, label, beyond in (
        ("force_crossover_radius_m", "o", "force crossover", 1.04),
        ("power_crossover_radius_m", "s", "power crossover", 1.08),
    ):
        values = [r.get(key) for r in records]
        x = [largest * beyond if v == "> sweep" else (np.nan if v is None else v) for v in values]
        right.plot(x, range(len(records)), marker, label=label, alpha=0.8)
    right.axvline(350.0, color="C0", ls=":", lw=1, label="paper: force 350 m")
    right.axvline(200.0, color="C1", ls=":", lw=1, label="paper: power 200 m")
    right.axvline(largest, color="grey", lw=0.8)
    right.set_xlabel(f"crossover radius [m] (right of the grey line: beyond {largest:.0f} m)")
    right.legend(fontsize=7, loc="center left")
    fig.suptitle(f"{study.name}: the paper's conclusions over the parameters it does not give")
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


#: short factor names for the figure's row labels
SHORT_NAMES = {"friction": "mu", "wheel_semi_spacing": "planes", "flange_back": "b2b"}


def _point_label(study, record: dict[str, Any]) -> str:
    """A short label: ``key=value`` of the point's factors (stiffnesses in MN/m), or
    ``default data`` for the point without overrides."""
    keys = sorted(_factor_keys(study))
    parts = []
    for key in keys:
        value = record.get(key)
        if value is None:
            continue
        name = key.replace("vehicle.overrides.", "").split(".")[-1]
        name = SHORT_NAMES.get(name, name)
        if name in ("kx", "ky", "kz") and isinstance(value, float) and value >= 1e5:
            parts.append(f"{name} {value / 1e6:g}M")
        else:
            parts.append(f"{name} {_cell(value)}")
    return ", ".join(parts) if parts else "default data"


def write_conclusions(study, out_dir: str | Path, records: list[dict[str, Any]]) -> list[Path]:
    """``conclusions.csv``, ``conclusions.md`` and ``conclusions.png`` in ``out_dir`` from the
    records of :func:`evaluate`."""
    out_dir = Path(out_dir)
    csv_path = out_dir / "conclusions.csv"
    columns = sorted({key for record in records for key in record})
    import io

    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns)
    writer.writeheader()
    for record in records:
        writer.writerow({k: _csv(record.get(k)) for k in columns})
    write_text_atomic(csv_path, buffer.getvalue())
    md_path = out_dir / "conclusions.md"
    write_text_atomic(md_path, conclusions_markdown(study, records))
    png_path = out_dir / "conclusions.png"
    plot_conclusions(study, records, png_path)
    return [csv_path, md_path, png_path]


def _csv(value: Any) -> Any:
    if isinstance(value, list):
        return " ".join(f"{v:.4g}" for v in value)
    return "" if value is None else value
