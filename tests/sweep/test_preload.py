"""The Dask worker preload (``dask worker --preload tramdyn.sweep.preload``)."""

from __future__ import annotations

import logging

from tramdyn.sweep import preload


def test_dask_setup_loads_the_engine_and_says_so(caplog):
    class Worker:  # the hook only receives the worker; it must not need more of it
        pass

    with caplog.at_level(logging.INFO, logger="distributed.worker"):
        preload.dask_setup(Worker())
    assert "tramdyn engine loaded in" in caplog.text
    # loaded: a second time costs no compilation or kernel loading
    assert preload.load_engine() < 5.0
