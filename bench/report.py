"""What every benchmark records and how it writes it: the machine, the checkout, the time, JSON
results and Markdown tables.

The one writer of the bench scripts' results (``bench/results/*.json``) and of the Markdown they
print or put on a page (docs/performance.md, the table of bench_route_memory.py). Only the
standard library at import: bench/performance pins its process to one core and sets the thread
counts before numba or numpy are imported, and imports this module first.
"""

from __future__ import annotations

import datetime
import json
import os
import platform
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "bench" / "results"


# -- the machine, the checkout, the time --------------------------------------------------------
def cpu_model() -> str:
    """The processor's model name (``/proc/cpuinfo``), else what ``platform`` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine_summary() -> str:
    """``<cpu model>, <n> cores, <system>``: the machine in one line."""
    return f"{cpu_model()}, {os.cpu_count()} cores, {platform.system()}"


def git_output(*args: str, root: Path = ROOT) -> str:
    """The stripped output of a read-only git command in ``root`` ('' if git fails)."""
    try:
        out = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True,
                             timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        return ""
    return out.stdout.strip() if out.returncode == 0 else ""


def git_state(root: Path = ROOT, sources: str = "src") -> dict:
    """Commit (short) and the locally modified files under ``sources`` of the checkout."""
    status = git_output("status", "--porcelain", "--", sources, root=root)
    return {"commit": git_output("rev-parse", "--short", "HEAD", root=root) or None,
            "modified_sources": [line[3:] for line in status.splitlines() if line.strip()]}


def now() -> str:
    """Local time with its offset, to the second (ISO 8601)."""
    return datetime.datetime.now().astimezone().isoformat(timespec="seconds")


def load_average() -> list[float]:
    """The 1, 5 and 15 min load averages, rounded to 0.01."""
    return [round(x, 2) for x in os.getloadavg()]


# -- JSON --------------------------------------------------------------------------------------
def read_json(path: Path, missing: dict | None = None) -> dict:
    """The JSON object in ``path``; ``missing`` (default ``{}``) when there is no such file."""
    path = Path(path)
    if not path.is_file():
        return {} if missing is None else missing
    return json.loads(path.read_text(encoding="utf-8"))


def json_text(data, indent: int = 2) -> str:
    """``data`` as the results files hold it: indented, numpy scalars as floats, final
    newline."""
    return json.dumps(data, indent=indent, default=float) + "\n"


def write_json(path: Path, data, indent: int = 2) -> None:
    """Write ``data`` to ``path`` atomically (an interrupted run keeps the previous file)."""
    from tramdyn.io import write_text_atomic

    write_text_atomic(path, json_text(data, indent))


# -- Markdown ----------------------------------------------------------------------------------
def table(header: list[str], rows: list[list]) -> list[str]:
    """A Markdown table (one line per row) and the blank line after it."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines + [""]


def fmt(value, digits: int = 2) -> str:
    """A float with ``digits`` decimals, other values as they print, None as '–'."""
    if value is None:
        return "–"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def pct(value) -> str:
    """A relative value as a signed percentage with 3 decimals, None as '–'."""
    return "–" if value is None else f"{100 * value:+.3f} %"


def write_page(path: Path, lines: list[str]) -> None:
    """Write a Markdown page atomically: the lines, trailing blank lines cut, one newline."""
    from tramdyn.io import write_text_atomic

    write_text_atomic(path, "\n".join(lines).rstrip() + "\n")
