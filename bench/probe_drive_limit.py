"""Issue 19: which drive state sets the error-controlled steps (tram35 ``edcs``, irregular
tangent): :mod:`bench.probe_step_limit` with the drive states named (wheel's i_d, i_q, z_d,
z_q; axle's ESCS integral and filter).

Run (from the repository root): ``python bench/probe_drive_limit.py --set track.curve=null``
(every option of probe_step_limit). ``--atol-currents A`` [A] sets the absolute tolerance of
the motor currents i_d, i_q alone (the default: ``solver.atol.drive`` x the base current), by
wrapping :meth:`Simulation.tolerance_arrays` (no source change, no recompilation).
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


def set_current_atol(amperes: float) -> None:
    """Every Simulation built from now on: atol of i_d and i_q = ``amperes``."""
    from tramdyn.drive.dcs import I_D, I_Q, WHEEL_STATES
    from tramdyn.sim.simulation import Simulation

    arrays = Simulation.tolerance_arrays

    def with_currents(self):
        atol, rtol = arrays(self)
        if self.drive.motors:
            for w in range(self.drive_layout.n_wheels):
                o = self.index_drive + WHEEL_STATES * w
                atol[o + I_D] = atol[o + I_Q] = amperes
        return atol, rtol

    Simulation.tolerance_arrays = with_currents


original = probe.state_names
probe.state_names = named_states

if __name__ == "__main__":
    import argparse

    pre = argparse.ArgumentParser(add_help=False)
    pre.add_argument("--atol-currents", type=float)
    known, rest = pre.parse_known_args()
    if known.atol_currents is not None:
        set_current_atol(known.atol_currents)
    probe.main(rest)
