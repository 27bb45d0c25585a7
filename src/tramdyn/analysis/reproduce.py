"""Reproduction of Barbera et al. (2014): the runs behind each figure, and the headline numbers.

:func:`reproduce` runs the scenarios of the requested figures (in parallel, skipping runs whose
inputs have not changed), writes one NetCDF run file per scenario under ``DIR/runs``, the
paper-like figures (:mod:`tramdyn.analysis.figures`) and ``DIR/summary.json`` /
``DIR/summary.md``: every number the paper states, ours beside it, with the ratio.

Every run on irregular track is made once per irregularity seed of the ensemble (``seeds``,
default 1..10; run files ``<run>-seed<k>.nc``), and each number it gives is the ensemble's
(:mod:`tramdyn.analysis.ensemble`: mean, median, bootstrap interval, per-seed values). The
figures draw the ensemble's first seed only, one sample like the paper's.

A run is skipped when its run file exists, finished with status ``ok`` and carries in its
attribute ``input_hash`` the hash of the same inputs: the resolved scenario (its irregularity
seed included), the vehicle parameter tree, the drive parameter set and the tramdyn version.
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

from tramdyn.analysis import ensemble
from tramdyn.analysis.figures import draw_figures
from tramdyn.analysis.measures import (  # noqa: F401  (re-exported: the reproduction's API)
    bogie_energy,
    crossover_radius,
    curve_interval,
    edcs_events,
    front_outer_wheel,
    run_config,
    sign_changes,
    steady_state,
    switch_times,
)
from tramdyn.analysis.runs import (  # noqa: F401  (re-exported: the reproduction's API)
    FIGURES,
    MODES,
    PAPER,
    RUNS,
    STEADY_ACCELERATION,
    STEADY_APPROACH,
    STEADY_DURATION,
    STEADY_RADII,
    STEADY_WINDOW,
    RunSpec,
    steady_run_name,
)
from tramdyn.errors import InputError

# -- the runs (the catalogue is tramdyn.analysis.runs) -----------------------------------------

def seeded_run(run: RunSpec, seed: int) -> RunSpec:
    """The member ``seed`` of the ensemble of ``run``: its irregularity seed set to ``seed``."""
    return RunSpec(
        f"{run.name}-seed{seed}",
        run.preset,
        (*run.overrides, f"track.irregularity.seed={seed}"),
        int(seed),
    )


def is_irregular(run: RunSpec, extra_overrides: Sequence[str] = ()) -> bool:
    """Whether ``run`` (with ``extra_overrides``) has an irregularity: then it is an ensemble."""
    return resolve(run, extra_overrides).track.irregularity.level != "none"


def members(
    run: RunSpec, seeds: Sequence[int], extra_overrides: Sequence[str] = ()
) -> list[RunSpec]:
    """The runs that make ``run``: one per seed on irregular track, else ``run`` itself."""
    if not is_irregular(run, extra_overrides):
        return [run]
    return [seeded_run(run, seed) for seed in seeds]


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


def runs_for(
    figures: Sequence[str],
    seeds: Sequence[int] | None = None,
    extra_overrides: Sequence[str] = (),
) -> list[RunSpec]:
    """The distinct runs behind ``figures``, in a fixed order (longest first helps --jobs):
    every run on irregular track once per seed of ``seeds`` (default 1..10)."""
    seeds = ensemble.parse_seeds(ensemble.DEFAULT_SEEDS if seeds is None else seeds)
    names: list[str] = []
    for fig in figures:
        names += [r for r in FIGURES[fig] if r not in names]
    return [member for n in names for member in members(RUNS[n], seeds, extra_overrides)]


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
        # the model's source: a changed kernel, contact law or profile re-runs every case
        "engine": _engine_digest(),
    }
    if scenario.drive.mode in ("escs", "edcs"):
        inputs["drive"] = _parameter_text("drive", scenario.drive.parameters)
    text = json.dumps(inputs, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()


@functools.lru_cache(maxsize=1)
def _engine_digest() -> str:
    import tramdyn

    return tramdyn.engine_digest()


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


#: simulated time of the run that compiles the engine before the parallel runs start [s]
WARM_UP_DURATION = 0.01


def prepare_workers(runs: Sequence[RunSpec], extra_overrides: Sequence[str] = ()) -> float:
    """Before parallel workers start: build (or load) the contact tables of every vehicle of
    ``runs`` in this process and, when the numba cache is cold, compile the engine by running
    the first run for :data:`WARM_UP_DURATION`; returns the seconds spent.

    Without it every worker of a cold start compiled the same kernels at once (about 30 s of
    CPU each, the workers competing for the cores) and built the same tables; the workers then
    load both from the caches (with fork they inherit the compiled kernels). A run that fails
    here is left to its worker to report.
    """
    import tramdyn
    from tramdyn.scenarios.build import build_simulation

    start = time.perf_counter()
    cold = tramdyn.numba_cache_is_cold()
    vehicles = set()
    for run in runs:
        try:
            scenario = resolve(run, extra_overrides)
            key = scenario.vehicle.model_dump_json()
            if key in vehicles and not cold:
                continue
            vehicles.add(key)
            if cold:
                scenario = resolve(run, [*extra_overrides, f"duration={WARM_UP_DURATION}"])
                build_simulation(scenario).run()
                cold = False
            else:
                build_simulation(scenario)  # its vehicle's contact tables, built or loaded
        except Exception:  # noqa: BLE001 - its worker will report it
            continue
    return time.perf_counter() - start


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
    seeds: str | int | Sequence[int] | None = None,
) -> Reproduction:
    """Run, plot and summarise the figures ``names`` (``fig2`` ... ``fig13``, ``all``).

    ``seeds``: the irregularity seeds of the ensembles, a SPEC of
    :func:`tramdyn.analysis.ensemble.parse_seeds` or a list (default 1..10); the figures draw
    the smallest. ``jobs``: parallel worker processes (default: all cores; 1 runs in this
    process). ``on_run(outcome, done, total)`` is called as each run finishes or is skipped.
    ``force`` re-runs even up-to-date runs. Returns a :class:`Reproduction`.
    """
    start = time.perf_counter()
    _parameter_text.cache_clear()
    _engine_digest.cache_clear()
    seeds = ensemble.parse_seeds(ensemble.DEFAULT_SEEDS if seeds is None else seeds)
    chosen = figure_names(names)
    jobs = (os.cpu_count() or 1) if jobs is None else int(jobs)
    if jobs < 1:
        raise InputError("--jobs", jobs, "an integer >= 1")
    out = Path(out)
    run_dir = out / "runs"
    run_dir.mkdir(parents=True, exist_ok=True)
    result = Reproduction(figures=chosen)
    pending = []
    specs = runs_for(chosen, seeds, extra_overrides)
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
        prepare_workers([run for run, _, _ in pending], extra_overrides)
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

    datasets, ensembles = load_runs(run_dir, seeds, extra_overrides)
    if figures:
        result.figure_files = draw_figures(chosen, datasets, out)
    summary = build_summary(datasets, ensembles, seeds)
    summary["meta"]["extra_overrides"] = list(extra_overrides)
    result.summary_files = write_summary(summary, out)
    result.seconds = time.perf_counter() - start
    return result


#: what the summary reads from an ensemble member other than the figures' seed: loading only
#: these keeps 100 run files in memory in a few MB (the figures' runs are loaded whole)
SUMMARY_VARIABLES = (
    "frictional_energy",
    "axle_curvature",
    "edcs_event_time",
    "edcs_event_bogie",
    "edcs_event_kind",
)


def load_runs(
    run_dir: Path,
    seeds: Sequence[int] | None = None,
    extra_overrides: Sequence[str] = (),
) -> tuple[dict, dict]:
    """Every up-to-date run file under ``run_dir``: ``(datasets, ensembles)``.

    ``datasets``: run name of :data:`RUNS` -> Dataset, loaded whole; for a run on irregular
    track, its member of the smallest seed (the one the figures draw). ``ensembles``: run name
    -> {seed: Dataset} for the runs on irregular track, the members other than the figures'
    with :data:`SUMMARY_VARIABLES` only. Run files of stale inputs are left out, so that the
    summary never mixes old results in.
    """
    import xarray as xr

    seeds = ensemble.parse_seeds(ensemble.DEFAULT_SEEDS if seeds is None else seeds)
    datasets: dict = {}
    ensembles: dict = {}
    for name, run in RUNS.items():
        for member in members(run, seeds, extra_overrides):
            path = Path(run_dir) / f"{member.name}.nc"
            stored = _stored_attrs(path).get("input_hash")
            if stored is None or stored != input_hash(resolve(member, extra_overrides)):
                continue
            if member.seed is None or member.seed == seeds[0]:
                with xr.open_dataset(path, engine="h5netcdf") as data:
                    data = datasets[name] = data.load()
            else:
                data = read_summary_variables(path)
            if member.seed is not None:
                ensembles.setdefault(name, {})[member.seed] = data
    return datasets, ensembles


def read_summary_variables(path: str | os.PathLike[str]):
    """A run file's :data:`SUMMARY_VARIABLES`, its coordinates and attributes as a Dataset.

    Read with h5netcdf directly: ``xarray.open_dataset`` spends 0.3-0.5 s on the metadata of a
    tram35 file's 24 variables before reading any, 70 ensemble members 20-30 s; this reads the
    few the summary needs in a tenth of that. Strings come back as bytes and are decoded.
    """
    import h5netcdf
    import xarray as xr

    def decoded(value):
        if isinstance(value, bytes | np.bytes_):
            return value.decode()
        if isinstance(value, np.ndarray) and value.dtype == object:
            return np.array([decoded(v) for v in value.ravel()]).reshape(value.shape)
        return value

    with h5netcdf.File(path, "r") as handle:
        variables = handle.variables
        names = [n for n in SUMMARY_VARIABLES if n in variables]
        coords = sorted({dim for n in names for dim in variables[n].dimensions} & set(variables))
        data = xr.Dataset(
            {n: (variables[n].dimensions, decoded(variables[n][...])) for n in names},
            coords={c: (variables[c].dimensions, decoded(variables[c][...])) for c in coords},
            attrs={key: decoded(value) for key, value in handle.attrs.items()},
        )
        # bogie_energy selects the wheels of each bogie: the bogie coordinate, whose dimension
        # no summary variable has
        if "bogie" in variables and "bogie" not in data.coords:
            data = data.assign_coords(bogie=("bogie", decoded(variables["bogie"][...])))
    return data


# -- the summary -------------------------------------------------------------------------------

#: the issue's ratio checks: (name, numerator key, denominator key, comparison, limit); on
#: ensembles the ratio is that of the mean energies, with its paired bootstrap interval
RATIO_CHECKS = (
    ("tangent E_IRW / E_solid", "tangent.energy_irw_J", "tangent.energy_solid_J", ">=", 1.2),
    ("EDCS E_solid / E_EDCS", "edcs.energy_solid_J", "edcs.energy_edcs_J", ">=", 1.15),
    ("EDCS E_EDCS / E_IRW", "edcs.energy_edcs_J", "edcs.energy_irw_J", "<=", 1.05),
)
#: summary keys that are ratios of two others: key -> (numerator key, denominator key)
RATIOS = {"tangent.energy_ratio": ("tangent.energy_irw_J", "tangent.energy_solid_J")}
FORCE_CHECK_RADIUS = 200.0  # [m] solid > IRW front-outer abs(Fy) needed at every radius <= this


def _off_time(data) -> float:
    return switch_times(data)[0]


def _on_time(data) -> float:
    return switch_times(data)[1]


def _curve_exit_time(data) -> float:
    return curve_interval(data, "B1A2")[1]


#: key -> (run of :data:`RUNS`, the number read from one of its datasets). Of a run on
#: irregular track the summary gives the ensemble's statistics (what is read must be in
#: :data:`SUMMARY_VARIABLES`).
SCALARS: dict[str, tuple[str, Callable]] = {
    "tangent.energy_solid_J": ("tangent-solid", bogie_energy),
    "tangent.energy_irw_J": ("tangent-irw", bogie_energy),
    "edcs.off_time_s": ("edcs-tare", _off_time),
    "edcs.curve_exit_time_s": ("edcs-tare", _curve_exit_time),
    "edcs.on_time_s": ("edcs-tare", _on_time),
    "edcs.energy_edcs_J": ("edcs-full-edcs", bogie_energy),
    "edcs.energy_solid_J": ("edcs-full-solid", bogie_energy),
    "edcs.energy_irw_J": ("edcs-full-irw", bogie_energy),
    "braking.off_time_s": ("edcs-braking", _off_time),
    "braking.on_time_s": ("edcs-braking", _on_time),
}


def _crossover_note(radii, solid, irw, value) -> str | None:
    """Why a crossover is ``None``, or which other sign changes the sweep has."""
    changes = sign_changes(radii, solid, irw)
    others = [f"{at:.0f} m ({'solid below' if way == 'down' else 'solid above'} IRW beyond)"
              for at, way in changes]
    if value is None:
        return (f"> {radii[-1]:.0f} m (solid exceeds IRW at every radius of the sweep, "
                f"{radii[0]:.0f}–{radii[-1]:.0f} m)")
    if not math.isfinite(value):
        text = f"none: solid does not exceed IRW at {radii[0]:.0f} m, the smallest radius"
        return text + (f"; sign changes at {', '.join(others)}" if others else
                       " nor at any larger one")
    if len(changes) > 1:
        return f"the first of the sign changes at {', '.join(others)}"
    return None


def _entry(key: str, value, statistic: ensemble.EnsembleStatistic | None = None) -> dict:
    paper, unit, text = PAPER[key]
    ratio = None
    if isinstance(value, float) and paper is not None and math.isfinite(value):
        ratio = value / paper
    entry = {"value": value, "paper": paper, "ratio": ratio, "unit": unit, "description": text}
    if statistic is not None:
        entry.update({k: v for k, v in statistic.as_dict().items() if k != "value"})
    return entry


def _finite(value: float) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _steady_summary(d: dict, values: dict, notes: dict) -> list[dict]:
    """The steady-curving sweep (Fig. 5) into ``values`` and ``notes``: forces and powers per
    radius and mode, the crossover radii; returns its check (none without the sweep's runs)."""
    checks: list[dict] = []
    sweep = [r for r in STEADY_RADII if all(steady_run_name(m, r) in d for m in MODES)]
    if sweep:
        values["steady.radius_m"] = list(sweep)
        for mode in MODES:
            pairs = [steady_state(d[steady_run_name(mode, r)]) for r in sweep]
            values[f"steady.front_outer_lateral_force_{mode}_N"] = [p[0] for p in pairs]
            values[f"steady.frictional_power_{mode}_W"] = [p[1] for p in pairs]
        curves = {
            "steady.force_crossover_radius_m": (
                np.abs(values["steady.front_outer_lateral_force_solid_N"]),
                np.abs(values["steady.front_outer_lateral_force_irw_N"]),
            ),
            "steady.power_crossover_radius_m": (
                np.asarray(values["steady.frictional_power_solid_W"]),
                np.asarray(values["steady.frictional_power_irw_W"]),
            ),
        }
        for key, (solid, irw) in curves.items():
            crossing = crossover_radius(sweep, solid, irw)
            note = _crossover_note(sweep, solid, irw, crossing)
            if note:
                notes[key] = note
            values[key] = _finite(crossing)
        solid_force, irw_force = curves["steady.force_crossover_radius_m"]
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
    return checks


def _summary_meta(d: dict, ensembles: dict, seeds: list[int]) -> dict:
    """The summary's ``meta``: status, vehicle, load and wall time of every run (each seed of
    an ensemble), the ensemble and the steady-curving settings."""
    run_attrs = {name: data for name, data in d.items() if name not in ensembles}
    for name, runs in ensembles.items():
        run_attrs.update({f"{name}-seed{seed}": data for seed, data in runs.items()})
    return {
        "runs": {
            name: {
                "status": str(data.attrs.get("status")),
                "vehicle": str(data.attrs.get("vehicle")),
                "load": str(data.attrs.get("load")),
                "wall_time_s": float(data.attrs.get("wall_time_s", math.nan)),
            }
            for name, data in sorted(run_attrs.items())
        },
        "ensemble": {
            "seeds": seeds,
            "figure_seed": seeds[0] if seeds else None,
            "runs": sorted(ensembles),
            "smooth_track_runs": sorted(name for name in d if name not in ensembles),
            "bootstrap": dict(ensemble.BOOTSTRAP),
        },
        "steady": {
            "lateral_acceleration_m_s2": STEADY_ACCELERATION,
            "duration_s": STEADY_DURATION,
            "mean_over_last_s": STEADY_WINDOW,
        },
    }


def build_summary(
    datasets: dict, ensembles: dict | None = None, seeds: Sequence[int] | None = None
) -> dict:
    """The headline numbers from the run datasets available.

    ``datasets``: run name of :data:`RUNS` -> Dataset; ``ensembles``: run name -> {seed:
    Dataset} for the runs on irregular track (their numbers are then the ensemble's: mean,
    median, bootstrap interval, per-seed values); ``seeds``: the ensemble asked for (default:
    every seed in ``ensembles``), so that a seed without a finished run shows as missing.

    Returns {key: {value, paper, ratio, unit, description[, median, ci90, per_seed, seeds,
    missing_seeds, bootstrap]}} for every key of :data:`PAPER` (value ``None`` where the runs it
    needs are missing), plus ``checks`` (the issue's ratio tests) and ``meta``.
    """
    ensembles = ensembles or {}
    if seeds is None:
        seeds = sorted({seed for members_ in ensembles.values() for seed in members_})
    seeds = [int(s) for s in seeds]
    values: dict[str, object] = {key: None for key in PAPER}
    statistics: dict[str, ensemble.EnsembleStatistic] = {}
    by_seed: dict[str, list[float]] = {}  # key -> value of each of ``seeds`` (NaN: none)
    notes: dict[str, str] = {}
    d = datasets
    for key, (run, read) in SCALARS.items():
        if run in ensembles:
            runs = ensembles[run]
            by_seed[key] = [
                float(read(runs[s])) if s in runs and runs[s].attrs.get("status") == "ok"
                else math.nan
                for s in seeds
            ]
            statistic = ensemble.ensemble_mean(by_seed[key], seeds)
            if statistic is None:
                notes[key] = f"no value on any seed ({ensemble.seeds_text(seeds)})"
            else:
                statistics[key], values[key] = statistic, statistic.value
        elif run in d:
            values[key] = _finite(float(read(d[run])))

    def ratio_of(numerator: str, denominator: str):
        """(value, statistic) of numerator / denominator: over the seeds both have, if
        ensembles; (None, None) when either is missing."""
        if numerator in by_seed and denominator in by_seed:
            statistic = ensemble.ensemble_ratio(by_seed[numerator], by_seed[denominator], seeds)
            return (None, None) if statistic is None else (statistic.value, statistic)
        a, b = values[numerator], values[denominator]
        return (None, None) if a is None or b is None else (a / b, None)

    for key, (numerator, denominator) in RATIOS.items():
        values[key], statistic = ratio_of(numerator, denominator)
        if statistic is not None:
            statistics[key] = statistic

    checks = []
    for name, numerator, denominator, comparison, limit in RATIO_CHECKS:
        ratio, statistic = ratio_of(numerator, denominator)
        if ratio is None:
            continue

        def holds(x: float) -> bool:
            return x >= limit if comparison == ">=" else x <= limit  # noqa: B023

        check = {
            "name": f"{name} {comparison} {limit}",
            "value": ratio,
            "limit": limit,
            "paper": PAPER[numerator][0] / PAPER[denominator][0],
            "passed": bool(holds(ratio)),
        }
        if statistic is not None:
            check["ci90"] = list(statistic.ci90)
            check["interval_clear"] = bool(all(holds(x) for x in statistic.ci90))
            check["seeds"] = list(statistic.seeds)
        checks.append(check)

    checks += _steady_summary(d, values, notes)
    summary: dict = {key: _entry(key, values[key], statistics.get(key)) for key in PAPER}
    for key, note in notes.items():
        summary[key]["note"] = note
    summary["checks"] = checks
    summary["meta"] = _summary_meta(d, ensembles, seeds)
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
    if unit == "1":
        return f"{value:.3f}"
    return f"{value:.4g} {unit}"


def _fmt_bare(value, unit: str) -> str:
    """A per-seed table cell: the number in the row's unit (J, s, 1), no unit text."""
    if value is None:
        return "–"
    return f"{value:.0f}" if unit == "J" else f"{value:.3f}" if unit == "1" else f"{value:.2f}"


def _interval(entry_or_check: dict, unit: str) -> str:
    """``lo–hi unit`` of an entry's or check's ``ci90`` (– when it has none)."""
    ci = entry_or_check.get("ci90")
    if not ci:
        return "–"
    low, high = _fmt(ci[0], unit), _fmt(ci[1], unit)
    if " " in low and low.split(" ", 1)[1] == high.split(" ", 1)[-1]:
        low = low.split(" ", 1)[0]  # the unit once
    return f"{low}–{high}"


def _seed_count(entry: dict) -> str:
    if "seeds" not in entry:
        return "–"
    text = f"{len(entry['seeds'])}"
    if entry.get("missing_seeds"):
        text += f" (none on {', '.join(str(s) for s in entry['missing_seeds'])})"
    return text


def headline_table(summary: dict) -> list[str]:
    """The headline numbers as Markdown table lines: per paper number, ours (ensemble mean),
    the median, the interval, the seeds, the paper's and the ratio (summary.md, the README)."""
    lines = [
        "| quantity | key | ours | median | 90 % interval | seeds | paper | ours / paper |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for key, entry in summary.items():
        if not key.startswith(("tangent.", "edcs.", "braking.", "steady.")):
            continue
        if isinstance(entry["value"], list):
            continue
        unit = entry["unit"]
        ours = _fmt(entry["value"], unit)
        if entry.get("note"):
            ours = entry["note"] if entry["value"] is None else f"{ours} ({entry['note']})"
        ratio = "–" if entry["ratio"] is None else f"{entry['ratio']:.3f}"
        median = _fmt(entry.get("median"), unit)
        lines.append(
            f"| {entry['description']} | `{key}` | {ours} | {median} | {_interval(entry, unit)}"
            f" | {_seed_count(entry)} | {_fmt(entry['paper'], unit)} | {ratio} |"
        )
    return lines


def checks_table(summary: dict) -> list[str]:
    """The issue's checks as Markdown table lines (summary.md, the README)."""
    lines = [
        "| check | ours | 90 % interval | seeds | paper | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for check in summary["checks"]:
        ours = "–" if check["value"] is None else f"{check['value']:.3f}"
        paper = "–" if check["paper"] is None else f"{check['paper']:.3f}"
        verdict = "pass" if check["passed"] else "**FAIL**"
        if "interval_clear" in check:
            verdict += (" (interval clear of the limit)" if check["interval_clear"]
                        else " (interval reaches past the limit)")
        lines.append(
            f"| {check['name']} | {ours} | {_interval(check, '1')} | "
            f"{len(check['seeds']) if 'seeds' in check else '–'} | {paper} | {verdict} |"
        )
    return lines


def summary_markdown(summary: dict) -> str:
    """``summary.md``: the headline numbers (ensemble mean, median, interval), the numbers seed
    by seed, the Fig. 5 sweep and the checks as tables."""
    meta = summary["meta"]
    members_ = meta.get("ensemble") or {}
    seeds = members_.get("seeds") or []
    lines = ["# Reproduction of Barbera et al. (2014): ours vs the paper", ""]
    if members_.get("runs"):
        level = members_["bootstrap"]["level"]
        lines += [
            f"Runs on irregular track ({', '.join(members_['runs'])}) are ensembles over the "
            f"irregularity seeds {ensemble.seeds_text(seeds)}: *ours* is the mean over the seeds "
            "(of a ratio: the ratio of the mean energies), with the median of the per-seed "
            f"values and a {100 * level:.0f} % bootstrap interval of the mean "
            f"({members_['bootstrap']['resamples']} resamples of the seeds, generator seed "
            f"{members_['bootstrap']['rng_seed']}). The other runs are on smooth track: one run "
            f"each. The figures show one sample, seed {members_['figure_seed']}, like the "
            "paper's.",
            "",
        ]
    lines += headline_table(summary)
    per_seed = [k for k, e in summary.items() if isinstance(e, dict) and "per_seed" in e]
    if per_seed and seeds:
        lines += [
            "",
            "Seed by seed (energies in J, times in s; – : no value on that seed):",
            "",
            "| key | " + " | ".join(f"seed {s}" for s in seeds) + " |",
            "|---|" + "---|" * len(seeds),
        ]
        for key in per_seed:
            entry = summary[key]
            value_of = dict(zip(entry["seeds"], entry["per_seed"], strict=True))
            cells = [_fmt_bare(value_of.get(s), entry["unit"]) for s in seeds]
            lines.append(f"| `{key}` | " + " | ".join(cells) + " |")
    radii = summary["steady.radius_m"]["value"]
    if radii:
        steady = meta["steady"]
        lines += [
            "",
            f"Fig. 5 sweep (steady state: mean over the last {steady['mean_over_last_s']} s of "
            f"{steady['duration_s']} s, lateral acceleration {steady['lateral_acceleration_m_s2']} "
            "m/s², no cant, no transition, smooth track); the paper gives these only as curves:",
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
        lines += ["", *checks_table(summary)]
    bad = {n: r["status"] for n, r in meta["runs"].items() if r["status"] != "ok"}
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
