"""Issue 19: J f (the exact directional derivative of the right-hand side along f) against
W f (what the error-controlled engine's W holds: the axle's block, the speed column and the
position column) for the drive rows (i_d, i_q, z_d, z_q of every wheel, the ESCS integral and
filter of every axle) and, for comparison, the wheel-spin and axle roll-velocity rows.

Run (from the repository root; STATES from ``bench/probe_step_limit.py --set track.curve=null
--set solver.method=rk4 --set solver.time_step=4.1666666666666665e-05 --set
solver.output_rate=2000 --duration 4 --save-states STATES``):

    python bench/probe_w_drive.py STATES

Prints, per row kind, the median and largest |J f − W f| / max|J f| over the rows of that kind
and the chosen instants, and |J f| against the row's atol per step of 1 ms (how much of the
tolerance the row's curvature spends).
"""

from __future__ import annotations

import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from bench.performance.common import build, overrides_for  # noqa: E402


def row_kinds(sim) -> dict[str, list[int]]:
    from tramdyn.drive.dcs import AXLE_STATES, WHEEL_STATES

    nb = sim.vehicle.n_bodies
    layout = sim.drive_layout
    kinds = {name: [] for name in ("i_d", "i_q", "z_d", "z_q", "escs integral", "escs filter")}
    for w in range(layout.n_wheels):
        for k, name in enumerate(("i_d", "i_q", "z_d", "z_q")):
            kinds[name].append(sim.index_drive + WHEEL_STATES * w + k)
    for a in range(layout.n_axles):
        for k, name in enumerate(("escs integral", "escs filter")):
            kinds[name].append(sim.index_drive + layout.axle_start + AXLE_STATES * a + k)
    kinds["spins"] = list(range(12 * nb, sim.index_s))
    kinds["axle roll velocity"] = [6 * nb + 6 * int(b) + 3 for b in sim.vehicle.axle_body]
    return kinds


def main(path: str) -> None:
    _, sim, _ = build([*overrides_for("tram35", None, 5.0), "track.curve=null"], "edcs")
    recorded = np.load(path)
    times, states = recorded["time"], recorded["states"]
    blocks = sim.jacobian_blocks()
    energies = np.zeros(states.shape[1], bool)
    energies[sim.index_energy: sim.index_drive] = True
    energies[sim.index_electrical:] = True
    kinds = row_kinds(sim)
    owner = {}
    for a in range(blocks.shape[0]):
        for k in blocks[a][blocks[a] >= 0]:
            owner[int(k)] = a
    gaps = {name: [] for name in kinds}
    sizes = {name: [] for name in kinds}
    for t in np.arange(1.0, 4.0, 0.25):
        i = int(np.argmin(abs(times - t)))
        y = states[i].copy()
        f, _, _ = sim.evaluate(y, times[i])
        eps = 1e-4 / max(np.abs(np.where(energies, 0.0, f)).max(), 1e-30)

        def directional(mask, y=y, f=f, eps=eps, i=i):
            d = np.where(mask, f, 0.0)
            plus, _, _ = sim.evaluate(y + eps * d, times[i])
            minus, _, _ = sim.evaluate(y - eps * d, times[i])
            return (plus - minus) / (2 * eps)

        jf = directional(~energies)
        wf = np.zeros_like(jf)
        for a in range(blocks.shape[0]):
            mask = np.zeros(y.size, bool)
            mask[blocks[a][blocks[a] >= 0]] = True
            mask[sim.index_speed] = mask[sim.index_s] = True
            part = directional(mask)
            rows = blocks[a][blocks[a] >= 0]
            wf[rows] = part[rows]
        for name, rows in kinds.items():
            rows = np.asarray(rows)
            scale = max(np.abs(jf[rows]).max(), 1e-300)
            gaps[name].append(np.abs(jf[rows] - wf[rows]) / scale)
            sizes[name].append(np.abs(jf[rows]))
        print(f"t={times[i]:.3f}: " + ", ".join(
            f"{n} {np.max(np.abs(jf[r] - wf[r])) / max(np.abs(jf[r]).max(), 1e-300):.1e}"
            for n, r in kinds.items()), flush=True)
    print("row kind: median / largest |Jf - Wf| / max|Jf|, median |Jf| of the rows")
    for name in kinds:
        g = np.concatenate(gaps[name])
        s = np.concatenate(sizes[name])
        print(f"  {name:<20} {np.median(g):.2e} / {g.max():.2e}, |Jf| median {np.median(s):.3e}")


if __name__ == "__main__":
    main(sys.argv[1])
