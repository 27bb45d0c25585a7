"""Kernels: the per-call cost of the contact and drive kernels, from bench_wheel_contact.py and
bench_drive.py run as subprocesses (no target; shown on the page)."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from bench.performance.common import ROOT, measured_line, not_measured, run_child
from bench.report import fmt, read_json, table

NAME = "kernels"
TITLE = "Kernels"
#: script name -> its extra arguments
SCRIPTS = {"wheel_contact": lambda options: ["--calls", str(options.kernel_calls)],
           "drive": lambda options: ["--quick"]}


def measure(options) -> dict:
    out = {}
    with tempfile.TemporaryDirectory(prefix="tramdyn-bench-") as folder:
        for name, extra in SCRIPTS.items():
            path = Path(folder) / f"{name}.json"
            command = [sys.executable, str(ROOT / "bench" / f"bench_{name}.py"),
                       *extra(options), "--json", str(path)]
            result = run_child(command)
            if result["exit_code"] != 0:  # once more: a cache rewritten meanwhile by another job
                result = run_child(command)
            if result["exit_code"] != 0 or not path.is_file():
                last = (result["stderr"].strip().splitlines() or [""])[-1][:200]
                out[name] = {"failed": f"exit code {result['exit_code']}: {last}"}
                print(f"  bench_{name}.py FAILED: {out[name]['failed']}", flush=True)
                continue
            out[name] = read_json(path)
            print(f"  bench_{name}.py done ({result['wall_s']:.1f} s)", flush=True)
    return out


def document(section: dict | None) -> list[str]:
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    lines = [heading, "", measured_line(section), ""]
    rows = [[f"`bench/bench_{name}.py`", f"failed ({section[name]['failed']})", ""]
            for name in SCRIPTS if "failed" in section.get(name, {})]
    for law, r in section.get("wheel_contact", {}).get("results", {}).items():
        rows.append([f"wheel_contact ({law}): geometry lookup + multi-Hertz + creepages + "
                     "creep forces, one wheel", fmt(r["ns_per_call"] / 1e3, 2),
                     "`bench/bench_wheel_contact.py`"])
    for name, ns in section.get("drive", {}).get("ns_per_call", {}).items():
        rows.append([name, fmt(ns / 1e3, 2), "`bench/bench_drive.py --quick`"])
    return lines + table(["kernel", "µs per call", "script"], rows)
