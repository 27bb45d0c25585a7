"""f. Peak memory: the resident set of a 15 s tram35 ``edcs`` run with the default recording,
in a child process with a warm cache (issue 8: < 500 MB)."""

from __future__ import annotations

import tempfile
from pathlib import Path

from bench.performance.common import (
    PRESET,
    chosen_methods,
    measured_line,
    not_measured,
    run_attrs,
    run_child,
    target,
    tramdyn_command,
    warm_up,
)

NAME = "memory"
TITLE = "f. Peak memory"


def measure(options) -> dict:  # noqa: ARG001  (every section: measure(options))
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


def targets(section: dict | None) -> list[dict]:
    if not section:
        return [target("peak memory, tram35 edcs 15 s", "< 500 MB", "–", None)]
    run = section["run"]
    return [target("peak memory, tram35 edcs 15 s, default recording", "< 500 MB",
                   f"{run['max_rss_MB']:.0f} MB",
                   run["max_rss_MB"] < 500.0 and run["exit_code"] == 0)]


def document(section: dict | None, startup: dict | None) -> list[str]:
    """The memory part; ``startup`` (section e) adds the cold run's peak."""
    heading = f"## {TITLE}"
    if not section:
        return not_measured(heading, NAME)
    run = section["run"]
    text = (f"`{section['tramdyn_command']}` (warm cache, default recording at 200 Hz): peak "
            "resident set size of the process (`os.wait4`, `ru_maxrss`) "
            f"**{run['max_rss_MB']:.0f} MB**; wall {run['wall_s']:.1f} s (stepping "
            f"{run['attrs']['wall_time_s']:.1f} s); results file {run['file_MB']:.1f} MB.")
    if startup:
        text += (f" The same command with an empty numba cache (section e) peaks at "
                 f"{startup['cold']['max_rss_MB']:.0f} MB: compiling the kernels takes "
                 "the extra memory.")
    return [heading, "", measured_line(section), "", text, ""]
