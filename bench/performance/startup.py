"""e. Start-up: ``tramdyn run edcs`` in a fresh process with an empty numba cache (cold) and
again (warm), and a warm child that says where the time before the first step goes (issue 8:
cold < 60 s, warm overhead < 3 s)."""

from __future__ import annotations

import json
import os
import sys
import tempfile
import time
from pathlib import Path

from bench.performance.common import (
    PRESET,
    measured_line,
    not_measured,
    run_attrs,
    run_child,
    source_digest,
    target,
    tramdyn_command,
)
from bench.report import fmt, table

NAME = "startup"
TITLE = "e. Start-up"
#: what runs the instrumented child: this package's command line, ``--child-startup OUT``
CHILD = [sys.executable, "-m", "bench.performance", "--child-startup"]


def clean_env(cache_home: Path | None) -> dict:
    env = dict(os.environ)
    if cache_home is not None:
        # tramdyn chooses NUMBA_CACHE_DIR under XDG_CACHE_HOME when it is not set already
        env.pop("NUMBA_CACHE_DIR", None)
        env["XDG_CACHE_HOME"] = str(cache_home)
    return env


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


def cold_and_warm(command: list[str], env: dict, out: Path, repeat: int) -> tuple[dict, list]:
    """The CLI run with an empty cache, then ``repeat`` times with the cache it filled."""
    print("  cold start (empty numba cache) ...", flush=True)
    cold = run_child(command, env)
    if cold["exit_code"] != 0:
        raise SystemExit(f"cold run failed:\n{cold['stderr']}")
    cold["attrs"] = run_attrs(out)
    print(f"  cold: {cold['wall_s']:.1f} s total, compile {cold['attrs']['compile_time_s']:.1f}"
          f" s, stepping {cold['attrs']['wall_time_s']:.1f} s, peak RSS "
          f"{cold['max_rss_MB']:.0f} MB", flush=True)
    warm_cli = []
    for _ in range(repeat):
        result = run_child(command + ["--overwrite"], env)
        result["attrs"] = run_attrs(out)
        result["overhead_s"] = result["wall_s"] - result["attrs"]["wall_time_s"]
        warm_cli.append(result)
        print(f"  warm CLI: {result['wall_s']:.2f} s total, stepping "
              f"{result['attrs']['wall_time_s']:.2f} s, everything else "
              f"{result['overhead_s']:.2f} s", flush=True)
    return cold, warm_cli


def instrumented(env: dict, out: Path, repeat: int) -> list[dict]:
    """``repeat`` warm children of :func:`child_startup`: their time breakdowns."""
    breakdowns = []
    for _ in range(repeat):
        parent_start = time.time()
        result = run_child([*CHILD, str(out)], env)
        if result["exit_code"] != 0:
            raise SystemExit(f"instrumented start failed:\n{result['stderr']}")
        child = json.loads(result["stdout"].strip().splitlines()[-1])
        breakdowns.append(startup_breakdown(parent_start, child))
        print("  warm, instrumented: " + ", ".join(f"{k} {v:.3f}"
                                                   for k, v in breakdowns[-1].items()),
              flush=True)
    return breakdowns


def measure(options) -> dict:
    digest = source_digest()
    with tempfile.TemporaryDirectory(prefix="tramdyn-bench-") as folder:
        folder = Path(folder)
        env = clean_env(folder / "cache")
        out = folder / "x.nc"
        command = tramdyn_command() + ["run", PRESET, "--out", str(out), "--no-progress"]
        cold, warm_cli = cold_and_warm(command, env, out, options.startup_repeat)
        breakdowns = instrumented(env, folder / "y.nc", options.startup_repeat)
    for result in [cold, *warm_cli]:
        result.pop("stdout", None)
    best = min(breakdowns, key=lambda b: b["to_first_step_s"])
    changed = source_digest() != digest
    if changed:
        print("  WARNING: tramdyn's source changed during the measurement: a warm run may have "
              "compiled; measure again", flush=True)
    return {"source_changed_during_measurement": changed,
            "tramdyn_command": f"tramdyn run {PRESET} --out <tmp>/x.nc --no-progress",
            "cold": cold, "warm_cli": warm_cli, "warm_instrumented": breakdowns,
            "warm_overhead_s": best["to_first_step_s"], "warm_breakdown": best}


def targets(section: dict | None) -> list[dict]:
    """Issue 8's bounds (cold < 60 s, warm overhead < 3 s) and issue 19's (cold <= 15 s, warm
    <= 1.5 s to the first step)."""
    if not section:
        return [target("cold start of `tramdyn run edcs`", "< 60 s (issue 8), <= 15 s (issue 19)",
                       "–", None),
                target("warm start overhead", "< 3 s (issue 8), <= 1.5 s (issue 19)", "–", None)]
    cold = section["cold"]
    overhead = section["warm_overhead_s"]
    measured = f"{cold['wall_s']:.1f} s (compile {cold['attrs']['compile_time_s']:.1f} s)"
    ran = cold["exit_code"] == 0
    return [
        target("cold start of `tramdyn run edcs` (empty numba cache)", "< 60 s in total",
               measured, cold["wall_s"] < 60.0 and ran),
        target("cold start of `tramdyn run edcs` (empty numba cache), issue 19", "<= 15 s",
               measured, cold["wall_s"] <= 15.0 and ran),
        target("warm start overhead (process start to the first time step)", "< 3 s",
               f"{overhead:.2f} s", overhead < 3.0),
        target("warm start overhead (process start to the first time step), issue 19",
               "<= 1.5 s", f"{overhead:.2f} s", overhead <= 1.5)]


def run_row(label: str, run: dict, wall_digits: int = 2) -> list:
    a = run["attrs"]
    return [label, fmt(run["wall_s"], wall_digits), fmt(a["compile_time_s"]),
            fmt(a["setup_time_s"]), fmt(a["wall_time_s"]), fmt(run["wall_s"] - a["wall_time_s"]),
            fmt(run["max_rss_MB"], 0)]


def document(section: dict | None) -> list[str]:
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    b = section["warm_breakdown"]
    lines = [
        heading, "", measured_line(section), "",
        f"`{section['tramdyn_command']}` in a subprocess. Cold: numba's cache empty "
        "(`XDG_CACHE_HOME` a new temporary folder; tramdyn puts its numba cache there). "
        "Warm: the same command again. The breakdown comes from a child that does what the "
        "command does, with timestamps (import of `tramdyn.cli` and the engine; scenario; "
        "build incl. the contact-geometry tables; numba cache load and equilibrium from the "
        "run's attrs).", ""]
    rows = [run_row("cold (empty cache)", section["cold"], 1)]
    rows += [run_row("warm", r) for r in section["warm_cli"]]
    lines += table(["run", "total wall s", "compile / cache load s", "equilibrium s",
                    "stepping s", "total − stepping s", "peak RSS MB"], rows)
    lines += ["Warm start, process start to the first time step (best of "
              f"{len(section['warm_instrumented'])}):", ""]
    keys = ("interpreter_s", "import_s", "scenario_s", "build_s", "cache_load_s",
            "equilibrium_s", "to_first_step_s", "upper_bound_s")
    lines += table(["interpreter", "imports", "scenario", "build", "cache load", "equilibrium",
                    "to first step", "upper bound*"], [[fmt(b[k], 3) for k in keys]])
    lines += ["\\* everything in the process except the stepping and the writing (includes "
              "the assembly of the results after the last step).", ""]
    return lines
