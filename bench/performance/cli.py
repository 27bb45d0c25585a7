"""The command line of ``python bench/bench_performance.py`` / ``python -m bench.performance``."""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import bench.performance
from bench.performance.common import (
    COMMAND,
    DOC,
    REFERENCE_CACHE,
    RESULTS,
    machine,
    pin_to_one_core,
    source_digest,
)
from bench.performance.page import write_docs
from bench.performance.sections import SECTIONS
from bench.performance.startup import child_startup
from bench.performance.targets import targets, verdict
from bench.report import load_average, now, read_json, write_json


def floats(text: str) -> list[float]:
    return [float(x) for x in text.split(",") if x.strip()]


def words(text: str) -> list[str]:
    return [x.strip() for x in text.split(",") if x.strip()]


def parser() -> argparse.ArgumentParser:
    doc = bench.performance.__doc__
    p = argparse.ArgumentParser(
        prog=COMMAND.split()[-1], description=doc.split("\n\n")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter, epilog=doc.split("\n\n", 1)[1])
    for name in SECTIONS:
        p.add_argument(f"--{name}", action="store_true", help=f"run section {name}")
    p.add_argument("--all", action="store_true", help="every section, kernels included")
    p.add_argument("--docs", action="store_true",
                   help="write docs/performance.md from the JSON (alone: nothing is run)")
    p.add_argument("--quick", action="store_true",
                   help="short durations, one repeat (marked as quick in the JSON)")
    p.add_argument("--methods", default="all",
                   help="tramdyn integrators for a, b, d: all, default or a comma list")
    p.add_argument("--duration", type=float, default=None, help="a, b: simulated s [15]")
    p.add_argument("--repeat", type=int, default=None, help="a: runs per case [3]")
    p.add_argument("--durations", type=floats, default=None, help="c: [10,20,40]")
    p.add_argument("--layouts", type=words, default=["A", "ABA", "ABABA", "ABABABA"],
                   help="c: vehicle layouts")
    p.add_argument("--size-duration", type=float, default=None, help="c: simulated s [10]")
    p.add_argument("--scaling-repeat", type=int, default=None, help="c: best of [1]")
    p.add_argument("--ivp-methods", type=words, default=["RK45", "LSODA", "BDF"])
    p.add_argument("--ivp-vehicles", type=words, default=["module-a", "tram35"])
    p.add_argument("--ivp-window", type=float, default=None, help="d: simulated s [1]")
    p.add_argument("--ivp-cap", type=float, default=None, help="d: wall s per run [120]")
    p.add_argument("--ivp-rtol", type=float, default=1e-6)
    p.add_argument("--startup-repeat", type=int, default=2)
    p.add_argument("--kernel-calls", type=int, default=200_000)
    p.add_argument("--refresh-reference", action="store_true",
                   help="b: recompute the tight reference even if cached")
    p.add_argument("--reuse-reference", action="store_true",
                   help="b: use a cached reference although the engine changed (marked)")
    p.add_argument("--reference-cache", type=Path, default=REFERENCE_CACHE)
    p.add_argument("--cpu", type=int, default=None, help="core to pin to [first allowed]")
    p.add_argument("--json", type=Path, default=RESULTS)
    p.add_argument("--doc", type=Path, default=DOC)
    p.add_argument("--child-startup", default=None, help=argparse.SUPPRESS)
    return p


def parse(argv: list[str] | None) -> argparse.Namespace:
    options = parser().parse_args(argv)
    quick = options.quick
    defaults = {"duration": 5.0 if quick else 15.0, "repeat": 1 if quick else 3,
                "durations": [2.0, 4.0, 8.0] if quick else [10.0, 20.0, 40.0],
                "size_duration": 2.0 if quick else 10.0, "scaling_repeat": 1,
                "ivp_window": 0.2 if quick else 1.0, "ivp_cap": 30.0 if quick else 120.0}
    for key, value in defaults.items():
        if getattr(options, key) is None:
            setattr(options, key, value)
    return options


def chosen_sections(options) -> list[str]:
    """The sections to run; none named and no ``--docs``: a-f and the page."""
    chosen = [name for name in SECTIONS if getattr(options, name)]
    if options.all:
        return list(SECTIONS)
    if not chosen and not options.docs:
        options.docs = True
        return [name for name in SECTIONS if name != "kernels"]
    return chosen


def run_section(name: str, options, info: dict, argv: list[str]) -> dict | None:
    """One section's results with when, where and how they were measured (None: it failed;
    the JSON keeps its previous results)."""
    print(f"[{name}]", flush=True)
    start_load = load_average()
    started = now()
    start = time.perf_counter()
    digest = source_digest()
    try:
        result = SECTIONS[name].measure(options)
    except (Exception, SystemExit) as exc:  # keep the other sections (and the old result)
        import traceback

        traceback.print_exc()
        print(f"section {name} failed ({exc}); its previous results are kept", flush=True)
        return None
    result.setdefault("source_changed_during_measurement", source_digest() != digest)
    result.update(measured_at=started, load_average_start=start_load,
                  load_average_end=load_average(), section_wall_s=time.perf_counter() - start,
                  machine=info, quick=options.quick, command=f"{COMMAND} " + " ".join(argv))
    return result


def print_targets(report: dict) -> None:
    print("\ntargets:")
    for t in targets(report):
        print(f"  {verdict(t['pass']):<12} {t['name']}: {t['measured']} (wanted "
              f"{t['target']}) {t['note']}")


def measure_and_report(options, argv: list[str], machine_of: Callable[[], dict]) -> None:
    """Run the chosen sections (``machine_of()``: the machine and checkout they record), merge
    each into the JSON as it ends, then the page and the targets."""
    chosen = chosen_sections(options)
    report = read_json(options.json)
    report.setdefault("sections", {})
    info = None
    if chosen:
        info = machine_of()
        report["machine"] = info
        print(f"{info['cpu_model']}, pinned to core {info['pinned_core']} of "
              f"{info['cores_allowed']}, load {load_average()}, commit {info['commit']}"
              f"{' (modified sources)' if info['modified_sources'] else ''}")
    failed = []
    for name in chosen:
        result = run_section(name, options, info, argv)
        if result is None:
            failed.append(name)
            continue
        report["sections"][name] = result
        # after every section: a later failure keeps what was measured
        write_json(options.json, report)
    if options.docs:
        write_docs(report, options.doc)
        print(f"wrote {options.doc}")
    if report["sections"]:
        print_targets(report)
    if failed:
        raise SystemExit(f"failed sections: {', '.join(failed)}")


def main(argv: list[str] | None = None) -> None:
    options = parse(argv)
    if options.child_startup:  # child of section e: no pinning of its own (inherited)
        child_startup(options.child_startup)
        return
    assert "numba" not in sys.modules, "numba imported before the thread settings"
    core, allowed = pin_to_one_core(options.cpu)
    measure_and_report(options, sys.argv[1:] if argv is None else argv,
                       lambda: machine(core, allowed))
