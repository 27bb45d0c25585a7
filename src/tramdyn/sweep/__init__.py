"""Parameter studies on Dask: study files, runs with resume, metrics, EDCS threshold tuning.

See docs/sweep.md. The names below are imported on first use (PEP 562): the client of a study
(``tramdyn sweep``) needs only the study and the run loop, not the engine that the metrics and
the cases import, which would cost it 1.4 s at start; the Dask imports happen inside
:func:`run_study`.
"""

from __future__ import annotations

import importlib
from typing import Any

_WHERE = {
    "METRICS": "metrics",
    "compute_metrics": "metrics",
    "SweepSummary": "run",
    "read_results": "run",
    "run_case": "run",
    "run_study": "run",
    "Case": "study",
    "Study": "study",
    "case_hash": "study",
    "load_study": "study",
    "envelope_markdown": "envelope",
    "envelope_table": "envelope",
    "EdcsTuning": "tune",
    "Interval": "tune",
    "margins_from_rows": "tune",
    "plot_tuning": "tune",
    "tune_edcs": "tune",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str) -> Any:
    if name not in _WHERE:
        raise AttributeError(f"module 'tramdyn.sweep' has no attribute {name!r}")
    return getattr(importlib.import_module(f"tramdyn.sweep.{_WHERE[name]}"), name)


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
