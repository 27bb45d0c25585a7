"""What the sections share: the one core, the scenarios and runs, their statistics and metrics,
subprocesses, and the line that says where and when a section was measured."""

from __future__ import annotations

import numbers
import os
import platform
import subprocess
import sys
import tempfile
import time
import typing
from pathlib import Path

from bench.report import RESULTS as RESULTS_DIR
from bench.report import ROOT, cpu_model, git_state

RESULTS = RESULTS_DIR / "performance.json"
REFERENCE_CACHE = RESULTS_DIR / "performance_reference.json"
DOC = ROOT / "docs" / "performance.md"
ENGINE_JSON = RESULTS_DIR / "engine.json"
#: the command line the results and the page name (``python -m bench.performance`` is the same)
COMMAND = "python bench/bench_performance.py"

THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                    "MKL_NUM_THREADS")
PRESET = "edcs"

#: metrics of runs made in this process, (vehicle, layout, method, duration) -> metrics, so
#: that the accuracy section reuses the real-time runs of the same case instead of running them
#: again
RUN_METRICS: dict[tuple, dict] = {}


# ----------------------------------------------------------------------------------------------
# machine, one core
# ----------------------------------------------------------------------------------------------
def pin_to_one_core(cpu: int | None) -> tuple[int, list[int]]:
    """Pin this process (and its future children) to one core; one thread for numba and BLAS.

    Must run before numba (or numpy's BLAS) is imported: both read their thread counts then.
    """
    for name in THREAD_VARIABLES:
        os.environ[name] = "1"
    allowed = sorted(os.sched_getaffinity(0))
    core = allowed[0] if cpu is None else cpu
    if core not in allowed:
        raise SystemExit(f"--cpu {core}: not among the cores this process may use {allowed}")
    os.sched_setaffinity(0, {core})
    return core, allowed


def machine(core: int, allowed: list[int]) -> dict:
    import numba
    import numpy
    import scipy

    import tramdyn

    return {
        "cpu_model": cpu_model(),
        "cores_online": os.cpu_count(),
        "cores_allowed": allowed,
        "pinned_core": core,
        "threads": {name: os.environ.get(name) for name in THREAD_VARIABLES},
        "system": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "numba": numba.__version__,
        "tramdyn": tramdyn.__version__,
        **git_state(ROOT),
    }


def source_digest() -> str:
    """A digest of tramdyn's compiled source (:func:`tramdyn.engine_digest`, which names the
    numba cache folder): if it changes during a measurement, a run in between compiled instead
    of loading."""
    import tramdyn

    return tramdyn.engine_digest()


# ----------------------------------------------------------------------------------------------
# integrators
# ----------------------------------------------------------------------------------------------
def solver_methods() -> tuple[str | None, list[str]]:
    """(default, all) values of ``solver.method`` in the scenario schema; (None, []) if absent."""
    from tramdyn.scenarios.schema import Scenario

    solver_model = Scenario.model_fields["solver"].annotation
    field = getattr(solver_model, "model_fields", {}).get("method")
    if field is None:
        return None, []
    choices = [str(c) for c in typing.get_args(field.annotation)]
    default = field.default if isinstance(field.default, str) else None
    return default, choices or ([default] if default else [])


def chosen_methods(option: str) -> list[str | None]:
    """The tramdyn integrators to measure: ``all``, ``default`` or a comma list."""
    default, known = solver_methods()
    if not known:
        return [None]  # the engine has one integrator: nothing to pass
    if option == "default":
        return [default]
    if option == "all":
        return [default] + [m for m in known if m != default]
    wanted = [m.strip() for m in option.split(",") if m.strip()]
    unknown = [m for m in wanted if m not in known]
    if unknown:
        raise SystemExit(f"--methods {option}: unknown {unknown}; the engine offers {known}")
    return wanted


def default_label(rows: list[dict]) -> str | None:
    """The engine's default integrator (the schema's ``solver.method`` default; an engine
    without that key has one integrator, that of the rows)."""
    default, _ = solver_methods()
    if default is not None:
        return default
    return rows[0]["method"] if rows else None


def method_label(method: str | None, attrs: dict) -> str:
    return method or str(attrs.get("integrator", "?")).split()[0]


# ----------------------------------------------------------------------------------------------
# scenarios and runs
# ----------------------------------------------------------------------------------------------
def overrides_for(vehicle: str = "tram35", layout: str | None = None, duration: float = 15.0,
                  method: str | None = None, time_step: float | None = None,
                  mode: str | None = None) -> list[str]:
    overrides = [f"vehicle.name={vehicle}", f"duration={duration!r}"]
    if layout is not None:
        overrides.append(f"vehicle.layout={layout}")
    if method is not None:
        overrides.append(f"solver.method={method}")
    if time_step is not None:
        overrides.append(f"solver.time_step={time_step!r}")
    if mode is not None:
        overrides.append(f"drive.mode={mode}")
    return overrides


def build(overrides: list[str], preset: str = PRESET):
    """(scenario, simulation, build wall time [s]) of ``preset`` with ``overrides``."""
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    scenario = load_scenario(preset, overrides)
    start = time.perf_counter()
    simulation = build_simulation(scenario)
    return scenario, simulation, time.perf_counter() - start


def timed_run(simulation, initial_state=None):
    """``simulation.run()`` and the share of the core the stepping got (1: the core was ours).

    The share is this thread's CPU time over the wall time between the run's progress reports
    (every 0.25 s simulated), i.e. over the stepping alone; with fewer than three reports, over
    the whole call. Below 1 the core was shared with other processes.
    """
    samples = []

    def progress(t: float, total: float) -> None:  # noqa: ARG001
        samples.append((time.perf_counter(), time.thread_time()))

    wall, cpu = time.perf_counter(), time.thread_time()
    data = simulation.run(progress=progress, initial_state=initial_state)
    if len(samples) >= 3:
        (wall, cpu), (wall_end, cpu_end) = samples[0], samples[-1]
    else:
        wall_end, cpu_end = time.perf_counter(), time.thread_time()
    share = (cpu_end - cpu) / (wall_end - wall) if wall_end > wall else 1.0
    data.attrs["bench_cpu_share"] = min(share, 1.0)
    return data


def integer_counters(attrs: dict) -> dict:
    """Every ``n_*`` attribute of a run holding an integer (new counters picked up)."""
    return {k: int(v) for k, v in attrs.items() if k.startswith("n_")
            and isinstance(v, numbers.Real) and not isinstance(v, bool)
            and float(v).is_integer()}


def step_statistics(data) -> dict:
    """Counters and timings of a run from its results attrs."""
    attrs = data.attrs
    n_steps = int(attrs["n_steps"])
    wall = float(attrs["wall_time_s"])
    integrator = str(attrs.get("integrator", ""))
    n_rhs = attrs.get("n_rhs")
    estimated = n_rhs is None
    if estimated:  # the engine before n_rhs: classical RK4, four RHS per step
        n_rhs = 4 * n_steps
    n_jacobians = attrs.get("n_jacobians")
    if n_jacobians is None and integrator.startswith("rk4"):
        n_jacobians = 0
    simulated = float(data["time"].values[-1]) if data.sizes["time"] else 0.0
    share = float(attrs.get("bench_cpu_share", 1.0))
    return {
        "integrator": integrator,
        "status": str(attrs["status"]),
        "simulated_s": simulated,
        "wall_s": wall,
        "realtime_factor": simulated / wall if wall > 0 else float("inf"),
        "cpu_share": share,
        # the stepping's CPU time: what it costs on a core of its own
        "cpu_s": wall * share,
        "realtime_factor_cpu": simulated / (wall * share) if wall * share > 0 else float("inf"),
        "n_steps": n_steps,
        "n_rhs": int(n_rhs),
        "n_rhs_estimated": estimated,
        "n_jacobians": None if n_jacobians is None else int(n_jacobians),
        "time_step_ms": 1e3 * float(attrs["time_step_s"]),
        "us_per_step": 1e6 * wall / max(n_steps, 1),
        "us_per_rhs": 1e6 * wall / max(int(n_rhs), 1),
        "compile_or_cache_load_s": float(attrs["compile_time_s"]),
        "equilibrium_s": float(attrs["setup_time_s"]),
        "counters": integer_counters(attrs),
    }


def run_metrics(data) -> dict:
    """Frictional energy per bogie, peak |lateral force| of the leading bogie's wheels, Y/Q."""
    from tramdyn.sim.results import bogie_energy

    wheels = [str(w) for w in data["wheel"].values]
    leading = [w for w in wheels if w.startswith(str(data["bogie"].values[0]) + "A")]
    lateral = abs(data["lateral_force"])
    quotient = data["derailment_quotient"]
    flat = int(quotient.values.argmax()) if quotient.size else 0
    peak_time, peak_wheel = divmod(flat, len(wheels))
    return {
        "status": str(data.attrs["status"]),
        "method": str(data.attrs.get("integrator", "?")),
        "time_step_ms": 1e3 * float(data.attrs["time_step_s"]),
        "frictional_energy_J": bogie_energy(data),
        "peak_lateral_force_N": {w: float(lateral.sel(wheel=w).max()) for w in leading},
        "peak_yq": float(quotient.max()) if quotient.size else 0.0,
        "peak_yq_wheel": wheels[peak_wheel],
        "peak_yq_time_s": float(data["time"].values[peak_time]) if quotient.size else 0.0,
    }


def relative_errors(test: dict, reference: dict) -> dict:
    """(test - reference) / reference of the metrics of :func:`run_metrics`."""
    def rel(a: float, b: float) -> float:
        return (a - b) / b if b != 0 else float("nan")

    energy = {b: rel(test["frictional_energy_J"][b], e)
              for b, e in reference["frictional_energy_J"].items()}
    lateral = {w: rel(test["peak_lateral_force_N"][w], f)
               for w, f in reference["peak_lateral_force_N"].items()}
    total = rel(sum(test["frictional_energy_J"].values()),
                sum(reference["frictional_energy_J"].values()))
    return {
        "frictional_energy": energy,
        "frictional_energy_total": total,
        "frictional_energy_max_abs": max(abs(v) for v in energy.values()),
        "peak_lateral_force": lateral,
        "peak_lateral_force_max_abs": max(abs(v) for v in lateral.values()),
        "peak_yq": rel(test["peak_yq"], reference["peak_yq"]),
    }


# ----------------------------------------------------------------------------------------------
# subprocesses: wall time and the child's own peak memory (wait4)
# ----------------------------------------------------------------------------------------------
def run_child(command: list[str], env: dict | None = None, timeout: float = 900.0) -> dict:
    """Run ``command``; wall time, exit code, peak RSS [MB] and CPU time of that child only."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.perf_counter()
        process = subprocess.Popen(command, env=env, stdout=out, stderr=err, cwd=ROOT)
        while True:
            pid, status, usage = os.wait4(process.pid, os.WNOHANG)
            if pid == process.pid:
                break
            if time.perf_counter() - start > timeout:
                process.kill()
                pid, status, usage = os.wait4(process.pid, 0)
                break
            time.sleep(0.02)
        wall = time.perf_counter() - start
        process.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
        out.seek(0)
        err.seek(0)
        return {
            "command": " ".join(command),
            "wall_s": wall,
            "exit_code": process.returncode,
            "timed_out": wall > timeout,
            "max_rss_MB": usage.ru_maxrss / 1024.0,  # Linux: kilobytes
            "cpu_s": usage.ru_utime + usage.ru_stime,
            "stdout": out.read()[-4000:],
            "stderr": err.read()[-2000:],
        }


def tramdyn_command() -> list[str]:
    script = Path(sys.executable).with_name("tramdyn")
    if script.is_file():
        return [str(script)]
    return [sys.executable, "-c", "import sys; from tramdyn.cli import main; sys.exit(main())"]


def warm_up(methods: list[str | None]) -> None:
    """A 0.05 s run per integrator in a subprocess: numba's disk cache is then filled, and the
    first run of this process measures a cache load, not a compilation."""
    for method in methods:
        command = tramdyn_command() + ["run", PRESET, "--no-progress", "--set", "duration=0.05"]
        if method is not None:
            command += ["--set", f"solver.method={method}"]
        result = run_child(command)
        if result["exit_code"] != 0:
            raise SystemExit(f"warm-up failed: {result['command']}\n{result['stderr']}")


def run_attrs(path: Path) -> dict:
    """The timing and status attributes of a results file."""
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as data:
        return {k: data.attrs[k] for k in ("wall_time_s", "compile_time_s", "setup_time_s",
                                           "n_steps", "integrator", "status")
                if k in data.attrs}


# ----------------------------------------------------------------------------------------------
# the page and the targets
# ----------------------------------------------------------------------------------------------
def measured_line(section: dict) -> str:
    """When, where and how a section was measured: the first line of its part of the page."""
    m = section["machine"]
    load = f"load average {section['load_average_start'][0]:.2f} at start, " \
           f"{section['load_average_end'][0]:.2f} at end"
    modified = (f"; uncommitted changes in {len(m['modified_sources'])} source files"
                if m.get("modified_sources") else "")
    if section.get("source_changed_during_measurement"):
        modified += "; **the source changed during this measurement** (a run may have compiled)"
    return (f"_Measured {section['measured_at']}, core {m['pinned_core']} of "
            f"{m['cpu_model']} ({m['cores_online']} cores), {load}; commit "
            f"{m.get('commit')}{modified}; `{section['command']}`._")


def not_measured(heading: str, flag: str) -> list[str]:
    return [heading, "", f"Not measured yet (`--{flag}`).", ""]


def target(name: str, wanted: str, measured: str, passed: bool | None,
           note: str = "") -> dict:
    """One row of the targets table (``passed`` None: not measured)."""
    return {"name": name, "target": wanted, "measured": measured, "pass": passed, "note": note}


def quick_note(section: dict) -> str:
    return "quick run (shorter than the issue's case)" if section.get("quick") else ""
