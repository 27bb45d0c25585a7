"""Figures and numbers of docs/validation/drives.md (drives and control layers, coupled model).

    /work/.venv/bin/python docs/validation/make_drive_figures.py

Runs the paper's section 4-5 cases through the whole engine (tram35, bogie B1): `entrance`
(Fig. 8), `exit` (Fig. 9), `edcs` at tare and full load with EDCS, solid axles and IRW
(Figs. 10-12), `edcs-braking` (Fig. 13), `tangent` with the electric shaft (ESCS) against
solid axles, and the run-time cost of the drive. Writes the PNGs next to this script and the
page itself; every number on the page comes from these runs (the paper's numbers are the
constants marked PAPER_*). About a minute and a half on 2 cores.
"""

from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO))  # the bench package

from bench.report import machine_summary  # noqa: E402

from tramdyn.drive.parameters import load_drive  # noqa: E402
from tramdyn.io import atomic_path, write_text_atomic  # noqa: E402
from tramdyn.scenarios.build import build_simulation  # noqa: E402
from tramdyn.scenarios.schema import load_scenario  # noqa: E402
from tramdyn.sim.simulation import auto_time_step  # noqa: E402
from tramdyn.vehicle.parameters import load_vehicle  # noqa: E402

B1_WHEELS = ("B1A1L", "B1A1R", "B1A2L", "B1A2R")
WHEEL_STYLE = {  # leading axle solid, trailing dashed; left blue, right red
    "B1A1L": ("tab:blue", "-"),
    "B1A1R": ("tab:red", "-"),
    "B1A2L": ("tab:cyan", "--"),
    "B1A2R": ("tab:orange", "--"),
}
AXLE_STYLE = {"B1A1": ("tab:purple", "-"), "B1A2": ("tab:green", "--")}
EVENT_COLOR = {"off": "tab:red", "on": "tab:green"}
MODE_TEXT = {
    "edcs": "electronic differential (EDCS)",
    "solid": "solid axles",
    "irw": "IRW",
    "escs": "electric shaft (ESCS) always on",
}

# the paper's numbers (Barbera et al., VSD 2014)
PAPER_EXIT_CURVE = (2.0, 9.0)  # [s] Fig. 9: the bogie enters at about 2 s, exits at 9 s
PAPER_EDCS_TIMES = {"off": 1.4, "exit": 6.7, "on": 8.3}  # [s] section 5, Fig. 10
PAPER_EDCS_ENERGY = {"edcs": 45.3e3, "solid": 59.0e3, "irw": 46.0e3}  # [J] Fig. 12, bogie B1
PAPER_BRAKING_TIMES = {"off": 1.4, "on": 7.9}  # [s] section 5, Fig. 13
PAPER_BRAKING_WINDOWS = ((1.0, 4.8), (10.8, 14.6))  # [s] braking, traction (section 5)
PAPER_BRAKING_MEAN_SPEED = 36.0 / 3.6  # [m/s] Fig. 13 caption: "average speed V = 36 km/h"
CONTACT_SEMI_DISTANCE = 0.75  # [m] e, half the distance of the contact circles (REFERENCE.md 5)
CREEP_COEFFICIENT = 5e6  # [N] longitudinal creep coefficient, order of magnitude (REFERENCE.md 7)

# criteria of issue 6 where it gives numbers; the others are this page's reading of its words
ESCS_TOLERANCE = 0.10  # ESCS vs solid on `tangent`: energy and lateral-force peaks within 10 %
COST_LIMIT = 0.50  # the drive adds at most 50 % to the run time
OFF_DELAY_BAND = (0.3, 0.7)  # [s] "about 0.5 s after its trailing axle enters the curve"
WELL_BELOW = 0.90  # EDCS/solid energy at most this ("well below solid axles")
ABOUT_EQUAL = 0.10  # |EDCS/IRW - 1| at most this ("about equal to IRW")
COST_REPEATS = 3  # wall-time samples per mode (the machine is shared: the minimum counts)


def _save(fig, name: str) -> None:
    with atomic_path(HERE / name) as tmp:
        fig.savefig(tmp, dpi=110, format="png", bbox_inches="tight")
    print(f"[figure] {name}", flush=True)


def _check(ok: bool) -> str:
    return "pass" if ok else "**FAIL**"


def _run(preset: str, *overrides: str):
    t0 = time.perf_counter()
    data = build_simulation(load_scenario(preset, list(overrides))).run()
    label = " ".join((preset, *overrides))
    print(
        f"[run] {label}: {time.perf_counter() - t0:.1f} s (stepping {data.attrs['wall_time_s']:.1f}"
        f" s), status {data.attrs['status']}",
        flush=True,
    )
    return data


def _bogie_energy(data, bogie: str = "B1") -> float:
    wheels = [w for w in data["wheel"].values if str(w).startswith(bogie + "A")]
    return float(data["frictional_energy"].sel(wheel=wheels).sum())


def _curve_interval(data, axle: str) -> tuple[float, float]:
    """(entry, exit) [s]: first and last output sample with the axle on curved track."""
    curvature = np.abs(data["axle_curvature"].sel(axle=axle).values)
    inside = np.flatnonzero(curvature > 0.5 * curvature.max())
    t = data["time"].values
    return float(t[inside[0]]), float(t[inside[-1]])


def _events(data, bogie: str = "B1") -> list[tuple[float, str]]:
    times = data["edcs_event_time"].values
    bogies = data["edcs_event_bogie"].values
    kinds = data["edcs_event_kind"].values
    return [
        (float(t), str(k)) for t, b, k in zip(times, bogies, kinds, strict=True) if str(b) == bogie
    ]


def _all_events(data) -> dict[str, list[tuple[float, str]]]:
    return {str(b): _events(data, str(b)) for b in data["bogie"].values}


def _off_delays(data) -> dict[str, tuple[float, float]]:
    """Per bogie: (trailing-axle curve entry [s], first 'off' minus that [s], NaN: none)."""
    out = {}
    for bogie, events in _all_events(data).items():
        entry = _curve_interval(data, bogie + "A2")[0]
        offs = [w for w, k in events if k == "off"]
        out[bogie] = (entry, offs[0] - entry if offs else float("nan"))
    return out


def _num(value: float, spec: str = ".3f", unit: str = "") -> str:
    """A number for the page, '–' where there is none (NaN)."""
    return "–" if not np.isfinite(value) else f"{value:{spec}}{unit}"


def _speed_difference(data, axle: str) -> np.ndarray:
    """w_L - w_R [rad/s] (the ESCS error; negative in a left curve, the right wheel outer)."""
    speed = data["wheel_speed"]
    return speed.sel(wheel=axle + "L").values - speed.sel(wheel=axle + "R").values


def _reference_difference(data, axle: str) -> np.ndarray:
    """|T_req,R - T_req,L| [N m], the quantity the EDCS watches on the trailing axle: the
    torques the ESCS requires, before the drive's limit (issue 18)."""
    ref = data["torque_request"]
    return np.abs(ref.sel(wheel=axle + "R").values - ref.sel(wheel=axle + "L").values)


def _moving_average(t: np.ndarray, x: np.ndarray, window: float) -> np.ndarray:
    """Trailing moving average over `window` [s] of output samples; NaN until it is full."""
    n = int(round(window / float(np.median(np.diff(t)))))
    out = np.full(x.size, np.nan)
    cumulative = np.concatenate(([0.0], np.cumsum(x)))
    out[n - 1 :] = (cumulative[n:] - cumulative[:-n]) / n
    return out


def _first(t: np.ndarray, mask: np.ndarray) -> float:
    index = np.flatnonzero(mask)
    return float(t[index[0]]) if index.size else float("nan")


def _settles_below(t: np.ndarray, x: np.ndarray, level: float, after: float) -> float:
    """First time >= `after` from which |x| stays below `level` to the end (NaN: never)."""
    above = np.flatnonzero((np.abs(x) >= level) & (t >= after))
    if above.size == 0:
        return after
    if above[-1] + 1 >= t.size:
        return float("nan")
    return float(t[above[-1] + 1])


def _mark_events(ax, events, label: bool = False) -> None:
    for when, kind in events:
        ax.axvline(
            when,
            color=EVENT_COLOR[kind],
            lw=1.0,
            ls="-.",
            label=f"EDCS '{kind}'" if label else None,
        )


def _shade_curve(ax, interval, label: str | None = None) -> None:
    ax.axvspan(*interval, color="0.92", zorder=0, label=label)


def _wheel_lines(ax, data, variable: str, scale: float = 1.0) -> None:
    t = data["time"].values
    for wheel in B1_WHEELS:
        color, style = WHEEL_STYLE[wheel]
        ax.plot(
            t,
            data[variable].sel(wheel=wheel).values / scale,
            color=color,
            ls=style,
            lw=0.9,
            label=wheel,
        )


def _wheel_legend(fig, ax) -> None:
    handles, labels = ax.get_legend_handles_labels()
    keep = [(h, lab) for h, lab in zip(handles, labels, strict=True) if lab in B1_WHEELS]
    fig.legend(
        [h for h, _ in keep],
        [lab for _, lab in keep],
        loc="lower center",
        ncol=4,
        fontsize=9,
        title="wheel (bogie B1, axle A1 leading / A2 trailing, L left / R right)",
        title_fontsize=9,
    )


# -- 1. curve entrance, ESCS on (Fig. 8) ------------------------------------------------------
def entrance(plt, limit: float, threshold: float) -> dict:
    data = _run("entrance")
    t = data["time"].values
    ref = data["torque_reference"]
    lead_in, trail_in = _curve_interval(data, "B1A1")[0], _curve_interval(data, "B1A2")[0]
    trailing = np.abs(ref.sel(wheel=["B1A2L", "B1A2R"]).values)
    saturated = np.all(trailing >= limit - 1.0, axis=1)
    difference = _reference_difference(data, "B1A2")
    lead_difference = _reference_difference(data, "B1A1")
    first_sat = _first(t, saturated)
    first_above = _first(t, difference > threshold)
    after = t >= first_sat if np.isfinite(first_sat) else np.zeros(t.size, bool)
    late = t >= t[-1] - 1.0  # the last second
    dw_trail, dw_lead = _speed_difference(data, "B1A2"), _speed_difference(data, "B1A1")
    # before it reaches the curve the trailing axle turns with the bogie: a yaw rate asks
    # opposite longitudinal creepages +-e psi'/V of two wheels held at one speed
    yaw_rate = np.gradient(data["axle_yaw"].sel(axle="B1A2").values, t)
    straight = t < trail_in
    speed = float(data["vehicle_speed"].values[0])
    out = {
        "yaw_rate": float(np.abs(yaw_rate[straight]).max()),
        "yaw_creepage": float(np.abs(yaw_rate[straight]).max()) * CONTACT_SEMI_DISTANCE / speed,
        "trail_load": float(
            data["vertical_force"].sel(wheel=["B1A2L", "B1A2R"]).values[straight].mean()
        ),
        "trail_y_at_sat": float(
            np.interp(_first(t, saturated), t, data["axle_lateral_displacement"].sel(axle="B1A2"))
        ),
        "lead_in": lead_in,
        "trail_in": trail_in,
        "first_sat": first_sat,
        "sat_fraction": float(saturated[after].mean()) if after.any() else 0.0,
        "first_above": first_above,
        "max_difference": float(difference.max()),
        "above_fraction": float((difference[after] > threshold).mean()) if after.any() else 0.0,
        "lead_max_ref": float(np.abs(ref.sel(wheel=["B1A1L", "B1A1R"]).values).max()),
        "lead_max_difference": float(lead_difference.max()),
        # the leading axle's flange impact at the entry gives a spike of about 10 ms (to the
        # limit since issue 15: the wheels' yaw inertia in the axle, the yaw-aware contact);
        # what the EDCS would see, were it to watch the leading axle, is its sustained level
        "lead_p99_difference": float(np.percentile(lead_difference, 99)),
        "dw_trail_late": float(dw_trail[late].mean()),
        "dw_lead_late": float(dw_lead[late].mean()),
        "dw_trail_before": float(np.abs(dw_trail[t < first_sat]).max())
        if np.isfinite(first_sat)
        else float("nan"),
        "trail_signs": (
            float(np.median(ref.sel(wheel="B1A2L").values[late])),
            float(np.median(ref.sel(wheel="B1A2R").values[late])),
        ),
        "duration": float(t[-1]),
        "status": data.attrs["status"],
    }
    out["ok"] = (
        data.attrs["status"] == "ok"
        and np.isfinite(first_sat)
        and first_above >= trail_in - 0.2
        and out["max_difference"] > threshold
        and out["lead_p99_difference"] < threshold
    )
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    _wheel_lines(axes[0], data, "torque_reference")
    for level in (-limit, limit):
        axes[0].axhline(level, color="0.5", lw=0.7, ls=":")
    axes[0].set_ylabel("reference torque [N m]")
    axes[0].set_title(f"(a) reference torques from the ESCS (dotted: ±{limit:.0f} N m limit)")
    axes[1].plot(t, difference, color=AXLE_STYLE["B1A2"][0], label="trailing axle B1A2")
    axes[1].plot(t, lead_difference, color=AXLE_STYLE["B1A1"][0], label="leading axle B1A1")
    axes[1].axhline(threshold, color="k", lw=0.8, ls=":", label=f"{threshold:.0f} N m")
    axes[1].set_ylabel("abs(T_req,R − T_req,L) [N m]")
    axes[1].set_title("(b) reference-torque difference of each axle (EDCS threshold dotted)")
    axes[1].legend(fontsize=8, loc="center right")
    _wheel_lines(axes[2], data, "wheel_speed")
    axes[2].set_ylabel("wheel speed [rad/s]")
    axes[2].set_title("(c) wheel angular speeds")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.axvline(lead_in, color="0.4", lw=0.8, ls="--")
        ax.axvline(trail_in, color="0.4", lw=0.8, ls=":")
    axes[0].text(lead_in, 0.9 * limit, " A1 enters", color="0.3", fontsize=8, va="top")
    axes[0].text(trail_in, 0.7 * limit, " A2 enters", color="0.3", fontsize=8, va="top")
    _wheel_legend(fig, axes[0])
    fig.suptitle(
        "tram35 tare, bogie B1, curve entrance with the ESCS on: R 100 m, 25 km/h,"
        " coasting (cf. paper Fig. 8)"
    )
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    _save(fig, "drives_entrance.png")
    plt.close(fig)
    return out


# -- 2. curve exit, ESCS off (Fig. 9) ---------------------------------------------------------
def kinematic_difference(speed: float, radius: float, rolling_radius: float) -> float:
    """(V / r0)(2 e / R) [rad/s]: speed difference of a free IRW pair rolling on a curve."""
    return speed / rolling_radius * 2.0 * CONTACT_SEMI_DISTANCE / radius


def exit_section(plt, rolling_radius: float, speed_threshold: float, window: float) -> dict:
    scenario = load_scenario("exit")
    data = _run("exit")
    t = data["time"].values
    lead, trail = _curve_interval(data, "B1A1"), _curve_interval(data, "B1A2")
    kinematic = kinematic_difference(scenario.speed, scenario.track.curve.radius, rolling_radius)
    steady = (t >= trail[0] + 1.5) & (t <= lead[1] - 0.2)
    dw = {axle: _speed_difference(data, axle) for axle in ("B1A1", "B1A2")}
    average = _moving_average(t, dw["B1A2"], window)
    out = {
        "lead": lead,
        "trail": trail,
        "kinematic": kinematic,
        "steady_window": (float(t[steady][0]), float(t[steady][-1])),
        "steady": {axle: float(dw[axle][steady].mean()) for axle in dw},
        "steady_ptp": {axle: float(np.ptp(dw[axle][steady])) for axle in dw},
        "settle": _settles_below(t, dw["B1A2"], speed_threshold, trail[1]),
        "average_below": _first(t, (t > trail[1]) & (np.abs(average) < speed_threshold)),
        "status": data.attrs["status"],
        "speed": scenario.speed,
        "radius": scenario.track.curve.radius,
    }
    ratio = {axle: abs(out["steady"][axle]) / kinematic for axle in dw}
    out["ratio"] = ratio
    out["ok"] = (
        data.attrs["status"] == "ok"
        and abs(out["steady"]["B1A2"]) > abs(out["steady"]["B1A1"])
        and np.isfinite(out["settle"])
    )
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    _wheel_lines(axes[0], data, "wheel_speed")
    axes[0].set_ylabel("wheel speed [rad/s]")
    axes[0].set_title("(a) wheel angular speeds")
    for axle in dw:
        color, style = AXLE_STYLE[axle]
        axes[1].plot(t, dw[axle], color=color, ls=style, lw=0.9, label=f"{axle}: ω_L − ω_R")
    axes[1].plot(
        t, average, color="k", lw=0.8, label=f"B1A2, {window:.0f} s moving average (output samples)"
    )
    axes[1].axhline(
        -kinematic, color="tab:brown", ls=":", label=f"−(V/r0)(2e/R) = {-kinematic:.3f} rad/s"
    )
    for level in (-speed_threshold, speed_threshold):
        axes[1].axhline(level, color="0.5", lw=0.6, ls="--")
    axes[1].set_ylabel("speed difference [rad/s]")
    axes[1].set_title(f"(b) speed difference of each axle (dashed: ±{speed_threshold} rad/s)")
    axes[1].legend(fontsize=8, loc="upper center", ncol=2)
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        _shade_curve(ax, trail)
        _shade_curve(ax, lead)
    _wheel_legend(fig, axes[0])
    fig.suptitle(
        "tram35 tare, bogie B1, curve exit with the ESCS off (IRW): R 100 m, 25 km/h,"
        " coasting (grey: B1 on the curve; cf. paper Fig. 9)"
    )
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    _save(fig, "drives_exit.png")
    plt.close(fig)
    return out


# -- 3. EDCS (Figs. 10-12) --------------------------------------------------------------------
def _edcs_timeline(
    data, threshold: float, switch_off_time: float, window: float, speed_threshold: float
) -> dict:
    """Events of B1 and the instants they follow from, measured on the output samples."""
    t = data["time"].values
    events = _events(data)
    offs = [w for w, k in events if k == "off"]
    ons = [w for w, k in events if k == "on"]
    trail = _curve_interval(data, "B1A2")
    lead = _curve_interval(data, "B1A1")
    difference = _reference_difference(data, "B1A2")
    dw = _speed_difference(data, "B1A2")
    out = {
        "events": events,
        "offs": offs,
        "ons": ons,
        "trail": trail,
        "lead": lead,
        "first_above": _first(t, difference > threshold),
        "all": _all_events(data),
        "delays": _off_delays(data),
    }
    shaft = data["shaft_active"].sel(bogie="B1").values
    out["shaft_before"] = float(shaft[t < lead[0]].min())
    for key in ("on_predicted", "shaft_after", "dw_curve", "shaft_off_min"):
        out[key] = float("nan")
    if offs and ons:
        # the EDCS averages from the step after the authority reached 0; the output-sample
        # average over the same span predicts the 'on' to within an output interval
        start = offs[0] + switch_off_time
        predicted = float("nan")
        for k in np.flatnonzero(t >= start + window):
            span = (t > t[k] - window) & (t <= t[k]) & (t > start)
            if abs(dw[span].mean()) < speed_threshold:
                predicted = float(t[k])
                break
        out["on_predicted"] = predicted
        after = t >= ons[0] + switch_off_time + 0.01
        out["shaft_after"] = float(shaft[after].min()) if after.any() else float("nan")
        curve_off = (t >= offs[0] + switch_off_time + 0.5) & (t <= trail[1])
        out["dw_curve"] = float(dw[curve_off].mean())
        out["shaft_off_min"] = float(
            shaft[(t > offs[0] + switch_off_time + 0.01) & (t < ons[0])].max()
        )
    return out


def _edcs_figure(
    plt,
    data,
    timeline: dict,
    threshold: float,
    speed_threshold: float,
    title: str,
    name: str,
    variable: str = "torque_motor",
    speed_panel: bool = False,
) -> None:
    t = data["time"].values
    rows = 4 if speed_panel else 3
    fig, axes = plt.subplots(rows, 1, figsize=(9, 2.6 * rows + 1), sharex=True)
    _wheel_lines(axes[0], data, variable)
    axes[0].set_ylabel("motor torque [N m]")
    axes[0].set_title("(a) torques applied to the wheels (electromagnetic)")
    for axle in ("B1A1", "B1A2"):
        color, style = AXLE_STYLE[axle]
        axes[1].plot(
            t,
            _speed_difference(data, axle),
            color=color,
            ls=style,
            lw=0.9,
            label=f"{axle}: ω_L − ω_R",
        )
    for level in (-speed_threshold, speed_threshold):
        axes[1].axhline(level, color="0.5", lw=0.6, ls="--")
    axes[1].set_ylabel("speed difference [rad/s]")
    axes[1].set_title(
        f"(b) speed difference front and rear axle (dashed: ±{speed_threshold} rad/s)"
    )
    axes[2].plot(
        t,
        data["shaft_active"].sel(bogie="B1").values,
        color="k",
        lw=1.0,
        label="shaft authority B1",
    )
    axes[2].plot(
        t,
        _reference_difference(data, "B1A2") / threshold,
        color="tab:green",
        lw=0.7,
        label=f"trailing abs(T_req,R − T_req,L) / {threshold:.0f} N m",
    )
    axes[2].set_ylabel("[–]")
    axes[2].set_title("(c) shaft authority and the trailing axle's request difference")
    if speed_panel:
        axes[3].plot(t, 3.6 * data["vehicle_speed"].values, color="k", lw=1.0)
        axes[3].set_ylabel("vehicle speed [km/h]")
        axes[3].set_title("(d) vehicle speed")
    for k, ax in enumerate(axes):
        _shade_curve(ax, timeline["trail"], "B1A2 on the curve" if k == 1 else None)
        _mark_events(ax, timeline["events"], label=(k == 1))
    axes[1].legend(fontsize=8, loc="lower right", ncol=2)
    axes[2].legend(fontsize=8, loc="center right")
    axes[-1].set_xlabel("time [s]")
    _wheel_legend(fig, axes[0])
    fig.suptitle(title)
    fig.tight_layout(rect=(0.0, 0.05, 1.0, 1.0))
    _save(fig, name)
    plt.close(fig)


def _energy_windows(data, lead: tuple, trail: tuple) -> dict:
    """B1 frictional energy [J] before, on and after the curve (trapezoid on the output
    power), and the same over the run against the engine's `frictional_energy`."""
    t = data["time"].values
    power = data["frictional_power"].sel(wheel=list(B1_WHEELS)).values.sum(axis=1)
    spans = {
        "before": t < lead[0],
        "curve": (t >= lead[0]) & (t <= trail[1]),
        "after": t > trail[1],
    }
    out = {}
    for key, mask in spans.items():
        index = np.flatnonzero(mask)
        lo, hi = max(index[0] - 1, 0), index[-1] + 1  # close the gaps between the spans
        out[key] = float(
            np.trapezoid(power[lo:hi], t[lo:hi])
            if key != "before"
            else np.trapezoid(power[:hi], t[:hi])
        )
    out["trapezoid_total"] = float(np.trapezoid(power, t))
    return out


def edcs_section(plt, drive, limit: float) -> dict:
    threshold = drive.values()["edcs.torque_threshold"]
    speed_threshold = drive.values()["edcs.speed_threshold"]
    window = drive.values()["edcs.average_window"]
    off_time = drive.values()["edcs.switch_off_time"]
    hold = drive.values()["edcs.hold_time"]
    tare = _run("edcs")
    timeline = _edcs_timeline(tare, threshold, off_time, window, speed_threshold)
    _edcs_figure(
        plt,
        tare,
        timeline,
        threshold,
        speed_threshold,
        "tram35 tare, bogie B1, EDCS: tangent, 50 m of R 100 m, tangent; 36 km/h, ERRI high"
        " (cf. paper Fig. 10)",
        "drives_edcs_tare.png",
    )
    tl = timeline
    ok = (
        tare.attrs["status"] == "ok"
        and len(tl["offs"]) == 1
        and len(tl["ons"]) == 1
        and OFF_DELAY_BAND[0] <= tl["offs"][0] - tl["trail"][0] <= OFF_DELAY_BAND[1]
        and tl["ons"][0] > tl["trail"][1]
        and tl["shaft_before"] == 1.0
        and tl["shaft_after"] == 1.0
    )
    full = {
        mode: _run("edcs", "vehicle.load=full", f"drive.mode={mode}")
        for mode in ("edcs", "solid", "irw")
    }
    full_timeline = _edcs_timeline(full["edcs"], threshold, off_time, window, speed_threshold)
    energy = {mode: _bogie_energy(data) for mode, data in full.items()}
    windows = {
        mode: _energy_windows(data, full_timeline["lead"], full_timeline["trail"])
        for mode, data in full.items()
    }
    peaks = {
        mode: float(np.abs(data["lateral_force"].sel(wheel="B1A1R").values).max())
        for mode, data in full.items()
    }
    steady = {}
    for mode, data in full.items():
        t = data["time"].values
        span = (t >= full_timeline["trail"][0] + 1.0) & (t <= full_timeline["lead"][1] - 0.2)
        steady[mode] = float(data["lateral_force"].sel(wheel="B1A1R").values[span].mean())
    for variable, unit, scale, name, paper in (
        ("lateral_force", "lateral force [kN] (+ left)", 1e3, "drives_edcs_lateral.png", 11),
        ("frictional_power", "frictional power [W]", 1.0, "drives_edcs_power.png", 12),
    ):
        fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True, sharey=True)
        for k, (ax, mode) in enumerate(zip(axes, ("edcs", "solid", "irw"), strict=True)):
            _wheel_lines(ax, full[mode], variable, scale)
            _shade_curve(ax, full_timeline["trail"])
            _shade_curve(ax, full_timeline["lead"])
            if mode == "edcs":
                _mark_events(ax, full_timeline["events"], label=True)
                handles, labels = ax.get_legend_handles_labels()
                n = len(full_timeline["events"])
                ax.legend(handles[-n:], labels[-n:], fontsize=8, loc="upper right")
            ax.set_ylabel(unit)
            ax.set_title(f"({'abc'[k]}) {MODE_TEXT[mode]}: B1 energy {energy[mode] / 1e3:.2f} kJ")
        axes[-1].set_xlabel("time [s]")
        _wheel_legend(fig, axes[0])
        fig.suptitle(
            f"tram35 full load, bogie B1, `edcs` track, 36 km/h, ERRI high (grey: B1 on"
            f" the curve; cf. paper Fig. {paper})"
        )
        fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
        _save(fig, name)
        plt.close(fig)
    ratio_solid = energy["edcs"] / energy["solid"]
    ratio_irw = energy["edcs"] / energy["irw"]
    energy_ok = (
        all(d.attrs["status"] == "ok" for d in full.values())
        and ratio_solid <= WELL_BELOW
        and abs(ratio_irw - 1.0) <= ABOUT_EQUAL
        and len(full_timeline["offs"]) == 1
        and len(full_timeline["ons"]) == 1
    )
    return {
        "tare": timeline,
        "full": full_timeline,
        "energy": energy,
        "windows": windows,
        "peaks": peaks,
        "steady_fy": steady,
        "ratio_solid": ratio_solid,
        "ratio_irw": ratio_irw,
        "ok": ok,
        "energy_ok": energy_ok,
        "threshold": threshold,
        "hold": hold,
        "switch_off_time": off_time,
        "window": window,
        "speed_threshold": speed_threshold,
        "wall": tare.attrs["wall_time_s"],
        "tare_steps": tare.attrs["n_steps"],
        "duration": float(tare["time"].values[-1]),
        "trail_difference_max": {
            b: float(_reference_difference(tare, b + "A2").max())
            for b in map(str, tare["bogie"].values)
        },
        "trail_above_time": {
            b: float(
                (_reference_difference(tare, b + "A2") > threshold).sum()
                / tare.attrs["output_rate_hz"]
            )
            for b in map(str, tare["bogie"].values)
        },
        "longest_above": {
            b: _longest_run(tare, b, threshold) for b in map(str, tare["bogie"].values)
        },
    }


def _longest_run(data, bogie: str, threshold: float) -> tuple[float, float]:
    """(start, length) [s] of the longest stretch of output samples with the trailing axle's
    reference difference above the threshold."""
    t = data["time"].values
    above = np.concatenate(
        ([0], (_reference_difference(data, bogie + "A2") > threshold).astype(int), [0])
    )
    edges = np.flatnonzero(np.diff(above))
    if edges.size == 0:
        return float("nan"), 0.0
    starts, ends = edges[::2], edges[1::2]
    k = int(np.argmax(ends - starts))
    return float(t[starts[k]]), float(t[ends[k] - 1] - t[starts[k]])


def bogie_diagnosis(c: dict, reference_events: dict) -> dict:
    """`edcs` tare over 10 s recorded at every step: what each bogie's EDCS saw on the curve."""
    scenario = load_scenario("edcs")
    step = scenario.solver.time_step or auto_time_step(scenario.speed)
    data = _run("edcs", "duration=10.0", f"solver.output_rate={1.0 / step}")
    t = data["time"].values
    inner = "L" if scenario.track.curve.direction == "left" else "R"
    rows = {}
    for bogie in map(str, data["bogie"].values):
        axle = bogie + "A2"
        entry, leave = _curve_interval(data, axle)
        shaft = data["shaft_active"].sel(bogie=bogie).values
        on_curve = (t >= entry) & (t <= leave) & (shaft == 1.0)
        above = _reference_difference(data, axle) > c["threshold"]
        first = _first(t, above & (t >= entry - 0.5))
        watched = on_curve & (t >= first)
        ref = np.abs(data["torque_reference"].sel(wheel=[axle + "L", axle + "R"]).values)
        saturated = np.all(ref >= c["limit"] - 1.0, axis=1)
        below = np.concatenate(([0], (watched & ~above).astype(int), [0]))
        edges = np.flatnonzero(np.diff(below))
        dips = (edges[1::2] - edges[::2]) * step
        load = data["vertical_force"].sel(wheel=axle + inner).values
        force = np.abs(data["longitudinal_force"].sel(wheel=axle + inner).values)
        rows[bogie] = {
            "curve": (entry, leave),
            "shaft_on_time": float(on_curve.sum() * step),
            "saturated": float(saturated[watched].mean()) if watched.any() else float("nan"),
            "dips": int(dips.size),
            "dip_median": float(np.median(dips)) if dips.size else float("nan"),
            "longest": _longest_run(data, bogie, c["threshold"]),
            "inner_capacity": float(c["friction"] * load[watched].mean() * c["r0"])
            if watched.any()
            else float("nan"),
            "inner_force": float(force[watched].mean() * c["r0"])
            if watched.any()
            else float("nan"),
            "events": _events(data, bogie),
        }
    # the same run, recorded more often: the events before 10 s must be the 15 s run's
    same = all(
        [ev for ev in reference_events[b] if ev[0] < 10.0] == rows[b]["events"] for b in rows
    )
    return {"rows": rows, "step": step, "inner": inner, "same_events": same}


# -- 4. EDCS with braking and traction (Fig. 13) ----------------------------------------------
def braking_section(plt, drive) -> dict:
    values = drive.values()
    threshold, speed_threshold = values["edcs.torque_threshold"], values["edcs.speed_threshold"]
    scenario = load_scenario("edcs-braking")
    data = _run("edcs-braking")
    timeline = _edcs_timeline(
        data,
        threshold,
        values["edcs.switch_off_time"],
        values["edcs.average_window"],
        speed_threshold,
    )
    _edcs_figure(
        plt,
        data,
        timeline,
        threshold,
        speed_threshold,
        "tram35 tare, bogie B1, EDCS with braking at curve entry and traction after exit"
        " (cf. paper Fig. 13)",
        "drives_edcs_braking.png",
        speed_panel=True,
    )
    t = data["time"].values
    windows = [tuple(w) for w in scenario.drive.driver_torque["windows"]]
    ramp = float(scenario.drive.driver_torque.get("ramp", 0.0))
    motor = data["torque_motor"].sel(wheel=list(B1_WHEELS)).values.mean(axis=1)
    shaft = data["shaft_active"].sel(bogie="B1").values
    window_torque = []
    for start, end, torque in windows:
        inner = (t >= start + ramp + 0.05) & (t <= end - ramp - 0.05)
        on, off = inner & (shaft > 0.0), inner & (shaft == 0.0)
        window_torque.append(
            {
                "start": start,
                "end": end,
                "torque": torque,
                "mean": float(motor[inner].mean()),
                "mean_off": float(motor[off].mean()) if off.any() else float("nan"),
                "mean_on": float(motor[on].mean()) if on.any() else float("nan"),
                "time_on": float(on.sum() / data.attrs["output_rate_hz"]),
                "inner": (start + ramp + 0.05, end - ramp - 0.05),
            }
        )
    speed = data["vehicle_speed"].values
    tl = timeline
    ok = (
        data.attrs["status"] == "ok"
        and len(tl["offs"]) == 1
        and len(tl["ons"]) == 1
        and tl["ons"][0] > tl["trail"][1]
    )
    return {
        "timeline": timeline,
        "windows": window_torque,
        "ramp": ramp,
        "speed": (
            float(speed[0]),
            float(speed.min()),
            float(t[np.argmin(speed)]),
            float(speed[-1]),
        ),
        "mean_speed": float(np.trapezoid(speed, t) / (t[-1] - t[0])),
        "ok": ok,
        "status": data.attrs["status"],
    }


# -- 5. ESCS as a shaft on tangent track ------------------------------------------------------
def tangent_section(plt) -> dict:
    runs = {mode: _run("tangent", f"drive.mode={mode}") for mode in ("escs", "solid", "irw")}
    out = {"energy": {}, "peak": {}, "max_reference": {}, "max_difference": {}}
    for mode, data in runs.items():
        out["energy"][mode] = _bogie_energy(data)
        out["peak"][mode] = {
            w: float(np.abs(data["lateral_force"].sel(wheel=w).values).max()) for w in B1_WHEELS
        }
        out["max_reference"][mode] = float(
            np.abs(data["torque_reference"].sel(wheel=list(B1_WHEELS)).values).max()
        )
        out["max_difference"][mode] = float(
            max(_reference_difference(data, a).max() for a in ("B1A1", "B1A2"))
        )
    ratios = [out["energy"]["escs"] / out["energy"]["solid"]] + [
        out["peak"]["escs"][w] / out["peak"]["solid"][w] for w in B1_WHEELS
    ]
    out["ratios"] = ratios
    out["events"] = _all_events(runs["escs"])
    out["ok"] = all(d.attrs["status"] == "ok" for d in runs.values()) and all(
        abs(r - 1.0) <= ESCS_TOLERANCE for r in ratios
    )
    fig, axes = plt.subplots(3, 1, figsize=(9, 9), sharex=True, sharey=True)
    for k, (ax, mode) in enumerate(zip(axes, ("escs", "solid", "irw"), strict=True)):
        _wheel_lines(ax, runs[mode], "lateral_force", 1e3)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("lateral force [kN] (+ left)")
        ax.set_title(
            f"({'abc'[k]}) {MODE_TEXT[mode]}: B1 energy {out['energy'][mode] / 1e3:.3f} kJ"
        )
    axes[-1].set_xlabel("time [s]")
    _wheel_legend(fig, axes[0])
    fig.suptitle("tram35 full load, bogie B1, tangent, 40 km/h, ERRI B176 high")
    fig.tight_layout(rect=(0.0, 0.06, 1.0, 1.0))
    _save(fig, "drives_tangent.png")
    plt.close(fig)
    return out


# -- 6. cost of the drive ---------------------------------------------------------------------
def cost_section(first_edcs_wall: float, first_steps: int) -> dict:
    load = os.getloadavg()
    walls = {"edcs": [first_edcs_wall], "irw": []}
    steps = {"edcs": first_steps}
    for _ in range(COST_REPEATS):  # interleaved, so a busy spell hits both modes
        for mode in ("irw", "edcs"):
            if mode == "edcs" and len(walls["edcs"]) >= COST_REPEATS:
                continue
            data = _run("edcs", f"drive.mode={mode}")
            walls[mode].append(data.attrs["wall_time_s"])
            steps[mode] = data.attrs["n_steps"]
    best = {mode: min(v) for mode, v in walls.items()}
    overhead = best["edcs"] / best["irw"] - 1.0
    median_overhead = float(np.median(walls["edcs"]) / np.median(walls["irw"]) - 1.0)
    return {
        "walls": walls,
        "best": best,
        "steps": steps,
        "overhead": overhead,
        "median_overhead": median_overhead,
        "load": load,
        "machine": machine_summary(),
        # per simulated second, what a user pays: with error-controlled steps the drive's
        # states take part in the step choice, so its steps count in its cost (the former
        # fixed-step check also asked for equal step counts)
        "ok": overhead <= COST_LIMIT,
    }


# -- page -------------------------------------------------------------------------------------
def _ratio(ours: float, paper: float) -> str:
    return f"{ours / paper:.2f}"


def _event_text(events) -> str:
    return ", ".join(f"{kind} {when:.3f} s" for when, kind in events) or "none"


def _page(r: dict) -> str:
    L = []  # noqa: N806 (the page's lines)
    add = L.append
    c = r["constants"]
    add("# Drives and control layers in the coupled model: validation")
    add("")
    add(
        "Generated by `docs/validation/make_drive_figures.py` (do not edit by hand): every "
        "number below comes from the runs of that script; the paper's numbers (Barbera et al., "
        "VSD 2014, sections 4–5) are quoted next to ours with the ratio ours / paper. tram35, "
        "bogie B1 (the first), drive set `drive-hub-motor` (torque limit "
        f"{c['limit']:.0f} N m per wheel, EDCS threshold {c['threshold']:.0f} N m for "
        f"{c['hold']} s, off in {c['off_time']} s, {c['window']} s moving average against "
        f"{c['speed_threshold']} rad/s). Sign conventions: lateral forces **+ to the left**; "
        "speed difference ω_L − ω_R (the ESCS error), negative in the left curves here (the "
        "right wheel is the outer one); the torque difference the EDCS watches is "
        "abs(T_req,R − T_req,L) on the trailing axle A2, the torques the ESCS requires before "
        "the drive's limit (`torque_request`). Grey bands in the figures: B1's axles "
        "on the curve (from `axle_curvature`); dash-dotted lines: EDCS events (red 'off', "
        "green 'on'). Unit and logic tests of the drive are in tests/drive/ "
        "(docs/drive.md, section 8); this page is about the coupled runs."
    )
    add("")

    # 1
    e = r["entrance"]
    add("## 1. Curve entrance with the ESCS on (paper Fig. 8)")
    add("")
    add(
        "`entrance` preset: R 100 m left without transition, 25 km/h, tare, coasting, no "
        f"irregularity, `drive.mode=escs` for the whole run ({e['duration']:.0f} s). "
        "**Compared:** the paper's observation that on curve entry the reference torques of "
        "the trailing axle rise much more than those of the leading axle and saturate, and "
        "that the wheel speeds of the trailing axle then part. **Check** (issue 6): the "
        "trailing axle saturates and its reference difference exceeds the "
        f"{c['threshold']:.0f} N m threshold; the leading axle's stays below it. The paper "
        "gives no numbers for Fig. 8 beyond the threshold."
    )
    add("")
    add("![entrance](drives_entrance.png)")
    add("")
    add("| quantity | ours |")
    add("|---|---|")
    add(f"| B1A1 / B1A2 enter the curve | {e['lead_in']:.3f} s / {e['trail_in']:.3f} s |")
    add(
        f"| both trailing references at ±{c['limit']:.0f} N m from | {e['first_sat']:.3f} s"
        f" ({100 * e['sat_fraction']:.1f} % of the samples after) |"
    )
    add(
        f"| trailing references at the end (median of the last second), L / R |"
        f" {e['trail_signs'][0]:+.0f} / {e['trail_signs'][1]:+.0f} N m |"
    )
    add(
        f"| trailing difference first > {c['threshold']:.0f} N m | {e['first_above']:.3f} s"
        f" ({100 * e['above_fraction']:.1f} % of the samples after the saturation) |"
    )
    add(
        f"| largest trailing difference | {e['max_difference']:.0f} N m"
        f" (= 2 × limit: {2 * c['limit']:.0f} N m; threshold ratio"
        f" {e['max_difference'] / c['threshold']:.3f}) |"
    )
    add(f"| B1A2 lateral displacement at the saturation | {1e3 * e['trail_y_at_sat']:+.3f} mm |")
    add(
        f"| B1A2 largest yaw rate before it enters / e ψ'/V | {1e3 * e['yaw_rate']:.1f} mrad/s /"
        f" {1e3 * e['yaw_creepage']:.2f} ‰ |"
    )
    add(
        f"| leading axle: largest abs(reference) / difference (99th percentile) |"
        f" {e['lead_max_ref']:.0f} N m / {e['lead_max_difference']:.0f} N m"
        f" ({e['lead_p99_difference']:.0f} N m) |"
    )
    add(
        f"| trailing ω_L − ω_R: largest before saturation / mean of the last second |"
        f" {e['dw_trail_before']:+.4f} / {e['dw_trail_late']:+.4f} rad/s |"
    )
    add(f"| leading ω_L − ω_R, mean of the last second | {e['dw_lead_late']:+.4f} rad/s |")
    add(f"| check | {_check(e['ok'])} |")
    add("")
    linear_force = CREEP_COEFFICIENT * e["yaw_creepage"]
    add(
        "The trailing axle saturates before it reaches the curve: when the leading axle's "
        "flange contact turns the bogie, the still straight trailing axle yaws with it, and a "
        "yaw rate ψ' asks opposite longitudinal creepages ±e ψ'/V of its two wheels, which "
        "the electric shaft (holding them at one speed) answers with opposite torques. With a "
        f"creep coefficient of about {CREEP_COEFFICIENT / 1e6:.0f} MN (REFERENCE.md, section 7) "
        f"the largest e ψ'/V asks about {linear_force / 1e3:.1f} kN per wheel, against "
        f"{c['limit'] / c['r0'] / 1e3:.2f} kN at the torque limit and "
        f"μ Q = {c['friction'] * e['trail_load'] / 1e3:.2f} kN of adhesion (mean trailing "
        "wheel load before the entry): the references run into the limit within a few "
        "hundredths of a second, while the axle's lateral displacement is still small (table)."
    )
    add("")
    add(
        "The EDCS watches the request, not the saturated references: its largest trailing "
        f"difference is {e['max_difference']:.0f} N m, "
        f"{e['max_difference'] / c['threshold']:.2f} times the threshold (the ESCS output "
        f"range bounds it at 2 x 2 x {c['limit']:.0f} N m). With the references at their "
        "limit the request keeps rising with the speed difference the drives cannot hold "
        "(back-calculation: the applied torque plus kp e; docs/drive.md, section 3), so the "
        "switch-off no longer relies on both references staying saturated (issue 18)."
    )
    add("")

    # 2
    x = r["exit"]
    add("## 2. Curve exit with the ESCS off (paper Fig. 9)")
    add("")
    add(
        "`exit` preset: the same curve, 48.6 m long, `drive.mode=irw` (shaft off), tare, "
        "coasting. **Compared:** (i) the in-curve speed difference of each axle, mean over "
        f"{x['steady_window'][0]:.2f}–{x['steady_window'][1]:.2f} s (both axles on the curve, "
        "1.5 s after the trailing axle entered), with the kinematic estimate of a free IRW pair "
        f"(V/r0)(2e/R), V = {x['speed']:.3f} m/s, r0 = {c['r0']} m, e = "
        f"{CONTACT_SEMI_DISTANCE} m, R = {x['radius']:.0f} m; (ii) the paper's statement that "
        "the trailing axle's difference is the larger one and that the speeds become equal "
        "as soon as the bogie leaves the curve. **Check:** trailing larger than leading, and "
        f"the trailing difference settles below {c['speed_threshold']} rad/s after the exit. "
        "No tolerance on the kinematic ratio: the estimate ignores the rolling-radius "
        "difference of a displaced axle and the flange contact, so it is information."
    )
    add("")
    add("![exit](drives_exit.png)")
    add("")
    add("| quantity | ours | paper | ours / paper |")
    add("|---|---|---|---|")
    add(
        f"| B1A1 enters the curve | {x['lead'][0]:.3f} s | ≈ {PAPER_EXIT_CURVE[0]:.0f} s |"
        f" {_ratio(x['lead'][0], PAPER_EXIT_CURVE[0])} |"
    )
    add(
        f"| B1A2 leaves the curve | {x['trail'][1]:.3f} s | ≈ {PAPER_EXIT_CURVE[1]:.0f} s |"
        f" {_ratio(x['trail'][1], PAPER_EXIT_CURVE[1])} |"
    )
    add("")
    add(
        "| axle | in-curve mean ω_L − ω_R [rad/s] | peak-to-peak [rad/s] |"
        " kinematic −(V/r0)(2e/R) [rad/s] | abs(ours) / kinematic |"
    )
    add("|---|---|---|---|---|")
    for axle in ("B1A1", "B1A2"):
        add(
            f"| {axle} | {x['steady'][axle]:+.4f} | {x['steady_ptp'][axle]:.4f} |"
            f" {-x['kinematic']:+.4f} | {x['ratio'][axle]:.3f} |"
        )
    add("")
    add(
        f"After B1A2 leaves the curve ({x['trail'][1]:.3f} s) its ω_L − ω_R stays below "
        f"{c['speed_threshold']} rad/s in magnitude from {x['settle']:.3f} s "
        f"({x['settle'] - x['trail'][1]:.3f} s later); its {c['window']:.0f} s moving average "
        f"(output samples, the whole history) falls below it at {x['average_below']:.3f} s "
        f"({x['average_below'] - x['trail'][1]:.3f} s after the exit). Check: "
        f"{_check(x['ok'])}."
    )
    add("")

    # 3
    ed = r["edcs"]
    tl = ed["tare"]
    add("## 3. Electronic differential on a 50 m curve (paper Figs. 10–12)")
    add("")
    add("### 3a. Tare: switching (Fig. 10)")
    add("")
    add(
        "`edcs` preset: tangent, 50 m of R 100 m left, tangent; 36 km/h, ERRI B176 high "
        f"(seed 1), tare, coasting, {ed['duration']:.0f} s. **Compared:** the switching instants "
        "of B1 with the paper's; the switch-off against the first output sample above the "
        "threshold plus the hold time; the 'on' against the moving average recomputed from "
        "the output samples (from the step the authority reached 0). **Checks** (issue 6): "
        "B1 switches off once, about 0.5 s after its trailing axle enters the curve "
        f"(accepted: {OFF_DELAY_BAND[0]}–{OFF_DELAY_BAND[1]} s), and on once, after the "
        "trailing axle leaves it; `shaft_active` is 1 on both tangents (before B1A1 enters; "
        f"from the end of the {ed['switch_off_time']} s ramp after 'on' to the end)."
    )
    add("")
    add("![edcs tare](drives_edcs_tare.png)")
    add("")
    add("| instant (B1) | ours [s] | paper [s] | ours / paper |")
    add("|---|---|---|---|")
    off = tl["offs"][0] if tl["offs"] else float("nan")
    on = tl["ons"][0] if tl["ons"] else float("nan")
    p = PAPER_EDCS_TIMES
    add(f"| leading axle B1A1 enters the curve | {tl['lead'][0]:.3f} | – | |")
    add(f"| trailing axle B1A2 enters the curve | {tl['trail'][0]:.3f} | – | |")
    add(
        f"| trailing difference first > {ed['threshold']:.0f} N m (output) |"
        f" {tl['first_above']:.3f} | – | |"
    )
    add(f"| shaft off (event) | {off:.3f} | {p['off']} | {_ratio(off, p['off'])} |")
    add(
        f"| trailing axle leaves the curve | {tl['trail'][1]:.3f} | {p['exit']} |"
        f" {_ratio(tl['trail'][1], p['exit'])} |"
    )
    add(f"| shaft on (event) | {on:.3f} | {p['on']} | {_ratio(on, p['on'])} |")
    add(
        f"| on − trailing exit | {on - tl['trail'][1]:.3f} | {p['on'] - p['exit']:.1f} |"
        f" {_ratio(on - tl['trail'][1], p['on'] - p['exit'])} |"
    )
    add("")
    add(
        f"- off − trailing entry = {off - tl['trail'][0]:.3f} s; off − first sample above the "
        f"threshold = {off - tl['first_above']:.3f} s (hold time {ed['hold']} s, output "
        f"interval 5 ms). The trailing difference crosses the threshold "
        f"{tl['trail'][0] - tl['first_above']:.3f} s *before* the trailing axle reaches the "
        "curve, as in section 1 (the bogie's yaw rate)."
    )
    add(
        f"- 'on' predicted from the output samples: {tl['on_predicted']:.3f} s (event "
        f"{on:.3f} s, difference {on - tl['on_predicted']:+.3f} s)."
    )
    add(
        f"- shaft authority: minimum {tl['shaft_before']:.0f} before the curve, at most "
        f"{tl['shaft_off_min']:.0f} between the ramps, minimum {tl['shaft_after']:.0f} after "
        "the 'on' ramp."
    )
    add(
        f"- mean trailing ω_L − ω_R on the curve with the shaft off: {tl['dw_curve']:+.4f} "
        f"rad/s; kinematic −(V/r0)(2e/R) = {-r['edcs_kinematic']:+.4f} rad/s (ratio "
        f"{abs(tl['dw_curve']) / r['edcs_kinematic']:.3f})."
    )
    add(f"- check: {_check(ed['ok'])}")
    add("")
    add(
        "Time bases: our first axle reaches the curve at "
        f"{tl['lead'][0]:.2f} s (preset); the paper does not say when its bogie enters, and "
        f"its numbers do not fit together on a {r['edcs_curve'][0]:.0f} m curve at "
        f"{3.6 * r['edcs_curve'][1]:.0f} km/h ({r['edcs_curve'][0] / r['edcs_curve'][1]:.1f} s "
        f"on the curve): an 'off' at {p['off']} s means the threshold was crossed by "
        f"{p['off'] - ed['hold']:.1f} s, while a trailing-axle exit at {p['exit']} s puts that "
        "axle's entry at "
        f"{p['exit'] - r['edcs_curve'][0] / r['edcs_curve'][1]:.1f} s, "
        f"{p['exit'] - r['edcs_curve'][0] / r['edcs_curve'][1] - p['off'] + ed['hold']:.1f} s "
        f"later (ours crosses {tl['trail'][0] - tl['first_above']:.3f} s before its trailing "
        "axle enters). So the delays (off − entry, on − exit) compare better than the instants, "
        "and of those the paper gives on − exit."
    )
    add("")
    add("All bogies in this run (the EDCS runs one state machine per bogie):")
    add("")
    add(
        "| bogie | events | off − trailing entry [s] | largest trailing difference [N m] |"
        " time above the threshold [s] | longest stretch above (output samples) |"
    )
    add("|---|---|---|---|---|---|")
    for bogie, events in tl["all"].items():
        start, length = ed["longest_above"][bogie]
        add(
            f"| {bogie} | {_event_text(events)} | {_num(tl['delays'][bogie][1])} |"
            f" {ed['trail_difference_max'][bogie]:.0f} |"
            f" {ed['trail_above_time'][bogie]:.2f} | {length:.3f} s from {start:.3f} s |"
        )
    add("")
    dg = r["diagnosis"]
    add(
        f"What each bogie's EDCS saw, from the same case over 10 s recorded at every step "
        f"({1e3 * dg['step']:.4f} ms; events before 10 s identical to the 15 s run: "
        f"{'yes' if dg['same_events'] else '**no**'}). Counted while the trailing axle is on "
        "the curve with the shaft fully on, from the first sample above the threshold: the "
        f"share of steps with both trailing references at ±{c['limit']:.0f} N m, the dips of "
        f"the difference to ≤ {c['threshold']:.0f} N m (each resets the hold timer), and the "
        f"inner trailing wheel ({dg['inner']}): its adhesion limit μ Q r0 (mean Q) against the "
        "torque limit, and its mean abs(Fx) r0."
    )
    add("")
    add(
        "| bogie | shaft on, trailing axle on the curve [s] | both saturated | dips | median dip"
        " [ms] | longest above [s] | inner μ Q r0 [N m] | inner abs(Fx) r0 [N m] |"
    )
    add("|---|---|---|---|---|---|---|---|")
    for bogie, row in dg["rows"].items():
        add(
            f"| {bogie} | {row['shaft_on_time']:.3f} | {100 * row['saturated']:.1f} % |"
            f" {row['dips']} | {_num(1e3 * row['dip_median'], '.2f')} |"
            f" {row['longest'][1]:.4f} |"
            f" {row['inner_capacity']:.0f} | {row['inner_force']:.0f} |"
        )
    add("")
    silent = [b for b, ev in tl["all"].items() if not any(k == "off" for _, k in ev)]
    if silent:
        worst = dg["rows"][silent[0]]
        add(
            f"**Open point:** {', '.join(silent)} never switches off, although its trailing "
            f"difference exceeds the threshold for {ed['trail_above_time'][silent[0]]:.2f} s in "
            f"total: it dips below {worst['dips']} times (median {1e3 * worst['dip_median']:.1f}"
            f" ms), so no stretch lasts the {ed['hold']} s hold (longest "
            f"{worst['longest'][1]:.3f} s). Its inner trailing wheel can transmit only "
            f"{worst['inner_capacity']:.0f} N m (μ Q r0), less than the {c['limit']:.0f} N m "
            "limit: that wheel sits at adhesion and the reference keeps falling out of "
            "saturation; the saturated difference is only "
            f"{2 * c['limit'] - ed['threshold']:.0f} N m above the threshold to begin with. "
            "The issue's checks are on B1 and pass, but on this tram the rear bogie runs "
            "through the curve with the shaft on (the solid-axle behaviour the EDCS is meant "
            "to avoid)."
        )
        add("")

    add("### 3b. Full load: EDCS vs solid axles vs IRW (Figs. 11, 12)")
    add("")
    fl = ed["full"]
    add(
        "`edcs` preset with `vehicle.load=full`, `drive.mode=edcs`, `solid` and `irw` (same "
        f"track and irregularity). EDCS events of B1 at full load: {_event_text(fl['events'])} "
        f"(B1A2 on the curve {fl['trail'][0]:.3f}–{fl['trail'][1]:.3f} s). **Compared:** the "
        "lateral forces and the frictional power of B1's four wheels, and the frictional "
        "energy of B1 over the run (sum of `frictional_energy` of its four wheels) with the "
        "paper's. **Check** (issue 6, our reading of its words): EDCS 'well below' solid "
        f"axles (EDCS/solid ≤ {WELL_BELOW}) and 'about equal' to IRW (within "
        f"±{100 * ABOUT_EQUAL:.0f} %), one 'off' and one 'on'."
    )
    add("")
    add(
        "EDCS events of all bogies at full load (off − trailing-axle entry in brackets): "
        + "; ".join(
            f"{bo}: {_event_text(ev)} ({_num(fl['delays'][bo][1], '.2f', ' s')})"
            for bo, ev in fl["all"].items()
        )
        + "."
    )
    late = [
        bo
        for bo, (_, delay) in fl["delays"].items()
        if not OFF_DELAY_BAND[0] <= delay <= OFF_DELAY_BAND[1]
    ]
    if late:
        add(
            f"Outside {OFF_DELAY_BAND[0]}–{OFF_DELAY_BAND[1]} s: {', '.join(late)} (the end "
            "bogie's trailing references fall out of saturation as at tare, section 3a; at "
            "full load they stay saturated long enough only late in the curve)."
        )
    add("")
    add("![edcs lateral](drives_edcs_lateral.png)")
    add("")
    add("![edcs power](drives_edcs_power.png)")
    add("")
    en, pe = ed["energy"], PAPER_EDCS_ENERGY
    add("| B1 frictional energy | EDCS | solid | IRW | EDCS / solid | EDCS / IRW |")
    add("|---|---|---|---|---|---|")
    add(
        f"| ours [kJ] | {en['edcs'] / 1e3:.2f} | {en['solid'] / 1e3:.2f} |"
        f" {en['irw'] / 1e3:.2f} | {ed['ratio_solid']:.3f} | {ed['ratio_irw']:.3f} |"
    )
    add(
        f"| paper [kJ] | {pe['edcs'] / 1e3:.1f} | {pe['solid'] / 1e3:.1f} |"
        f" {pe['irw'] / 1e3:.1f} | {pe['edcs'] / pe['solid']:.3f} |"
        f" {pe['edcs'] / pe['irw']:.3f} |"
    )
    add(
        f"| ours / paper | {_ratio(en['edcs'], pe['edcs'])} | {_ratio(en['solid'], pe['solid'])}"
        f" | {_ratio(en['irw'], pe['irw'])} |"
        f" {_ratio(ed['ratio_solid'], pe['edcs'] / pe['solid'])} |"
        f" {_ratio(ed['ratio_irw'], pe['edcs'] / pe['irw'])} |"
    )
    add(
        f"| check | | | | {_check(ed['ratio_solid'] <= WELL_BELOW)} |"
        f" {_check(abs(ed['ratio_irw'] - 1) <= ABOUT_EQUAL)} |"
    )
    add("")
    add(
        "Where the energy goes (trapezoid on the 200 Hz output power of B1; before B1A1 enters,"
        " while B1 is on the curve, after B1A2 leaves):"
    )
    add("")
    add(
        "| mode | before [kJ] | on the curve [kJ] | after [kJ] | trapezoid total / engine |"
        " front outer B1A1R: peak abs(Fy) [kN] | in-curve mean Fy [kN] |"
    )
    add("|---|---|---|---|---|---|---|")
    for mode in ("edcs", "solid", "irw"):
        w = ed["windows"][mode]
        add(
            f"| {mode} | {w['before'] / 1e3:.3f} | {w['curve'] / 1e3:.2f} |"
            f" {w['after'] / 1e3:.3f} | {w['trapezoid_total'] / en[mode]:.4f} |"
            f" {ed['peaks'][mode] / 1e3:.2f} | {ed['steady_fy'][mode] / 1e3:+.2f} |"
        )
    add("")
    add(r["energy_note"])
    add("")

    # 4
    b = r["braking"]
    bt = b["timeline"]
    add("## 4. Braking at curve entry, traction after the exit (paper Fig. 13)")
    add("")
    add(
        "`edcs-braking` preset: the `edcs` track, tare, variable speed from "
        f"{3.6 * b['speed'][0]:.0f} km/h, driver torque per wheel in time windows (ramps "
        f"{b['ramp']} s). **Compared:** B1's switching instants with the paper's; the mean "
        "motor torque of B1's wheels inside each window with the driver's. **Check** "
        "(issue 6): switching once each way regardless of the driver torques, the 'on' after "
        "the trailing axle leaves the curve."
    )
    add("")
    add("![edcs braking](drives_edcs_braking.png)")
    add("")
    off = bt["offs"][0] if bt["offs"] else float("nan")
    on = bt["ons"][0] if bt["ons"] else float("nan")
    pb = PAPER_BRAKING_TIMES
    add("| quantity | ours | paper | ours / paper |")
    add("|---|---|---|---|")
    add(f"| B1A2 on the curve | {bt['trail'][0]:.3f}–{bt['trail'][1]:.3f} s | – | |")
    add(f"| shaft off | {off:.3f} s | {pb['off']} s | {_ratio(off, pb['off'])} |")
    add(f"| shaft on | {on:.3f} s | {pb['on']} s | {_ratio(on, pb['on'])} |")
    add(f"| on − trailing exit | {on - bt['trail'][1]:.3f} s | – | |")
    add(f"| 'on' predicted from the output samples | {bt['on_predicted']:.3f} s | – | |")
    for w, paper in zip(b["windows"], PAPER_BRAKING_WINDOWS, strict=True):
        kind = "braking" if w["torque"] < 0 else "traction"
        add(
            f"| {kind} window (driver {w['torque']:+.0f} N m per wheel) | {w['start']}–"
            f"{w['end']} s | {paper[0]}–{paper[1]} s | |"
        )
        add(
            f"| mean B1 motor torque in {w['inner'][0]:.2f}–{w['inner'][1]:.2f} s: all /"
            f" shaft off / shaft on ({w['time_on']:.3f} s) | {w['mean']:+.1f} /"
            f" {_num(w['mean_off'], '+.1f')} / {_num(w['mean_on'], '+.1f')} N m | – | |"
        )
    add(
        f"| vehicle speed: start / min (at {b['speed'][2]:.2f} s) / end |"
        f" {3.6 * b['speed'][0]:.1f} / {3.6 * b['speed'][1]:.1f} / {3.6 * b['speed'][3]:.1f}"
        " km/h | – | |"
    )
    add(
        f"| mean vehicle speed over the run | {3.6 * b['mean_speed']:.1f} km/h |"
        f" {3.6 * PAPER_BRAKING_MEAN_SPEED:.0f} km/h |"
        f" {b['mean_speed'] / PAPER_BRAKING_MEAN_SPEED:.2f} |"
    )
    add(
        "| events of all bogies | "
        + "; ".join(f"{bo}: {_event_text(ev)}" for bo, ev in bt["all"].items())
        + " | | |"
    )
    add(f"| check | {_check(b['ok'])} | | |")
    add("")
    add(
        "With the shaft off the wheels get exactly the driver's torque; while the shaft is "
        "still on at the start of the braking window, the trailing axle's references are "
        "saturated at opposite limits, so the driver's part of them is lost and the mean "
        "torque of the bogie is smaller (the ESCS keeps the mean only without saturation)."
        f" The preset starts at {3.6 * b['speed'][0]:.0f} km/h, so its mean speed is below the "
        f"paper's 'average {3.6 * PAPER_BRAKING_MEAN_SPEED:.0f} km/h' and the bogie leaves the "
        f"curve at {bt['trail'][1]:.2f} s instead of "
        f"{r['edcs']['tare']['trail'][1]:.2f} s at constant speed; the 'on' follows the exit "
        f"by {on - bt['trail'][1]:.2f} s here and by "
        f"{r['edcs']['tare']['ons'][0] - r['edcs']['tare']['trail'][1]:.2f} s at constant "
        "speed."
    )
    add("")

    # 5
    tg = r["tangent"]
    add("## 5. The electric shaft on tangent track (paper section 4.2)")
    add("")
    add(
        "`tangent` preset (full load, 40 km/h, ERRI B176 high, seed 1, 10 s) with "
        "`drive.mode=escs` (shaft always on), `solid` and `irw`. **Compared:** B1's "
        "frictional energy and the peak abs(lateral force) of each B1 wheel, ESCS against "
        f"solid axles. **Tolerance** (issue 6): within {100 * ESCS_TOLERANCE:.0f} % each. "
        "IRW for reference."
    )
    add("")
    add("![tangent](drives_tangent.png)")
    add("")
    add("| quantity | ESCS | solid | IRW | ESCS / solid | IRW / solid |")
    add("|---|---|---|---|---|---|")
    te = tg["energy"]
    add(
        f"| B1 frictional energy [kJ] | {te['escs'] / 1e3:.4f} | {te['solid'] / 1e3:.4f} |"
        f" {te['irw'] / 1e3:.4f} | {te['escs'] / te['solid']:.3f} |"
        f" {te['irw'] / te['solid']:.3f} |"
    )
    for wheel in B1_WHEELS:
        pk = {m: tg["peak"][m][wheel] for m in ("escs", "solid", "irw")}
        add(
            f"| peak abs(Fy) {wheel} [kN] | {pk['escs'] / 1e3:.3f} | {pk['solid'] / 1e3:.3f} |"
            f" {pk['irw'] / 1e3:.3f} | {pk['escs'] / pk['solid']:.3f} |"
            f" {pk['irw'] / pk['solid']:.3f} |"
        )
    add(
        f"| check (all five ESCS/solid within ±{100 * ESCS_TOLERANCE:.0f} %) |"
        f" {_check(tg['ok'])} | | | worst {max(abs(x - 1) for x in tg['ratios']) * 100:.1f} % | |"
    )
    add("")
    add(
        f"With the shaft on, the largest B1 reference torque is {tg['max_reference']['escs']:.0f}"
        f" N m and the largest reference difference of an axle "
        f"{tg['max_difference']['escs']:.0f} N m, "
        f"{100 * tg['max_difference']['escs'] / c['threshold']:.1f} % of the EDCS threshold "
        "(the paper: 'much higher than the torque difference required by the ESCS' on tangent "
        "track with irregularity)."
    )
    add("")

    # 6
    co = r["cost"]
    add("## 6. Cost of the drive")
    add("")
    add(
        "`edcs` preset (tare, 15 s) with `drive.mode=edcs` (PMSM currents as states, DCS, "
        "ESCS, EDCS on 16 wheels / 8 axles / 4 bogies) against `drive.mode=irw` (no drive), "
        f"{COST_REPEATS} runs each, interleaved; `wall_time_s` (time stepping only). Machine: "
        f"{co['machine']}, load average at the start {co['load'][0]:.2f} (shared: the "
        "minimum is the fair figure). **Criterion** (issue 6): the drive adds at most "
        f"{100 * COST_LIMIT:.0f} % of wall time per simulated second (the steps are the "
        "error-controlled default's, so the drive's states take part in choosing them)."
    )
    add("")
    add("| mode | steps | wall times [s] | best [s] | µs / step (best) |")
    add("|---|---|---|---|---|")
    for mode in ("irw", "edcs"):
        add(
            f"| {mode} | {co['steps'][mode]} | {', '.join(f'{w:.2f}' for w in co['walls'][mode])}"
            f" | {co['best'][mode]:.2f} | {1e6 * co['best'][mode] / co['steps'][mode]:.1f} |"
        )
    add("")
    add(
        f"Overhead of the drive: {100 * co['overhead']:+.1f} % (best against best; medians "
        f"{100 * co['median_overhead']:+.1f} %) — {_check(co['ok'])}."
    )
    add("")
    add(f"Script total run time: {r['total_time']:.0f} s.")
    add("")
    return "\n".join(L)


def _energy_note(ed: dict) -> str:
    en, pe = ed["energy"], PAPER_EDCS_ENERGY
    level = {m: en[m] / pe[m] for m in en}
    lo, hi = min(level.values()), max(level.values())
    w = ed["windows"]
    curve_share = w["edcs"]["curve"] / en["edcs"]
    ps, pi = pe["edcs"] / pe["solid"], pe["edcs"] / pe["irw"]
    return (
        f"Our absolute level is {100 * lo:.0f}–{100 * hi:.0f} % of the paper's (a factor "
        f"{1 / hi:.1f}–{1 / lo:.1f} lower); the ratios between the running gears are what this "
        f"comparison can carry: EDCS/solid {ed['ratio_solid']:.3f} (paper {ps:.3f}), EDCS/IRW "
        f"{ed['ratio_irw']:.3f} (paper {pi:.3f}). {100 * curve_share:.0f} % of the EDCS "
        "bogie's energy is dissipated while B1 is on the curve, as in the paper (which "
        "explains its small EDCS/IRW gain the same way). The level was not expected to match: "
        "the tram wheel and grooved-rail profiles, the friction coefficient, the suspension "
        "data, the irregularity sample and the paper's run length are our assumptions or "
        "unknown (docs/validation/vehicle.md, section 6b, finds the same on tangent track)."
    )


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    start = time.perf_counter()
    drive = load_drive(load_scenario("edcs").drive.parameters)
    values = drive.values()
    vehicle = load_vehicle("tram35").values()
    constants = {
        "limit": values["motor.torque_limit"],
        "threshold": values["edcs.torque_threshold"],
        "hold": values["edcs.hold_time"],
        "off_time": values["edcs.switch_off_time"],
        "window": values["edcs.average_window"],
        "speed_threshold": values["edcs.speed_threshold"],
        "r0": vehicle["contact.nominal_radius"],
        "friction": vehicle["contact.friction"],
    }
    results = {"constants": constants}
    steps = (
        ("entrance", lambda: entrance(plt, constants["limit"], constants["threshold"])),
        (
            "exit",
            lambda: exit_section(
                plt, constants["r0"], constants["speed_threshold"], constants["window"]
            ),
        ),
        ("edcs", lambda: edcs_section(plt, drive, constants["limit"])),
        ("diagnosis", lambda: bogie_diagnosis(constants, results["edcs"]["tare"]["all"])),
        ("braking", lambda: braking_section(plt, drive)),
        ("tangent", lambda: tangent_section(plt)),
        ("cost", lambda: cost_section(results["edcs"]["wall"], results["edcs"]["tare_steps"])),
    )
    for name, call in steps:
        t0 = time.perf_counter()
        results[name] = call()
        print(f"[{name}] {time.perf_counter() - t0:.1f} s", flush=True)
    edcs = load_scenario("edcs")
    results["edcs_kinematic"] = kinematic_difference(
        edcs.speed, edcs.track.curve.radius, constants["r0"]
    )
    results["edcs_curve"] = (edcs.track.curve.length, edcs.speed)
    results["energy_note"] = _energy_note(results["edcs"])
    results["total_time"] = time.perf_counter() - start
    page = _page(results)
    write_text_atomic(HERE / "drives.md", page)
    print(page)
    print(f"[python {platform.python_version()}] total {results['total_time']:.1f} s")


if __name__ == "__main__":
    main()
