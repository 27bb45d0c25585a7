"""Run reports: the per-segment table of a run and its totals (the page is
:mod:`tramdyn.analysis.report_page`).

``tramdyn report RUN.nc --out DIR`` writes ``DIR/report.html`` (one self-contained page that
shows its figures, PNG files next to it) and ``DIR/segments.csv`` (one row per route segment).
The data functions here take the results Dataset of a run (the contract of DESIGN.md) and
return plain numbers; the figures are drawn by :mod:`tramdyn.analysis.report_figures`.

**Attribution to segments.** Energy goes where the wheel is when it is dissipated or
delivered: every output sample of a wheel is attributed to the route segment under *that
wheel's axle* at that time, s_axle = ``vehicle_position`` + ``axle_offset`` (the same position
at which the run evaluated the track under the axle). A bogie's energy in a segment is the sum
over its four wheels, so a long vehicle's bogies each book their share of a curve when they run
through it, not when the front of the vehicle does. Integrals over time are the trapezoidal
rule over the output samples (sample weights = half the intervals on each side), so the sum
over all segments plus what was dissipated off the segments (axles behind the route's start
at the beginning of the run) is the trapezoidal integral of the whole run; it differs from the
solver's own integral ``frictional_energy`` by the output sampling only (the report shows
both). An EDCS switching is counted in the segment under the bogie's centre (the mean
position of its axles) at the event's time.

**Columns of segments.csv** (one set of per-bogie columns for each bogie B1, B2, ...):

- ``segment``, ``kind`` (tangent, transition, curve), ``s_start_m``, ``s_end_m``,
  ``length_m``, ``radius_m`` (empty for tangents and transitions), ``direction``;
- ``frictional_energy_<B>_J``: creep-force dissipation of the bogie's wheels;
- ``frictional_energy_per_km_<B>_J_per_km``: that energy over the distance the bogie ran in
  the segment (the mean over its axles of ∫|V| dt while on it), times 1000;
- ``wear_number_mean_<B>_N``: the same energy per metre run and per wheel (the
  distance-weighted mean of the wear number Tγ, J/m = N);
- ``wear_number_peak_<B>_N``: the largest sample of ``wear_number`` of its wheels while the
  vehicle moves faster than :data:`MOVING_SPEED` (at standstill the wear number is a ratio of
  two vanishing numbers);
- ``yq_peak_<B>``: the largest Y/Q of its wheels (``derailment_quotient``);
- ``edcs_switchings_<B>``: EDCS events (off and on) of the bogie;
- ``traction_energy_<B>_J`` / ``braking_energy_<B>_J``: ∫ max(±T_m ω, 0) dt over its wheels,
  T_m the motor (applied) torque and ω the wheel speed: the mechanical work the drives put in
  (traction) and take out (braking, electric or applied torque);
- ``distance_<B>_m``: the distance run in the segment (less than ``length_m`` where the run
  ended, or started, with the bogie inside the segment);
- ``electrical_energy_<B>_J`` (runs with hub motors whose results have ``electrical_power``):
  ∫ P_el dt at the motor terminals (net: negative when the motors regenerate more than they
  take); ``copper_loss_energy_<B>_J`` when the results carry a copper-loss power;
- ``yq_peak`` and ``yq_peak_wheel``: the largest Y/Q over all wheels and the wheel it was on.

Runs without a segment list (a route from a curvature CSV or a polyline) get segments from the
route's curvature: tangent where |κ| < :data:`TANGENT_CURVATURE`, curve elsewhere, one segment
per stretch of one sign (radius: 1 / the median |κ| of the stretch). Result files written
before the route geometry was stored get the segments of the scenario's ``track.curve``
(approach tangent, transition, curve, transition, exit tangent) rebuilt from its config.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tramdyn.errors import InputError

#: Results variables a report needs (the others are used when present).
REQUIRED = (
    "frictional_power",
    "wear_number",
    "derailment_quotient",
    "torque_motor",
    "wheel_speed",
    "vehicle_speed",
    "vehicle_position",
)
#: Samples with |V| below this [m/s] do not count for the peak wear number.
MOVING_SPEED = 0.5
#: Below this |curvature| [1/m] (R > 10 km) a route without a segment list is tangent.
TANGENT_CURVATURE = 1e-4
#: The report page and its table.
REPORT_FILE = "report.html"
SEGMENTS_FILE = "segments.csv"


@dataclass(frozen=True)
class Segment:
    """One route segment as the report lists it."""

    kind: str  #: tangent, transition or curve
    start: float  #: s at its start [m]
    end: float  #: s at its end [m]
    radius: float = math.inf  #: [m], inf for tangents and transitions
    direction: str = ""  #: left / right for curves

    @property
    def length(self) -> float:
        return self.end - self.start


# -- reading the results -------------------------------------------------------------------


def check_results(data, source: str = "results", path: object = None) -> None:
    """Refuse a Dataset that is not a tramdyn run's results, naming what is missing
    (``source``: the field's name in the message, ``path``: the file, if any)."""
    for kind, names, present in (
        ("variable", REQUIRED, data.variables),
        ("coordinate", ("time", "wheel", "axle", "bogie"), data.coords),
    ):
        for name in names:
            if name not in present:
                raise InputError(
                    f"{source} {kind} {name}", "missing" if path is None else str(path),
                    "present (as in every results file written by tramdyn run --out)",
                )


def config(data) -> dict:
    """The run's resolved scenario (attribute ``config``, JSON)."""
    text = data.attrs.get("config", "{}")
    try:
        return json.loads(text) if isinstance(text, str) else dict(text)
    except (TypeError, ValueError):
        return {}


def status(data) -> str:
    """``ok``, or ``failed: <reason>`` (a run that stopped early), or ``unknown``."""
    return str(data.attrs.get("status", "unknown"))


def _valid_samples(data) -> np.ndarray:
    """Samples with a finite time and position (a streamed, failed file may end in NaN)."""
    t = np.asarray(data["time"].values, dtype=float)
    s = np.asarray(data["vehicle_position"].values, dtype=float)
    return np.isfinite(t) & np.isfinite(s)


def sample_weights(time: np.ndarray) -> np.ndarray:
    """Trapezoidal-rule weights [s]: ∑ w_i f_i is the trapezoidal integral of f over time."""
    t = np.asarray(time, dtype=float)
    if t.size < 2:
        return np.zeros_like(t)
    gaps = np.diff(t)
    weights = np.zeros_like(t)
    weights[:-1] += 0.5 * gaps
    weights[1:] += 0.5 * gaps
    return weights


def axle_offsets(data) -> np.ndarray:
    """Axle positions relative to ``vehicle_position`` [m], in the order of ``axle``.

    From the results' ``axle_offset``; older files: from the vehicle the config describes.
    """
    if "axle_offset" in data.variables:
        return np.asarray(data["axle_offset"].values, dtype=float)
    vehicle = _vehicle_from_config(data)
    offsets = vehicle.body_x0[vehicle.axle_body]
    names = list(vehicle.axle_names)
    return np.array([offsets[names.index(str(a))] for a in data["axle"].values], dtype=float)


def _vehicle_from_config(data):
    from tramdyn.scenarios.build import vehicle_tree
    from tramdyn.vehicle.model import build_vehicle

    vehicle_config = config(data).get("vehicle") or {}
    mode = (config(data).get("drive") or {}).get("mode", "irw")
    tree = vehicle_tree(
        vehicle_config.get("name", data.attrs.get("vehicle", "tram35")),
        vehicle_config.get("layout"), vehicle_config.get("overrides"),
    )
    return build_vehicle(tree, vehicle_config.get("load", data.attrs.get("load", "full")),
                         "solid" if mode == "solid" else "irw")


def wheel_axle_index(data) -> np.ndarray:
    """For each wheel (``B1A1L`` ...), the index of its axle (``B1A1``) in ``axle``."""
    axles = [str(a) for a in data["axle"].values]
    return np.array([axles.index(str(w)[:-1]) for w in data["wheel"].values], dtype=int)


def bogie_members(data, dim: str) -> dict[str, np.ndarray]:
    """Indices along ``dim`` (wheel or axle) of each bogie's members (names ``B1A1...``)."""
    names = [str(n) for n in data[dim].values]
    return {
        str(b): np.array([i for i, n in enumerate(names) if n.startswith(str(b) + "A")], int)
        for b in data["bogie"].values
    }


def axle_positions(data) -> np.ndarray:
    """(time, axle) route position of every axle [m] (valid samples only)."""
    valid = _valid_samples(data)
    position = np.asarray(data["vehicle_position"].values, dtype=float)[valid]
    return position[:, None] + axle_offsets(data)[None, :]


# -- segments --------------------------------------------------------------------------------


def route_segments(data) -> list[Segment]:
    """The route's segments: stored ones, else from the route's curvature, else from the
    config's ``track.curve`` (see the module docstring)."""
    if "segment_start" in data.variables and data.sizes.get("segment", 0) > 0:
        kinds = [str(k) for k in data["segment_kind"].values]
        starts = np.asarray(data["segment_start"].values, dtype=float)
        ends = np.asarray(data["segment_end"].values, dtype=float)
        radii = np.asarray(data["segment_radius"].values, dtype=float)
        out = []
        for kind, start, end, radius in zip(kinds, starts, ends, radii, strict=True):
            direction = _direction(data, 0.5 * (start + end)) if kind == "curve" else ""
            out.append(Segment(kind, float(start), float(end), float(radius), direction))
        return out
    if "route_curvature" in data.variables:
        return segments_from_curvature(
            np.asarray(data["route_s"].values, dtype=float),
            np.asarray(data["route_curvature"].values, dtype=float),
        )
    return segments_from_config(config(data), axle_offsets(data))


def _direction(data, s: float) -> str:
    if "route_curvature" not in data.variables:
        return ""
    curvature = float(np.interp(s, data["route_s"].values, data["route_curvature"].values))
    return "left" if curvature > 0 else "right" if curvature < 0 else ""


def segments_from_curvature(s: np.ndarray, curvature: np.ndarray) -> list[Segment]:
    """Tangents (|κ| < TANGENT_CURVATURE) and curves (one per stretch of one sign)."""
    if s.size < 2:
        return []
    sign = np.where(np.abs(curvature) < TANGENT_CURVATURE, 0, np.sign(curvature)).astype(int)
    # each interval between two profile points takes the sign of its midpoint's class
    interval_sign = np.where(sign[:-1] == sign[1:], sign[:-1], 0)
    breaks = np.flatnonzero(np.diff(interval_sign)) + 1
    starts = np.concatenate([[0], breaks])
    ends = np.concatenate([breaks, [interval_sign.size]])
    out = []
    for a, b in zip(starts, ends, strict=True):
        kind_sign = int(interval_sign[a])
        if kind_sign == 0:
            out.append(Segment("tangent", float(s[a]), float(s[b])))
        else:
            radius = 1.0 / float(np.median(np.abs(curvature[a : b + 1])))
            out.append(Segment("curve", float(s[a]), float(s[b]), radius,
                               "left" if kind_sign > 0 else "right"))
    return out


def segments_from_config(scenario: dict, offsets: np.ndarray) -> list[Segment]:
    """The layout ``tramdyn.scenarios.build`` makes of ``track.curve`` (older result files)."""
    from tramdyn.scenarios.build import RUN_IN

    track = scenario.get("track") or {}
    curve = track.get("curve")
    first_axle = RUN_IN - float(np.min(offsets)) + float(np.max(offsets))
    speed = float(scenario.get("speed", 0.0))
    duration = float(scenario.get("duration", 0.0))
    factor = 2.0 if scenario.get("variable_speed") else 1.0
    needed = first_axle + speed * duration * factor + 50.0
    if not curve:
        return [Segment("tangent", 0.0, needed)]
    out = [Segment("tangent", 0.0, first_axle + float(track.get("approach", 0.0)))]
    transition = float(curve.get("transition", 0.0))

    def add(kind, length, radius=math.inf, direction=""):
        out.append(Segment(kind, out[-1].end, out[-1].end + length, radius, direction))

    if transition > 0:
        add("transition", transition)
    add("curve", float(curve["length"]), float(curve["radius"]), curve.get("direction", "left"))
    if transition > 0:
        add("transition", transition)
    add("tangent", max(needed - out[-1].end, 50.0))
    return out


def _segment_index(positions: np.ndarray, segments: Sequence[Segment]) -> np.ndarray:
    """Index of the segment under each position (-1: before the first or after the last)."""
    if not segments:
        return np.full(positions.shape, -1, dtype=int)
    starts = np.array([g.start for g in segments])
    end = segments[-1].end
    index = np.searchsorted(starts, positions, side="right") - 1
    index[(positions < starts[0]) | (positions > end)] = -1
    return index


# -- the table -------------------------------------------------------------------------------


def _sum_by_segment(index: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    """Sum of ``values`` per segment; index -1 goes to the last slot (off the segments)."""
    slot = np.where(index < 0, n, index)
    return np.bincount(slot.ravel(), weights=values.ravel(), minlength=n + 1)


def _max_by_segment(index: np.ndarray, values: np.ndarray, n: int) -> np.ndarray:
    out = np.full(n + 1, -np.inf)
    slot = np.where(index < 0, n, index)
    finite = np.isfinite(values)
    np.maximum.at(out, slot[finite], values[finite])
    return out


def _power_series(data, valid: np.ndarray) -> dict[str, np.ndarray]:
    """(time, wheel) powers [W] the table integrates, by column stem."""
    torque = np.asarray(data["torque_motor"].values, dtype=float)[valid]
    omega = np.asarray(data["wheel_speed"].values, dtype=float)[valid]
    mechanical = np.nan_to_num(torque * omega)
    series = {
        "frictional_energy": np.nan_to_num(
            np.asarray(data["frictional_power"].values, dtype=float)[valid]),
        "traction_energy": np.maximum(mechanical, 0.0),
        "braking_energy": np.maximum(-mechanical, 0.0),
    }
    if "electrical_power" in data.variables:
        series["electrical_energy"] = np.nan_to_num(
            np.asarray(data["electrical_power"].values, dtype=float)[valid])
    for name in copper_loss_variables(data):
        series["copper_loss_energy"] = series.get("copper_loss_energy", 0.0) + np.nan_to_num(
            np.asarray(data[name].values, dtype=float)[valid])
    return series


def copper_loss_variables(data) -> list[str]:
    """(time, wheel) variables in W whose name says copper loss (the electrical side's)."""
    return [
        name for name in data.data_vars
        if "copper" in str(name) and data[name].dims == ("time", "wheel")
        and data[name].attrs.get("units") == "W"
    ]


@dataclass(frozen=True)
class SegmentTable:
    """The per-segment numbers: ``columns`` name -> one value per segment, in order; ``off``
    the same integrals for what happened off the segments (axles before the route's start or
    beyond its end)."""

    segments: list[Segment]
    columns: dict[str, list]
    off: dict[str, float]
    bogies: list[str]

    def rows(self) -> list[dict]:
        return [
            {name: values[k] for name, values in self.columns.items()}
            for k in range(len(self.segments))
        ]


def segment_table(data, segments: Sequence[Segment] | None = None) -> SegmentTable:
    """The per-segment table of a run (columns: see the module docstring)."""
    check_results(data)
    segments = list(route_segments(data) if segments is None else segments)
    n = len(segments)
    valid = _valid_samples(data)
    t = np.asarray(data["time"].values, dtype=float)[valid]
    weight = sample_weights(t)
    speed = np.abs(np.nan_to_num(np.asarray(data["vehicle_speed"].values, dtype=float)[valid]))
    axle_s = axle_positions(data)
    axle_index = _segment_index(axle_s, segments)  # (time, axle)
    wheel_index = axle_index[:, wheel_axle_index(data)]  # (time, wheel)
    wheels_of = bogie_members(data, "wheel")
    axles_of = bogie_members(data, "axle")
    bogies = list(wheels_of)
    wheel_names = [str(w) for w in data["wheel"].values]

    columns: dict[str, list] = {
        "segment": list(range(1, n + 1)),
        "kind": [g.kind for g in segments],
        "s_start_m": [g.start for g in segments],
        "s_end_m": [g.end for g in segments],
        "length_m": [g.length for g in segments],
        "radius_m": [g.radius if math.isfinite(g.radius) else None for g in segments],
        "direction": [g.direction for g in segments],
    }
    off: dict[str, float] = {}
    series = _power_series(data, valid)
    moving = speed > MOVING_SPEED
    wear = np.asarray(data["wear_number"].values, dtype=float)[valid]
    wear = np.where(moving[:, None], wear, np.nan)
    yq = np.asarray(data["derailment_quotient"].values, dtype=float)[valid]
    yq_by_wheel = np.stack(
        [_max_by_segment(wheel_index[:, j], yq[:, j], n) for j in range(len(wheel_names))]
    )  # (wheel, segment + off)
    event_slot = _event_segments(data, segments, axle_s, t)

    for bogie in bogies:
        wheels = wheels_of[bogie]
        axles = axles_of[bogie]
        distance = np.mean(
            [_sum_by_segment(axle_index[:, a], weight * speed, n) for a in axles], axis=0
        )
        sums = {
            stem: sum(
                _sum_by_segment(wheel_index[:, j], weight * values[:, j], n) for j in wheels
            )
            for stem, values in series.items()
        }
        friction = sums["frictional_energy"]
        with np.errstate(divide="ignore", invalid="ignore"):
            per_km = np.where(distance > 0, 1e3 * friction / distance, np.nan)
            wear_mean = np.where(distance > 0, friction / (len(wheels) * distance), np.nan)
        wear_peak = np.max(
            [_max_by_segment(wheel_index[:, j], wear[:, j], n) for j in wheels], axis=0
        )
        columns[f"frictional_energy_{bogie}_J"] = list(friction[:n])
        columns[f"frictional_energy_per_km_{bogie}_J_per_km"] = list(per_km[:n])
        columns[f"wear_number_mean_{bogie}_N"] = list(wear_mean[:n])
        columns[f"wear_number_peak_{bogie}_N"] = _finite_or_none(wear_peak[:n])
        columns[f"yq_peak_{bogie}"] = _finite_or_none(yq_by_wheel[wheels].max(axis=0)[:n])
        counts = np.bincount(event_slot.get(bogie, np.zeros(0, int)), minlength=n + 1)
        columns[f"edcs_switchings_{bogie}"] = [int(c) for c in counts[:n]]
        for stem in series:
            if stem == "frictional_energy":
                continue
            columns[f"{stem}_{bogie}_J"] = list(sums[stem][:n])
        columns[f"distance_{bogie}_m"] = list(distance[:n])
        off[f"frictional_energy_{bogie}_J"] = float(friction[n])
        off[f"edcs_switchings_{bogie}"] = int(counts[n])
        for stem in series:
            if stem != "frictional_energy":
                off[f"{stem}_{bogie}_J"] = float(sums[stem][n])
    peak = yq_by_wheel[:, :n]
    best = np.argmax(peak, axis=0) if n else np.zeros(0, int)
    columns["yq_peak"] = _finite_or_none(peak.max(axis=0)) if n else []
    columns["yq_peak_wheel"] = [
        wheel_names[j] if np.isfinite(peak[j, k]) else "" for k, j in enumerate(best)
    ]
    return SegmentTable(segments, columns, off, bogies)


def _finite_or_none(values: np.ndarray) -> list:
    return [float(v) if np.isfinite(v) else None for v in values]


def bogie_positions(data, axle_s: np.ndarray | None = None) -> dict[str, np.ndarray]:
    """(time,) route position of each bogie's centre (mean of its axles) [m]."""
    axle_s = axle_positions(data) if axle_s is None else axle_s
    return {b: axle_s[:, a].mean(axis=1) for b, a in bogie_members(data, "axle").items()}


def edcs_events(data) -> list[tuple[float, str, str]]:
    """(time [s], bogie, kind) of every EDCS event, in time order."""
    if "edcs_event_time" not in data.variables:
        return []
    rows = zip(data["edcs_event_time"].values, data["edcs_event_bogie"].values,
               data["edcs_event_kind"].values, strict=True)
    return sorted((float(t), str(b), str(k)) for t, b, k in rows if np.isfinite(t))


def _event_segments(data, segments, axle_s, t) -> dict[str, np.ndarray]:
    """Per bogie, the table slot (segment index, or n for off) of each of its events."""
    n = len(segments)
    centres = bogie_positions(data, axle_s)
    slots: dict[str, list[int]] = {}
    for when, bogie, _kind in edcs_events(data):
        if bogie not in centres or t.size == 0:
            continue
        where = float(np.interp(when, t, centres[bogie]))
        index = int(_segment_index(np.array([where]), segments)[0])
        slots.setdefault(bogie, []).append(n if index < 0 else index)
    return {b: np.array(v, dtype=int) for b, v in slots.items()}


# -- totals over the run ------------------------------------------------------------------


def run_totals(data, table: SegmentTable | None = None) -> dict[str, dict[str, float]]:
    """Per bogie: distance run on the segments [m], energies [J] on them and off them,
    frictional energy per km, the solver's ``frictional_energy`` for comparison."""
    table = segment_table(data) if table is None else table
    out = {}
    wheels_of = bogie_members(data, "wheel")
    for bogie in table.bogies:
        row = {"distance_m": float(np.nansum(table.columns[f"distance_{bogie}_m"]))}
        for name, values in table.columns.items():
            if name.endswith(f"_{bogie}_J"):
                stem = name[: -len(f"_{bogie}_J")]
                row[f"{stem}_J"] = float(np.nansum(values)) + table.off.get(name, 0.0)
        row["frictional_energy_off_segments_J"] = table.off[f"frictional_energy_{bogie}_J"]
        distance = row["distance_m"]
        on_segments = row["frictional_energy_J"] - row["frictional_energy_off_segments_J"]
        row["frictional_energy_per_km_J_per_km"] = (
            1e3 * on_segments / distance if distance > 0 else math.nan
        )
        if "frictional_energy" in data.variables:
            solver = np.asarray(data["frictional_energy"].values, dtype=float)
            row["frictional_energy_solver_J"] = float(np.nansum(solver[wheels_of[bogie]]))
        row["edcs_switchings"] = int(np.sum(table.columns[f"edcs_switchings_{bogie}"])) + int(
            table.off[f"edcs_switchings_{bogie}"])
        out[bogie] = row
    return out


# -- the route map's colour --------------------------------------------------------------


def route_power(data) -> tuple[np.ndarray, np.ndarray]:
    """(route s [m], frictional power [W]) for the plan-view map: at each point of the route
    geometry (``route_s``, 1 m apart), the sum over the wheels of the mean frictional power each
    wheel dissipated while its axle was within half a step of the point (NaN where no wheel
    passed). One number per place: the power the passing vehicle's wheels dissipated there."""
    s = np.asarray(data["route_s"].values, dtype=float)
    valid = _valid_samples(data)
    t = np.asarray(data["time"].values, dtype=float)[valid]
    weight = sample_weights(t)
    if t.size == 1:
        weight = np.ones(1)
    power = np.nan_to_num(np.asarray(data["frictional_power"].values, dtype=float)[valid])
    axle_s = axle_positions(data)[:, wheel_axle_index(data)]
    edges = np.concatenate([[s[0]], 0.5 * (s[1:] + s[:-1]), [s[-1]]])
    total = np.zeros(s.size)
    visited = np.zeros(s.size, dtype=bool)
    for j in range(power.shape[1]):
        where = axle_s[:, j]
        inside = (where >= edges[0]) & (where <= edges[-1])
        index = np.clip(np.searchsorted(edges, where[inside], side="right") - 1, 0, s.size - 1)
        time_in = np.bincount(index, weights=weight[inside], minlength=s.size)
        energy = np.bincount(index, weights=weight[inside] * power[inside, j], minlength=s.size)
        seen = time_in > 0
        total[seen] += energy[seen] / time_in[seen]
        visited |= seen
    return s, np.where(visited, total, np.nan)


# -- writing the report ----------------------------------------------------------------------


def write_segments_csv(table: SegmentTable, path: str | Path) -> Path:
    """``segments.csv``: the table's columns, SI units in the names, empty = not defined."""
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    names = list(table.columns)
    writer.writerow(names)
    for row in table.rows():
        writer.writerow([_csv_cell(row[name]) for name in names])
    path = Path(path)
    path.write_text(buffer.getvalue(), encoding="utf-8")
    return path


def _csv_cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if not math.isfinite(value) else f"{value:.6g}"
    return str(value)
