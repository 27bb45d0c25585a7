"""Dask worker preload: import the engine and load its compiled kernels when a worker starts.

    dask worker tcp://HEAD:8786 --nthreads 1 --nworkers 8 --preload tramdyn.sweep.preload

A new worker process otherwise spends its first case importing tramdyn (about 1.6 s) and
loading the numba kernels from the cache (or compiling them, 35-40 s, when the cache is empty);
with the preload that happens before the worker joins the scheduler, so every case a study
sends it runs at full speed and a running cluster serves many studies, each from a fresh
``tramdyn sweep`` process, without paying it again (docs/sweep.md, Throughput).
"""

from __future__ import annotations

import time

#: simulated time of the loading run [s]: its first steps call every kernel of a run
PRELOAD_DURATION = 0.02


def load_engine() -> float:
    """Import the engine and run the single-module vehicle for :data:`PRELOAD_DURATION`;
    returns the seconds spent. The kernels are typed on plain arrays, so one vehicle loads
    them for every vehicle."""
    start = time.perf_counter()
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario
    from tramdyn.sweep.metrics import compute_metrics  # noqa: F401 - imported for the cases
    from tramdyn.sweep.run import _netcdf_bytes  # noqa: F401 - the results encoding too

    spec = load_scenario("edcs", ["vehicle.name=module-a", f"duration={PRELOAD_DURATION}"])
    build_simulation(spec).run()
    return time.perf_counter() - start


def dask_setup(worker) -> None:  # the hook ``dask worker --preload`` calls
    import logging

    seconds = load_engine()
    logging.getLogger("distributed.worker").info("tramdyn engine loaded in %.2f s", seconds)
