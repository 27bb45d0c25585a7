"""Figures and numbers of docs/validation/vehicle.md (vehicle model and simulation engine).

    /work/.venv/bin/python docs/validation/make_vehicle_figures.py

Runs every case on the page (a single wheelset on cones, static equilibria, the `curve` and
`tangent` presets, the mirror pair, the benchmark), writes the PNGs next to this script and the
page itself; every number on the page comes from these runs. About a minute on 2 cores.

The wheelset set-ups (cone on knife-edge rails, single-axle model, zero crossings) are those of
tests/sim/test_wheelset.py, imported from there so that page and tests cannot drift apart.
"""

from __future__ import annotations

import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
from scipy.signal import find_peaks

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "tests" / "sim"))
sys.path.insert(0, str(REPO))  # the bench package

from bench.bench_engine import measure  # noqa: E402
from bench.report import machine_summary  # noqa: E402
from test_wheelset import GAUGE, cone_geometry, single_axle, zero_crossings  # noqa: E402

from tramdyn.io import atomic_path, write_text_atomic  # noqa: E402
from tramdyn.scenarios.build import build_simulation  # noqa: E402
from tramdyn.scenarios.schema import load_scenario  # noqa: E402
from tramdyn.sim.rhs import D_FZ  # noqa: E402
from tramdyn.sim.simulation import Simulation, SolverSpec, auto_time_step  # noqa: E402
from tramdyn.track.irregularity import Irregularity  # noqa: E402
from tramdyn.track.layout import Curve, Tangent, TrackLayout  # noqa: E402
from tramdyn.vehicle.model import AXLE_IRW, AXLE_SOLID  # noqa: E402
from tramdyn.vehicle.parameters import GRAVITY, load_vehicle  # noqa: E402

B1_WHEELS = ("B1A1L", "B1A1R", "B1A2L", "B1A2R")
WHEEL_STYLE = {  # leading axle solid, trailing dashed; left blue, right red
    "B1A1L": ("tab:blue", "-"),
    "B1A1R": ("tab:red", "-"),
    "B1A2L": ("tab:cyan", "--"),
    "B1A2R": ("tab:orange", "--"),
}
MODES = ("solid", "irw")
MODE_TEXT = {"solid": "solid axles", "irw": "IRW"}
PAPER_TANGENT_ENERGY = {"solid": 3.7e3, "irw": 5.7e3}  # [J] per bogie, Barbera et al. 2014
FLANGE_PROXY = 3000.0  # [N] |Fy| above which a wheel is counted as in flange contact
PEAK_LEVEL = 5000.0  # [N] lateral-force peaks counted above this
PEAK_SEPARATION = 0.1  # [s] two counted peaks of one wheel are at least this far apart
STEADY = (6.0, 10.0)  # [s] window of the steady-state means in the curve


def _save(fig, name: str) -> None:
    with atomic_path(HERE / name) as tmp:
        fig.savefig(tmp, dpi=110, format="png", bbox_inches="tight")
    print(f"[figure] {name}", flush=True)


def _simulation(preset: str, *overrides: str) -> Simulation:
    return build_simulation(load_scenario(preset, list(overrides)))


def _bogie_energy(data, bogie: str = "B1") -> float:
    wheels = [w for w in data["wheel"].values if str(w).startswith(bogie + "A")]
    return float(data["frictional_energy"].sel(wheel=wheels).sum())


def _check(ok: bool) -> str:
    return "pass" if ok else "**FAIL**"


def _klingel_wavelength(geometry, conicity: float) -> tuple[float, float, float]:
    """(wavelength, e, r0) [m] as the test computes them (contact over the knife edge)."""
    e = GAUGE / 2 - geometry.left.rail_y_offset
    radius = geometry.rigid(0.0).left.rolling_radius
    return 2 * np.pi * np.sqrt(radius * e / conicity), e, radius


# -- 1. Klingel ------------------------------------------------------------------------------
def klingel(plt) -> dict:
    speed = 2.0
    rows = []
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=False)
    for ax, conicity in zip(axes, (0.05, 0.1), strict=True):
        geometry = cone_geometry(conicity)
        wavelength, e, radius = _klingel_wavelength(geometry, conicity)
        sim = Simulation(
            single_axle(AXLE_SOLID),
            TrackLayout([Tangent(200.0)]),
            Irregularity.none(300.0),
            speed=speed,
            duration=2.2 * wavelength / speed,
            start=20.0,
            geometry=geometry,
            solver=SolverSpec(output_rate=500.0),
        )
        state = sim.equilibrium(fixed={1: 0.5e-3, 5: 0.0})
        data = sim.run(initial_state=state)
        t = data["time"].values
        y = data["axle_lateral_displacement"][:, 0].values
        crossings = zero_crossings(t, y)
        measured = speed * (2 * np.diff(crossings)).mean()
        error = measured / wavelength - 1
        peaks = np.abs(y[find_peaks(np.abs(y))[0]])
        rows.append(
            {
                "conicity": conicity,
                "e": e,
                "r0": radius,
                "wavelength": wavelength,
                "measured": measured,
                "error": error,
                "half_periods": len(crossings) - 1,
                "amplitude_ratio": peaks[-1] / peaks[0] if peaks.size > 1 else np.nan,
                "status": data.attrs["status"],
                "ok": data.attrs["status"] == "ok" and abs(error) < 0.02,
            }
        )
        ax.plot(speed * t, 1e3 * y, color="tab:blue", label="simulated y")
        for k in range(3):
            ax.axvline(k * wavelength, color="0.6", lw=0.8, ls=":")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel("axle lateral y [mm] (+ left)")
        ax.set_title(
            f"λ = {conicity}: Klingel L = {wavelength:.3f} m (dotted), measured {measured:.3f} m"
            f" ({100 * error:+.2f} %)"
        )
        secondary = ax.secondary_xaxis("top", functions=(lambda s: s / speed, lambda t: t * speed))
        secondary.set_xlabel("time [s]")
    axes[-1].set_xlabel("distance travelled [m] (V = 2 m/s)")
    fig.suptitle("Free solid wheelset, cones on knife-edge rails, released 0.5 mm off centre")
    fig.tight_layout()
    _save(fig, "vehicle_klingel.png")
    plt.close(fig)
    wheel_load = float(single_axle(AXLE_SOLID).body_mass[0]) * GRAVITY / 2
    return {"rows": rows, "speed": speed, "wheel_load": wheel_load}


# -- 2. pure rolling in a curve --------------------------------------------------------------
def pure_rolling(plt) -> dict:
    conicity, curve_radius, speed = 0.1, 1000.0, 2.0
    geometry = cone_geometry(conicity)
    _, e, rolling_radius = _klingel_wavelength(geometry, conicity)
    target = -2.0 * e * rolling_radius / curve_radius  # r_L - r_R for (R - e)/(R + e)
    y_grid = np.linspace(-0.006, 0.0, 121)
    sweep = geometry.sweep(y_grid)
    expected = -float(np.interp(target, sweep.delta_r, y_grid))
    linear = rolling_radius * e / (conicity * curve_radius)
    tangent_length = 25.0
    damping = 2e4  # [N s/m and N m s/rad], as in the test
    model = single_axle(AXLE_SOLID, damping_to_ground=damping)
    sim = Simulation(
        model,
        TrackLayout([Tangent(tangent_length), Curve(curve_radius, 400.0, "left")]),
        Irregularity.none(500.0),
        speed=speed,
        duration=60.0,
        start=20.0,
        geometry=geometry,
        solver=SolverSpec(output_rate=20.0),
    )
    data = sim.run()
    t = data["time"].values
    y = data["axle_lateral_displacement"][:, 0].values
    final = y[-20:]
    settled_mean = -float(final.mean())
    error = settled_mean / expected - 1
    spread = float(np.ptp(final))
    ok = (
        data.attrs["status"] == "ok"
        and spread < 0.03 * expected
        and abs(error) < 0.01
        and abs(expected / linear - 1) < 0.08
    )
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, 1e3 * y, label="simulated y (solid axle, yaw spring + lateral damper to ground)")
    ax.axhline(
        -1e3 * expected,
        color="tab:green",
        ls="--",
        label=f"pure rolling on the rigid Δr(y): {-1e3 * expected:.3f} mm",
    )
    ax.axhline(
        -1e3 * linear, color="tab:red", ls=":", label=f"linear r0 e/(λR): {-1e3 * linear:.3f} mm"
    )
    ax.axvline((tangent_length - 20.0) / speed, color="0.5", lw=0.8)
    ax.text((tangent_length - 20.0) / speed, -0.5, " curve entry", color="0.4", va="center")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("axle lateral y [mm] (+ left, towards the inner rail)")
    ax.set_title(
        f"Solid axle, λ = {conicity}, left curve R = {curve_radius:.0f} m, V = {speed} m/s"
    )
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    _save(fig, "vehicle_pure_rolling.png")
    plt.close(fig)
    return {
        "expected": expected,
        "linear": linear,
        "settled": settled_mean,
        "error": error,
        "spread": spread,
        "linear_error": expected / linear - 1,
        "effective_conicity": conicity * linear / expected,
        "conicity": conicity,
        "yaw_stiffness": float(model.element_stiffness[0, 2]),
        "damping": damping,
        "centripetal": speed**2 / curve_radius,
        "ok": ok,
        "status": data.attrs["status"],
    }


# -- 3. solid vs IRW released off centre -----------------------------------------------------
def solid_vs_irw(plt) -> dict:
    conicity, speed, offset = 0.1, 2.0, 2e-3
    geometry = cone_geometry(conicity)
    wavelength, _, _ = _klingel_wavelength(geometry, conicity)
    half_period = 0.5 * wavelength / speed
    runs = {}
    for axle_type, label in ((AXLE_SOLID, "solid"), (AXLE_IRW, "irw")):
        sim = Simulation(
            single_axle(axle_type),
            TrackLayout([Tangent(200.0)]),
            Irregularity.none(300.0),
            speed=speed,
            duration=20.0,
            start=20.0,
            geometry=geometry,
            solver=SolverSpec(output_rate=20.0),
        )
        state = sim.equilibrium(fixed={1: offset, 5: 0.0})
        data = sim.run(initial_state=state)
        runs[label] = (data["time"].values, data["axle_lateral_displacement"][:, 0].values)
    t, solid = runs["solid"]
    t_irw, irw = runs["irw"]
    out = {
        "half_period": half_period,
        "solid_min_half": float(solid[t <= half_period].min()),
        "irw_min": float(irw.min()),
        "irw_min_half": float(irw[t_irw <= half_period].min()),
        "irw_final": float(irw[-1]),
        "offset": offset,
    }
    # as tests/sim/test_wheelset.py: within half a Klingel period the IRW axle does not cross
    # the centre (no kinematic self-centring); later it may yaw away (the negative
    # gravitational yaw stiffness of coned wheels, shown since the contact is yaw-aware)
    out["ok"] = (
        out["solid_min_half"] < 0.0
        and t_irw[-1] > half_period
        and bool(np.all(irw[t_irw <= half_period] > 0.0))
        and out["irw_min_half"] > 0.25 * offset
    )
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, 1e3 * solid, label="solid axle")
    ax.plot(t_irw, 1e3 * irw, label="IRW axle")
    ax.axvline(half_period, color="0.5", lw=0.8, ls=":")
    ax.text(half_period, 1e3 * offset, " half a Klingel period", color="0.4", va="top")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("axle lateral y [mm] (+ left)")
    ax.set_title(
        f"Single axle released {1e3 * offset:.0f} mm off centre, λ = {conicity},"
        f" V = {speed} m/s, tangent"
    )
    ax.legend()
    fig.tight_layout()
    _save(fig, "vehicle_solid_vs_irw.png")
    plt.close(fig)
    return out


# -- 4. static equilibrium -------------------------------------------------------------------
def equilibrium() -> list[dict]:
    rows = []
    for vehicle in ("tram35", "module-a"):
        params = load_vehicle(vehicle)
        for load in ("tare", "full"):
            sim = _simulation("curve", f"vehicle.name={vehicle}", f"vehicle.load={load}")
            state = sim.equilibrium()
            dstate, diagnostics, status = sim.evaluate(state)
            wheel_loads = diagnostics[:, D_FZ]
            weight = params.total_mass(load) * GRAVITY
            bogie_loads = wheel_loads.reshape(-1, 4).sum(axis=1)
            split = np.array(params.bogie_loads(load))
            nb = sim.vehicle.n_bodies
            row = {
                "vehicle": vehicle,
                "load": load,
                "weight": weight,
                "wheel_sum": float(wheel_loads.sum()),
                "error": float(wheel_loads.sum() / weight - 1),
                "bogie": bogie_loads,
                "split": split,
                "bogie_dev": bogie_loads / split - 1,
                "symmetry": float(np.max(np.abs(bogie_loads / bogie_loads[::-1] - 1))),
                "mean_axle": float(wheel_loads.mean() * 2),
                "mean_axle_params": params.mean_axle_load(load),
                "max_accel": float(np.abs(dstate[6 * nb : 12 * nb]).max()),
                "status": status,
            }
            row["ok"] = (
                status == 0
                and abs(row["error"]) < 1e-3
                and np.all(np.abs(row["bogie_dev"]) < 0.06)
                and row["symmetry"] < 1e-4
                and abs(row["mean_axle"] / row["mean_axle_params"] - 1) < 1e-3
                and row["max_accel"] < 2e-2
            )
            rows.append(row)
    return rows


# -- 5. convergence (and the curve runs of section 6) ----------------------------------------
def convergence() -> tuple[list[dict], dict]:
    """Default step and half of it on `curve` (tram35), recorded at 1/step: both sample the
    same instants. Returns the table rows and the default-step datasets (for section 6)."""
    rows, curve_runs = [], {}
    for mode in MODES:
        # RK4, the reference integrator: the default ros2's accuracy (energies within 0.2 %,
        # impact peaks damped) is measured against it in docs/performance.md
        sim = _simulation("curve", f"drive.mode={mode}", "solver.method=rk4")
        dt = sim.solver.time_step or auto_time_step(sim.speed, "rk4")
        result = {"mode": mode, "dt": dt}
        histories = {}
        for factor in (1.0, 0.5):
            data = _simulation(
                "curve",
                f"drive.mode={mode}",
                "solver.method=rk4",
                f"solver.time_step={dt * factor}",
                f"solver.output_rate={1 / dt}",
            ).run()
            key = "coarse" if factor == 1.0 else "fine"
            result[key] = {
                "energy": _bogie_energy(data),
                "peak": float(np.abs(data["lateral_force"].sel(wheel=list(B1_WHEELS))).max()),
                "status": data.attrs["status"],
                "wall": data.attrs["wall_time_s"],
            }
            histories[key] = data
            if factor == 1.0:
                curve_runs[mode] = data
        result["energy_change"] = result["fine"]["energy"] / result["coarse"]["energy"] - 1
        result["peak_change"] = result["fine"]["peak"] / result["coarse"]["peak"] - 1
        coarse, fine = histories["coarse"], histories["fine"]
        if coarse.sizes["time"] == fine.sizes["time"] and np.allclose(
            coarse["time"].values, fine["time"].values, rtol=0.0, atol=1e-9
        ):
            for variable in ("longitudinal_force", "lateral_force"):
                a = coarse[variable].sel(wheel=list(B1_WHEELS)).values
                b = fine[variable].sel(wheel=list(B1_WHEELS)).values
                worst = np.unravel_index(np.argmax(np.abs(a - b)), a.shape)
                result[variable] = (
                    float(np.abs(a - b).max()),
                    float(coarse["time"].values[worst[0]]),
                    B1_WHEELS[worst[1]],
                )
        result["ok"] = (
            result["coarse"]["status"] == result["fine"]["status"] == "ok"
            and abs(result["energy_change"]) < 0.01
            and abs(result["peak_change"]) < 0.01
        )
        rows.append(result)
    return rows, curve_runs


# -- 6. the paper's section 2 ------------------------------------------------------------------
def _four_wheels(
    plt,
    runs: dict,
    variable: str,
    scale: float,
    ylabel: str,
    title: str,
    name: str,
    band: tuple[float, float] | None = None,
) -> None:
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True, sharey=True)
    for ax, mode in zip(axes, MODES, strict=True):
        data = runs[mode]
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
        if band is not None:
            for level in band:
                ax.axhline(level / scale, color="0.6", lw=0.7, ls=":")
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_ylabel(ylabel)
        ax.set_title(f"({'ab'[MODES.index(mode)]}) {MODE_TEXT[mode]}")
    axes[-1].set_xlabel("time [s]")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="lower center",
        ncol=4,
        fontsize=9,
        title="wheel (bogie B1, axle A1 leading / A2 trailing, L left / R right)",
        title_fontsize=9,
    )
    fig.suptitle(title)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    _save(fig, name)
    plt.close(fig)


def curve_section(plt, runs: dict) -> dict:
    title = "tram35, bogie B1, left curve R = 100 m, 25 km/h, no transition"
    _four_wheels(
        plt,
        runs,
        "longitudinal_force",
        1e3,
        "longitudinal force [kN]",
        title + " (cf. paper Fig. 4)",
        "vehicle_curve_longitudinal.png",
    )
    _four_wheels(
        plt,
        runs,
        "lateral_force",
        1e3,
        "lateral force [kN] (+ left)",
        title,
        "vehicle_curve_lateral.png",
    )
    steady = {}
    for mode in MODES:
        window = runs[mode].sel(time=slice(*STEADY))
        steady[mode] = {
            wheel: (
                float(window["longitudinal_force"].sel(wheel=wheel).mean()),
                float(window["lateral_force"].sel(wheel=wheel).mean()),
                float(window["vertical_force"].sel(wheel=wheel).mean()),
                float(window["frictional_power"].sel(wheel=wheel).mean()),
            )
            for wheel in B1_WHEELS
        }
    energy = {mode: _bogie_energy(runs[mode]) for mode in MODES}
    preset = load_scenario("curve")
    # the oscillation of the front outer wheel's lateral force after the flange impact
    ringing = {}
    for mode in MODES:
        force = runs[mode]["lateral_force"].sel(wheel="B1A1R")
        burst = force.sel(time=slice(0.9, 1.4)).values
        rate = 1.0 / float(np.median(np.diff(runs[mode]["time"].values)))
        # minus a cubic trend (the quasi-static rise of the force), Hann-windowed
        samples = np.arange(burst.size)
        ringing_part = burst - np.polyval(np.polyfit(samples, burst, 3), samples)
        spectrum = np.abs(np.fft.rfft(ringing_part * np.hanning(burst.size)))
        frequency = np.fft.rfftfreq(burst.size, 1.0 / rate)
        ringing[mode] = {
            "frequency": float(frequency[1:][np.argmax(spectrum[1:])]),
            "ptp": [
                float(np.ptp(force.sel(time=slice(a, a + 0.1)).values)) for a in (0.9, 1.4, 1.9)
            ],
        }
    # the test's check (test_paper_section_2_curve_longitudinal_forces) runs module-a
    module = {}
    for mode in MODES:
        data = _simulation("curve", "vehicle.name=module-a", f"drive.mode={mode}").run()
        module[mode] = float(np.abs(data.sel(time=slice(5.0, None))["longitudinal_force"]).max())
    tram_late = {
        mode: float(
            np.abs(
                runs[mode]
                .sel(time=slice(5.0, None))["longitudinal_force"]
                .sel(wheel=list(B1_WHEELS))
            ).max()
        )
        for mode in MODES
    }
    return {
        "steady": steady,
        "energy": energy,
        "ringing": ringing,
        # the first axle starts `approach` metres before the curve (scenarios.build)
        "entry": preset.track.approach / preset.speed,
        "module_peak_fx": module,
        "tram_peak_fx": tram_late,
        "ok": module["solid"] > 5000.0 and module["irw"] < 0.1 * module["solid"],
        "status": {mode: runs[mode].attrs["status"] for mode in MODES},
    }


def _count_peaks(t: np.ndarray, force: np.ndarray) -> int:
    rate = 1.0 / np.median(np.diff(t))
    distance = max(1, int(round(PEAK_SEPARATION * rate)))
    return len(find_peaks(np.abs(force), height=PEAK_LEVEL, distance=distance)[0])


def tangent_section(plt) -> dict:
    runs = {mode: _simulation("tangent", f"drive.mode={mode}").run() for mode in MODES}
    title = "tram35, bogie B1, tangent track, 40 km/h, ERRI B176 high"
    _four_wheels(
        plt,
        runs,
        "lateral_force",
        1e3,
        "lateral force [kN] (+ left)",
        title + " (cf. paper Fig. 2)",
        "vehicle_tangent_lateral.png",
        band=(-FLANGE_PROXY, FLANGE_PROXY),
    )
    _four_wheels(
        plt,
        runs,
        "frictional_power",
        1.0,
        "frictional power [W]",
        title + " (cf. paper Fig. 3)",
        "vehicle_tangent_power.png",
    )
    out = {"energy": {}, "flange_time": {}, "peaks": {}, "max_fy": {}, "status": {}}
    for mode in MODES:
        data = runs[mode]
        t = data["time"].values
        lateral = data["lateral_force"].sel(wheel=list(B1_WHEELS)).values
        out["energy"][mode] = _bogie_energy(data)
        out["flange_time"][mode] = float((np.abs(lateral) > FLANGE_PROXY).mean())
        out["peaks"][mode] = sum(_count_peaks(t, lateral[:, k]) for k in range(4))
        out["max_fy"][mode] = float(np.abs(lateral).max())
        out["status"][mode] = data.attrs["status"]
        out.setdefault("rate", data.attrs["output_rate_hz"])
    out["ensemble"] = _tangent_ensemble(runs)
    ens = out["ensemble"]
    # the criteria of test_paper_section_2_tangent_irw_dissipates_more, on the ensemble (one
    # seed decides nothing: the per-seed ratio spans a factor of ten)
    out["ok"] = (
        all(s == "ok" for s in out["status"].values())
        and ens["all_ok"]
        and ens["energy"].value > 1.2
        and ens["energy"].ci90[0] > 1.0
        and ens["flange"].ci90[0] > 1.0
    )
    return out


def _tangent_ensemble(seed_one_runs: dict) -> dict:
    """B1's frictional energy and flange-time share over irregularity seeds 1-10 (the
    reproduction's ensemble), solid and IRW; seed 1 is the figures' runs."""
    from tramdyn.analysis.ensemble import DEFAULT_SEEDS, ensemble_ratio

    seeds = list(range(1, DEFAULT_SEEDS + 1))
    energy = {mode: [] for mode in MODES}
    flange = {mode: [] for mode in MODES}
    all_ok = True
    for seed in seeds:
        for mode in MODES:
            data = seed_one_runs[mode] if seed == 1 else _simulation(
                "tangent", f"drive.mode={mode}", f"track.irregularity.seed={seed}").run()
            all_ok &= data.attrs["status"] == "ok"
            energy[mode].append(_bogie_energy(data))
            lateral = data["lateral_force"].sel(wheel=list(B1_WHEELS)).values
            flange[mode].append(float((np.abs(lateral) > FLANGE_PROXY).mean()))
    return {
        "seeds": seeds,
        "all_ok": all_ok,
        "energy": ensemble_ratio(energy["irw"], energy["solid"], seeds),
        "flange": ensemble_ratio(flange["irw"], flange["solid"], seeds),
        "mean_energy": {mode: float(np.mean(energy[mode])) for mode in MODES},
        "irw_less": sum(i < s for i, s in zip(energy["irw"], energy["solid"], strict=True)),
    }


#: (force, displacement) tolerances of the mirror check per integrator, as in
#: tests/sim/test_engine.py::test_left_and_right_curves_mirror_each_other (the reasons there):
#: fixed steps show the model's symmetry to round-off; the error-controlled default takes
#: different steps on the two sides, so it mirrors to its step error
MIRROR_TOLERANCES = {"ros2": (1e-3, 1e-7), "ros2-adaptive": (3e-2, 2e-6)}


def mirror() -> dict:
    return {method: _mirror(method, *tolerances)
            for method, tolerances in MIRROR_TOLERANCES.items()}


def _mirror(method: str, force_tolerance: float, displacement_tolerance: float) -> dict:
    runs = {
        direction: _simulation(
            "curve",
            "vehicle.name=module-a",
            "drive.mode=solid",
            "duration=3.0",
            f"track.curve.direction={direction}",
            f"solver.method={method}",
        ).run()
        for direction in ("left", "right")
    }
    left, right = runs["left"], runs["right"]
    rows = []
    worst_ratio = 0.0
    for axle in ("B1A1", "B1A2"):
        for a, b in ((axle + "L", axle + "R"), (axle + "R", axle + "L")):
            fy_l = left["lateral_force"].sel(wheel=a).values
            fy_r = right["lateral_force"].sel(wheel=b).values
            fx_l = left["longitudinal_force"].sel(wheel=a).values
            fx_r = right["longitudinal_force"].sel(wheel=b).values
            fy_scale = float(np.abs(fy_l).max())
            fx_scale = max(float(np.abs(fx_l).max()), 1.0)
            row = {
                "pair": (a, b),
                "fy_sum": float(np.abs(fy_l + fy_r).max()),
                "fy_scale": fy_scale,
                "fx_diff": float(np.abs(fx_l - fx_r).max()),
                "fx_scale": fx_scale,
            }
            worst_ratio = max(worst_ratio, row["fy_sum"] / fy_scale, row["fx_diff"] / fx_scale)
            rows.append(row)
    y_diff = float(
        np.abs(
            left["axle_lateral_displacement"].values + right["axle_lateral_displacement"].values
        ).max()
    )
    energy = (_bogie_energy(left), _bogie_energy(right))
    energy_dev = energy[1] / energy[0] - 1
    return {
        "rows": rows,
        "y_diff": y_diff,
        "energy": energy,
        "energy_dev": energy_dev,
        "worst_ratio": worst_ratio,
        "steps": (left.attrs["n_steps"], right.attrs["n_steps"]),
        "tolerances": (force_tolerance, displacement_tolerance),
        "ok": left.attrs["status"] == right.attrs["status"] == "ok"
        and worst_ratio < force_tolerance
        and y_diff < displacement_tolerance
        and abs(energy_dev) < 1e-4,
    }


# -- 7. speed ---------------------------------------------------------------------------------
COLD_START = """
import json, time
t0 = time.perf_counter()
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
t1 = time.perf_counter()
sim = build_simulation(load_scenario("curve", ["vehicle.name=module-a", "duration=0.1"]))
t2 = time.perf_counter()
data = sim.run()
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "build": t2 - t1, "run": t3 - t2,
                  "setup": data.attrs["setup_time_s"], "compile": data.attrs["compile_time_s"],
                  "wall": data.attrs["wall_time_s"]}))
"""


def cold_start() -> dict:
    """Compile times from an empty numba cache, in a fresh process (about 30 s)."""
    import json
    import subprocess
    import tempfile

    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        done = subprocess.run(
            [sys.executable, "-c", COLD_START],
            env=env,
            capture_output=True,
            text=True,
            check=True,
            timeout=600,
        )
    return json.loads(done.stdout.strip().splitlines()[-1])


def speed() -> dict:
    load = os.getloadavg()
    rows = [
        measure("curve", vehicle, mode, 10.0)
        for vehicle in ("module-a", "tram35")
        for mode in MODES
    ]
    return {"rows": rows, "machine": machine_summary(), "load": load, "cold": cold_start()}


# -- page -------------------------------------------------------------------------------------
def _page(r: dict) -> str:
    L = []  # noqa: N806 (the page's lines)
    add = L.append
    add("# Vehicle model and simulation engine: validation")
    add("")
    add(
        "Generated by `docs/validation/make_vehicle_figures.py` (do not edit by hand): every "
        "number below comes from the runs of that script. Sign convention (paper and "
        "DESIGN.md): track frame x forward, **y and lateral forces positive to the left**; a "
        "left curve turns towards +y. Wheels are labelled as in the results, `B1A1L` = bogie 1, "
        "leading axle, left wheel. The tolerances are those of the tests named in each section "
        "(tests/sim/test_wheelset.py, tests/sim/test_engine.py)."
    )
    add("")

    # 1
    k = r["klingel"]
    add("## 1. Klingel wavelength of a free solid wheelset")
    add("")
    add(
        f"A wheelset on its own ({k['wheel_load'] / 1e3:.0f} kN per wheel, no suspension), "
        "purely conical wheels on "
        "knife-edge rails (contact angle = cone angle on both sides, so no gravitational "
        f"stiffness), V = {k['speed']} m/s, released 0.5 mm off centre with no yaw from the "
        "static equilibrium. **Compared:** the wavelength measured from the zero crossings of "
        "y(t) (mean period × V) with Klingel's L = 2π sqrt(r0 e / λ), where e is the lateral "
        "semi-distance of the contacts (half gauge plus the crown offset of the knife edge) and "
        "r0 the centred rolling radius over the edge. **Tolerance:** 2 % "
        "(`test_free_solid_wheelset_oscillates_at_klingel_wavelength`)."
    )
    add("")
    add(
        "| λ | r0 [m] | e [m] | Klingel L [m] | measured [m] | error | half periods used |"
        " last/first amplitude | check |"
    )
    add("|---|---|---|---|---|---|---|---|---|")
    for row in k["rows"]:
        add(
            f"| {row['conicity']} | {row['r0']:.5f} | {row['e']:.5f} | {row['wavelength']:.3f} |"
            f" {row['measured']:.3f} | {100 * row['error']:+.2f} % | {row['half_periods']} |"
            f" {row['amplitude_ratio']:.3f} | {_check(row['ok'])} |"
        )
    add("")
    add("![Klingel](vehicle_klingel.png)")
    add("")

    # 2
    p = r["pure_rolling"]
    add("## 2. Pure rolling offset of a solid axle in a curve")
    add("")
    add(
        "Same cones, λ = 0.1, left curve R = 1000 m without transition, V = 2 m/s, 60 s. The "
        f"axle has a yaw spring-damper ({p['yaw_stiffness'] / 1e6:.0f} MN m/rad, "
        f"{p['damping'] / 1e3:.0f} kN m s/rad) and a lateral damper "
        f"({p['damping'] / 1e3:.0f} kN s/m) to a frame that follows the track: they damp the "
        "kinematic oscillation and "
        "carry no force in steady pure rolling. **Compared:** the mean offset of the last 20 "
        "samples (1 s) with the offset at which the rigid rolling-radius difference of the "
        "contact geometry is r_L − r_R = −2 e r0 / R (pure rolling, (R − e)/(R + e)), and the "
        "linear estimate r0 e / (λ R). **Tolerances** "
        "(`test_solid_wheelset_settles_at_the_pure_rolling_offset_in_a_curve`): settled "
        "(peak-to-peak of the last second < 3 % of the offset), mean within 1 % of the "
        "rigid-Δr offset, rigid-Δr and linear offsets within 8 % of each other."
    )
    add("")
    add("| quantity | value |")
    add("|---|---|")
    add(f"| offset from the rigid Δr(y) (towards the outer rail) | {1e3 * p['expected']:.4f} mm |")
    add(
        f"| linear r0 e/(λR) | {1e3 * p['linear']:.4f} mm "
        f"(rigid Δr is {100 * p['linear_error']:+.1f} % from it) |"
    )
    add(f"| simulated, mean of the last second | {1e3 * p['settled']:.4f} mm |")
    add(f"| error vs the rigid-Δr offset | {100 * p['error']:+.2f} % (tolerance 1 %) |")
    add(
        f"| peak-to-peak of the last second | {1e6 * p['spread']:.3f} µm "
        f"({100 * p['spread'] / p['expected']:.3f} % of the offset; tolerance 3 %) |"
    )
    add(f"| check | {_check(p['ok'])} |")
    add("")
    add(
        "The linear estimate is a few per cent off because the wheelset rolls on the cones, "
        "which shifts both contacts (effective conicity "
        f"{p['effective_conicity'] / p['conicity']:.3f} λ); the residual 'centrifugal' "
        f"acceleration V²/R = {p['centripetal']:.3f} m/s² needs a little lateral creep, so the "
        "settled offset is not exactly the kinematic one either."
    )
    add("")
    add("![pure rolling](vehicle_pure_rolling.png)")
    add("")

    # 3
    s = r["solid_vs_irw"]
    add("## 3. Solid axle vs IRW released off centre")
    add("")
    add(
        "Same cones, λ = 0.1, tangent, 2 m/s, both axles released 2 mm to the left, no yaw, "
        "20 s, no suspension. **Compared:** the solid axle is driven back through the centre by "
        "its longitudinal creep forces within half a Klingel period; the IRW axle has no such "
        "kinematic self-centring and only creeps back slowly (gravitational stiffness of the "
        "rolled cones). **Criteria** (`test_irw_wheelset_has_no_kinematic_self_centring`): "
        "solid min y over the first half period < 0; IRW y > 0 throughout; IRW min over the "
        "first half period > 25 % of the initial offset."
    )
    add("")
    add("| quantity | value |")
    add("|---|---|")
    add(f"| half a Klingel period | {s['half_period']:.3f} s |")
    add(f"| solid: min y in the first half period | {1e3 * s['solid_min_half']:+.3f} mm |")
    add(f"| IRW: min y in the first half period | {1e3 * s['irw_min_half']:+.3f} mm |")
    add(f"| IRW: min y over the run | {1e3 * s['irw_min']:+.3f} mm (it yaws away later:"
        " the negative gravitational yaw stiffness of coned wheels) |")
    add(f"| IRW: y at the end | {1e3 * s['irw_final']:+.3f} mm |")
    add(f"| check | {_check(s['ok'])} |")
    add("")
    add("![solid vs IRW](vehicle_solid_vs_irw.png)")
    add("")

    # 4
    add("## 4. Static equilibrium")
    add("")
    add(
        "The static equilibrium the runs start from (`Simulation.equilibrium()`, on the `curve` "
        "preset's start position on tangent track), evaluated once more with "
        "`Simulation.evaluate`. **Compared:** the vehicle weight (parameter-set total mass × g) "
        "with the sum of the vertical wheel forces; twice the mean wheel load with the "
        "parameter set's mean axle load; the bogie loads (sum of four wheels) with the "
        "parameter set's simple split (each A carbody on its bogie, each B carbody half on "
        "each neighbouring A). **Tolerances** (`test_static_equilibrium_carries_the_weight`): "
        "weight 0.1 %, mean axle load 0.1 %, bogie loads 6 % (the articulated chain is "
        "statically indeterminate: joint pitch stiffness and secondary spring pairs shift "
        "load), front/rear symmetry 1e-4, largest residual acceleration 2e-2 m/s²."
    )
    add("")
    add(
        "| vehicle | load | weight [kN] | Σ wheel loads [kN] | rel. error | mean axle load [kN] |"
        " bogie loads [kN] (front first) | simple split [kN] | deviation | max abs accel."
        " [m/s², rad/s²] |"
        " check |"
    )
    add("|---|---|---|---|---|---|---|---|---|---|---|")
    for row in r["equilibrium"]:
        add(
            f"| {row['vehicle']} | {row['load']} | {row['weight'] / 1e3:.3f} |"
            f" {row['wheel_sum'] / 1e3:.3f} | {row['error']:+.1e} |"
            f" {row['mean_axle'] / 1e3:.2f} (set: {row['mean_axle_params'] / 1e3:.2f}) |"
            f" {', '.join(f'{v / 1e3:.2f}' for v in row['bogie'])} |"
            f" {', '.join(f'{v / 1e3:.2f}' for v in row['split'])} |"
            f" {', '.join(f'{100 * v:+.1f} %' for v in row['bogie_dev'])} |"
            f" {row['max_accel']:.1e} | {_check(row['ok'])} |"
        )
    add("")

    # 5
    add("## 5. Convergence in the time step")
    add("")
    conv = r["convergence"]
    add(
        f"`curve` preset (tram35, full load, R 100 m left, 25 km/h, 10 s), fixed-step RK4 at the "
        f"automatic step ({1e3 * conv[0]['dt']:.4f} ms) and at half of it, both recorded at "
        f"{1 / conv[0]['dt']:.0f} Hz (= 1/step) so that they sample the same instants (at "
        "200 Hz the peak of the curve-entry transient would be a sampling lottery). "
        "**Compared:** frictional energy of bogie B1 (sum of its four wheels over the run) and "
        "the peak |lateral force| over the four B1 wheels. **Tolerance:** 1 % "
        "(`test_halving_the_step_changes_curve_results_by_under_one_percent`, which runs the "
        "solid-axle case; the IRW case is shown as well)."
    )
    add("")
    add(
        "| drive | E_B1 at dt [kJ] | E_B1 at dt/2 [kJ] | change | peak abs(Fy) at dt [kN] |"
        " at dt/2 [kN] | change | check |"
    )
    add("|---|---|---|---|---|---|---|---|")
    for row in conv:
        c, f = row["coarse"], row["fine"]
        add(
            f"| {row['mode']} | {c['energy'] / 1e3:.4f} | {f['energy'] / 1e3:.4f} |"
            f" {100 * row['energy_change']:+.3f} % | {c['peak'] / 1e3:.3f} |"
            f" {f['peak'] / 1e3:.3f} | {100 * row['peak_change']:+.3f} % | {_check(row['ok'])} |"
        )
    add("")
    add(
        "Not a test criterion, for information: the largest difference between the dt and dt/2 "
        "time histories at the same instant (B1 wheels, whole run):"
    )
    add("")
    for row in conv:
        parts = []
        for variable, label in (("longitudinal_force", "Fx"), ("lateral_force", "Fy")):
            if variable in row:
                value, when, wheel = row[variable]
                parts.append(f"{label} {value:.0f} N ({wheel}, t = {when:.3f} s)")
        add(f"- {row['mode']}: " + ("; ".join(parts) if parts else "instants differ"))
    add("")
    add(
        "These differences sit in short bursts (instants above), each followed by a lightly "
        "damped oscillation of a few hundred hertz whose phase differs between dt and dt/2; "
        "amplitudes, energies and peaks agree (table)."
    )
    add("")

    # 6
    cs = r["curve"]
    add("## 6. The paper's section 2, qualitatively (tram35, bogie B1)")
    add("")
    add("### 6a. Curve R 100 m, 25 km/h: solid axles vs IRW (paper Fig. 4)")
    add("")
    add(
        "The `curve` preset with `drive.mode=solid` and `irw` (the default-step runs of "
        "section 5). Paper: IRW longitudinal forces almost zero, solid-axle ones significant "
        "(opposite on the two wheels of an axle). Our B1A1 enters the curve at "
        f"{cs['entry']:.2f} s; "
        f"the steady-state values are means over {STEADY[0]:.0f}–{STEADY[1]:.0f} s."
    )
    add("")
    add("![curve longitudinal](vehicle_curve_longitudinal.png)")
    add("")
    add("![curve lateral](vehicle_curve_lateral.png)")
    add("")
    add(
        "| wheel | Fx solid [kN] | Fx IRW [kN] | Fy solid [kN] | Fy IRW [kN] | Fz solid [kN] |"
        " Fz IRW [kN] | P solid [W] | P IRW [W] |"
    )
    add("|---|---|---|---|---|---|---|---|---|")
    for wheel in B1_WHEELS:
        so, ir = cs["steady"]["solid"][wheel], cs["steady"]["irw"][wheel]
        add(
            f"| {wheel} | {so[0] / 1e3:+.2f} | {ir[0] / 1e3:+.3f} | {so[1] / 1e3:+.2f} |"
            f" {ir[1] / 1e3:+.2f} | {so[2] / 1e3:.2f} | {ir[2] / 1e3:.2f} | {so[3]:.0f} |"
            f" {ir[3]:.0f} |"
        )
    add("")
    e = cs["energy"]
    add(
        f"Frictional energy of B1 over the 10 s: solid {e['solid'] / 1e3:.2f} kJ, IRW "
        f"{e['irw'] / 1e3:.2f} kJ (ratio IRW/solid {e['irw'] / e['solid']:.2f})."
    )
    add("")
    st = cs["steady"]["solid"]
    lead = 0.5 * (abs(st["B1A1L"][0]) + abs(st["B1A1R"][0]))
    trail = 0.5 * (abs(st["B1A2L"][0]) + abs(st["B1A2R"][0]))
    add(
        f"Solid axles, steady state: mean abs(Fx) {trail / 1e3:.2f} kN on the trailing axle vs "
        f"{lead / 1e3:.2f} kN on the leading one, opposite on the two wheels of an axle (the "
        "paper, section 5: the longitudinal forces on the trailing axle are 'definitely "
        "higher'). The front outer wheel B1A1R carries the largest lateral force: "
        f"{st['B1A1R'][1] / 1e3:+.2f} kN with solid axles vs "
        f"{cs['steady']['irw']['B1A1R'][1] / 1e3:+.2f} kN with IRW (paper, section 2: higher "
        "with solid axles, from their counter-steering yaw moment)."
    )
    add("")
    rg = cs["ringing"]
    add(
        "At the flange impact on curve entry the front outer wheel's lateral force rings: "
        + "; ".join(
            f"{MODE_TEXT[mode]} {rg[mode]['frequency']:.0f} Hz, peak-to-peak "
            + ", ".join(f"{v / 1e3:.1f}" for v in rg[mode]["ptp"])
            + " kN over 0.9–1.0, 1.4–1.5, 1.9–2.0 s"
            for mode in MODES
        )
        + ". The contact's normal damping (docs/model.md, Contact) takes the ring out within a "
        "few cycles (before it, the ~160 Hz ring of the elastic contact still had 20 % of its "
        "peak-to-peak 0.5 s later)."
    )
    add("")
    mp, tp = cs["module_peak_fx"], cs["tram_peak_fx"]
    add(
        "Check (`test_paper_section_2_curve_longitudinal_forces`, run on **module-a**): peak "
        "|Fx| over all wheels after 5 s > 5 kN with solid axles and IRW < 10 % of that: "
        f"module-a solid {mp['solid'] / 1e3:.2f} kN, IRW {mp['irw'] / 1e3:.3f} kN "
        f"({100 * mp['irw'] / mp['solid']:.2f} %) — {_check(cs['ok'])}. The same on tram35 "
        f"B1: solid {tp['solid'] / 1e3:.2f} kN, IRW {tp['irw'] / 1e3:.3f} kN."
    )
    add("")

    tg = r["tangent"]
    add("### 6b. Tangent, 40 km/h, ERRI B176 high: solid axles vs IRW (paper Figs. 2, 3)")
    add("")
    add(
        "The `tangent` preset (band 3–150 m; figures and table: irregularity seed 1) with "
        "`drive.mode=solid` and "
        f"`irw`, recorded at {tg['rate']:.0f} Hz. Paper: the solid axles' self-centring avoids "
        "or limits flange contact, so the IRW bogie has more and higher lateral-force peaks and "
        "dissipates more energy (5.7 kJ vs 3.7 kJ). Flange-contact proxy: time fraction of the "
        f"four B1 wheel-samples with |Fy| > {FLANGE_PROXY / 1e3:.0f} kN (dotted lines); peaks: "
        f"local maxima of |Fy| above {PEAK_LEVEL / 1e3:.0f} kN per wheel, at least "
        f"{PEAK_SEPARATION} s apart, summed over the four wheels. **Criteria** "
        "(`test_paper_section_2_tangent_irw_dissipates_more`), on the ensemble of seeds "
        f"{tg['ensemble']['seeds'][0]}–{tg['ensemble']['seeds'][-1]} (one seed decides "
        "nothing): E_IRW / E_solid (ratio of the mean energies) > 1.2 with its 90 % bootstrap "
        "interval above 1, and the interval of the flange-time ratio above 1."
    )
    add("")
    add("![tangent lateral](vehicle_tangent_lateral.png)")
    add("")
    add("![tangent power](vehicle_tangent_power.png)")
    add("")
    add("| quantity | solid | IRW | IRW / solid |")
    add("|---|---|---|---|")
    te, tf, tk, tm = tg["energy"], tg["flange_time"], tg["peaks"], tg["max_fy"]
    add(
        f"| frictional energy B1, ours [kJ] | {te['solid'] / 1e3:.3f} | {te['irw'] / 1e3:.3f} |"
        f" {te['irw'] / te['solid']:.2f} |"
    )
    pe = PAPER_TANGENT_ENERGY
    add(
        f"| frictional energy per bogie, paper [kJ] | {pe['solid'] / 1e3:.1f} |"
        f" {pe['irw'] / 1e3:.1f} | {pe['irw'] / pe['solid']:.2f} |"
    )
    add(f"| ours / paper | {te['solid'] / pe['solid']:.2f} | {te['irw'] / pe['irw']:.2f} | |")
    ratio = tf["irw"] / tf["solid"] if tf["solid"] > 0 else float("inf")
    add(
        f"| time fraction abs(Fy) > {FLANGE_PROXY / 1e3:.0f} kN | {100 * tf['solid']:.2f} % |"
        f" {100 * tf['irw']:.2f} % | {ratio:.2f} |"
    )
    add(f"| peaks abs(Fy) > {PEAK_LEVEL / 1e3:.0f} kN (4 wheels) | {tk['solid']} | {tk['irw']} | |")
    add(
        f"| max abs(Fy) [kN] | {tm['solid'] / 1e3:.2f} | {tm['irw'] / 1e3:.2f} |"
        f" {tm['irw'] / tm['solid']:.2f} |"
    )
    ens = tg["ensemble"]
    seeds = f"seeds {ens['seeds'][0]}–{ens['seeds'][-1]}"
    add(
        f"| frictional energy B1, mean of {seeds} [kJ] | {ens['mean_energy']['solid'] / 1e3:.3f}"
        f" | {ens['mean_energy']['irw'] / 1e3:.3f} | {ens['energy'].value:.2f} "
        f"({ens['energy'].ci90[0]:.2f}–{ens['energy'].ci90[1]:.2f}) |"
    )
    add(
        f"| time fraction abs(Fy) > {FLANGE_PROXY / 1e3:.0f} kN, ratio of the means, {seeds} |"
        f" | | {ens['flange'].value:.2f} ({ens['flange'].ci90[0]:.2f}–"
        f"{ens['flange'].ci90[1]:.2f}) |"
    )
    add(f"| check ({seeds}) | {_check(tg['ok'])} | | |")
    add("")
    add(r["tangent_note"])
    add("")

    mirrors = r["mirror"]
    mi = mirrors["ros2"]
    add("### 6c. Left and right curves mirror each other")
    add("")
    add(
        "`curve` preset on module-a, solid axles, 3 s, `track.curve.direction=left` and "
        "`right`. **Compared:** lateral force of a wheel in the left curve with minus that of "
        "its mirror wheel (other side) in the right curve; longitudinal forces equal; axle "
        "lateral displacements opposite; B1 frictional energies equal. **Tolerances** "
        "(`test_left_and_right_curves_mirror_each_other`), with fixed steps (`ros2`, 0.5 ms: "
        "the same steps on both sides, so the model's symmetry to round-off): max "
        "abs(Fy_left + Fy_right) < 1e-3 × max abs(Fy_left), the same for Fx (difference, scale "
        "at least 1 N), displacements 1e-7 m, energy 1e-4. The table is that run."
    )
    add("")
    add(
        "| left-curve wheel | right-curve wheel | max abs(Fy_left + Fy_right) [N] |"
        " max abs(Fy_left) [N] | max abs(Fx_left − Fx_right) [N] | max abs(Fx_left) [N] |"
    )
    add("|---|---|---|---|---|---|")
    for row in mi["rows"]:
        add(
            f"| {row['pair'][0]} | {row['pair'][1]} | {row['fy_sum']:.3g} |"
            f" {row['fy_scale']:.0f} | {row['fx_diff']:.3g} | {row['fx_scale']:.0f} |"
        )
    add("")
    add(
        f"Axle lateral displacements: max abs(y_left + y_right) = {mi['y_diff']:.2e} m; B1 "
        f"energy left {mi['energy'][0]:.2f} J, right {mi['energy'][1]:.2f} J "
        f"({mi['energy_dev']:+.1e}) — {_check(mi['ok'])}."
    )
    add("")
    ad = mirrors["ros2-adaptive"]
    add(
        "With the error-controlled default (`ros2-adaptive`) round-off tips the step "
        f"controller differently on the two sides ({ad['steps'][0]} against {ad['steps'][1]} "
        "steps), so the two runs are two approximations of the flange impact, each within the "
        f"step error: forces {100 * ad['worst_ratio']:.2f} % of their peak apart (tolerance "
        f"{100 * ad['tolerances'][0]:.0f} %), displacements {ad['y_diff']:.2e} m (tolerance "
        f"{ad['tolerances'][1]:.0e} m), energy {ad['energy_dev']:+.1e} — {_check(ad['ok'])}."
    )
    add("")

    # 7
    sp = r["speed"]
    add("## 7. Speed")
    add("")
    add(
        f"Machine: {sp['machine']}; load average at the start of the benchmark "
        f"{sp['load'][0]:.2f} (the machine is shared, other processes ran at the same time, "
        "so these are lower bounds of the speed). One process, one core (the engine is "
        "single-threaded). `curve` preset, 10 s simulated, recorded at 200 Hz, measured "
        "with `bench/bench_engine.py`'s `measure`: wall time of the time stepping only; "
        "compile (or cache load) and the static equilibrium apart. **Targets** (issue 5): "
        "tram35 faster than real time, module-a at least 10× faster."
    )
    add("")
    add(
        "| vehicle | drive | steps | dt [ms] | wall [s] | simulated s / wall s | µs / step |"
        " compile or cache load [s] | equilibrium [s] | target |"
    )
    add("|---|---|---|---|---|---|---|---|---|---|")
    for row in sp["rows"]:
        target = 10.0 if row["vehicle"] == "module-a" else 1.0
        add(
            f"| {row['vehicle']} | {row['mode']} | {row['steps']} | {row['time_step_ms']:.4f} |"
            f" {row['wall_s']:.2f} | {row['realtime_factor']:.1f} | {row['us_per_step']:.1f} |"
            f" {row['compile_or_cache_load_s']:.3f} | {row['equilibrium_s']:.3f} |"
            f" ≥ {target:.0f}: {_check(row['realtime_factor'] >= target)} |"
        )
    add("")
    cold = sp["cold"]
    add(
        "Compile time from an empty numba cache (`NUMBA_CACHE_DIR` set to an empty folder, a "
        "fresh process, module-a, `curve`, 0.1 s): "
        f"import {cold['import']:.1f} s, building the simulation (contact-geometry tables "
        "and their kernels) "
        f"{cold['build']:.1f} s, `run()` {cold['run']:.1f} s of which the static equilibrium "
        f"(which first calls, hence compiles, the right-hand side) {cold['setup']:.1f} s and "
        f"the attribute `compile_time_s` (the time-step loop only) {cold['compile']:.1f} s. "
        "With the cache filled (the table above) all of that is a cache load of a fraction of "
        "a second. Note that on a cold cache `compile_time_s` does not include the right-hand "
        "side's compilation, which lands in `setup_time_s`."
    )
    add("")
    add(f"Script total run time: {r['total_time']:.0f} s.")
    add("")
    return "\n".join(L)


def _tangent_note(tg: dict) -> str:
    ens = tg["ensemble"]
    te, paper = ens["mean_energy"], PAPER_TANGENT_ENERGY
    ours_ratio, paper_ratio = ens["energy"].value, paper["irw"] / paper["solid"]
    factor = (paper["solid"] + paper["irw"]) / (te["solid"] + te["irw"])
    order = (
        "more than the solid axles, as in the paper"
        if ours_ratio > 1
        else ("**less** than the solid axles, opposite to the paper")
    )
    seed_one = tg["energy"]["irw"] / tg["energy"]["solid"]
    return (
        f"Over seeds {ens['seeds'][0]}–{ens['seeds'][-1]} our IRW bogie dissipates "
        f"{ours_ratio:.2f}× the solid-axle bogie's energy ({order}; paper {paper_ratio:.2f}× on "
        f"its one sample); on {ens['irw_less']} of the {len(ens['seeds'])} seeds it dissipates "
        f"less ({'seed 1 among them' if seed_one < 1 else 'not seed 1'}: {seed_one:.2f}×): "
        "the IRW bogie reaches the flanges in long "
        "bouts on some tracks and hardly at all on others. Our mean absolute level is far "
        "below the paper's: "
        f"{100 * te['solid'] / paper['solid']:.1f} % of it with solid axles, "
        f"{100 * te['irw'] / paper['irw']:.1f} % with IRW, and our lateral forces peak at "
        f"{tg['max_fy']['irw'] / 1e3:.1f} kN. It was not expected to match closely: the "
        "irregularity sample (ERRI B176 'high' realised with our seed and band), the tram wheel "
        "and grooved rail profiles, the friction coefficient and the suspension data are our "
        "own assumptions (the paper does not give them), and frictional energy on tangent track "
        "grows steeply with flange contact, which is rare in our runs. Still, a factor of "
        f"{factor:.0f} is large; whether the irregularity amplitudes or the creep forces at "
        "small creepage account for it is an open point. Only the comparison between the two "
        "running gears on the same track is meaningful here."
    )


def main() -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    start = time.perf_counter()
    results = {}
    for name, call in (
        ("klingel", lambda: klingel(plt)),
        ("pure_rolling", lambda: pure_rolling(plt)),
        ("solid_vs_irw", lambda: solid_vs_irw(plt)),
        ("equilibrium", equilibrium),
    ):
        t0 = time.perf_counter()
        results[name] = call()
        print(f"[{name}] {time.perf_counter() - t0:.1f} s", flush=True)
    t0 = time.perf_counter()
    results["convergence"], curve_runs = convergence()
    print(f"[convergence] {time.perf_counter() - t0:.1f} s", flush=True)
    for name, call in (
        ("curve", lambda: curve_section(plt, curve_runs)),
        ("tangent", lambda: tangent_section(plt)),
        ("mirror", mirror),
        ("speed", speed),
    ):
        t0 = time.perf_counter()
        results[name] = call()
        print(f"[{name}] {time.perf_counter() - t0:.1f} s", flush=True)
    results["tangent_note"] = _tangent_note(results["tangent"])
    results["total_time"] = time.perf_counter() - start
    page = _page(results)
    write_text_atomic(HERE / "vehicle.md", page)
    print(page)
    print(f"[python {platform.python_version()}] total {results['total_time']:.1f} s")


if __name__ == "__main__":
    main()
