"""Reproduction of Barbera et al. (2014): the runs behind each figure, and the headline numbers.

:func:`reproduce` runs the scenarios of the requested figures (in parallel, skipping runs whose
inputs have not changed), writes one NetCDF run file per scenario under ``DIR/runs``, the
paper-like figures (:mod:`tramdyn.analysis.figures`) and ``DIR/summary.json`` /
``DIR/summary.md``: every number the paper states, ours beside it, with the ratio.

A run is skipped when its run file exists, finished with status ``ok`` and carries in its
attribute ``input_hash`` the hash of the same inputs: the resolved scenario, the vehicle
parameter tree, the drive parameter set and the tramdyn version.
"""

from __future__ import annotations

import functools
import hashlib
import json
import math
import os
import time
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tramdyn.errors import InputError
from tramdyn.sim import results

# -- the runs ----------------------------------------------------------------------------------

#: Fig. 5 sweep: curve radii [m] and the lateral acceleration they are run at [m/s^2]
STEADY_RADII = (25.0, 50.0, 75.0, 100.0, 150.0, 200.0, 250.0, 300.0)
STEADY_ACCELERATION = 0.5
STEADY_DURATION = 8.0  # [s] simulated per radius
STEADY_WINDOW = 2.0  # [s] the steady-state values are means over the last STEADY_WINDOW
STEADY_APPROACH = 2.0  # [m] tangent before the curve: the bogie is in it after about 1 s
MODES = ("solid", "irw")


@dataclass(frozen=True)
class RunSpec:
    """One simulation: a preset with overrides; ``name`` is the run file's stem."""

    name: str
    preset: str
    overrides: tuple[str, ...] = ()


def steady_run_name(mode: str, radius: float) -> str:
    return f"steady-{mode}-R{radius:03.0f}"


def _steady_runs() -> list[RunSpec]:
    runs = []
    for mode in MODES:
        for radius in STEADY_RADII:
            speed = math.sqrt(STEADY_ACCELERATION * radius)
            # long enough that the whole vehicle stays in the curve to the end
            length = max(200.0, speed * STEADY_DURATION + 60.0)
            runs.append(
                RunSpec(
                    steady_run_name(mode, radius),
                    "curve",
                    (
                        f"drive.mode={mode}",
                        f"track.curve.radius={radius}",
                        f"track.curve.length={length}",
                        f"track.approach={STEADY_APPROACH}",
                        f"speed={speed!r}",
                        f"duration={STEADY_DURATION}",
                    ),
                )
            )
    return runs


RUNS: dict[str, RunSpec] = {
    run.name: run
    for run in [
        *(RunSpec(f"tangent-{m}", "tangent", (f"drive.mode={m}",)) for m in MODES),
        *(RunSpec(f"curve-{m}", "curve", (f"drive.mode={m}",)) for m in MODES),
        *_steady_runs(),
        RunSpec("entrance", "entrance"),
        RunSpec("exit", "exit"),
        RunSpec("edcs-tare", "edcs"),
        *(
            RunSpec(f"edcs-full-{m}", "edcs", ("vehicle.load=full", f"drive.mode={m}"))
            for m in ("edcs", "solid", "irw")
        ),
        RunSpec("edcs-braking", "edcs-braking"),
    ]
}

#: figure -> the runs it is drawn from (figs. 1, 6 and 7 are sketches and block diagrams)
FIGURES: dict[str, tuple[str, ...]] = {
    "fig2": ("tangent-solid", "tangent-irw"),
    "fig3": ("tangent-solid", "tangent-irw"),
    "fig4": ("curve-solid", "curve-irw"),
    "fig5": tuple(steady_run_name(m, r) for m in MODES for r in STEADY_RADII),
    "fig8": ("entrance",),
    "fig9": ("exit",),
    "fig10": ("edcs-tare",),
    "fig11": ("edcs-full-edcs", "edcs-full-solid", "edcs-full-irw"),
    "fig12": ("edcs-full-edcs", "edcs-full-solid", "edcs-full-irw"),
    "fig13": ("edcs-braking",),
}


def figure_names(names: Iterable[str] | None) -> list[str]:
    """The figures of ``names`` in paper order; ``all`` (or nothing) means every figure."""
    requested = list(names or ["all"])
    out: list[str] = []
    for name in requested:
        key = name.strip().lower()
        if key == "all":
            chosen = list(FIGURES)
        elif key in FIGURES:
            chosen = [key]
        else:
            raise InputError("NAME", name, f"all or one of {', '.join(FIGURES)}")
        out += [c for c in chosen if c not in out]
    return sorted(out, key=lambda f: int(f[3:]))


def runs_for(figures: Sequence[str]) -> list[RunSpec]:
    """The distinct runs behind ``figures``, in a fixed order (longest first helps --jobs)."""
    names: list[str] = []
    for fig in figures:
        names += [r for r in FIGURES[fig] if r not in names]
    return [RUNS[n] for n in names]


# -- inputs and their hash ---------------------------------------------------------------------


def resolve(run: RunSpec, extra_overrides: Sequence[str] = ()):
    """The validated :class:`~tramdyn.scenarios.schema.Scenario` of a run.

    ``extra_overrides`` are applied after the run's own (tests use them to make every run
    small, e.g. ``vehicle.name=module-a``, ``duration=1``).
    """
    from tramdyn.scenarios.schema import load_scenario

    return load_scenario(run.preset, [*run.overrides, *extra_overrides])


def input_hash(scenario) -> str:
    """SHA-256 of everything a run's result depends on: scenario, vehicle and drive data."""
    import tramdyn

    inputs = {
        "scenario": scenario.model_dump(),
        "vehicle": _parameter_text("vehicle", scenario.vehicle.name),
        "tramdyn": getattr(tramdyn, "__version__", "unknown"),
    }
    if scenario.drive.mode in ("escs", "edcs"):
        inputs["drive"] = _parameter_text("drive", scenario.drive.parameters)
    text = json.dumps(inputs, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


@functools.lru_cache(maxsize=32)
def _parameter_text(kind: str, name: str) -> str:
    """The resolved vehicle or drive parameter set as JSON (cached: :func:`reproduce` clears
    the cache at its start, so an edited parameter file counts from the next call)."""
    if kind == "vehicle":
        from tramdyn.scenarios.build import vehicle_tree

        tree = vehicle_tree(name)
    else:
        from tramdyn.drive.parameters import load_drive

        tree = load_drive(name).values()
    return json.dumps(tree, sort_keys=True, default=str)


def _stored_attrs(path: Path) -> dict:
    """``input_hash`` and ``status`` of a run file, read without decoding its variables
    ({} when the file is missing or unreadable)."""
    if not path.exists():
        return {}
    import h5netcdf

    try:
        with h5netcdf.File(path, "r") as handle:
            return {key: str(handle.attrs.get(key, "")) for key in ("input_hash", "status")}
    except (OSError, ValueError):  # truncated or not NetCDF: treated as missing
        return {}


def _up_to_date(path: Path, digest: str) -> bool:
    attrs = _stored_attrs(path)
    return attrs.get("input_hash") == digest and attrs.get("status") == "ok"


def _execute(preset: str, overrides: tuple[str, ...], path: str, digest: str) -> tuple:
    """Worker: run one scenario, write its run file; returns (status, wall time [s])."""
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario
    from tramdyn.sim.results import write_dataset

    start = time.perf_counter()
    data = build_simulation(load_scenario(preset, list(overrides))).run()
    data.attrs["input_hash"] = digest
    write_dataset(data, path)
    return str(data.attrs["status"]), time.perf_counter() - start


@dataclass
class RunOutcome:
    name: str
    path: Path
    status: str
    skipped: bool
    seconds: float  # wall time of the whole run in its worker (0 when skipped) [s]


@dataclass
class Reproduction:
    """What :func:`reproduce` did: runs, figure files, summary files and total time [s]."""

    figures: list[str]
    runs: list[RunOutcome] = field(default_factory=list)
    figure_files: list[Path] = field(default_factory=list)
    summary_files: list[Path] = field(default_factory=list)
    seconds: float = 0.0


def reproduce(
    names: Iterable[str] | None = None,
    out: str | os.PathLike[str] = "reproduction",
    jobs: int | None = None,
    extra_overrides: Sequence[str] = (),
    force: bool = False,
    on_run: Callable[[RunOutcome, int, int], None] | None = None,
    figures: bool = True,
) -> Reproduction:
    """Run, plot and summarise the figures ``names`` (``fig2`` ... ``fig13``, ``all``).

    ``jobs``: parallel worker processes (default: all cores; 1 runs in this process).
    ``on_run(outcome, done, total)`` is called as each run finishes or is skipped.
    ``force`` re-runs even up-to-date runs. Returns a :class:`Reproduction`.
    """
    start = time.perf_counter()
    _parameter_text.cache_clear()
    chosen = figure_names(names)
    jobs = (os.cpu_count() or 1) if jobs is None else int(jobs)
    if jobs < 1:
        raise InputError("--jobs", jobs, "an integer >= 1")
    out = Path(out)
    run_dir = out / "runs"
    run_dir.mkdir(parents=True, exist_ok=True)
    result = Reproduction(figures=chosen)
    pending = []
    specs = runs_for(chosen)
    total = len(specs)
    for run in specs:
        scenario = resolve(run, extra_overrides)  # bad overrides fail here, before any run
        digest = input_hash(scenario)
        path = run_dir / f"{run.name}.nc"
        if not force and _up_to_date(path, digest):
            outcome = RunOutcome(run.name, path, "ok", True, 0.0)
            result.runs.append(outcome)
            if on_run:
                on_run(outcome, len(result.runs), total)
        else:
            pending.append((run, path, digest))

    def finished(run: RunSpec, path: Path, status: str, seconds: float) -> None:
        outcome = RunOutcome(run.name, path, status, False, seconds)
        result.runs.append(outcome)
        if on_run:
            on_run(outcome, len(result.runs), total)

    arguments = {
        run.name: (run.preset, (*run.overrides, *extra_overrides), str(path), digest)
        for run, path, digest in pending
    }
    if jobs == 1 or len(pending) <= 1:
        for run, path, _ in pending:
            status, seconds = _execute(*arguments[run.name])
            finished(run, path, status, seconds)
    elif pending:
        with ProcessPoolExecutor(max_workers=min(jobs, len(pending))) as pool:
            futures = {
                pool.submit(_execute, *arguments[run.name]): (run, path) for run, path, _ in pending
            }
            for future in as_completed(futures):
                run, path = futures[future]
                status, seconds = future.result()
                finished(run, path, status, seconds)
    order = {run.name: k for k, run in enumerate(specs)}
    result.runs.sort(key=lambda o: order[o.name])

    datasets = load_runs(run_dir, extra_overrides)
    if figures:
        from tramdyn.analysis.figures import draw_figures

        result.figure_files = draw_figures(chosen, datasets, out)
    summary = build_summary(datasets)
    summary["meta"]["extra_overrides"] = list(extra_overrides)
    result.summary_files = write_summary(summary, out)
    result.seconds = time.perf_counter() - start
    return result


def load_runs(run_dir: Path, extra_overrides: Sequence[str] = ()) -> dict:
    """Every up-to-date run file under ``run_dir`` (name -> Dataset, loaded into memory).

    Run files of stale inputs are left out, so that the summary never mixes old results in.
    """
    import xarray as xr

    out = {}
    for name, run in RUNS.items():
        path = Path(run_dir) / f"{name}.nc"
        stored = _stored_attrs(path).get("input_hash")
        if stored is None or stored != input_hash(resolve(run, extra_overrides)):
            continue
        with xr.open_dataset(path, engine="h5netcdf") as data:
            out[name] = data.load()
    return out


# -- the summary -------------------------------------------------------------------------------

#: key -> (paper value, unit, what it is)
PAPER = {
    "tangent.energy_solid_J": (3.7e3, "J", "frictional energy of bogie B1, tangent, solid axles"),
    "tangent.energy_irw_J": (5.7e3, "J", "frictional energy of bogie B1, tangent, IRW"),
    "edcs.off_time_s": (1.4, "s", "EDCS switches the shaft of B1 off (tare, fig. 10)"),
    "edcs.curve_exit_time_s": (6.7, "s", "trailing axle of B1 leaves the curve (tare)"),
    "edcs.on_time_s": (8.3, "s", "EDCS switches the shaft of B1 on again (tare)"),
    "edcs.energy_edcs_J": (45.3e3, "J", "frictional energy of B1, full load, EDCS"),
    "edcs.energy_solid_J": (59.0e3, "J", "frictional energy of B1, full load, solid axles"),
    "edcs.energy_irw_J": (46.0e3, "J", "frictional energy of B1, full load, IRW"),
    "braking.off_time_s": (1.4, "s", "EDCS 'off' of B1 with braking at entry (fig. 13)"),
    "braking.on_time_s": (7.9, "s", "EDCS 'on' of B1 with traction after exit (fig. 13)"),
    "steady.radius_m": (None, "m", "curve radii of the Fig. 5 sweep"),
    "steady.front_outer_lateral_force_solid_N": (
        None, "N", "steady lateral force on the front outer wheel (B1A1, outer rail), solid",
    ),
    "steady.front_outer_lateral_force_irw_N": (
        None, "N", "steady lateral force on the front outer wheel (B1A1, outer rail), IRW",
    ),
    "steady.frictional_power_solid_W": (None, "W", "steady total frictional power of B1, solid"),
    "steady.frictional_power_irw_W": (None, "W", "steady total frictional power of B1, IRW"),
    "steady.force_crossover_radius_m": (
        350.0, "m", "radius below which solid axles give the larger front-outer abs(Fy)",
    ),
    "steady.power_crossover_radius_m": (
        200.0, "m", "radius below which solid axles give the larger frictional power",
    ),
}

#: the issue's ratio checks: (name, numerator key, denominator key, comparison, limit, paper)
RATIO_CHECKS = (
    ("tangent E_IRW / E_solid", "tangent.energy_irw_J", "tangent.energy_solid_J", ">=", 1.2),
    ("EDCS E_solid / E_EDCS", "edcs.energy_solid_J", "edcs.energy_edcs_J", ">=", 1.15),
    ("EDCS E_EDCS / E_IRW", "edcs.energy_edcs_J", "edcs.energy_irw_J", "<=", 1.05),
)
FORCE_CHECK_RADIUS = 200.0  # [m] solid > IRW front-outer abs(Fy) needed at every radius <= this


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


def _config(data) -> dict:
    config = data.attrs.get("config", "{}")
    return json.loads(config) if isinstance(config, str) else dict(config)


def front_outer_wheel(data) -> str:
    """B1's leading wheel on the outer rail: right in a left curve, left in a right one."""
    curve = (_config(data).get("track") or {}).get("curve") or {}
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


def crossover_radius(radii, solid, irw) -> float | None:
    """Smallest radius [m] at which ``solid`` stops exceeding ``irw`` (linear interpolation
    of the difference); ``None`` when solid exceeds IRW at every radius of the sweep, NaN
    when it does not at the smallest."""
    radii, difference = np.asarray(radii, float), np.asarray(solid, float) - np.asarray(irw)
    if difference[0] <= 0.0:
        return math.nan
    for k in range(1, radii.size):
        if difference[k] <= 0.0:
            a, b = difference[k - 1], difference[k]
            return float(radii[k - 1] + (radii[k] - radii[k - 1]) * a / (a - b))
    return None


def _entry(key: str, value) -> dict:
    paper, unit, text = PAPER[key]
    ratio = None
    if isinstance(value, float) and paper is not None and math.isfinite(value):
        ratio = value / paper
    return {"value": value, "paper": paper, "ratio": ratio, "unit": unit, "description": text}


def _finite(value: float) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def build_summary(datasets: dict) -> dict:
    """The headline numbers from the run datasets available (name -> Dataset).

    Returns {key: {value, paper, ratio, unit, description}} for every key of :data:`PAPER`
    (value ``None`` where the runs it needs are missing), plus ``checks`` (the issue's ratio
    tests) and ``meta`` (run statuses).
    """
    values: dict[str, object] = {key: None for key in PAPER}
    d = datasets
    if "tangent-solid" in d:
        values["tangent.energy_solid_J"] = bogie_energy(d["tangent-solid"])
    if "tangent-irw" in d:
        values["tangent.energy_irw_J"] = bogie_energy(d["tangent-irw"])
    if "edcs-tare" in d:
        off, on = switch_times(d["edcs-tare"])
        values["edcs.off_time_s"] = _finite(off)
        values["edcs.on_time_s"] = _finite(on)
        values["edcs.curve_exit_time_s"] = _finite(curve_interval(d["edcs-tare"], "B1A2")[1])
    for mode in ("edcs", "solid", "irw"):
        if f"edcs-full-{mode}" in d:
            values[f"edcs.energy_{mode}_J"] = bogie_energy(d[f"edcs-full-{mode}"])
    if "edcs-braking" in d:
        off, on = switch_times(d["edcs-braking"])
        values["braking.off_time_s"], values["braking.on_time_s"] = _finite(off), _finite(on)
    checks = []
    sweep = [r for r in STEADY_RADII if all(steady_run_name(m, r) in d for m in MODES)]
    if sweep:
        values["steady.radius_m"] = list(sweep)
        for mode in MODES:
            pairs = [steady_state(d[steady_run_name(mode, r)]) for r in sweep]
            values[f"steady.front_outer_lateral_force_{mode}_N"] = [p[0] for p in pairs]
            values[f"steady.frictional_power_{mode}_W"] = [p[1] for p in pairs]
        solid_force = np.abs(values["steady.front_outer_lateral_force_solid_N"])
        irw_force = np.abs(values["steady.front_outer_lateral_force_irw_N"])
        values["steady.force_crossover_radius_m"] = crossover_radius(sweep, solid_force, irw_force)
        values["steady.power_crossover_radius_m"] = crossover_radius(
            sweep,
            values["steady.frictional_power_solid_W"],
            values["steady.frictional_power_irw_W"],
        )
        small = [k for k, r in enumerate(sweep) if r <= FORCE_CHECK_RADIUS]
        checks.append(
            {
                "name": f"Fig. 5: solid > IRW front-outer abs(Fy) at every R <= "
                f"{FORCE_CHECK_RADIUS:.0f} m",
                "value": None,
                "limit": None,
                "paper": None,
                "passed": bool(small) and bool(np.all(solid_force[small] > irw_force[small])),
            }
        )
    for name, numerator, denominator, comparison, limit in RATIO_CHECKS:
        a, b = values[numerator], values[denominator]
        if a is None or b is None:
            continue
        ratio = a / b
        passed = ratio >= limit if comparison == ">=" else ratio <= limit
        paper = PAPER[numerator][0] / PAPER[denominator][0]
        checks.insert(
            len(checks) - (1 if sweep else 0),
            {
                "name": f"{name} {comparison} {limit}",
                "value": ratio,
                "limit": limit,
                "paper": paper,
                "passed": bool(passed),
            },
        )
    notes = {}
    for key in ("steady.force_crossover_radius_m", "steady.power_crossover_radius_m"):
        if sweep and values[key] is None:
            notes[key] = f"> {sweep[-1]:.0f} m (solid exceeds IRW at every radius of the sweep)"
        elif sweep and not math.isfinite(values[key]):
            values[key] = None
            notes[key] = f"< {sweep[0]:.0f} m (solid does not exceed IRW at any radius)"
    summary: dict = {key: _entry(key, values[key]) for key in PAPER}
    for key, note in notes.items():
        summary[key]["note"] = note
    summary["checks"] = checks
    summary["meta"] = {
        "runs": {
            name: {
                "status": str(data.attrs.get("status")),
                "vehicle": str(data.attrs.get("vehicle")),
                "load": str(data.attrs.get("load")),
                "wall_time_s": float(data.attrs.get("wall_time_s", math.nan)),
            }
            for name, data in sorted(d.items())
        },
        "steady": {
            "lateral_acceleration_m_s2": STEADY_ACCELERATION,
            "duration_s": STEADY_DURATION,
            "mean_over_last_s": STEADY_WINDOW,
        },
    }
    return _json_clean(summary)


def _json_clean(value):
    """NaN and infinities -> None, numpy scalars -> Python: the summary is strict JSON."""
    if isinstance(value, dict):
        return {k: _json_clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_clean(v) for v in value]
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    return value


def _fmt(value, unit: str) -> str:
    if value is None:
        return "–"
    if isinstance(value, float) and not math.isfinite(value):
        return "–"
    if unit == "J":
        return f"{value / 1e3:.2f} kJ"
    if unit == "s":
        return f"{value:.2f} s"
    if unit == "m":
        return f"{value:.0f} m"
    return f"{value:.4g} {unit}"


def summary_markdown(summary: dict) -> str:
    """``summary.md``: the headline numbers, the Fig. 5 sweep and the checks as tables."""
    lines = ["# Reproduction of Barbera et al. (2014): ours vs the paper", ""]
    lines += ["| quantity | key | ours | paper | ours / paper |", "|---|---|---|---|---|"]
    for key, entry in summary.items():
        if not key.startswith(("tangent.", "edcs.", "braking.", "steady.")):
            continue
        if isinstance(entry["value"], list):
            continue
        value = entry["value"]
        if value is None and entry.get("note"):
            ours = entry["note"]
        else:
            ours = _fmt(value, entry["unit"])
        ratio = "–" if entry["ratio"] is None else f"{entry['ratio']:.3f}"
        lines.append(
            f"| {entry['description']} | `{key}` | {ours} | "
            f"{_fmt(entry['paper'], entry['unit'])} | {ratio} |"
        )
    radii = summary["steady.radius_m"]["value"]
    if radii:
        meta = summary["meta"]["steady"]
        lines += [
            "",
            f"Fig. 5 sweep (steady state: mean over the last {meta['mean_over_last_s']} s of "
            f"{meta['duration_s']} s, lateral acceleration {meta['lateral_acceleration_m_s2']} "
            "m/s², no cant, no transition); the paper gives these only as curves:",
            "",
            "| R [m] | V [km/h] | front outer Fy solid [kN] | Fy IRW [kN] |"
            " B1 frictional power solid [W] | power IRW [W] |",
            "|---|---|---|---|---|---|",
        ]
        s = summary
        for k, radius in enumerate(radii):
            speed = 3.6 * math.sqrt(STEADY_ACCELERATION * radius)
            lines.append(
                f"| {radius:.0f} | {speed:.1f} |"
                f" {s['steady.front_outer_lateral_force_solid_N']['value'][k] / 1e3:+.2f} |"
                f" {s['steady.front_outer_lateral_force_irw_N']['value'][k] / 1e3:+.2f} |"
                f" {s['steady.frictional_power_solid_W']['value'][k]:.0f} |"
                f" {s['steady.frictional_power_irw_W']['value'][k]:.0f} |"
            )
    if summary["checks"]:
        lines += ["", "| check | ours | paper | verdict |", "|---|---|---|---|"]
        for check in summary["checks"]:
            ours = "–" if check["value"] is None else f"{check['value']:.3f}"
            paper = "–" if check["paper"] is None else f"{check['paper']:.3f}"
            verdict = "pass" if check["passed"] else "**FAIL**"
            lines.append(f"| {check['name']} | {ours} | {paper} | {verdict} |")
    bad = {n: r["status"] for n, r in summary["meta"]["runs"].items() if r["status"] != "ok"}
    if bad:
        text = ", ".join(f"{n} ({s})" for n, s in bad.items())
        lines += ["", f"Runs that did not finish: {text}"]
    return "\n".join(lines) + "\n"


def write_summary(summary: dict, out: str | os.PathLike[str]) -> list[Path]:
    """Write ``summary.json`` and ``summary.md`` into ``out`` (atomically); returns the paths."""
    from tramdyn.io import write_text_atomic

    out = Path(out)
    json_path, md_path = out / "summary.json", out / "summary.md"
    write_text_atomic(json_path, json.dumps(summary, indent=2, allow_nan=False) + "\n")
    write_text_atomic(md_path, summary_markdown(summary))
    return [json_path, md_path]
