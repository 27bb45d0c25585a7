"""What the reproduction reads from a run: bogie energies, curve intervals, EDCS events and
switching times, the front outer wheel, Fig. 5's steady state and its crossovers.

Plain functions of a run's results (an xarray Dataset); used by the summary
(:mod:`tramdyn.analysis.reproduce`), the figures (:mod:`tramdyn.analysis.figures`) and the
sweep metrics.
"""

from __future__ import annotations

import json
import math

import numpy as np

from tramdyn.analysis.runs import STEADY_WINDOW
from tramdyn.sim import results


def bogie_energy(data, bogie: str = "B1") -> float:
    """Frictional energy of one bogie's wheels over the run [J]."""
    return results.bogie_energy(data)[bogie]


def curve_interval(data, axle: str) -> tuple[float, float]:
    """(entry, exit) [s]: first and last output sample with ``axle`` on curved track (NaN:
    not on the curve, or the entry or exit is outside the run)."""
    curvature = np.abs(data["axle_curvature"].sel(axle=axle).values)
    if curvature.max() <= 0.0:
        return math.nan, math.nan
    inside = np.flatnonzero(curvature > 0.5 * curvature.max())
    t = data["time"].values
    # on the curve at the first (last) sample: the entry (exit) is outside the run
    entry = math.nan if inside[0] == 0 else float(t[inside[0]])
    exit_ = math.nan if inside[-1] == t.size - 1 else float(t[inside[-1]])
    return entry, exit_


def edcs_events(data, bogie: str = "B1") -> list[tuple[float, str]]:
    """The EDCS events of one bogie: (time [s], 'off' | 'on'), in time order."""
    events = zip(
        data["edcs_event_time"].values,
        data["edcs_event_bogie"].values,
        data["edcs_event_kind"].values,
        strict=True,
    )
    return sorted((float(t), str(k)) for t, b, k in events if str(b) == bogie)


def switch_times(data, bogie: str = "B1") -> tuple[float, float]:
    """(first 'off', first 'on' after it) [s] of ``bogie``; NaN where there is none."""
    events = edcs_events(data, bogie)
    off = next((t for t, k in events if k == "off"), math.nan)
    on = next((t for t, k in events if k == "on" and t > off), math.nan)
    return off, on


def run_config(data) -> dict:
    """The run's scenario as stored in its ``config`` attribute (a dict)."""
    config = data.attrs.get("config", "{}")
    return json.loads(config) if isinstance(config, str) else dict(config)


def front_outer_wheel(data) -> str:
    """B1's leading wheel on the outer rail: right in a left curve, left in a right one."""
    curve = (run_config(data).get("track") or {}).get("curve") or {}
    return "B1A1R" if curve.get("direction", "left") == "left" else "B1A1L"


def steady_state(data, window: float = STEADY_WINDOW) -> tuple[float, float]:
    """(front outer wheel lateral force [N], total frictional power of B1 [W]), both the mean
    over the last ``window`` seconds."""
    t = data["time"].values
    last = t >= t[-1] - window
    force = float(data["lateral_force"].sel(wheel=front_outer_wheel(data)).values[last].mean())
    wheels = [w for w in data["wheel"].values if str(w).startswith("B1A")]
    power = data["frictional_power"].sel(wheel=wheels).sum("wheel").values[last].mean()
    return force, float(power)


def sign_changes(radii, solid, irw) -> list[tuple[float, str]]:
    """Every radius [m] where ``solid - irw`` changes sign, linearly interpolated, with
    ``"down"`` where solid stops exceeding IRW and ``"up"`` where it starts to."""
    radii, difference = np.asarray(radii, float), np.asarray(solid, float) - np.asarray(irw)
    out = []
    for k in range(1, radii.size):
        a, b = difference[k - 1], difference[k]
        if (a > 0.0) != (b > 0.0):
            at = radii[k] if a == b else radii[k - 1] + (radii[k] - radii[k - 1]) * a / (a - b)
            out.append((float(at), "down" if a > 0.0 else "up"))
    return out


def crossover_radius(radii, solid, irw) -> float | None:
    """Smallest radius [m] at which ``solid`` stops exceeding ``irw`` (linear interpolation
    of the difference); ``None`` when solid exceeds IRW at every radius of the sweep, NaN
    when it does not at the smallest."""
    if float(np.asarray(solid, float)[0] - np.asarray(irw, float)[0]) <= 0.0:
        return math.nan
    changes = sign_changes(radii, solid, irw)
    return changes[0][0] if changes else None
