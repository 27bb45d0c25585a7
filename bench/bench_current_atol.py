"""Issue 19: the motor currents' absolute tolerance against rk4 at 1/24 ms, with
:mod:`bench.bench_tolerance_groups` (same cases, same output), plus ESCS/EDCS tangent cases
``e1`` ... ``e20`` (tram35, ``tangent`` preset with ``drive.mode=edcs``, seed N, 10 s; give them
their own ``--reference-cache``).

Run (from the repository root):

    python bench/bench_current_atol.py --label default --cases tram35 --json J
    python bench/bench_current_atol.py --atol-currents 1.76 --label iq1.76 --cases tram35 --json J
    python bench/bench_current_atol.py --label default --cases e1 --json J --reference-cache R
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import bench.bench_tolerance_groups as groups  # noqa: E402
from bench.probe_drive_limit import set_current_atol  # noqa: E402

_case = groups.case


def case(short: str) -> tuple:
    if short[0] == "e" and short[1:].isdigit():
        return ("tram35", "tangent", ("drive.mode=edcs", f"track.irregularity.seed={short[1:]}"),
                10.0)
    return _case(short)


groups.case = case

if __name__ == "__main__":
    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--atol-currents", type=float)
    known, rest = pre.parse_known_args()
    if known.atol_currents is not None:
        set_current_atol(known.atol_currents)
    groups.main(rest)
