"""Where the rejected steps of the error-controlled default are (issue 19, W's position column):
for each case, with ``solver.position_column`` on and off, the rejected attempts by the state
group of their largest error ratio, by what preceded them (a growth of the step, a landing on a
stop, a fresh Jacobian or factorisation), and the attempt's size against the last accepted one.

Run (from the repository root): ``python bench/probe_rejections.py --cases tram35,t1``.
Prints a table; ``--save DIR`` keeps the step logs (``<case>-<on|off>.npy``).
"""

from __future__ import annotations

import argparse
import collections
import os
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

for _name in ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"


def step_log(short: str, on: bool, duration: float | None, controller: dict | None = None):
    import numpy as np

    from bench.bench_tolerance_groups import case, state_groups
    from bench.performance.common import build, overrides_for
    from tramdyn.sim.adaptive import CONTROLLER, N_LOG

    vehicle, preset, extra, full = case(short)
    duration = duration or full
    _, sim, _ = build([*overrides_for(vehicle, None, duration, None), *extra,
                       f"solver.position_column={'true' if on else 'false'}"], preset)
    sim.step_log = np.zeros((int(60000 * duration), N_LOG))
    saved = dict(CONTROLLER)
    CONTROLLER.update(controller or {})  # copied into the run's settings array
    try:
        data = sim.run()
    finally:
        CONTROLLER.clear()
        CONTROLLER.update(saved)
    owner = {}
    for name, indices in state_groups(sim).items():
        for k in indices:
            owner[k] = name
    return sim.step_log[: sim._step_log_count[0]].copy(), owner, data.attrs


def analyse(log, owner) -> dict:
    import numpy as np

    from tramdyn.sim.adaptive import L_JACOBIAN, L_OUTCOME, L_STEP, L_STOP, L_WORST

    out = collections.OrderedDict()
    rejected = np.flatnonzero(log[:, L_OUTCOME] == 1.0)
    accepted = log[:, L_OUTCOME] == 0.0
    out["attempts"] = len(log)
    out["rejected"] = len(rejected)
    groups = collections.Counter(owner.get(int(log[k, L_WORST]), "?") for k in rejected)
    out["rejected by group"] = dict(groups.most_common(5))
    after = collections.Counter()
    ratios = []
    for k in rejected:
        if k == 0:
            continue
        previous = k - 1
        if log[previous, L_OUTCOME] == 1.0:
            after["after a rejection"] += 1
            continue
        last = previous
        while last >= 0 and not accepted[last]:
            last -= 1
        ratio = log[k, L_STEP] / log[last, L_STEP]
        ratios.append(ratio)
        if log[last, L_STOP] != 0.0:
            after["after a landing"] += 1
        elif ratio > 1.0 + 1e-6:
            after["after a growth"] += 1
        else:
            after["same step"] += 1
        if log[k, L_JACOBIAN] == 1.0:
            after["new Jacobian"] += 1
    out["first rejections after"] = dict(after)
    if ratios:
        out["step / last accepted (median)"] = float(np.median(ratios))
    free = accepted & (log[:, L_STOP] == 0.0)
    out["free accepted"] = int(free.sum())
    out["landings"] = int((accepted & (log[:, L_STOP] != 0.0)).sum())
    return out


def main(argv: list[str] | None = None) -> None:
    import numpy as np

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default="tram35,t1")
    p.add_argument("--duration", type=float, default=None, help="[s] (default: the case's)")
    p.add_argument("--only", choices=("on", "off"), default=None)
    p.add_argument("--save", type=Path, default=None)
    p.add_argument("--controller", action="append", default=[],
                   help="KEY=VALUE of tramdyn.sim.adaptive.CONTROLLER (repeat)")
    options = p.parse_args(argv)
    controller = {k: float(v) for k, v in (item.split("=") for item in options.controller)}
    for short in options.cases.split(","):
        for on in (True, False):
            if options.only and options.only != ("on" if on else "off"):
                continue
            log, owner, attrs = step_log(short, on, options.duration, controller)
            if options.save:
                options.save.mkdir(parents=True, exist_ok=True)
                np.save(options.save / f"{short}-{'on' if on else 'off'}.npy", log)
            print(short, "column on" if on else "column off", f"RHS {attrs['n_rhs']}",
                  f"factorisations {attrs['n_factorizations']}",
                  f"Jacobians {attrs['n_jacobians']}")
            for key, value in analyse(log, owner).items():
                print("   ", key, value)


if __name__ == "__main__":
    main()
