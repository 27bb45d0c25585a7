"""Issue 19: J f (the exact directional derivative of the right-hand side along f) against
W f (the axle block's part of it, what the error-controlled engine's W holds) for the axle
roll-velocity rows, and the part that W leaves out: the vehicle position's column times V.

Run (from the repository root; STATES from ``bench/probe_step_limit.py --keep cross_level
--set solver.method=rk4 --set solver.time_step=4.1666666666666665e-05 --set
track.curve=null --save-states STATES``):

    python bench/probe_w_position.py STATES
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from bench.performance.common import build, overrides_for  # noqa: E402
from bench.probe_step_limit import edit_irregularity  # noqa: E402


def main(path: str) -> None:
    _, sim, _ = build([*overrides_for("tram35", None, 5.0), "track.curve=null"], "edcs")
    edit_irregularity(sim, ["cross_level"], {})
    recorded = np.load(path)
    times, states = recorded["time"], recorded["states"]
    nb = sim.vehicle.n_bodies
    blocks = sim.jacobian_blocks()
    axle_body = sim.vehicle.axle_body
    energies = slice(sim.index_energy, sim.index_energy + 2 * sim.vehicle.n_axles)
    for t in (3.0, 3.5, 4.0, 4.5):
        i = int(np.argmin(abs(times - t)))
        y = states[i].copy()
        f, _, _ = sim.evaluate(y, times[i])
        eps = 1e-4 / max(np.abs(f).max(), 1e-30)

        def directional(mask, y=y, f=f, eps=eps, i=i):
            d = np.where(mask, f, 0.0)
            plus, _, _ = sim.evaluate(y + eps * d, times[i])
            minus, _, _ = sim.evaluate(y - eps * d, times[i])
            return (plus - minus) / (2 * eps)

        every = np.ones(y.size, bool)
        every[energies] = False
        position = np.zeros(y.size, bool)
        position[sim.index_s] = True
        jf, js = directional(every), directional(position)
        parts = []
        for a in range(axle_body.size):
            row = 6 * nb + 6 * axle_body[a] + 3
            block = np.zeros(y.size, bool)
            block[blocks[a][blocks[a] >= 0]] = True
            wf = directional(block)
            parts.append(f"axle {a}: Jf {jf[row]:8.0f} Wf {wf[row]:8.0f} (df/ds)V {js[row]:8.0f}")
        print(f"t={times[i]:.3f} [rad/s^3]: " + " | ".join(parts))


if __name__ == "__main__":
    main(sys.argv[1])
