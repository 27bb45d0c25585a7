"""Issue 19: which drive state sets the error-controlled steps (tram35 ``edcs``, irregular
tangent): :mod:`bench.probe_step_limit` with the drive states named (wheel's i_d, i_q, z_d,
z_q; axle's ESCS integral and filter).

Run (from the repository root): ``python bench/probe_drive_limit.py --set track.curve=null``
(every option of probe_step_limit). ``--atol-currents A`` is ``--set solver.atol.currents=A``
[A], the motor currents' own tolerance (``null``: ``solver.atol.drive`` x the base current,
0.135 A, the value before the setting).
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import bench.probe_step_limit as probe  # noqa: E402

WHEEL_NAMES = ("i_d", "i_q", "z_d", "z_q")
AXLE_NAMES = ("escs integral", "escs filter")


def drive_names(sim) -> dict[int, str]:
    from tramdyn.drive.dcs import AXLE_STATES, WHEEL_STATES

    names = {}
    layout = sim.drive_layout
    for w in range(layout.n_wheels):
        for k, name in enumerate(WHEEL_NAMES):
            names[sim.index_drive + WHEEL_STATES * w + k] = f"{name} [wheel {w}]"
    for a in range(layout.n_axles):
        for k, name in enumerate(AXLE_NAMES):
            names[sim.index_drive + layout.axle_start + AXLE_STATES * a + k] = f"{name} [axle {a}]"
    return names


def named_states(sim) -> dict[int, str]:
    names = original(sim)
    names.update(drive_names(sim))
    return names


def with_current_atol(argv: list[str]) -> list[str]:
    """``argv`` with ``--atol-currents A`` turned into the scenario override
    ``--set solver.atol.currents=A``."""
    import argparse

    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--atol-currents")
    known, rest = pre.parse_known_args(argv)
    if known.atol_currents is not None:
        rest += ["--set", f"solver.atol.currents={known.atol_currents}"]
    return rest


original = probe.state_names
probe.state_names = named_states

if __name__ == "__main__":
    probe.main(with_current_atol(sys.argv[1:]))
