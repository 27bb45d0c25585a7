"""Issue 19 investigation (run from /tmp with the rk4 states of bench/probe_step_limit.py --save-states): J f (exact, directional FD) against W f (the axle block only) for the axle roll-velocity rows,
on states of the rk4 run (cross-level only)."""
import sys, numpy as np
sys.path.insert(0, "/work/wt/i19-steps")
from bench.performance.common import build, overrides_for
from bench.probe_step_limit import edit_irregularity
_, sim, _ = build([*overrides_for("tram35", None, 5.0), "track.curve=null"], "edcs")
edit_irregularity(sim, ["cross_level"], {})
z = np.load(sys.argv[1] if len(sys.argv) > 1 else "cl5k_rk4.npz"); T, X = z["time"], z["states"]
nb = sim.vehicle.n_bodies; blocks = sim.jacobian_blocks(); ab = sim.vehicle.axle_body
gamma = 1 + 1 / np.sqrt(2)
for t in (3.0, 3.5, 4.0, 4.5):
    i = int(np.argmin(abs(T - t))); y = X[i].copy()
    f, _, _ = sim.evaluate(y, T[i])
    eps = 1e-7 / max(np.abs(f).max(), 1e-30) * 1e3
    def directional(mask):
        d = np.where(mask, f, 0.0)
        fp, _, _ = sim.evaluate(y + eps * d, T[i]); fm, _, _ = sim.evaluate(y - eps * d, T[i])
        return (fp - fm) / (2 * eps)
    all_mask = np.ones(y.size, bool); all_mask[sim.index_energy:sim.index_energy + 2 * sim.vehicle.n_axles] = False
    Jf = directional(all_mask)
    s_only = np.zeros(y.size, bool); s_only[sim.index_s] = True
    Js = directional(s_only)
    line = []
    for a in range(4):
        r = 6 * nb + 6 * ab[a] + 3
        block = np.zeros(y.size, bool); block[blocks[a][blocks[a] >= 0]] = True
        Wf = directional(block)
        line.append(f"axle {a}: Jf {Jf[r]:9.0f}  Wf(block) {Wf[r]:9.0f}  (dF/ds)V {Js[r]:9.0f}")
    print(f"t={T[i]:.3f}: " + " | ".join(line))
