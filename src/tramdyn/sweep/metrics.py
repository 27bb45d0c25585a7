"""Metrics extracted from one run's results (an xarray Dataset of ``Simulation.run``).

Each metric maps the Dataset to named floats (SI units); per-bogie metrics give one column per
bogie, ``<metric>_<bogie>``. A value that does not exist for a run (no curve, no EDCS event) is
NaN. Curve entry and exit are taken from ``axle_curvature``: a bogie enters when its leading
axle first sees curvature and leaves when its trailing axle last sees it. Wheels are named
``B<i>A<j><L|R>``; axle 1 of a bogie leads, the last axle trails.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the module is imported by study clients that never hold a Dataset
    import xarray as xr

CURVATURE_TOLERANCE = 1e-9  # [1/m] below this the track counts as tangent


def _bogies(data: xr.Dataset) -> list[str]:
    return [str(b) for b in data["bogie"].values]


def _axles(data: xr.Dataset, bogie: str) -> list[str]:
    return [str(a) for a in data["axle"].values if str(a).startswith(bogie + "A")]


def _curve_times(data: xr.Dataset, axle: str) -> tuple[float, float]:
    """First and last time [s] the axle is on curved track, NaN if never."""
    curvature = np.abs(data["axle_curvature"].sel(axle=axle).values)
    inside = np.nonzero(curvature > CURVATURE_TOLERANCE)[0]
    if inside.size == 0:
        return float("nan"), float("nan")
    time = data["time"].values
    return float(time[inside[0]]), float(time[inside[-1]])


def _outer_side(data: xr.Dataset) -> str:
    """R for a left curve (positive curvature), L for a right curve; R on tangent track."""
    curvature = data["axle_curvature"].values
    signed = curvature[np.abs(curvature) > CURVATURE_TOLERANCE]
    return "L" if signed.size and np.mean(signed) < 0.0 else "R"


def frictional_energy(data: xr.Dataset) -> dict[str, float]:
    """Frictional energy [J] dissipated at the wheels of each bogie."""
    from tramdyn.sim.results import bogie_energy

    return {f"frictional_energy_{b}": e for b, e in bogie_energy(data).items()}


def electrical_energy(data: xr.Dataset) -> dict[str, float]:
    """Electrical energy at the motor terminals and copper losses [J] of each bogie's four
    motors (NaN without hub motors: drive modes solid, irw)."""
    from tramdyn.sim.results import bogie_energy

    values = {}
    for variable in ("electrical_energy", "copper_loss_energy"):
        if variable in data:
            values.update({f"{variable}_{b}": e for b, e in bogie_energy(data, variable).items()})
        else:
            values.update({f"{variable}_{b}": float("nan") for b in _bogies(data)})
    return values


def _front_outer_lateral(data: xr.Dataset) -> tuple[np.ndarray, str]:
    leading = str(data["axle"].values[0])
    return np.abs(data["lateral_force"].sel(wheel=leading + _outer_side(data)).values), leading


def lateral_force_peak(data: xr.Dataset) -> dict[str, float]:
    """Peak |lateral force| [N] on the vehicle's front outer wheel."""
    force, _ = _front_outer_lateral(data)
    return {"lateral_force_peak": float(force.max()) if force.size else float("nan")}


def lateral_force_steady(data: xr.Dataset) -> dict[str, float]:
    """Mean |lateral force| [N] on the front outer wheel over the second half of its curve time.

    The first half holds the entry transient; NaN on tangent track.
    """
    force, leading = _front_outer_lateral(data)
    start, end = _curve_times(data, leading)
    if not np.isfinite(start) or end <= start:
        return {"lateral_force_steady": float("nan")}
    time = data["time"].values
    window = (time >= 0.5 * (start + end)) & (time <= end)
    return {"lateral_force_steady": float(force[window].mean())}


def steady_state(data: xr.Dataset) -> dict[str, float]:
    """The reproduction's Fig. 5 quantities (``tramdyn.analysis.measures.steady_state``): the
    front outer wheel's lateral force [N] and B1's frictional power [W], means over the last
    2 s of the run."""
    from tramdyn.analysis.measures import steady_state as reproduction_steady_state

    force, power = reproduction_steady_state(data)
    return {"steady_front_outer_lateral_force": force, "steady_frictional_power_B1": power}


def _events(data: xr.Dataset, bogie: str, kind: str) -> np.ndarray:
    if "edcs_event_time" not in data or data.sizes.get("event", 0) == 0:
        return np.empty(0)
    times = data["edcs_event_time"].values
    mask = (data["edcs_event_bogie"].values.astype(str) == bogie) & (
        data["edcs_event_kind"].values.astype(str) == kind
    )
    return np.sort(times[mask])


def edcs_off_delay(data: xr.Dataset) -> dict[str, float]:
    """Time [s] from a bogie's curve entry (leading axle) to the EDCS switching off, per bogie."""
    result = {}
    for bogie in _bogies(data):
        entry, _ = _curve_times(data, _axles(data, bogie)[0])
        events = _events(data, bogie, "off")
        later = events[events >= entry] if np.isfinite(entry) else np.empty(0)
        result[f"edcs_off_delay_{bogie}"] = float(later[0] - entry) if later.size else np.nan
    return result


def edcs_on_delay(data: xr.Dataset) -> dict[str, float]:
    """Time [s] from a bogie's curve exit (trailing axle) to the EDCS switching on, per bogie."""
    result = {}
    for bogie in _bogies(data):
        _, exit_time = _curve_times(data, _axles(data, bogie)[-1])
        events = _events(data, bogie, "on")
        later = events[events >= exit_time] if np.isfinite(exit_time) else np.empty(0)
        result[f"edcs_on_delay_{bogie}"] = float(later[0] - exit_time) if later.size else np.nan
    return result


def edcs_switch_count(data: xr.Dataset) -> dict[str, float]:
    """Number of EDCS switchings (off and on) of all bogies."""
    return {"edcs_switch_count": float(data.sizes.get("event", 0))}


def max_derailment_quotient(data: xr.Dataset) -> dict[str, float]:
    """Largest Y/Q of any wheel at any time."""
    quotient = np.abs(data["derailment_quotient"].values)
    return {"max_derailment_quotient": float(np.nanmax(quotient)) if quotient.size else np.nan}


def _trailing_difference(data: xr.Dataset, variable: str) -> dict[str, float]:
    result = {}
    for bogie in _bogies(data):
        trailing = _axles(data, bogie)[-1]
        left = data[variable].sel(wheel=trailing + "L").values
        right = data[variable].sel(wheel=trailing + "R").values
        difference = np.abs(left - right)
        result[f"{variable}_difference_max_{bogie}"] = (
            float(difference.max()) if difference.size else float("nan")
        )
    return result


def trailing_torque_difference_max(data: xr.Dataset) -> dict[str, float]:
    """Largest |left - right| reference torque [N m] on each bogie's trailing axle; and of the
    torque request (``torque_request_difference_max_B<i>``, the EDCS's signal) where the run
    recorded it."""
    result = _trailing_difference(data, "torque_reference")
    if "torque_request" in data:
        result.update(_trailing_difference(data, "torque_request"))
    return result


def trailing_speed_difference_max(data: xr.Dataset) -> dict[str, float]:
    """Largest |left - right| wheel speed [rad/s] on each bogie's trailing axle."""
    return _trailing_difference(data, "wheel_speed")


#: the paper's EDCS timing (Barbera et al. 2014, sections 4.3 and 5; drive set drive-hub-motor)
HOLD_TIME = 0.5  # [s] the torque difference must stay above its threshold this long
AVERAGE_WINDOW = 2.0  # [s] moving average of the trailing-axle speed difference


def _trailing_abs_difference(data: xr.Dataset, variable: str, bogie: str) -> np.ndarray:
    trailing = _axles(data, bogie)[-1]
    left = data[variable].sel(wheel=trailing + "L").values
    right = data[variable].sel(wheel=trailing + "R").values
    return np.abs(left - right)


def _windows(time: np.ndarray, width: float) -> int:
    """Number of samples spanning ``width`` seconds (at least 1)."""
    if time.size < 2:
        return 1
    return max(1, int(round(width / float(time[1] - time[0]))) + 1)


def is_curve_run(data: xr.Dataset) -> bool:
    """True when any axle sees curvature during the run."""
    return bool(np.any(np.abs(data["axle_curvature"].values) > CURVATURE_TOLERANCE))


def run_kind(data: xr.Dataset) -> dict[str, float]:
    """``curve_run``: 1 when the track has a curve, else 0; ``shaft_active_fraction``: mean of
    the electric-shaft authority over time and bogies (1 = shaft always on, 0 = always IRW)."""
    active = data["shaft_active"].values if "shaft_active" in data else np.zeros(1)
    return {
        "curve_run": float(is_curve_run(data)),
        "shaft_active_fraction": float(np.mean(active)) if active.size else float("nan"),
    }


def _switching_signal(data: xr.Dataset) -> str:
    """The torque the EDCS watches: the ESCS's request (before the drive's limit); runs
    recorded before it existed give the reference torque."""
    return "torque_request" if "torque_request" in data else "torque_reference"


def torque_difference_sustained(data: xr.Dataset) -> dict[str, float]:
    """Largest level [N m] the trailing-axle |torque-request difference| (the EDCS's signal;
    the reference torque in older files) stays above for :data:`HOLD_TIME` without a break,
    per bogie: a torque threshold below it switches the shaft off. (Max over the run of the
    moving minimum over HOLD_TIME.)"""
    result = {}
    signal = _switching_signal(data)
    for bogie in _bogies(data):
        difference = _trailing_abs_difference(data, signal, bogie)
        width = _windows(data["time"].values, HOLD_TIME)
        if difference.size < width:
            result[f"torque_difference_sustained_{bogie}"] = float("nan")
            continue
        moving_min = np.lib.stride_tricks.sliding_window_view(difference, width).min(axis=1)
        result[f"torque_difference_sustained_{bogie}"] = float(moving_min.max())
    return result


def _moving_average(values: np.ndarray, width: int) -> np.ndarray:
    if values.size < width:
        return np.empty(0)
    return np.lib.stride_tricks.sliding_window_view(values, width).mean(axis=1)


def speed_difference_average(data: xr.Dataset) -> dict[str, float]:
    """Moving average over :data:`AVERAGE_WINDOW` of the trailing-axle |wheel-speed difference|
    [rad/s], per bogie: its minimum over windows lying wholly in the curve (``_curve``; a speed
    threshold above it would switch the shaft on in full curve) and its minimum over windows
    lying wholly after the curve exit (``_after_exit``; a threshold must exceed it for the shaft
    to come back on), and its minimum over windows ending within ON_ALLOWANCE after the exit
    (``_by_allowance``; a threshold must exceed it for the shaft to come back on within the
    allowance, issue 18). NaN where the curve or the tangent after it is shorter than the
    window."""
    result = {}
    time = data["time"].values
    width = _windows(time, AVERAGE_WINDOW)
    for bogie in _bogies(data):
        average = _moving_average(_trailing_abs_difference(data, "wheel_speed", bogie), width)
        window_start = time[: average.size]
        window_end = time[width - 1 : width - 1 + average.size]
        entry, exit_time = _curve_times(data, _axles(data, bogie)[-1])
        in_curve = (window_start >= entry) & (window_end <= exit_time)
        after = window_start > exit_time
        soon = (window_end > exit_time) & (window_end <= exit_time + ON_ALLOWANCE + 1e-9)
        result[f"speed_difference_average_curve_{bogie}"] = (
            float(average[in_curve].min()) if np.any(in_curve) else float("nan")
        )
        result[f"speed_difference_average_after_exit_{bogie}"] = (
            float(average[after].min()) if np.any(after) else float("nan")
        )
        result[f"speed_difference_average_by_allowance_{bogie}"] = (
            float(average[soon].min()) if np.any(soon) else float("nan")
        )
    return result

#: the envelope's targets for the EDCS (issue 18): switch off within OFF_ALLOWANCE after the
#: trailing axle enters a sharp curve, on within ON_ALLOWANCE after it leaves
SHARP_RADIUS = 150.0  # [m] curves of R <= 100 m are sharp, R >= 200 m mild; 150 m between
OFF_ALLOWANCE = 1.5  # [s]
ON_ALLOWANCE = 3.5  # [s]


def _intervals(data: xr.Dataset, axle: str) -> list[tuple[float, float, float]]:
    """(first, last time on the curve, largest |curvature| [1/m]) of every stretch of curved
    track under the axle, in order."""
    curvature = np.abs(data["axle_curvature"].sel(axle=axle).values)
    time = data["time"].values
    inside = curvature > CURVATURE_TOLERANCE
    out = []
    k = 0
    n = inside.size
    while k < n:
        if not inside[k]:
            k += 1
            continue
        start = k
        while k < n and inside[k]:
            k += 1
        out.append((float(time[start]), float(time[k - 1]),
                    float(curvature[start:k].max())))
    return out


def _curve_groups(data: xr.Dataset, bogie: str) -> list[dict]:
    """The bogie's curves as seen by its trailing axle, those with less than ON_ALLOWANCE of
    tangent between them merged (a reverse curve with a short tangent is one group: the shaft
    need not come on between its curves). Each group: trailing entry and exit [s], the leading
    axle's entry (an 'off' may come from then on), the largest curvature, the curves."""
    axles = _axles(data, bogie)
    trailing = _intervals(data, axles[-1])
    leading = _intervals(data, axles[0])
    groups: list[dict] = []
    for start, end, peak in trailing:
        if groups and start - groups[-1]["exit"] < ON_ALLOWANCE:
            group = groups[-1]
            group["exit"] = end
            group["curvature"] = max(group["curvature"], peak)
            group["curves"].append((start, end))
            continue
        # the leading axle entered this curve at the last of its entries before the trailing
        # axle's (at the latest the trailing axle's own entry)
        earlier = [s for s, _, _ in leading if s <= start + 1e-9]
        groups.append({"entry": start, "exit": end, "curvature": peak,
                       "lead_entry": max(earlier) if earlier else start,
                       "curves": [(start, end)]})
    return groups


def _pairs_fit(events: list[tuple[float, str]], curves: list[tuple[float, float]],
               lead_entry: float, sharp: bool = True) -> bool:
    """True when the events are one clean (off, on) pair for ``curves`` taken together: off
    from ``lead_entry`` on and within OFF_ALLOWANCE after the first entry (``sharp``; in a
    mild curve anywhere before the last exit), on within ON_ALLOWANCE after the last exit."""
    if len(events) != 2 or [k for _, k in events] != ["off", "on"]:
        return False
    off, on = events[0][0], events[1][0]
    entry, exit_time = curves[0][0], curves[-1][1]
    latest_off = entry + OFF_ALLOWANCE if sharp else exit_time
    return (lead_entry - 1e-9 <= off <= latest_off + 1e-9
            and exit_time < on <= exit_time + ON_ALLOWANCE + 1e-9)


def _edcs_events(data: xr.Dataset) -> dict[str, list[tuple[float, str]]]:
    """Each bogie's EDCS events, (time [s], 'off' | 'on'), in time order."""
    kinds = (data["edcs_event_kind"].values.astype(str) if "edcs_event_kind" in data
             else np.empty(0, dtype=str))
    times = data["edcs_event_time"].values if "edcs_event_time" in data else np.empty(0)
    owners = (data["edcs_event_bogie"].values.astype(str) if "edcs_event_bogie" in data
              else np.empty(0, dtype=str))
    return {bogie: sorted((float(t), str(k)) for t, k, b in zip(times, kinds, owners, strict=True)
                          if b == bogie)
            for bogie in _bogies(data)}


def edcs_switching_by_curve(data: xr.Dataset) -> tuple[list[dict], dict[str, int]]:
    """The EDCS's switching of every bogie, curve group by curve group (issue 18).

    A group is a curve as its trailing axle sees it, or several with less than ON_ALLOWANCE of
    tangent between them (a reverse curve; :func:`_curve_groups`). One row per bogie and
    group: ``bogie``, ``group`` (0, 1, ...), ``entry``/``exit`` of the trailing axle [s],
    ``radius`` [m] (of the sharpest curve), ``curves`` (number merged), ``sharp``
    (R <= 100 m), ``events`` (the (time, kind) inside the group's window, from the leading
    axle's entry to ON_ALLOWANCE after the exit), ``off_after_entry`` (first 'off' minus the
    entry) and ``on_after_exit`` (last 'on' minus the exit) [s], NaN without such an event,
    ``passed`` (one clean pair, or one per merged curve; a mild group may have none) and
    ``strict`` (one clean pair for the whole group). Also, per bogie, the number of events
    outside every group's window (switching on tangent track).
    """
    rows: list[dict] = []
    tangent_events: dict[str, int] = {}
    for bogie, mine in _edcs_events(data).items():
        used = set()
        for index, group in enumerate(_curve_groups(data, bogie)):
            start, stop = group["lead_entry"], group["exit"] + ON_ALLOWANCE
            inside = [(i, e) for i, e in enumerate(mine) if start - 1e-9 <= e[0] <= stop + 1e-9]
            used.update(i for i, _ in inside)
            events = [e for _, e in inside]
            offs = [t for t, k in events if k == "off"]
            ons = [t for t, k in events if k == "on"]
            sharp = group["curvature"] * SHARP_RADIUS >= 1.0
            clean = single = _pairs_fit(events, group["curves"], group["lead_entry"], sharp)
            if not clean and len(group["curves"]) > 1 and len(events) == 2 * len(group["curves"]):
                # one pair per curve of the merged group, each clean on its own
                clean = all(
                    _pairs_fit(events[2 * c : 2 * c + 2], [curve],
                               group["lead_entry"] if c == 0 else curve[0], sharp)
                    for c, curve in enumerate(group["curves"]))
            rows.append({
                "bogie": bogie, "group": index, "entry": group["entry"], "exit": group["exit"],
                "radius": 1.0 / group["curvature"], "curves": len(group["curves"]),
                "sharp": sharp, "events": events,
                "off_after_entry": offs[0] - group["entry"] if offs else math.nan,
                "on_after_exit": ons[-1] - group["exit"] if ons else math.nan,
                "passed": clean or not (sharp or events),
                "strict": single or not (sharp or events),
            })
        tangent_events[bogie] = len(mine) - len(used)
    return rows, tangent_events


def edcs_timing(data: xr.Dataset) -> dict[str, float]:
    """The EDCS's switching of each bogie against the envelope's targets (issue 18).

    Per bogie, from its curve groups (:func:`edcs_switching_by_curve`; times in s):
    ``edcs_off_after_entry_B<i>`` / ``edcs_on_after_exit_B<i>``: the worst (largest) over its
    curve groups of the first 'off' minus the trailing axle's entry and of the last 'on' of
    the group minus its exit (NaN where the group has no such event); ``edcs_events_B<i>``:
    number of events; ``edcs_tangent_events_B<i>``: events outside every group's window (from
    the leading axle's entry to ON_ALLOWANCE after the trailing axle's exit): the shaft
    switched on tangent track; ``edcs_pass_B<i>``: 1 when every sharp group (R <= 100 m; any
    curvature above 1/SHARP_RADIUS) holds exactly one clean (off, on) pair (off within
    OFF_ALLOWANCE after the entry, on within ON_ALLOWANCE after the exit), or, for a merged
    group, one per curve; every mild group (R >= 200 m) none or one clean pair; and no event
    falls outside the groups. ``edcs_strict_pass_B<i>``: the same, but a merged group (a
    reverse curve) must hold one pair only: the shaft stays off across the tangent between
    its curves ("on after the last curve"). ``edcs_pass``, ``edcs_strict_pass``: 1 when every
    bogie passes.
    """
    rows, tangent_events = edcs_switching_by_curve(data)
    events = _edcs_events(data)
    result: dict[str, float] = {}
    all_pass = all_strict = 1.0
    for bogie in _bogies(data):
        mine = [r for r in rows if r["bogie"] == bogie]
        passed = all(r["passed"] for r in mine) and tangent_events[bogie] == 0
        strict = passed and all(r["strict"] for r in mine)
        result[f"edcs_off_after_entry_{bogie}"] = _worst([r["off_after_entry"] for r in mine])
        result[f"edcs_on_after_exit_{bogie}"] = _worst([r["on_after_exit"] for r in mine])
        result[f"edcs_events_{bogie}"] = float(len(events[bogie]))
        result[f"edcs_tangent_events_{bogie}"] = float(tangent_events[bogie])
        result[f"edcs_pass_{bogie}"] = 1.0 if passed else 0.0
        result[f"edcs_strict_pass_{bogie}"] = 1.0 if strict else 0.0
        all_pass = min(all_pass, result[f"edcs_pass_{bogie}"])
        all_strict = min(all_strict, result[f"edcs_strict_pass_{bogie}"])
    result["edcs_pass"] = all_pass
    result["edcs_strict_pass"] = all_strict
    return result


def _worst(values: list[float]) -> float:
    finite = [v for v in values if not math.isnan(v)]
    if not values:
        return math.nan
    return max(finite) if len(finite) == len(values) else math.nan


METRICS: dict[str, Callable[[xr.Dataset], dict[str, float]]] = {
    "frictional_energy": frictional_energy,
    "electrical_energy": electrical_energy,
    "lateral_force_peak": lateral_force_peak,
    "lateral_force_steady": lateral_force_steady,
    "steady_state": steady_state,
    "edcs_off_delay": edcs_off_delay,
    "edcs_on_delay": edcs_on_delay,
    "edcs_switch_count": edcs_switch_count,
    "max_derailment_quotient": max_derailment_quotient,
    "trailing_torque_difference_max": trailing_torque_difference_max,
    "trailing_speed_difference_max": trailing_speed_difference_max,
    "run_kind": run_kind,
    "torque_difference_sustained": torque_difference_sustained,
    "speed_difference_average": speed_difference_average,
    "edcs_timing": edcs_timing,
}


def compute_metrics(data: xr.Dataset, names: list[str]) -> dict[str, float]:
    """All the named metrics of one run, as one flat dict of columns."""
    values: dict[str, float] = {}
    for name in names:
        values.update(METRICS[name](data))
    return values
