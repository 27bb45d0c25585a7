"""Performance of the whole engine on one core (issue 8): speed, accuracy, scaling, baseline.

Run (from the repository root, with the project's environment):

    python bench/bench_performance.py                  # sections a-f, then docs/performance.md
    python bench/bench_performance.py --realtime --scaling --quick   # a partial, short run
    python bench/bench_performance.py --docs           # only rewrite docs/performance.md

Sections (flags; any subset, the JSON ``bench/results/performance.json`` keeps the others):

  --realtime  a. simulated s per wall s of the time stepping, ``edcs`` preset, 15 s, on tram35,
              module-a and tram35 with layout A; compile or cache load and the static
              equilibrium timed apart; steps, right-hand sides (RHS), Jacobians, µs per RHS and
              per step; best and median of ``--repeat`` runs.
  --accuracy  b. frictional energy per bogie, peak |lateral force| per wheel of the leading
              bogie and peak Y/Q against a tight reference (rk4 at 1/24 ms, cached in
              ``bench/results/performance_reference.json`` until the engine's source changes),
              on ``edcs`` (tram35, module-a) and on the ``tangent`` preset with IRWs (seeds
              1-3).
  --scaling   c. wall time against simulated time (10, 20, 40 s) and against vehicle size
              (layouts A, ABA, ABABA, ABABABA), with linear fits.
  --ivp       d. the same RHS driven by ``scipy.integrate.solve_ivp`` (RK45, LSODA, BDF) over
              a short window from static equilibrium, EDCS switching frozen; ratio to tramdyn.
  --startup   e. cold start (empty numba cache) and warm start of ``tramdyn run edcs``.
  --memory    f. peak resident memory of a 15 s tram35 ``edcs`` run with default recording.
  --kernels   per-call cost of the contact and drive kernels (bench_wheel_contact.py and
              bench_drive.py, run as subprocesses).

The process pins itself to one core (the first one it may use, or ``--cpu``) and sets
NUMBA_NUM_THREADS=1 (and the BLAS thread counts) before numba is imported; subprocesses
inherit both. The integrator is whatever the engine offers: every ``solver.method`` the
scenario schema lists is measured, the schema's default decides the targets; where the results
lack ``n_rhs`` (the engine before the Rosenbrock integrator) 4 RHS per RK4 step are assumed.
"""

from __future__ import annotations

import argparse
import datetime
import hashlib
import json
import numbers
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
import typing
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results" / "performance.json"
REFERENCE_CACHE = ROOT / "bench" / "results" / "performance_reference.json"
DOC = ROOT / "docs" / "performance.md"
ENGINE_JSON = ROOT / "bench" / "results" / "engine.json"

THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                    "MKL_NUM_THREADS")
SECTIONS = ("realtime", "accuracy", "scaling", "ivp", "startup", "memory", "kernels")
PRESET = "edcs"
#: the tight reference of the accuracy section: rk4 at 1/24 ms (issue 19; 8x finer than rk4's
#: default 1/3 ms)
REFERENCE_STEP = 1.0 / 24000.0
#: its own check: the same at 1/12 ms (their difference bounds the reference's step error)
REFERENCE_CHECK_STEP = 1.0 / 12000.0
#: R^2 of a linear fit from which the scaling counts as linear
LINEAR_R2 = 0.99

#: metrics of runs made in this process, (vehicle, layout, method) -> metrics, so that the
#: accuracy section reuses the real-time runs of the same case instead of running them again
_RUN_METRICS: dict[tuple, dict] = {}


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


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def git_state() -> dict:
    """Commit and locally modified files of the checkout (read-only git commands)."""
    def git(*args: str) -> str:
        try:
            out = subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                                 timeout=20)
        except (OSError, subprocess.TimeoutExpired):
            return ""
        return out.stdout.strip() if out.returncode == 0 else ""

    status = git("status", "--porcelain", "--", "src")
    return {"commit": git("rev-parse", "--short", "HEAD") or None,
            "modified_sources": [line[3:] for line in status.splitlines() if line.strip()]}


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
        **git_state(),
    }


def now() -> str:
    return datetime.datetime.now().astimezone().isoformat(timespec="seconds")


def load_average() -> list[float]:
    return [round(x, 2) for x in os.getloadavg()]


# ----------------------------------------------------------------------------------------------
# scenarios and runs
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
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    scenario = load_scenario(preset, overrides)
    start = time.perf_counter()
    simulation = build_simulation(scenario)
    return scenario, simulation, time.perf_counter() - start


def method_label(method: str | None, attrs: dict) -> str:
    return method or str(attrs.get("integrator", "?")).split()[0]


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


def step_statistics(data) -> dict:
    """Counters and timings of a run from its results attrs (new counters picked up)."""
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
    counters = {k: int(v) for k, v in attrs.items() if k.startswith("n_")
                and isinstance(v, numbers.Real) and not isinstance(v, bool)
                and float(v).is_integer()}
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
        "counters": counters,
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


# ----------------------------------------------------------------------------------------------
# a. real-time factor
# ----------------------------------------------------------------------------------------------
REALTIME_CASES = (("tram35", None), ("module-a", None), ("tram35", "A"))


def section_realtime(options) -> dict:
    methods = chosen_methods(options.methods)
    warm_up(methods)
    duration = options.duration
    rows = []
    for vehicle, layout in REALTIME_CASES:
        for method in methods:
            runs = []
            for _ in range(options.repeat):
                _, simulation, build_s = build(overrides_for(vehicle, layout, duration, method))
                data = timed_run(simulation)
                stats = step_statistics(data)
                stats["build_s"] = build_s
                runs.append(stats)
                _RUN_METRICS[(vehicle, layout, method_label(method, data.attrs), duration)] = (
                    run_metrics(data))
            factors = [r["realtime_factor"] for r in runs]
            cpu_factors = [r["realtime_factor_cpu"] for r in runs]
            walls = [r["wall_s"] for r in runs]
            last = runs[-1]
            row = {
                "vehicle": vehicle,
                "layout": layout,
                "method": method_label(method, data.attrs),
                "integrator": last["integrator"],
                "status": last["status"],
                "simulated_s": last["simulated_s"],
                "n_bodies": simulation.vehicle.n_bodies,
                "n_wheels": 2 * simulation.vehicle.n_axles,
                "n_state": simulation.n_state,
                "realtime_factor_best": max(factors),
                "realtime_factor_median": statistics.median(factors),
                "realtime_factor_cpu_best": max(cpu_factors),
                "realtime_factor_cpu_median": statistics.median(cpu_factors),
                "cpu_share_min": min(r["cpu_share"] for r in runs),
                "wall_s_best": min(walls),
                "wall_s_median": statistics.median(walls),
                "n_steps": last["n_steps"],
                "n_rejected": last["counters"].get("n_rejected", 0),
                "min_step_ms": 1e3 * float(data.attrs.get("min_step_s",
                                                          last["time_step_ms"] / 1e3)),
                "max_step_ms": 1e3 * float(data.attrs.get("max_step_s",
                                                          last["time_step_ms"] / 1e3)),
                "n_rhs": last["n_rhs"],
                "n_rhs_estimated": last["n_rhs_estimated"],
                "n_jacobians": last["n_jacobians"],
                "time_step_ms": last["time_step_ms"],
                "us_per_rhs_best": 1e6 * min(walls) / max(last["n_rhs"], 1),
                "us_per_step_best": 1e6 * min(walls) / max(last["n_steps"], 1),
                "compile_or_cache_load_s_first": runs[0]["compile_or_cache_load_s"],
                "equilibrium_s_median": statistics.median(r["equilibrium_s"] for r in runs),
                "build_s_median": statistics.median(r["build_s"] for r in runs),
                "counters": last["counters"],
                "runs": [{k: r[k] for k in ("wall_s", "realtime_factor", "cpu_share",
                                            "compile_or_cache_load_s", "equilibrium_s",
                                            "build_s")} for r in runs],
            }
            rows.append(row)
            print(f"  {vehicle:<8} {layout or '-':<8} {row['method']:<5} "
                  f"{row['realtime_factor_best']:7.2f}x best {row['realtime_factor_median']:7.2f}x"
                  f" median (CPU time: {row['realtime_factor_cpu_median']:.2f}x, core share "
                  f"{row['cpu_share_min']:.2f})  {row['us_per_step_best']:6.1f} µs/step "
                  f"{row['us_per_rhs_best']:5.1f} µs/RHS  steps {row['n_steps']} "
                  f"RHS {row['n_rhs']} Jac {row['n_jacobians']}"
                  f"  load {row['compile_or_cache_load_s_first']:.2f} s equilibrium "
                  f"{row['equilibrium_s_median']:.2f} s  {row['status']}", flush=True)
    return {"preset": PRESET, "duration_s": duration, "repeat": options.repeat,
            "default_method": default_label(rows), "rows": rows}


# ----------------------------------------------------------------------------------------------
# b. accuracy against a tight reference
# ----------------------------------------------------------------------------------------------
#: (vehicle, layout, preset, extra overrides, label): issue 19's cases
ACCURACY_CASES = (
    ("tram35", None, PRESET, (), "tram35"),
    ("module-a", None, PRESET, (), "module-a"),
    *(("tram35", None, "tangent", ("drive.mode=irw", f"track.irregularity.seed={seed}"),
       f"tangent IRW seed {seed}") for seed in (1, 2, 3)),
)
#: the tangent preset's own duration
TANGENT_DURATION = 10.0


def engine_digest() -> str:
    """Digest of the engine's source (everything but the CLI, sweeps and reports): a cached
    reference is reused only while it is unchanged."""
    root = ROOT / "src" / "tramdyn"
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        relative = path.relative_to(root).as_posix()
        if relative.split("/")[0] in ("cli", "sweep", "analysis"):
            continue
        digest.update(relative.encode())
        digest.update(path.read_bytes())
    for path in sorted((root / "params").glob("*.yaml")) + sorted(
            (root / "scenarios" / "presets").glob("*.yaml")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def reference_metrics(vehicle: str, layout: str | None, duration: float, options,
                      preset: str = PRESET, extra: tuple = ()) -> dict:
    """The tight reference of a case (and its half-as-tight check), from the cache if valid."""
    default, known = solver_methods()
    method = "rk4" if "rk4" in known else None
    name = f"{vehicle}-{layout or 'own'}-{duration:g}s"
    if preset != PRESET or extra:
        name = "-".join([preset, *extra, name]).replace("=", "_")
    cache_path = options.reference_cache
    cache = json.loads(cache_path.read_text()) if cache_path.is_file() else {}
    digest = engine_digest()
    entry = cache.get(name)
    if entry is not None and not options.refresh_reference:
        if entry["engine_digest"] == digest or options.reuse_reference:
            entry = dict(entry)
            entry["reused"] = True
            entry["stale"] = entry["engine_digest"] != digest
            return entry
    results = {}
    for label, step in (("reference", REFERENCE_STEP), ("check", REFERENCE_CHECK_STEP)):
        print(f"  computing the {label} of {name}: rk4 at {1e3 * step:.5f} ms ...", flush=True)
        overrides = [*overrides_for(vehicle, layout, duration, method, step), *extra]
        _, simulation, _ = build(overrides, preset)
        data = timed_run(simulation)
        results[label] = {"overrides": overrides, "metrics": run_metrics(data),
                          "stats": step_statistics(data)}
    entry = {
        "engine_digest": digest,
        "computed_at": now(),
        "preset": preset,
        "method": "rk4",
        "time_step_s": REFERENCE_STEP,
        "check_time_step_s": REFERENCE_CHECK_STEP,
        **results,
        "check_vs_reference": relative_errors(results["check"]["metrics"],
                                              results["reference"]["metrics"]),
    }
    cache[name] = entry
    from tramdyn.io import write_text_atomic

    write_text_atomic(cache_path, json.dumps(cache, indent=2) + "\n")
    return {**entry, "reused": False, "stale": False}


def section_accuracy(options) -> dict:
    methods = chosen_methods(options.methods)
    rows = []
    for vehicle, layout, preset, extra, label_case in ACCURACY_CASES:
        duration = options.duration if preset == PRESET else min(options.duration,
                                                                  TANGENT_DURATION)
        reference = reference_metrics(vehicle, layout, duration, options, preset, extra)
        for method in methods:
            key = (vehicle, layout, method or "rk4", duration)
            metrics = _RUN_METRICS.get(key) if preset == PRESET else None
            stats = None
            if metrics is None:
                _, simulation, _ = build(
                    [*overrides_for(vehicle, layout, duration, method), *extra], preset)
                data = timed_run(simulation)
                metrics = run_metrics(data)
                stats = step_statistics(data)
                label = method_label(method, data.attrs)
            else:
                label = key[2]
            step_ms = metrics["time_step_ms"]
            errors = relative_errors(metrics, reference["reference"]["metrics"])
            rows.append({
                "vehicle": vehicle, "layout": layout, "case": label_case, "preset": preset,
                "overrides": list(extra), "duration_s": duration, "method": label,
                "time_step_ms": step_ms, "metrics": metrics, "errors": errors,
                "counters": (stats or {}).get("counters"),
                "reference": {k: reference[k] for k in ("computed_at", "engine_digest",
                                                        "reused", "stale", "time_step_s")},
                "reference_metrics": reference["reference"]["metrics"],
                "reference_check": reference["check_vs_reference"],
            })
            print(f"  {label_case:<18} {label:<17} energy max |err| "
                  f"{100 * errors['frictional_energy_max_abs']:.3f} % (B1 "
                  f"{100 * errors['frictional_energy']['B1']:+.3f} %)  peak |Fy| max |err| "
                  f"{100 * errors['peak_lateral_force_max_abs']:.3f} %  peak Y/Q err "
                  f"{100 * errors['peak_yq']:+.3f} %  (reference "
                  f"{'cached' if reference['reused'] else 'computed'}; its check at 1/12 ms: "
                  f"{100 * reference['check_vs_reference']['frictional_energy_max_abs']:.4f} %)",
                  flush=True)
    return {"preset": PRESET, "duration_s": options.duration, "rows": rows,
            "default_method": default_label(rows), "reference_method": "rk4",
            "reference_time_step_s": REFERENCE_STEP,
            "reference_check_time_step_s": REFERENCE_CHECK_STEP}


# ----------------------------------------------------------------------------------------------
# c. scaling
# ----------------------------------------------------------------------------------------------
def linear_fit(x: list[float], y: list[float]) -> dict:
    import numpy as np

    x_values, y_values = np.asarray(x, float), np.asarray(y, float)
    slope, intercept = np.polyfit(x_values, y_values, 1)
    residual = y_values - (slope * x_values + intercept)
    total = float(np.sum((y_values - y_values.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residual**2)) / total if total > 0 else float("nan")
    return {"slope": float(slope), "intercept": float(intercept), "r2": r2}


def section_scaling(options) -> dict:
    method = chosen_methods("default")[0]
    time_rows = []
    for duration in options.durations:
        walls = []
        for _ in range(options.scaling_repeat):
            _, simulation, _ = build(overrides_for("tram35", None, duration, method))
            data = timed_run(simulation)
            walls.append(step_statistics(data))
        best = min(walls, key=lambda r: r["wall_s"])
        time_rows.append({"duration_s": duration, "wall_s": best["wall_s"],
                          "cpu_s": min(r["cpu_s"] for r in walls),
                          "cpu_share": best["cpu_share"],
                          "n_steps": best["n_steps"], "n_rhs": best["n_rhs"],
                          "status": best["status"], "realtime_factor": best["realtime_factor"]})
        print(f"  tram35 {duration:5.1f} s simulated: {best['wall_s']:.2f} s wall "
              f"({best['realtime_factor']:.2f}x), {time_rows[-1]['cpu_s']:.2f} s CPU "
              f"{best['status']}", flush=True)
    size_rows = []
    for layout in options.layouts:
        walls = []
        for _ in range(options.scaling_repeat):
            _, simulation, _ = build(overrides_for("tram35", layout, options.size_duration,
                                                   method))
            data = timed_run(simulation)
            walls.append(step_statistics(data))
        best = min(walls, key=lambda r: r["wall_s"])
        vehicle = simulation.vehicle
        size_rows.append({
            "layout": layout, "n_carbodies": len(layout), "n_bogies": layout.count("A"),
            "n_bodies": vehicle.n_bodies, "n_wheels": 2 * vehicle.n_axles,
            "n_state": simulation.n_state, "wall_s": best["wall_s"],
            "wall_per_simulated_s": best["wall_s"] / best["simulated_s"],
            "cpu_per_simulated_s": min(r["cpu_s"] for r in walls) / best["simulated_s"],
            "cpu_share": best["cpu_share"],
            "us_per_rhs": best["us_per_rhs"], "n_steps": best["n_steps"],
            "n_rhs": best["n_rhs"], "status": best["status"],
        })
        print(f"  {layout:<8} {len(layout)} carbodies {vehicle.n_bodies:3d} bodies "
              f"{2 * vehicle.n_axles:3d} wheels: {size_rows[-1]['wall_per_simulated_s']:.4f} "
              f"wall s, {size_rows[-1]['cpu_per_simulated_s']:.4f} CPU s per simulated s  "
              f"{best['status']}", flush=True)
    fits = {}
    for clock in ("cpu", "wall"):
        fits[f"{clock}_vs_simulated_time"] = linear_fit(
            [r["duration_s"] for r in time_rows], [r[f"{clock}_s"] for r in time_rows])
        for size in ("carbodies", "bodies", "wheels"):
            fits[f"{clock}_cost_vs_{size}"] = linear_fit(
                [r[f"n_{size}"] for r in size_rows],
                [r[f"{clock}_per_simulated_s"] for r in size_rows])
    # the cost of one right-hand side (the work per step is a fixed number of them plus the
    # Jacobian updates, whose count follows each vehicle's EDCS events and saturations)
    for size in ("carbodies", "bodies", "wheels"):
        fits[f"rhs_cost_vs_{size}"] = linear_fit(
            [r[f"n_{size}"] for r in size_rows], [r["us_per_rhs"] for r in size_rows])
    for name, fit in fits.items():
        print(f"  fit {name}: slope {fit['slope']:.5g}, intercept {fit['intercept']:.4g}, "
              f"R² {fit['r2']:.5f}")
    return {"preset": PRESET, "method": method_label(method, data.attrs),
            "size_duration_s": options.size_duration, "repeat": options.scaling_repeat,
            "time_rows": time_rows, "size_rows": size_rows, "fits": fits}


# ----------------------------------------------------------------------------------------------
# d. solve_ivp on the same right-hand side
# ----------------------------------------------------------------------------------------------
class _WallCap(Exception):
    """Raised from inside the RHS when a solve_ivp run passes its wall-time cap."""


def absolute_tolerances(simulation):
    """atol per state, by what the state is (see the table in docs/performance.md)."""
    import numpy as np

    from tramdyn.drive.dcs import AXLE_STATES, I_D, I_Q, WHEEL_STATES, Z_D, Z_Q
    from tramdyn.drive.escs import ESCS_FILTER, ESCS_INTEGRAL

    nb = simulation.vehicle.n_bodies
    atol = np.empty(simulation.n_state)
    for b in range(nb):
        atol[6 * b : 6 * b + 3] = 1e-8  # x, y, z [m]: 0.01 µm, well under contact deflections
        atol[6 * b + 3 : 6 * b + 6] = 1e-8  # roll, pitch, yaw [rad]
        atol[6 * nb + 6 * b : 6 * nb + 6 * b + 6] = 1e-6  # velocities [m/s, rad/s]
    atol[12 * nb : simulation.index_s] = 1e-6  # wheel spins [rad/s] (creepage 2e-8 at 10 m/s)
    atol[simulation.index_s] = 1e-6  # vehicle position [m]
    atol[simulation.index_speed] = 1e-6  # speed [m/s]
    atol[simulation.index_energy : simulation.index_drive] = 1e-3  # frictional energy [J]
    layout = simulation.drive_layout
    start = simulation.index_drive
    for w in range(layout.n_wheels):
        o = start + WHEEL_STATES * w
        atol[o + I_D] = atol[o + I_Q] = 1e-3  # currents [A]
        atol[o + Z_D] = atol[o + Z_Q] = 1e-7  # PI integral parts [pu voltage]
    for a in range(layout.n_axles):
        o = start + layout.axle_start + AXLE_STATES * a
        atol[o + ESCS_INTEGRAL] = 1e-4  # [N m]
        atol[o + ESCS_FILTER] = 1e-7  # filtered speed difference [rad/s]
    atol[simulation.index_electrical :] = 1e-3  # the motors' energies [J] (rhs.E_*)
    return atol


def ivp_case(vehicle: str, options) -> dict:
    import numpy as np
    from scipy.integrate import solve_ivp

    from tramdyn.sim.results import bogie_energy
    from tramdyn.sim.rhs import N_DIAG, rhs

    window = options.ivp_window
    _, simulation, _ = build(overrides_for(vehicle, None, window))
    start = time.perf_counter()
    y0 = simulation.equilibrium()
    equilibrium_s = time.perf_counter() - start
    args = simulation._args
    n_wheels = 2 * simulation.vehicle.n_axles
    dstate = np.zeros(simulation.n_state)
    diagnostics = np.zeros((n_wheels, N_DIAG))
    calls = {"n": 0, "bad_status": 0, "deadline": float("inf"), "t": 0.0}

    def fun(t, y):
        calls["n"] += 1
        calls["t"] = max(calls["t"], t)
        # the EDCS switching lives in tramdyn's step loop: here the shaft authority stays as
        # it is in simulation._args at t = 0 (on), i.e. the EDCS is frozen
        if rhs(t, np.ascontiguousarray(y), dstate, *args, diagnostics) != 0:
            calls["bad_status"] += 1
        if time.perf_counter() > calls["deadline"]:
            raise _WallCap
        return dstate.copy()

    # cost of one RHS through Python, as solve_ivp sees it
    for _ in range(50):
        fun(0.0, y0)
    start = time.perf_counter()
    for _ in range(2000):
        fun(0.0, y0)
    python_call_us = 1e6 * (time.perf_counter() - start) / 2000
    print(f"  {vehicle:<8} one RHS through Python: {python_call_us:.1f} µs "
          f"({simulation.n_state} states)", flush=True)
    atol = absolute_tolerances(simulation)
    wheel_names = [str(w) for w in simulation.vehicle.wheel_names]
    bogies = [str(b) for b in simulation.vehicle.bogie_names]

    def energy_per_bogie(final_state) -> dict:
        energy = final_state[simulation.index_energy : simulation.index_energy + n_wheels]
        return {b: float(sum(e for w, e in zip(wheel_names, energy, strict=True)
                             if w.startswith(b + "A"))) for b in bogies}

    rows = []
    for method in options.ivp_methods:
        calls.update(n=0, bad_status=0, t=0.0)
        calls["deadline"] = time.perf_counter() + options.ivp_cap
        start = time.perf_counter()
        caught = warnings.catch_warnings(record=True)
        seen = caught.__enter__()
        warnings.simplefilter("always")
        try:
            solution = solve_ivp(fun, (0.0, window), y0, method=method, rtol=options.ivp_rtol,
                                 atol=atol)
            finished, message = bool(solution.success), str(solution.message)
        except _WallCap:
            solution, finished = None, False
            message = (f"did not finish in {options.ivp_cap:g} s (reached t = {calls['t']:.4f} "
                       f"s of {window:g} s)")
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as exc:
            # e.g. BDF: its numerical Jacobian grows the perturbation of states nothing
            # depends on (the energies) until it overflows, and the LU of inf/NaN fails
            solution, finished = None, False
            message = (f"failed at t = {calls['t']:.4f} s: {type(exc).__name__}: "
                       f"{' '.join(str(exc).split())[:120]}")
        finally:
            caught.__exit__(None, None, None)
        wall = time.perf_counter() - start
        calls["deadline"] = float("inf")
        row = {"method": method, "finished": finished, "message": message, "wall_s": wall,
               "nfev": calls["n"], "rhs_bad_status": calls["bad_status"],
               "t_reached_s": window if finished else calls["t"],
               "warnings": sorted({f"{w.category.__name__}: {w.message}" for w in seen})[:5]}
        if solution is not None:
            row.update(njev=int(solution.njev), nlu=int(solution.nlu),
                       n_steps=int(solution.t.size - 1))
            if finished:
                row["frictional_energy_J"] = energy_per_bogie(solution.y[:, -1])
        row["wall_per_simulated_s"] = wall / row["t_reached_s"] if row["t_reached_s"] else None
        rows.append(row)
        print(f"  {vehicle:<8} solve_ivp {method:<6} {'ok ' if finished else 'NOT'} "
              f"{wall:7.2f} s wall, {row['nfev']} RHS, {message}", flush=True)
    # tramdyn's own integrators on the same window and the same frozen shaft: mode escs is the
    # edcs drive with the shaft always on (the authority edcs starts with)
    own = []
    for method in chosen_methods(options.methods):
        _, frozen, _ = build(overrides_for(vehicle, None, window, method, mode="escs"))
        same_rhs = bool(frozen.n_state == simulation.n_state and np.array_equal(
            frozen.axle_authority, simulation.axle_authority) and np.array_equal(
            frozen.evaluate(y0)[0], simulation.evaluate(y0)[0]))
        data = timed_run(frozen, initial_state=y0)
        stats = step_statistics(data)
        own.append({"method": method_label(method, data.attrs), "wall_s": stats["wall_s"],
                    "wall_per_simulated_s": stats["wall_s"] / window,
                    "n_steps": stats["n_steps"], "n_rhs": stats["n_rhs"],
                    "n_jacobians": stats["n_jacobians"], "status": stats["status"],
                    "frictional_energy_J": bogie_energy(data), "same_rhs_as_edcs_t0": same_rhs})
        print(f"  {vehicle:<8} tramdyn {own[-1]['method']:<5} {stats['wall_s']:.3f} s wall, "
              f"{stats['n_rhs']} RHS, {stats['status']} (same RHS: {same_rhs})", flush=True)
    reference = own[0]
    for row in rows:
        if row["wall_per_simulated_s"] is not None:
            # the ratio of costs per simulated second (an unfinished run: on the part done)
            row["ratio_to_tramdyn"] = (row["wall_per_simulated_s"]
                                       / reference["wall_per_simulated_s"])
        if "frictional_energy_J" in row:
            row["energy_rel_diff_to_tramdyn"] = {
                b: (e - reference["frictional_energy_J"][b]) / reference["frictional_energy_J"][b]
                for b, e in row["frictional_energy_J"].items()}
    return {"vehicle": vehicle, "window_s": window, "equilibrium_s": equilibrium_s,
            "n_state": simulation.n_state, "python_rhs_call_us": python_call_us,
            "solve_ivp": rows, "tramdyn": own}


def section_ivp(options) -> dict:
    cases = [ivp_case(vehicle, options) for vehicle in options.ivp_vehicles]
    return {"preset": PRESET, "window_s": options.ivp_window, "rtol": options.ivp_rtol,
            "cap_s": options.ivp_cap, "cases": cases}


# ----------------------------------------------------------------------------------------------
# e. start-up, f. memory
# ----------------------------------------------------------------------------------------------
def clean_env(cache_home: Path | None) -> dict:
    env = dict(os.environ)
    if cache_home is not None:
        # tramdyn chooses NUMBA_CACHE_DIR under XDG_CACHE_HOME when it is not set already
        env.pop("NUMBA_CACHE_DIR", None)
        env["XDG_CACHE_HOME"] = str(cache_home)
    return env


def run_attrs(path: Path) -> dict:
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as data:
        return {k: data.attrs[k] for k in ("wall_time_s", "compile_time_s", "setup_time_s",
                                           "n_steps", "integrator", "status")
                if k in data.attrs}


def child_startup(out: str) -> None:
    """Child of the start-up section: ``tramdyn run edcs --out`` step by step, with timestamps.

    Prints one JSON line. Times are epoch seconds so that the parent can add the interpreter's
    own start-up (from its Popen to our first line).
    """
    stamps = {"child_start": time.time()}
    import tramdyn.cli  # noqa: F401  (what the command imports: typer, rich, every command)
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario
    from tramdyn.sim.results import write_dataset

    stamps["imported"] = time.time()
    scenario = load_scenario(PRESET, [])
    stamps["scenario"] = time.time()
    simulation = build_simulation(scenario)
    stamps["built"] = time.time()
    data = simulation.run()
    stamps["run_returned"] = time.time()
    write_dataset(data, out)
    stamps["written"] = time.time()
    attrs = {k: data.attrs[k] for k in ("wall_time_s", "compile_time_s", "setup_time_s")}
    print(json.dumps({"stamps": stamps, "attrs": attrs}))


def startup_breakdown(parent_start: float, child: dict) -> dict:
    s, a = child["stamps"], child["attrs"]
    first_step = s["built"] + a["compile_time_s"] + a["setup_time_s"]
    return {
        "interpreter_s": s["child_start"] - parent_start,
        "import_s": s["imported"] - s["child_start"],
        "scenario_s": s["scenario"] - s["imported"],
        "build_s": s["built"] - s["scenario"],
        "cache_load_s": a["compile_time_s"],
        "equilibrium_s": a["setup_time_s"],
        # process start to the first time step (the rest of run() before the loop allocates
        # the record arrays only)
        "to_first_step_s": first_step - parent_start,
        # upper bound: everything in the process but the stepping and the writing
        "upper_bound_s": (s["run_returned"] - parent_start) - a["wall_time_s"],
        "stepping_s": a["wall_time_s"],
        "write_s": s["written"] - s["run_returned"],
        "total_s": s["written"] - parent_start,
    }


def source_digest() -> str:
    """The name of the numba cache folder tramdyn would choose now (a digest of its source):
    if it changes during a measurement, a run in between compiled instead of loading."""
    import tramdyn

    return tramdyn._numba_cache_dir().name


def section_startup(options) -> dict:
    digest = source_digest()
    with tempfile.TemporaryDirectory(prefix="tramdyn-bench-") as folder:
        folder = Path(folder)
        env = clean_env(folder / "cache")
        out = folder / "x.nc"
        command = tramdyn_command() + ["run", PRESET, "--out", str(out), "--no-progress"]
        print("  cold start (empty numba cache) ...", flush=True)
        cold = run_child(command, env)
        if cold["exit_code"] != 0:
            raise SystemExit(f"cold run failed:\n{cold['stderr']}")
        cold["attrs"] = run_attrs(out)
        print(f"  cold: {cold['wall_s']:.1f} s total, compile {cold['attrs']['compile_time_s']:.1f}"
              f" s, stepping {cold['attrs']['wall_time_s']:.1f} s, peak RSS "
              f"{cold['max_rss_MB']:.0f} MB", flush=True)
        warm_cli = []
        for _ in range(options.startup_repeat):
            result = run_child(command + ["--overwrite"], env)
            result["attrs"] = run_attrs(out)
            result["overhead_s"] = result["wall_s"] - result["attrs"]["wall_time_s"]
            warm_cli.append(result)
            print(f"  warm CLI: {result['wall_s']:.2f} s total, stepping "
                  f"{result['attrs']['wall_time_s']:.2f} s, everything else "
                  f"{result['overhead_s']:.2f} s", flush=True)
        instrumented = []
        for _ in range(options.startup_repeat):
            parent_start = time.time()
            result = run_child([sys.executable, str(Path(__file__).resolve()),
                                "--child-startup", str(folder / "y.nc")], env)
            if result["exit_code"] != 0:
                raise SystemExit(f"instrumented start failed:\n{result['stderr']}")
            child = json.loads(result["stdout"].strip().splitlines()[-1])
            breakdown = startup_breakdown(parent_start, child)
            instrumented.append(breakdown)
            print("  warm, instrumented: " + ", ".join(f"{k} {v:.3f}"
                                                       for k, v in breakdown.items()), flush=True)
    for result in [cold, *warm_cli]:
        result.pop("stdout", None)
    best = min(instrumented, key=lambda b: b["to_first_step_s"])
    changed = source_digest() != digest
    if changed:
        print("  WARNING: tramdyn's source changed during the measurement: a warm run may have "
              "compiled; measure again", flush=True)
    return {"source_changed_during_measurement": changed,
            "tramdyn_command": f"tramdyn run {PRESET} --out <tmp>/x.nc --no-progress",
            "cold": cold, "warm_cli": warm_cli, "warm_instrumented": instrumented,
            "warm_overhead_s": best["to_first_step_s"], "warm_breakdown": best}


def section_memory(options) -> dict:
    warm_up(chosen_methods("default"))
    with tempfile.TemporaryDirectory(prefix="tramdyn-bench-") as folder:
        out = Path(folder) / "m.nc"
        command = tramdyn_command() + ["run", PRESET, "--out", str(out), "--no-progress"]
        result = run_child(command)
        if result["exit_code"] != 0:
            raise SystemExit(f"memory run failed:\n{result['stderr']}")
        result["attrs"] = run_attrs(out)
        result["file_MB"] = out.stat().st_size / 2**20
    result.pop("stdout", None)
    print(f"  peak RSS {result['max_rss_MB']:.0f} MB ({result['wall_s']:.1f} s, results file "
          f"{result['file_MB']:.1f} MB)", flush=True)
    return {"tramdyn_command": f"tramdyn run {PRESET} --out <tmp>/m.nc --no-progress",
            "run": result}


def section_kernels(options) -> dict:
    out = {}
    with tempfile.TemporaryDirectory(prefix="tramdyn-bench-") as folder:
        for name, extra in (("wheel_contact", ["--calls", str(options.kernel_calls)]),
                            ("drive", ["--quick"])):
            path = Path(folder) / f"{name}.json"
            command = [sys.executable, str(ROOT / "bench" / f"bench_{name}.py"), *extra,
                       "--json", str(path)]
            result = run_child(command)
            if result["exit_code"] != 0:  # once more: a cache rewritten meanwhile by another job
                result = run_child(command)
            if result["exit_code"] != 0 or not path.is_file():
                last = (result["stderr"].strip().splitlines() or [""])[-1][:200]
                out[name] = {"failed": f"exit code {result['exit_code']}: {last}"}
                print(f"  bench_{name}.py FAILED: {out[name]['failed']}", flush=True)
                continue
            out[name] = json.loads(path.read_text())
            print(f"  bench_{name}.py done ({result['wall_s']:.1f} s)", flush=True)
    return out


# ----------------------------------------------------------------------------------------------
# targets and docs/performance.md
# ----------------------------------------------------------------------------------------------
def default_label(rows: list[dict]) -> str | None:
    """The engine's default integrator (the schema's ``solver.method`` default; an engine
    without that key has one integrator, that of the rows)."""
    default, _ = solver_methods()
    if default is not None:
        return default
    return rows[0]["method"] if rows else None


def targets(report: dict) -> list[dict]:
    """Each target of issues 8 and 19 with the measured value and pass / fail (None: not
    measured). The real-time and accuracy targets are issue 19's (they replace issue 8's 5x,
    50x and 1 %)."""
    sections = report.get("sections", {})
    out = []

    def add(name: str, target: str, value: str, passed: bool | None, note: str = "") -> None:
        out.append({"name": name, "target": target, "measured": value, "pass": passed,
                    "note": note})

    realtime = sections.get("realtime")
    for vehicle, limit in (("tram35", 30.0), ("module-a", 150.0)):
        row = None
        if realtime:
            method = realtime.get("default_method")
            row = next((r for r in realtime["rows"] if r["vehicle"] == vehicle
                        and r["layout"] is None and r["method"] == method), None)
        label = "full tram (tram35)" if vehicle == "tram35" else "single module (module-a)"
        if row:
            add(f"{label}, edcs {realtime['duration_s']:g} s, warm, one core",
                f">= {limit:g}x real time (median)",
                f"{row['realtime_factor_median']:.2f}x median, {row['realtime_factor_best']:.2f}x"
                f" best ({row['method']})", row["realtime_factor_median"] >= limit
                and row["status"] == "ok", "; ".join(filter(None, [quick_note(realtime), (
                    f"core shared (share {row['cpu_share_min']:.2f}): "
                    f"{row['realtime_factor_cpu_median']:.2f}x on CPU time")
                    if row.get("cpu_share_min", 1.0) < 0.95 else ""])))
        else:
            add(f"{label}, edcs 15 s, warm, one core", f">= {limit:g}x real time", "–", None)
    accuracy = sections.get("accuracy")
    if accuracy:
        method = accuracy.get("default_method")
        rows = [r for r in accuracy["rows"] if r["method"] == method]
    if accuracy and rows:
        edcs = [r for r in rows if r.get("preset", PRESET) == PRESET]
        tangent = [r for r in rows if r.get("preset") == "tangent"]
        stale = any(r["reference"]["stale"] for r in rows)
        note = "reference stale (engine changed since)" if stale else quick_note(accuracy)
        worst = max(r["errors"]["frictional_energy_max_abs"] for r in edcs)
        add("frictional energy per bogie against rk4 at 1/24 ms, edcs",
            "within 0.2 % (every bogie, tram35 and module-a)",
            f"{100 * worst:.3f} % worst ({method})", worst <= 0.002 and not stale, note)
        peak = max(r["errors"]["peak_lateral_force_max_abs"] for r in edcs)
        add("B1's single-wheel peak lateral forces against rk4 at 1/24 ms, edcs",
            "within 3 % (tram35 and module-a)", f"{100 * peak:.2f} % worst ({method})",
            peak <= 0.03 and not stale, note)
        if tangent:
            b1 = [abs(r["errors"]["frictional_energy"]["B1"]) for r in tangent]
            every = max(r["errors"]["frictional_energy_max_abs"] for r in tangent)
            add("IRW tangent frictional energy (B1, the reproduction's number) against rk4 at "
                "1/24 ms", "within 2 % on seeds 1-3",
                f"B1 {100 * max(b1):.2f} % worst ({method}); every bogie {100 * every:.2f} %",
                max(b1) <= 0.02 and not stale, note)
    else:
        add("frictional energy per bogie against the tight reference", "within 0.2 %", "–",
            None)
    startup = sections.get("startup")
    if startup:
        cold = startup["cold"]["wall_s"]
        add("cold start of `tramdyn run edcs` (empty numba cache)", "< 60 s in total",
            f"{cold:.1f} s (compile {startup['cold']['attrs']['compile_time_s']:.1f} s)",
            cold < 60.0 and startup["cold"]["exit_code"] == 0)
        overhead = startup["warm_overhead_s"]
        add("warm start overhead (process start to the first time step)", "< 3 s",
            f"{overhead:.2f} s", overhead < 3.0)
    else:
        add("cold start of `tramdyn run edcs`", "< 60 s", "–", None)
        add("warm start overhead", "< 3 s", "–", None)
    scaling = sections.get("scaling")
    if scaling:
        # the fits of the stepping's CPU time: linearity is the code's, not the machine load's
        fit_time = scaling["fits"]["cpu_vs_simulated_time"]
        fit_size = scaling["fits"]["cpu_cost_vs_carbodies"]
        durations = ", ".join(f"{r['duration_s']:g}" for r in scaling["time_rows"])
        sizes = ", ".join(str(r["n_carbodies"]) for r in scaling["size_rows"])
        add(f"linear scaling in simulated time ({durations} s)", f"linear fit R² >= {LINEAR_R2}",
            f"R² {fit_time['r2']:.4f}, slope {fit_time['slope']:.4f} CPU s per s",
            fit_time["r2"] >= LINEAR_R2, quick_note(scaling))
        fit_rhs = scaling["fits"].get("rhs_cost_vs_carbodies")
        if fit_rhs is None:
            add(f"linear scaling in vehicle size ({sizes} carbodies)",
                f"linear fit R² >= {LINEAR_R2}",
                f"R² {fit_size['r2']:.4f}, slope {fit_size['slope']:.4f} CPU s per s per carbody",
                fit_size["r2"] >= LINEAR_R2, quick_note(scaling))
        else:
            counts = ", ".join(f"{r['n_rhs']}" for r in scaling["size_rows"])
            add(f"linear scaling in vehicle size ({sizes} carbodies)",
                f"linear fit R² >= {LINEAR_R2} of the cost per right-hand side",
                f"per RHS: R² {fit_rhs['r2']:.4f}, slope {fit_rhs['slope']:.3f} µs per carbody; "
                f"per simulated s: R² {fit_size['r2']:.4f} (RHS counts {counts}: the Jacobian "
                f"updates follow each vehicle's EDCS events)",
                fit_rhs["r2"] >= LINEAR_R2, quick_note(scaling))
    else:
        add("linear scaling in simulated time", f"R² >= {LINEAR_R2}", "–", None)
        add("linear scaling in vehicle size", f"R² >= {LINEAR_R2}", "–", None)
    ivp = sections.get("ivp")
    if ivp:
        ratios = [(c["vehicle"], r["method"], r.get("ratio_to_tramdyn"), r["finished"])
                  for c in ivp["cases"] for r in c["solve_ivp"]]
        shown = [r for r in ratios if r[2] is not None]
        if shown:
            text = ", ".join(f"{v} {m} {x:.0f}x{'' if done else ' (partial)'}"
                             for v, m, x, done in shown)
            add("ratio to scipy solve_ivp on the same RHS (cost per simulated s)",
                "shown; tramdyn faster than every solve_ivp method (ratio > 1)", text,
                all(x > 1.0 for _, _, x, _ in shown))
        else:
            add("ratio to scipy solve_ivp", "shown", "–", None)
    else:
        add("ratio to scipy solve_ivp", "shown", "–", None)
    memory = sections.get("memory")
    if memory:
        run = memory["run"]
        add("peak memory, tram35 edcs 15 s, default recording", "< 500 MB",
            f"{run['max_rss_MB']:.0f} MB", run["max_rss_MB"] < 500.0 and run["exit_code"] == 0)
    else:
        add("peak memory, tram35 edcs 15 s", "< 500 MB", "–", None)
    return out


def quick_note(section: dict) -> str:
    return "quick run (shorter than the issue's case)" if section.get("quick") else ""


def verdict(passed: bool | None) -> str:
    return {True: "pass", False: "**fail**", None: "not measured"}[passed]


def table(header: list[str], rows: list[list]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines + [""]


def f(value, digits: int = 2) -> str:
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def pct(value) -> str:
    return "–" if value is None else f"{100 * value:+.3f} %"


def measured_line(section: dict) -> str:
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


def write_docs(report: dict, path: Path) -> None:
    from tramdyn.io import write_text_atomic

    sections = report.get("sections", {})
    m = report.get("machine", {})
    lines = [
        "# Performance",
        "",
        "<!-- generated by bench/bench_performance.py --docs from bench/results/performance.json;"
        " do not edit by hand -->",
        "",
        f"Machine: **{m.get('cpu_model', '?')}**, {m.get('cores_online', '?')} cores (shared "
        f"with other jobs), {m.get('system', '')}, Python {m.get('python', '?')}, numpy "
        f"{m.get('numpy', '?')}, scipy {m.get('scipy', '?')}, numba {m.get('numba', '?')}. "
        "Every benchmark runs pinned to one core (`os.sched_setaffinity`) with "
        "`NUMBA_NUM_THREADS=1` and one BLAS thread; each section names its own time, load "
        "and commit (sections can be measured apart and are merged in the JSON).",
        "",
        "Reproduce (from the repository root):",
        "",
        "```bash",
        "python bench/bench_performance.py            # all sections a-f, then this page",
        "python bench/bench_performance.py --realtime --accuracy   # some sections only",
        "python bench/bench_performance.py --docs     # rewrite this page from the JSON",
        "```",
        "",
        "Wall times are those of the time stepping alone unless said otherwise: compilation or "
        "loading numba's cache, and the static equilibrium, are timed apart.",
        "",
        "## Targets (issues 8 and 19)",
        "",
    ]
    rows = [[t["name"], t["target"], t["measured"], verdict(t["pass"]), t["note"]]
            for t in targets(report)]
    lines += table(["target", "wanted", "measured", "result", "note"], rows)
    lines += ["Pass/fail is computed from the numbers below by `targets()` in the script. The "
              "real-time targets use the median of the repeats and the engine's default "
              "integrator; 'linear' means a linear least-squares fit with R² ≥ "
              f"{LINEAR_R2}; the solve_ivp target is our reading of 'the ratio': tramdyn's "
              "integrator must be faster than each solve_ivp method.", ""]
    parts = [
        ("a. Real-time factor", docs_realtime, ("realtime",)),
        ("b. Accuracy against a tight reference", docs_accuracy, ("accuracy",)),
        ("c. Scaling", docs_scaling, ("scaling",)),
        ("d. Baseline: scipy `solve_ivp` on the same right-hand side", docs_ivp, ("ivp",)),
        ("e. Start-up", docs_startup, ("startup",)),
        ("f. Peak memory", docs_memory, ("memory", "startup")),
        ("Kernels", docs_kernels, ("kernels",)),
    ]
    for title, writer, keys in parts:
        try:
            lines += writer(*(sections.get(k) for k in keys))
        except (KeyError, TypeError, IndexError):  # a section written by an older script
            lines += [f"## {title}", "", "The stored results are in an older format: measure "
                      "this section again.", ""]
        if writer is docs_memory:
            lines += docs_engine_presets()
    write_text_atomic(path, "\n".join(lines).rstrip() + "\n")


def docs_realtime(section: dict | None) -> list[str]:
    lines = ["## a. Real-time factor", ""]
    if not section:
        return lines + ["Not measured yet (`--realtime`).", ""]
    lines += [measured_line(section), "",
              f"`{PRESET}` preset ({section['duration_s']:g} s simulated, 36 km/h, ERRI high, "
              f"EDCS drives), {section['repeat']} run(s) each after a warm-up that fills numba's "
              "cache. µs per RHS = stepping wall time over the number of right-hand sides (the "
              "whole step's work, so an upper bound of one RHS); RHS counts marked * are "
              "4 per RK4 step (the engine did not count them). Load = compile or cache load of "
              "the first of the runs in the process (later cases reuse what is loaded). Core "
              "share = CPU time of the stepping over its wall time (below 1: another job had "
              "the core part of the time); sim s / CPU s is what a core of its own would give. "
              "The targets use the wall-clock median. Steps: accepted steps; the smallest "
              "includes steps shortened to end on a discontinuity or an EDCS sample; mean "
              "step = simulated time over accepted steps.", ""]
    rows = []
    for r in section["rows"]:
        rows.append([
            r["vehicle"] + (f" layout {r['layout']}" if r["layout"] else ""), r["method"],
            f(r["realtime_factor_best"]), f(r["realtime_factor_median"]),
            f(r["realtime_factor_cpu_median"]), f(r["cpu_share_min"]),
            f(r["wall_s_median"], 3), r["n_steps"], r.get("n_rejected", "–"),
            f"{r['n_rhs']}{'*' if r['n_rhs_estimated'] else ''}", f(r["n_jacobians"]),
            f(r["time_step_ms"], 4), step_range(r), f(r["us_per_step_best"], 1),
            f(r["us_per_rhs_best"], 1),
            f(r["compile_or_cache_load_s_first"]), f(r["equilibrium_s_median"]),
            f(r["build_s_median"]), r["status"]])
    lines += table(["vehicle", "method", "sim s / wall s best", "median",
                    "sim s / CPU s median", "core share (min)", "wall s (median)",
                    "steps (accepted)", "rejected", "RHS", "Jacobians", "mean step ms",
                    "smallest / largest step ms", "µs/step", "µs/RHS", "load s",
                    "equilibrium s", "build s", "status"], rows)
    return lines


def step_range(row: dict) -> str:
    if "min_step_ms" not in row:
        return "–"
    return f"{row['min_step_ms']:.2g} / {row['max_step_ms']:.3g}"


def docs_accuracy(section: dict | None) -> list[str]:
    lines = ["## b. Accuracy against a tight reference", ""]
    if not section:
        return lines + ["Not measured yet (`--accuracy`).", ""]
    check_ms = 1e3 * section.get("reference_check_time_step_s",
                                 2 * section["reference_time_step_s"])
    lines += [measured_line(section), "",
              f"The `{PRESET}` case ({section['duration_s']:g} s; tram35 and module-a) and the "
              "`tangent` case with IRWs (10 s, `drive.mode=irw`, irregularity seeds 1-3) with "
              "the engine's integrators against the same case with rk4 at "
              f"{1e3 * section['reference_time_step_s']:.4f} ms (computed once and cached in "
              "`bench/results/performance_reference.json` while the engine's source is "
              "unchanged). Relative errors (test − reference) / reference. Peaks from the "
              "recorded samples (200 Hz, the same instants in both runs). The reference's own "
              "step error is bounded by the last columns: the same rk4 at "
              f"{check_ms:.4f} ms against it.", ""]
    rows = []
    for r in section["rows"]:
        e, c = r["errors"], r["reference_check"]
        energies = ", ".join(f"{b} {pct(x)}" for b, x in e["frictional_energy"].items())
        lateral = ", ".join(f"{w} {pct(x)}" for w, x in e["peak_lateral_force"].items())
        counters = r.get("counters") or {}
        steps = (f"{counters['n_accepted']} / {counters.get('n_rejected', 0)}"
                 if "n_accepted" in counters else "–")
        rows.append([r.get("case", r["vehicle"]), r["method"], energies,
                     pct(e["frictional_energy_total"]), lateral, pct(e["peak_yq"]),
                     f(r["time_step_ms"], 4), steps,
                     f"{100 * c['frictional_energy_max_abs']:.4f} %",
                     f"{100 * c['peak_lateral_force_max_abs']:.4f} %"])
    lines += table(["case", "method", "frictional energy per bogie", "total energy",
                    "peak abs(lateral force), leading bogie", "peak Y/Q", "mean step ms",
                    "steps accepted / rejected", "reference check: energy",
                    "reference check: peak force"], rows)
    rows = []
    for r in section["rows"]:
        if r["method"] != section["rows"][0]["method"]:
            continue
        ref = r["reference_metrics"]
        rows.append([r.get("case", r["vehicle"]),
                     ", ".join(f"{b} {1e-3 * x:.4f}" for b, x in
                               ref["frictional_energy_J"].items()),
                     ", ".join(f"{w} {1e-3 * x:.2f}" for w, x in
                               ref["peak_lateral_force_N"].items()),
                     f"{ref['peak_yq']:.3f} ({ref['peak_yq_wheel']}, "
                     f"{ref['peak_yq_time_s']:.2f} s)",
                     "stale" if r["reference"]["stale"] else r["reference"]["computed_at"]])
    lines += ["Reference values:", ""]
    lines += table(["case", "frictional energy per bogie [kJ]",
                    "peak abs(lateral force) [kN]", "peak Y/Q", "reference computed"], rows)
    return lines


def docs_scaling(section: dict | None) -> list[str]:
    lines = ["## c. Scaling", ""]
    if not section:
        return lines + ["Not measured yet (`--scaling`).", ""]
    fits = section["fits"]
    lines += [measured_line(section), "",
              f"tram35, `{PRESET}` preset, method {section['method']}, best of "
              f"{section['repeat']}. Time of the stepping against the simulated time; CPU time = "
              "wall time × the share of the core the stepping got (this thread's CPU time "
              "over wall time between progress reports); the linearity targets use it, so "
              "that other jobs on the machine do not bend the line:", ""]
    rows = [[f(r["duration_s"], 0), f(r["wall_s"], 3), f(r["cpu_s"], 3),
             f(r["cpu_share"]), f(r["realtime_factor"]), r["n_steps"], r["n_rhs"], r["status"]]
            for r in section["time_rows"]]
    lines += table(["simulated s", "wall s", "CPU s", "core share", "sim s / wall s", "steps",
                    "RHS", "status"], rows)
    lines += [fit_line("CPU", fits["cpu_vs_simulated_time"]),
              fit_line("wall", fits["wall_vs_simulated_time"]), "",
              f"Cost against vehicle size (tram35 data, `vehicle.layout`, "
              f"{section['size_duration_s']:g} s simulated):", ""]
    rows = [[r["layout"], r["n_carbodies"], r["n_bogies"], r["n_bodies"], r["n_wheels"],
             r["n_state"], f(r["wall_per_simulated_s"], 4), f(r["cpu_per_simulated_s"], 4),
             f(r["cpu_share"]), r["n_rhs"], f(r["us_per_rhs"], 1), r["status"]]
            for r in section["size_rows"]]
    lines += table(["layout", "carbodies", "bogies", "bodies", "wheels", "states",
                    "wall s per simulated s", "CPU s per simulated s", "core share", "RHS",
                    "µs/RHS (wall)", "status"], rows)
    rows = [[name.replace("_", " "), f"{fit['slope']:.5f}", f"{fit['intercept']:.4f}",
             f"{fit['r2']:.5f}"] for name, fit in fits.items() if "_cost_vs_" in name]
    lines += ["Linear fits against the vehicle size: of the cost per simulated second (cpu, "
              "wall) and of the cost of one right-hand side (rhs, µs). The number of "
              "right-hand sides per simulated second is not a fixed multiple of the steps: "
              "the Jacobian updates (24 right-hand sides each) follow each vehicle's EDCS "
              "switchings and torque-reference saturations, hence the RHS column.", ""]
    lines += table(["fit", "slope", "intercept", "R²"], rows)
    return lines


def fit_line(clock: str, fit: dict) -> str:
    return (f"Linear fit, {clock} time: {fit['slope']:.4f} s per simulated s + "
            f"{fit['intercept']:.3f} s, R² = {fit['r2']:.5f}.  ")


def docs_ivp(section: dict | None) -> list[str]:
    lines = ["## d. Baseline: scipy `solve_ivp` on the same right-hand side", ""]
    if not section:
        return lines + ["Not measured yet (`--ivp`).", ""]
    lines += [
        measured_line(section), "",
        f"The numba right-hand side `tramdyn.sim.rhs.rhs` with the simulation's own arguments "
        f"(`Simulation._args`), called from Python by `scipy.integrate.solve_ivp`, over the "
        f"first {section['window_s']:g} s of the `{PRESET}` case from the static equilibrium. "
        "The EDCS switching runs in tramdyn's step loop, not in the RHS: here the shaft "
        "authority stays as at t = 0 (on). tramdyn's own integrators run the same window "
        "with `drive.mode=escs` (the same drive with the shaft always on; the script checks "
        "that both give the same RHS at the initial state) from the same initial state. "
        f"rtol = {section['rtol']:g}; atol per state: 1e-8 m / rad for positions and angles, "
        "1e-6 m/s / rad/s for velocities and wheel spins, 1e-6 for the vehicle position and "
        "speed, 1e-3 J for the frictional energies, 1e-3 A for motor currents, 1e-7 for the PI "
        "integral parts (pu voltage) and the ESCS filter (rad/s), 1e-4 N m for the ESCS "
        f"integral. Each solve_ivp run is stopped after {section['cap_s']:g} s of wall time. "
        "Ratio = solve_ivp wall time per simulated second over tramdyn's (first tramdyn row); "
        "for an unfinished run it is computed on the part done.", ""]
    rows = []
    for case in section["cases"]:
        for r in case["solve_ivp"]:
            energy = r.get("energy_rel_diff_to_tramdyn")
            rows.append([
                case["vehicle"], f"solve_ivp {r['method']}",
                "yes" if r["finished"] else r["message"], f(r["wall_s"]),
                f(r["wall_per_simulated_s"]), r["nfev"], f(r.get("njev")),
                f(r.get("ratio_to_tramdyn"), 1),
                ", ".join(f"{b} {pct(x)}" for b, x in energy.items()) if energy else "–"])
        for r in case["tramdyn"]:
            rows.append([case["vehicle"], f"tramdyn {r['method']}", r["status"],
                         f(r["wall_s"], 3), f(r["wall_per_simulated_s"], 3), r["n_rhs"],
                         f(r["n_jacobians"]), "1" if r is case["tramdyn"][0] else
                         f(r["wall_per_simulated_s"] / case["tramdyn"][0]["wall_per_simulated_s"],
                           2), "(reference)" if r is case["tramdyn"][0] else "–"])
    lines += table(["vehicle", "integrator", "finished", "wall s", "wall s per simulated s",
                    "RHS", "Jacobians", "ratio", "frictional energy vs tramdyn"], rows)
    lines += ["One RHS call through Python (what solve_ivp pays per evaluation, including "
              "numba's argument unboxing): " + ", ".join(
                  f"{c['vehicle']} {c['python_rhs_call_us']:.1f} µs ({c['n_state']} states)"
                  for c in section["cases"]) + ".", ""]
    return lines


def docs_startup(section: dict | None) -> list[str]:
    lines = ["## e. Start-up", ""]
    if not section:
        return lines + ["Not measured yet (`--startup`).", ""]
    cold = section["cold"]
    b = section["warm_breakdown"]
    warm = section["warm_cli"]
    lines += [
        measured_line(section), "",
        f"`{section['tramdyn_command']}` in a subprocess. Cold: numba's cache empty "
        "(`XDG_CACHE_HOME` a new temporary folder; tramdyn puts its numba cache there). "
        "Warm: the same command again. The breakdown comes from a child that does what the "
        "command does, with timestamps (import of `tramdyn.cli` and the engine; scenario; "
        "build incl. the contact-geometry tables; numba cache load and equilibrium from the "
        "run's attrs).", ""]
    rows = [["cold (empty cache)", f(cold["wall_s"], 1), f(cold["attrs"]["compile_time_s"]),
             f(cold["attrs"]["setup_time_s"]), f(cold["attrs"]["wall_time_s"]),
             f(cold["wall_s"] - cold["attrs"]["wall_time_s"]), f(cold["max_rss_MB"], 0)]]
    rows += [["warm", f(r["wall_s"]), f(r["attrs"]["compile_time_s"]),
              f(r["attrs"]["setup_time_s"]), f(r["attrs"]["wall_time_s"]),
              f(r["wall_s"] - r["attrs"]["wall_time_s"]), f(r["max_rss_MB"], 0)] for r in warm]
    lines += table(["run", "total wall s", "compile / cache load s", "equilibrium s",
                    "stepping s", "total − stepping s", "peak RSS MB"], rows)
    lines += ["Warm start, process start to the first time step (best of "
              f"{len(section['warm_instrumented'])}):", ""]
    lines += table(["interpreter", "imports", "scenario", "build", "cache load", "equilibrium",
                    "to first step", "upper bound*"],
                   [[f(b["interpreter_s"], 3), f(b["import_s"], 3), f(b["scenario_s"], 3),
                     f(b["build_s"], 3), f(b["cache_load_s"], 3), f(b["equilibrium_s"], 3),
                     f(b["to_first_step_s"], 3), f(b["upper_bound_s"], 3)]])
    lines += ["\\* everything in the process except the stepping and the writing (includes "
              "the assembly of the results after the last step).", ""]
    return lines


def docs_memory(section: dict | None, startup: dict | None) -> list[str]:
    lines = ["## f. Peak memory", ""]
    if not section:
        return lines + ["Not measured yet (`--memory`).", ""]
    run = section["run"]
    lines += [measured_line(section), "",
              f"`{section['tramdyn_command']}` (warm cache, default recording at 200 Hz): peak "
              "resident set size of the process (`os.wait4`, `ru_maxrss`) "
              f"**{run['max_rss_MB']:.0f} MB**; wall {run['wall_s']:.1f} s (stepping "
              f"{run['attrs']['wall_time_s']:.1f} s); results file {run['file_MB']:.1f} MB."]
    if startup:
        lines[-1] += (f" The same command with an empty numba cache (section e) peaks at "
                      f"{startup['cold']['max_rss_MB']:.0f} MB: compiling the kernels takes "
                      "the extra memory.")
    return lines + [""]


def docs_engine_presets() -> list[str]:
    """The per-preset table of bench/bench_engine.py (its own JSON), kept on this page."""
    lines = ["## Engine by preset (bench/bench_engine.py)", ""]
    if not ENGINE_JSON.is_file():
        return lines + ["`bench/results/engine.json` not found.", ""]
    report = json.loads(ENGINE_JSON.read_text())
    runs = report.get("runs", [])
    duration = runs[0]["simulated_s"] if runs else 0
    lines += [f"`python bench/bench_engine.py --duration {duration:g}` (results in "
              f"`bench/results/engine.json`; machine: {report.get('machine', '?')}, Python "
              f"{report.get('python', '?')}; not pinned to a core). Its µs per RHS assume 4 RHS "
              "per RK4 step.", ""]
    rows = [[r["vehicle"], r["preset"], r["mode"], f(r["realtime_factor"]),
             f(r["us_per_step"], 1), f(r["us_per_rhs"], 1), f(r["time_step_ms"], 4)]
            for r in runs]
    lines += table(["vehicle", "preset", "drive", "simulated s per wall s", "µs per step",
                    "µs per RHS", "step ms"], rows)
    return lines


def docs_kernels(section: dict | None) -> list[str]:
    lines = ["## Kernels", ""]
    if not section:
        return lines + ["Not measured yet (`--kernels`).", ""]
    lines += [measured_line(section), ""]
    rows = [[f"`bench/bench_{name}.py`", f"failed ({section[name]['failed']})", ""]
            for name in ("wheel_contact", "drive") if "failed" in section.get(name, {})]
    contact = section.get("wheel_contact", {})
    for law, r in contact.get("results", {}).items():
        rows.append([f"wheel_contact ({law}): geometry lookup + multi-Hertz + creepages + "
                     "creep forces, one wheel", f(r["ns_per_call"] / 1e3, 2),
                     "`bench/bench_wheel_contact.py`"])
    for name, ns in section.get("drive", {}).get("ns_per_call", {}).items():
        rows.append([name, f(ns / 1e3, 2), "`bench/bench_drive.py --quick`"])
    lines += table(["kernel", "µs per call", "script"], rows)
    return lines


# ----------------------------------------------------------------------------------------------
# main
# ----------------------------------------------------------------------------------------------
def floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def words(text: str) -> list[str]:
    return [x.strip() for x in text.split(",") if x.strip()]


def parse(argv: list[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    for name in SECTIONS:
        parser.add_argument(f"--{name}", action="store_true", help=f"run section {name}")
    parser.add_argument("--all", action="store_true", help="every section, kernels included")
    parser.add_argument("--docs", action="store_true",
                        help="write docs/performance.md from the JSON (alone: nothing is run)")
    parser.add_argument("--quick", action="store_true",
                        help="short durations, one repeat (marked as quick in the JSON)")
    parser.add_argument("--methods", default="all",
                        help="tramdyn integrators for a, b, d: all, default or a comma list")
    parser.add_argument("--duration", type=float, default=None, help="a, b: simulated s [15]")
    parser.add_argument("--repeat", type=int, default=None, help="a: runs per case [3]")
    parser.add_argument("--durations", type=floats, default=None, help="c: [10,20,40]")
    parser.add_argument("--layouts", type=words, default=["A", "ABA", "ABABA", "ABABABA"],
                        help="c: vehicle layouts")
    parser.add_argument("--size-duration", type=float, default=None, help="c: simulated s [10]")
    parser.add_argument("--scaling-repeat", type=int, default=None, help="c: best of [1]")
    parser.add_argument("--ivp-methods", type=words, default=["RK45", "LSODA", "BDF"])
    parser.add_argument("--ivp-vehicles", type=words, default=["module-a", "tram35"])
    parser.add_argument("--ivp-window", type=float, default=None, help="d: simulated s [1]")
    parser.add_argument("--ivp-cap", type=float, default=None, help="d: wall s per run [120]")
    parser.add_argument("--ivp-rtol", type=float, default=1e-6)
    parser.add_argument("--startup-repeat", type=int, default=2)
    parser.add_argument("--kernel-calls", type=int, default=200_000)
    parser.add_argument("--refresh-reference", action="store_true",
                        help="b: recompute the tight reference even if cached")
    parser.add_argument("--reuse-reference", action="store_true",
                        help="b: use a cached reference although the engine changed (marked)")
    parser.add_argument("--reference-cache", type=Path, default=REFERENCE_CACHE)
    parser.add_argument("--cpu", type=int, default=None, help="core to pin to [first allowed]")
    parser.add_argument("--json", type=Path, default=RESULTS)
    parser.add_argument("--doc", type=Path, default=DOC)
    parser.add_argument("--child-startup", default=None, help=argparse.SUPPRESS)
    options = parser.parse_args(argv)
    quick = options.quick
    defaults = {"duration": 5.0 if quick else 15.0, "repeat": 1 if quick else 3,
                "durations": [2.0, 4.0, 8.0] if quick else [10.0, 20.0, 40.0],
                "size_duration": 2.0 if quick else 10.0, "scaling_repeat": 1,
                "ivp_window": 0.2 if quick else 1.0, "ivp_cap": 30.0 if quick else 120.0}
    for key, value in defaults.items():
        if getattr(options, key) is None:
            setattr(options, key, value)
    return options


def main(argv: list[str] | None = None) -> None:
    options = parse(argv)
    if options.child_startup:  # child of section e: no pinning of its own (inherited)
        child_startup(options.child_startup)
        return
    assert "numba" not in sys.modules, "numba imported before the thread settings"
    core, allowed = pin_to_one_core(options.cpu)
    chosen = [name for name in SECTIONS if getattr(options, name)]
    if options.all:
        chosen = list(SECTIONS)
    elif not chosen and not options.docs:
        chosen = [name for name in SECTIONS if name != "kernels"]
        options.docs = True
    report = json.loads(options.json.read_text()) if options.json.is_file() else {}
    report.setdefault("sections", {})
    if chosen:
        info = machine(core, allowed)
        report["machine"] = info
        print(f"{info['cpu_model']}, pinned to core {core} of {allowed}, load "
              f"{load_average()}, commit {info['commit']}"
              f"{' (modified sources)' if info['modified_sources'] else ''}")
    runners = {"realtime": section_realtime, "accuracy": section_accuracy,
               "scaling": section_scaling, "ivp": section_ivp, "startup": section_startup,
               "memory": section_memory, "kernels": section_kernels}
    from tramdyn.io import write_text_atomic

    failed = []
    for name in chosen:
        print(f"[{name}]", flush=True)
        start_load = load_average()
        started = now()
        start = time.perf_counter()
        digest = source_digest()
        try:
            result = runners[name](options)
        except (Exception, SystemExit) as exc:  # keep the other sections (and the old result)
            import traceback

            traceback.print_exc()
            print(f"section {name} failed ({exc}); its previous results are kept", flush=True)
            failed.append(name)
            continue
        result.setdefault("source_changed_during_measurement", source_digest() != digest)
        result.update(measured_at=started, load_average_start=start_load,
                      load_average_end=load_average(),
                      section_wall_s=time.perf_counter() - start,
                      machine=info, quick=options.quick,
                      command="python bench/bench_performance.py " + " ".join(
                          sys.argv[1:] if argv is None else argv))
        report["sections"][name] = result
        # after every section: a later failure keeps what was measured
        write_text_atomic(options.json, json.dumps(report, indent=2, default=float) + "\n")
    if options.docs:
        write_docs(report, options.doc)
        print(f"wrote {options.doc}")
    if report["sections"]:
        print("\ntargets:")
        for t in targets(report):
            print(f"  {verdict(t['pass']):<12} {t['name']}: {t['measured']} (wanted "
                  f"{t['target']}) {t['note']}")
    if failed:
        raise SystemExit(f"failed sections: {', '.join(failed)}")


if __name__ == "__main__":
    main()
