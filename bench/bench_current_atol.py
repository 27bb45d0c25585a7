"""Issue 19: the motor currents' absolute tolerance against rk4 at 1/24 ms, with
:mod:`bench.bench_tolerance_groups` (same cases, same output), plus ESCS/EDCS tangent cases
``e1`` ... ``e20`` (tram35, ``tangent`` preset with ``drive.mode=edcs``, seed N, 10 s; give them
their own ``--reference-cache``).

Run (from the repository root):

    python bench/bench_current_atol.py --atol-currents null --label default --cases tram35 --json J
    python bench/bench_current_atol.py --label iq1.76 --cases tram35 --json J
    python bench/bench_current_atol.py --label default --atol-currents null --cases e1 --json J \
        --reference-cache R

(``--atol-currents A`` is ``--set solver.atol.currents=A``; the label ``default`` of the results
is the value before the setting, 0.135 A, i.e. ``null``.)
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import bench.bench_tolerance_groups as groups  # noqa: E402
from bench.probe_drive_limit import with_current_atol  # noqa: E402

_case = groups.case


def case(short: str) -> tuple:
    if short[0] == "e" and short[1:].isdigit():
        return ("tram35", "tangent", ("drive.mode=edcs", f"track.irregularity.seed={short[1:]}"),
                10.0)
    return _case(short)


groups.case = case

if __name__ == "__main__":
    groups.main(with_current_atol(sys.argv[1:]))
